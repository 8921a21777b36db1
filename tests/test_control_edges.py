"""The edges of the control layer that the mutation bench (bench/mutation.py) found untested:
calibration's percentiles and both-sided span, its refusals, the hysteresis lines themselves,
the choosers' output type, openness at its ends, and mirroring."""

from __future__ import annotations

import math

import numpy as np
import pytest

from gesture_gym.control import mappings
from gesture_gym.control.calibration import Calibrator
from gesture_gym.control.geometry import mirror, openness, synthetic_hand
from gesture_gym.envs.choosers import Hysteresis


def calibrate(values, min_span: float = 1e-6) -> tuple[float, float]:
    c = Calibrator(seconds=1.0, mapping="position", min_span=min_span)
    for i, v in enumerate(values):
        c.add(i / len(values), float(v))
    cal = c.result()
    return cal.neutral, cal.span


def test_the_span_is_the_wider_side_of_p05_and_p95_from_the_median():
    values = np.arange(101.0)  # median 50, p05 = 5, p95 = 95
    assert calibrate(values) == (50.0, 45.0)
    low_heavy = np.concatenate([np.linspace(-60, 0, 50), np.linspace(0, 10, 51)])  # reaches far left
    neutral, span = calibrate(low_heavy)
    p05, p95 = np.percentile(low_heavy, [5, 95])
    assert span == pytest.approx(neutral - p05) and span > p95 - neutral
    high_heavy = -low_heavy
    neutral, span = calibrate(high_heavy)
    assert span == pytest.approx(np.percentile(high_heavy, 95) - neutral)
    assert calibrate(np.full(30, 0.4), min_span=0.08) == (0.4, 0.08)  # a still hand: the floor


def test_the_calibrator_defaults_to_three_seconds_and_refuses_nonsense():
    c = Calibrator(mapping="position")
    assert c.seconds == 3.0 and c.mapping == "position" and c.min_span == mappings.get("position").min_span
    for t in np.arange(0.0, 2.95, 0.1):
        c.add(float(t), 0.5)
    assert not c.done
    c.add(3.0, 0.5)
    assert c.done
    for kwargs in ({"seconds": 0.0}, {"seconds": -1.0}, {"min_span": 0.0}, {"seconds": 0.0, "min_span": 1.0}):
        with pytest.raises(ValueError, match="seconds > 0 and min_span > 0"):
            Calibrator(**kwargs)
    assert Calibrator(seconds=0.5, min_span=1e-9).seconds == 0.5
    with pytest.raises(ValueError, match="unknown mapping 'wave': choose one of roll, position"):
        Calibrator(mapping="wave")
    with pytest.raises(ValueError, match="no hand was seen while calibrating"):
        Calibrator().result()
    assert Calibrator.for_mapping("position", 2.0).min_span == mappings.get("position").min_span


def test_hysteresis_switches_only_past_the_line_not_on_it():
    h = Hysteresis()  # on 0.2, off 0.1 (README: switching only past +/-0.2)
    assert h(-0.5) == 0
    assert h(0.2) == 0  # on the line: kept
    assert h(0.2001) == 1
    assert h(-0.2) == 1
    assert h(-0.2001) == 0
    h(0.1)
    assert h.centred  # |value| <= off is the centre band, the line included
    h(0.1001)
    assert not h.centred


def test_choices_come_out_as_integers():
    out = Hysteresis().over([0.5, -0.5, 0.0])
    assert out.dtype == np.int64 and out.tolist() == [1, 0, 0]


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
