"""Landmark geometry: roll sign and values, palm centre, openness, height, mirroring."""

from __future__ import annotations

import math

import numpy as np
import pytest

from gesture_gym.control import geometry
from gesture_gym.control.geometry import mirror, openness, synthetic_hand
from gesture_gym.control.mapper import GestureMapper, MapperConfig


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


# Mutants: Tests written to kill the survivors of the mutation bench
# (bench/mutation.py; the README lists the ones left, with why each is equivalent): settings' edges, defaults
# a user relies on, shapes and clamps of the mapper, the choosers' lines, the continuous CartPole's spaces,
# DDPG's refusals.


def hand(x: float = 0.5, roll_deg: float = 0.0) -> np.ndarray:
    h = geometry.synthetic_hand(wrist=(0.5, 0.75), roll_rad=math.radians(roll_deg), scale=0.15)
    h[:, 0] += x - geometry.palm_centre(h)[0]
    return h


@pytest.mark.mutant
@pytest.mark.parametrize("mapping", ["roll", "height", "openness"])
def test_each_mapping_reads_its_own_feature_with_the_aspect(mapping):
    h = hand(roll_deg=30.0)
    m = GestureMapper(-1.0, 1.0, MapperConfig(mapping, aspect=1.7))
    expected = {"roll": geometry.roll(h, 1.7), "height": geometry.height(h),
                "openness": geometry.openness(h, 1.7)}[mapping]
    assert m.feature(h) == pytest.approx(expected)
    assert m.update(0.0, h).raw == pytest.approx(expected)


@pytest.mark.mutant
def test_geometry_takes_two_columns_and_a_degenerate_hand_has_no_roll():
    h = hand(roll_deg=25.0)
    assert geometry.roll(h[:, :2]) == pytest.approx(geometry.roll(h))
    assert geometry.roll(np.full((21, 3), 0.5)) == 0.0


@pytest.mark.mutant
def test_the_synthetic_hand_is_a_rigid_upright_open_palm_by_default():
    def dists(h):
        xy = h[:, :2]
        return np.linalg.norm(xy[:, None] - xy[None], axis=2)

    upright = geometry.synthetic_hand()
    assert geometry.roll(upright) == pytest.approx(0.0, abs=1e-9)
    assert geometry.openness(upright) == 1.0
    np.testing.assert_allclose(dists(geometry.synthetic_hand(roll_rad=0.7)), dists(upright), atol=1e-12)
    np.testing.assert_allclose(geometry.synthetic_hand(open_=2.0), upright)
    np.testing.assert_allclose(geometry.synthetic_hand(open_=-1.0), geometry.synthetic_hand(open_=0.0))
    palm = np.linalg.norm(upright[9, :2] - upright[0, :2])
    assert 0.1 < palm < 0.3  # scale 0.2 of the picture, not 1.2


# Mutants: What the core group's mutation run left (bench/mutation.py
# --group core): a picture or a video checked whole before it gets its name, the scoreboard's fallback board,
# leagues and day, an env closed under a live window, the rate limit's edges, the mapper's refusals and
# openness on a wide image, an episode cut by its time limit, CartPole drawn in human mode.


@pytest.mark.mutant
def test_openness_follows_the_image_aspect() -> None:
    hand = geometry.synthetic_hand(roll_rad=0.8, open_=0.6)
    wide = GestureMapper(-1.0, 1.0, MapperConfig(mapping="openness", aspect=16 / 9))
    assert wide.feature(hand) == pytest.approx(geometry.openness(hand, 16 / 9))
    assert abs(geometry.openness(hand, 16 / 9) - geometry.openness(hand, 1.0)) > 0.01


# Edges: The edges of the control layer that the mutation bench
# (bench/mutation.py) found untested: calibration's percentiles and both-sided span, its refusals, the
# hysteresis lines themselves, the choosers' output type, openness at its ends, and mirroring.


def test_openness_runs_from_0_for_a_fist_to_1_for_an_open_hand_and_no_further():
    assert openness(synthetic_hand(open_=0.0)) == 0.0
    assert openness(synthetic_hand(open_=1.0)) == 1.0
    assert 0.3 < openness(synthetic_hand(open_=0.5)) < 0.7
    from gesture_gym.control.geometry import FINGERTIPS, palm_centre

    stretched, curled = synthetic_hand(open_=1.0), synthetic_hand(open_=0.0)
    centre = np.array(palm_centre(stretched))
    tips = list(FINGERTIPS)
    stretched[tips, :2] = centre + 3.0 * (stretched[tips, :2] - centre)  # past the open pose
    curled[tips, :2] = np.array(palm_centre(curled))  # tighter than a fist
    assert openness(stretched) == 1.0 and openness(curled) == 0.0
    collapsed = np.zeros((21, 3))
    assert openness(collapsed) == 0.0  # no palm to measure: closed, not open


def test_mirror_flips_x_about_the_centre_and_returns_floats():
    hand = synthetic_hand(wrist=(0.3, 0.6), roll_rad=math.radians(30)).astype(np.float32)
    m = mirror(hand)
    assert m.dtype == np.float64
    np.testing.assert_allclose(m[:, 0], 1.0 - hand[:, 0], atol=1e-7)
    np.testing.assert_array_equal(m[:, 1:], hand[:, 1:])
    m[0, 0] = 9.0
    assert hand[0, 0] != 9.0  # a copy, not a view
