"""A winning margin reads in the unit a class reads, and one too small to show says so."""

from __future__ import annotations

import pytest

from gesture_gym.game.scoring import Score
from gesture_gym.ui.text import margin


def _score(kind: str, **figures: float) -> Score:
    return Score(kind, 0.02 if kind == "cartpole" else 0.05, **figures)


def test_a_margin_is_the_gap_in_its_unit():
    assert margin(_score("cstr", ret=712.26), _score("cstr", ret=700.0)) == "by 12.3 in return (712.3 vs 700.0)"
    hvac = margin(_score("hvac", ret=-1.0, sums={"discomfort_kh": 0.5, "energy_kwh": 2.0}),
                  _score("hvac", ret=-1.5, sums={"discomfort_kh": 0.9, "energy_kwh": 2.1}))
    assert hvac == "by 0.50 cost + K·h (0.50 vs 0.90 K·h, 2.0 vs 2.1 kWh)"


@pytest.mark.parametrize(("kind", "a", "b", "said"), [
    ("hvac", {"ret": -0.001}, {"ret": -0.004},
     "by less than 0.01 cost + K·h (0.00 vs 0.00 K·h, 0.0 vs 0.0 kWh)"),
    ("cstr", {"ret": 5.02}, {"ret": 5.0}, "by less than 0.1 in return (5.0 vs 5.0)"),
    ("cartpole", {"best_streak": 101}, {"best_streak": 100}, "by less than 0.1 s of balance (2.0 vs 2.0 s)"),
])
def test_a_win_too_small_to_show_says_less_than(kind, a, b, said):
    assert margin(_score(kind, **a), _score(kind, **b)).startswith(said)


def test_a_pendulum_win_under_half_a_point_is_less_than_one_point():
    a, b = _score("pendulum", ret=-300.0, steps=200), _score("pendulum", ret=-301.0, steps=200)
    assert 0 < a.normalised - b.normalised < 0.5
    assert margin(a, b).startswith("by less than 1 point (")
    assert margin(a, a).startswith("by 0 points")  # a tie is not a win: the outcome says "A draw"
