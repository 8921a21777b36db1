"""Scores and matches made by hand for the game's tests (no tests here)."""

from __future__ import annotations

import numpy as np

from gesture_gym.game.match import Match, MatchConfig, TurnResult
from gesture_gym.game.plans import LanePlan, TurnPlan
from gesture_gym.game.scoring import Score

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
