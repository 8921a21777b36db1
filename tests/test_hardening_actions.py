"""#10 class 6: no rate limit can push an action outside the env's space; a negative or NaN rate is
refused (the game's Limits and the gesture mapper share `clip_action`)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from gesture_gym.control.mapper import clip_action


@pytest.mark.parametrize("rate", [-1.0, math.nan])
def test_a_negative_or_nan_rate_is_refused(rate: float) -> None:
    with pytest.raises(ValueError, match="max rate"):
        clip_action(np.array([1.5]), -2.0, 2.0, last=np.array([0.0]), max_rate=rate, dt=0.05)


def test_no_rate_takes_an_action_outside_the_space() -> None:
    """Pendulum's [-2, 2], random actions, last actions (even out of range) and rates."""
    rng = np.random.default_rng(0)
    for _ in range(2000):
        action = rng.uniform(-50, 50, 1)
        last = rng.uniform(-50, 50, 1)
        rate = float(rng.choice([0.0, 1e-3, 0.5, 3.0, 1e9, math.inf]))
        out = clip_action(action, -2.0, 2.0, last=last, max_rate=rate, dt=float(rng.uniform(0, 1)))
        assert -2.0 <= out[0] <= 2.0
