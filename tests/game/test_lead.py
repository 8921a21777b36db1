"""Who is ahead, at a glance: a score that builds up from 0 over a round to the round's own score (not
the score of the steps so far, which swings early), and the running margin in the header."""

from __future__ import annotations

import re
from itertools import pairwise

import gymnasium as gym
import numpy as np
import pygame
import pytest

from gesture_gym.game.lead import lead, lead_text, round_points
from gesture_gym.game.scoring import Score
from tests.game_kit import key, make_game, screen, ticks


@pytest.fixture(autouse=True)
def display():
    screen()
    yield


def _played(torque: float, steps: int, seed: int = 0) -> list[Score]:
    """A real Pendulum-v1 episode under a constant torque: the score after each step."""
    env = gym.make("Pendulum-v1")
    obs, _ = env.reset(seed=seed)
    score, out = Score.for_env("pendulum", 0.05), []
    for _ in range(steps):
        nxt, r, term, _, info = env.step(np.array([torque], np.float32))
        score.add(obs, r, term, info)
        obs = nxt
        out.append(Score(**{**score.__dict__}))
    env.close()
    return out


def test_the_round_score_builds_up_from_zero_to_the_rounds_score() -> None:
    steps = 200
    scores = _played(0.0, steps)
    built = [round_points(s, steps) for s in scores]
    assert abs(built[0]) < 1.0 and built[-1] == pytest.approx(scores[-1].normalised)
    early = [s.normalised for s in scores[:10]]  # the score of the steps so far: 100 falling to 64
    assert max(early) - min(early) > 30 and max(built[:10]) - min(built[:10]) < 5  # it swung; this did not
    assert max(built[:10]) < scores[-1].normalised  # nor does it promise early what the round won't give
    assert max(abs(b - a) for a, b in pairwise(built)) < 1.0  # a step moves it by less than a point


def test_the_margin_names_who_is_ahead() -> None:
    steps = 200
    idle, pushed = _played(0.0, 100)[-1], _played(2.0, 100)[-1]
    d = lead({"p1": idle, "agent": pushed}, steps)
    ahead = "p1" if round_points(idle, steps) > round_points(pushed, steps) else "agent"
    assert d.leader == ahead and d.gap > 0.5
    assert lead_text(d, str.upper) == f"{ahead.upper()} ahead by {d.gap:.0f} points"
    assert lead_text(lead({"p1": idle, "agent": idle}, steps), str.upper) == "level pegging"


@pytest.mark.parametrize(("env", "said"), [("hvac", "AGENT ahead by 3.7 cost + K·h"),
                                           ("cstr", "AGENT ahead by 3.7 in return")])
def test_the_margin_of_a_family_without_a_score_says_its_unit(env, said) -> None:
    """HVAC's lead is in its bill (the return is minus cost and K·h); the CSTR's in its return."""
    you, agent = Score.for_env(env, 0.1), Score.for_env(env, 0.1)
    you.ret, agent.ret = -10.0, -6.3
    assert lead_text(lead({"p1": you, "agent": agent}, 100), str.upper) == said


def test_the_header_shows_the_running_margin_while_a_versus_round_plays(tmp_path) -> None:
    game = make_game(tmp_path, camera=False, mode="versus", rounds=1, round_seconds=5.0)
    ticks(game, 1.5, script={0.1: [key(pygame.K_RIGHT)]})
    frame = game.presenter.frame()
    assert re.fullmatch(r"(YOU|AGENT) ahead by \d+ points|level pegging", frame.turn_text), frame.turn_text
    assert [lane.big_label for lane in frame.lanes] == ["score so far / 100"] * 2
