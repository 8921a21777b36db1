"""Tests of gesture_gym/control/mapper.py (a test's marker says its campaign: mutant, hardening, property)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from gesture_gym.control import geometry
from gesture_gym.control.mapper import GestureMapper, MapperConfig, clip_action

# Hardening: #10 class 6: no rate limit can push an action outside
# the env's space; a negative or NaN rate is refused (the game's Limits and the gesture mapper share
# `clip_action`).


@pytest.mark.hardening
@pytest.mark.parametrize("rate", [-1.0, math.nan])
def test_a_negative_or_nan_rate_is_refused(rate: float) -> None:
    with pytest.raises(ValueError, match="max rate"):
        clip_action(np.array([1.5]), -2.0, 2.0, last=np.array([0.0]), max_rate=rate, dt=0.05)


@pytest.mark.hardening
def test_no_rate_takes_an_action_outside_the_space() -> None:
    """Pendulum's [-2, 2], random actions, last actions (even out of range) and rates."""
    rng = np.random.default_rng(0)
    for _ in range(2000):
        action = rng.uniform(-50, 50, 1)
        last = rng.uniform(-50, 50, 1)
        rate = float(rng.choice([0.0, 1e-3, 0.5, 3.0, 1e9, math.inf]))
        out = clip_action(action, -2.0, 2.0, last=last, max_rate=rate, dt=float(rng.uniform(0, 1)))
        assert -2.0 <= out[0] <= 2.0


# Hardening: #30's planted bugs the suite missed or caught only by
# accident, each pinned here by a test that fails on it: the in-class budget in wall time (not CPU time), the
# position mapping on the palm centre (not the wrist), the DDPG soft update's direction and the actor's sign
# (each by a second assertion, independent of the autograd comparison in test_ddpg_update). The report's
# escaping: test_hardening_records.


def _tilted_hand() -> np.ndarray:
    """A hand rolled 40 degrees with its wrist at x = 0.5: the palm centre lies well to one side."""
    return geometry.synthetic_hand(roll_rad=np.radians(40), wrist=(0.5, 0.7), scale=0.2)


@pytest.mark.hardening
def test_position_reads_the_palm_centre_not_the_wrist() -> None:
    hand = _tilted_hand()
    palm = hand[[0, 5, 9, 13, 17], 0].mean()  # wrist and the four finger MCPs, as MediaPipe numbers them
    assert abs(palm - hand[0, 0]) > 0.05  # the two differ on this hand
    mapper = GestureMapper(-2.0, 2.0, MapperConfig(mapping="position"))
    assert mapper.feature(hand) == pytest.approx(palm, abs=1e-9)
    assert GestureMapper(-2.0, 2.0, MapperConfig(mapping="height")).feature(hand) == \
        pytest.approx(1.0 - hand[[0, 5, 9, 13, 17], 1].mean(), abs=1e-9)


@pytest.mark.hardening
def test_a_wrist_at_the_centre_with_the_palm_aside_steers() -> None:
    """Through the mapper's output: the default calibration centres x = 0.5, where the wrist is."""
    hand = _tilted_hand()
    mapper = GestureMapper(-2.0, 2.0, MapperConfig(mapping="position", dead_zone=0.0))
    out = None
    for k in range(30):
        out = mapper.update(k / 30, hand)
    palm_side = np.sign(hand[[0, 5, 9, 13, 17], 0].mean() - 0.5)
    assert out is not None and np.sign(float(np.ravel(out.action)[0])) == palm_side
    assert abs(float(np.ravel(out.action)[0])) > 0.2
