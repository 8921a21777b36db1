"""The sentences on screen: a match's headline gives the figures per round, in the family's unit."""

from __future__ import annotations

import numpy as np

from gesture_gym.game.modes import get as mode_rules
from gesture_gym.game.outcome import decide
from gesture_gym.game.scoring import Score
from gesture_gym.ui.text import outcome_headline


class _Result:
    """A played turn as decide() reads it: its plan's round and each owner's score."""

    def __init__(self, r: int, scores: dict[str, Score]) -> None:
        self.plan = type("Plan", (), {"round": r})()
        self.scores = scores


def _pendulum_round(upright_steps: int, ret: float, steps: int = 200) -> Score:
    s = Score.for_env("pendulum", 0.05)
    s.ret, s.steps, s.upright_steps = ret, steps, upright_steps
    return s


def test_the_solo_headline_gives_the_rounds_mean_not_their_total():
    rounds = [_pendulum_round(40, -900.0), _pendulum_round(80, -500.0)]  # 2.0 s and 4.0 s upright
    out = decide([_Result(i + 1, {"p1": sc}) for i, sc in enumerate(rounds)], lambda r: None,
                 mode_rules("solo"))
    said = outcome_headline(out, {"p1": "Ada"})
    mean = Score.total(rounds)
    mean.ret, mean.steps, mean.upright_steps = mean.ret / 2, mean.steps / 2, mean.upright_steps / 2
    assert said == f"Ada: score {mean.normalised:.0f} / 100, upright 3.0 s"  # not the total's 6.0 s


def test_the_solo_headline_of_cartpole_gives_the_longest_balance_per_round():
    rounds = []
    for best in (100, 300):  # 2.0 s and 6.0 s
        s = Score.for_env("cartpole", 0.02)
        s.ret, s.steps, s.best_streak, s.falls = float(best), 750, best, 1
        rounds.append(s)
    out = decide([_Result(i + 1, {"p1": sc}) for i, sc in enumerate(rounds)], lambda r: None,
                 mode_rules("solo"))
    assert outcome_headline(out, {"p1": "Ada"}) == "Ada: longest balance 4.0 of 15.0 s, 1 fall"
    rounds[1].falls = 2  # 1.5 a round
    out = decide([_Result(i + 1, {"p1": sc}) for i, sc in enumerate(rounds)], lambda r: None,
                 mode_rules("solo"))
    assert outcome_headline(out, {"p1": "Ada"}).endswith(", 1.5 falls")


def test_the_hvac_margin_has_its_unit():
    a, b = Score.for_env("hvac", 0.1), Score.for_env("hvac", 0.1)
    a.ret, b.ret = -10.0, -13.67
    a.sums.update(discomfort_kh=4.0, energy_kwh=20.0, cost=6.0)
    b.sums.update(discomfort_kh=6.0, energy_kwh=25.0, cost=7.67)
    out = decide([_Result(1, {"p1": a, "agent": b})], lambda r: "p1", mode_rules("versus"))
    said = outcome_headline(out, {"p1": "Ada", "agent": "Agent"})
    assert said.startswith("Ada wins by 3.67 cost + K·h ("), said
    assert np.isclose(float(said.split("by ")[1].split()[0]), 3.67)


def test_the_cstr_margin_has_its_unit():
    a, b = Score.for_env("cstr", 0.05), Score.for_env("cstr", 0.05)
    a.ret, b.ret = 620.1, 607.8
    out = decide([_Result(1, {"p1": a, "agent": b})], lambda r: "p1", mode_rules("versus"))
    said = outcome_headline(out, {"p1": "Ada", "agent": "Agent"})
    assert said.startswith("Ada wins by 12.3 in return (620.1 vs 607.8)"), said
