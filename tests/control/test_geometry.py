"""Landmark geometry: roll sign and values, palm centre, openness, height, mirroring."""

from __future__ import annotations

import math

import numpy as np
import pytest

from gesture_gym.control import geometry
from gesture_gym.control.geometry import mirror, synthetic_hand


@pytest.mark.parametrize("degrees", [0, 45, -45, 90, -90, 135, -170])
def test_roll_recovers_the_hand_angle(degrees: float) -> None:
    hand = synthetic_hand(wrist=(0.4, 0.6), roll_rad=math.radians(degrees), scale=0.15)
    assert geometry.roll(hand) == pytest.approx(math.radians(degrees), abs=1e-9)


def test_roll_sign_on_screen() -> None:
    up = np.zeros((21, 3))
    up[0] = (0.5, 0.8, 0)
    up[9] = (0.5, 0.6, 0)  # fingers up
    assert geometry.roll(up) == pytest.approx(0.0)
    left = up.copy()
    left[9] = (0.3, 0.8, 0)  # fingers to the screen's left: counter-clockwise, positive
    assert geometry.roll(left) == pytest.approx(math.pi / 2)
    right = up.copy()
    right[9] = (0.7, 0.8, 0)
    assert geometry.roll(right) == pytest.approx(-math.pi / 2)
    tilted = up.copy()
    tilted[9] = (0.4, 0.7, 0)  # up and to the left at 45 degrees
    assert geometry.roll(tilted) == pytest.approx(math.pi / 4)
    down = up.copy()
    down[9] = (0.5, 0.9, 0)
    assert abs(geometry.roll(down)) == pytest.approx(math.pi)


def test_roll_aspect_uses_pixel_angles() -> None:
    # In a 16:9 image a normalised step dx = dy is 16/9 times wider than tall on screen.
    hand = np.zeros((21, 3))
    hand[0] = (0.5, 0.8, 0)
    hand[9] = (0.4, 0.7, 0)
    assert geometry.roll(hand) == pytest.approx(math.pi / 4)
    assert geometry.roll(hand, aspect=16 / 9) == pytest.approx(math.atan(16 / 9))


def test_mirroring_flips_the_unmirrored_clockwise_roll_into_our_ccw_roll() -> None:
    # The traces give roll_cw = atan2(dx, -dy) of the unmirrored image; on the mirrored screen our
    # counter-clockwise roll must equal it (the conversion the trace tests rely on).
    for degrees in (-80, -30, 0, 20, 60):
        shown = synthetic_hand(wrist=(0.3, 0.7), roll_rad=math.radians(degrees))
        camera = mirror(shown)
        dx, dy = camera[9, :2] - camera[0, :2]
        roll_cw_unmirrored = math.atan2(dx, -dy)
        assert geometry.roll(shown) == pytest.approx(roll_cw_unmirrored, abs=1e-9)
        assert geometry.roll(camera) == pytest.approx(-roll_cw_unmirrored, abs=1e-9)


def test_palm_centre_is_mean_of_wrist_and_mcps() -> None:
    hand = np.full((21, 3), 9.0)  # other landmarks must not count
    for i, (x, y) in zip((0, 5, 9, 13, 17), [(0.1, 0.9), (0.2, 0.5), (0.3, 0.4), (0.4, 0.5),
                                              (0.5, 0.6)], strict=True):
        hand[i] = (x, y, 0.0)
    x, y = geometry.palm_centre(hand)
    assert (x, y) == pytest.approx((0.3, 0.58))
    assert geometry.height(hand) == pytest.approx(0.42)


def test_height_bottom_to_top() -> None:
    low = synthetic_hand(wrist=(0.5, 0.95), scale=0.1)
    high = synthetic_hand(wrist=(0.5, 0.35), scale=0.1)
    assert 0.0 < geometry.height(low) < geometry.height(high) < 1.0


def test_openness_fist_below_open_and_scale_and_roll_invariant() -> None:
    opens, fists = [], []
    for scale in (0.08, 0.3):
        for degrees in (-60, 0, 45):
            r = math.radians(degrees)
            opens.append(geometry.openness(synthetic_hand((0.5, 0.7), r, scale, open_=1.0)))
            fists.append(geometry.openness(synthetic_hand((0.5, 0.7), r, scale, open_=0.0)))
    assert min(opens) > 0.9
    assert max(fists) < 0.1
    assert max(opens) - min(opens) < 1e-9
    half = geometry.openness(synthetic_hand(open_=0.5))
    assert max(fists) < half < min(opens)


def test_bad_shape_is_rejected() -> None:
    with pytest.raises(ValueError, match="21"):
        geometry.roll(np.zeros((20, 3)))
