"""Tests of gesture_gym/game/outcome.py (a test's marker says its campaign: mutant, hardening, property)."""

from __future__ import annotations

import numpy as np
import pytest

from gesture_gym.game import modes
from gesture_gym.game.match import Match, MatchConfig, TurnResult
from gesture_gym.game.outcome import decide
from gesture_gym.game.plans import LanePlan, TurnPlan
from gesture_gym.game.scoring import Score

# Mutants: Tests written for the mutation bench's survivors in
# gesture_gym/game (match, scoring, outcome, plans): what results.json and the lesson report read from a
# score, the totals over rounds, who won and how.


UP, DOWN = np.array([1.0, 0.0, 0.0]), np.array([-1.0, 0.0, 0.0])


def pendulum(obs_seq, reward: float = -2.0, dt: float = 0.05, env: str = "pendulum") -> Score:
    s = Score.for_env(env, dt)
    for obs in obs_seq:
        s.add(obs, reward, False)
    return s


def scored(points: dict[str, float]) -> dict[str, Score]:
    out = {}
    for who, ret in points.items():
        s = Score.for_env("pendulum", 0.05)
        s.add(DOWN, ret, False)
        out[who] = s
    return out


def result(r: int, points: dict[str, float]) -> TurnResult:
    return TurnResult(TurnPlan(r, 1, 100 * (r - 1), tuple(LanePlan((p,)) for p in points)), scored(points))


def match(mode: str, rounds: int, *turns: dict[str, float]) -> Match:
    m = Match(MatchConfig("pendulum", mode, rounds=rounds))
    for i, points in enumerate(turns):
        m.results.append(result(i + 1, points))
        m.index += 1
    return m


@pytest.mark.mutant
def test_nothing_played_and_a_player_alone():
    assert decide([], lambda r: None, modes.get("versus")).decided == "nothing"
    alone = match("solo", 1, {"p1": -10.0}).outcome()
    assert (alone.decided, alone.winner, set(alone.totals)) == ("alone", None, {"p1"})
