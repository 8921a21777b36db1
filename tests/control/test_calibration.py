"""Tests of gesture_gym/control/calibration.py (a test's marker says its campaign)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from gesture_gym.control import mappings
from gesture_gym.control.calibration import Calibration, Calibrator

# Mutants: Tests written to kill the survivors of the mutation bench
# (bench/mutation.py; the README lists the ones left, with why each is equivalent): settings' edges, defaults
# a user relies on, shapes and clamps of the mapper, the choosers' lines, the continuous CartPole's spaces,
# DDPG's refusals.


@pytest.mark.mutant
def test_calibrations_are_finite_with_a_positive_span():
    for neutral, span in ((math.nan, 1.0), (0.0, math.inf), (0.0, 0.0), (math.inf, 1.0), (0.0, -1.0)):
        with pytest.raises(ValueError, match="calibration needs a finite neutral and a span > 0"):
            Calibration(neutral, span)
    assert Calibrator.for_mapping("roll").seconds == 3.0


# Properties: #30: property-based tests (Hypothesis) over the pure parts:
# the mapper, the One Euro filter, calibration, scoring and who won, the custom envs' step contract, the
# results and session schemas. No exception but the documented ones; outputs finite and inside their spaces;
# round trips exact.


FAST = settings(max_examples=60, deadline=None, database=None,  # no .hypothesis/ folder in the checkout
                suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])


finite = st.floats(-1e6, 1e6, allow_nan=False, allow_infinity=False)


coordinate = st.floats(-0.5, 1.5, allow_nan=False)


hand = st.lists(st.lists(coordinate, min_size=3, max_size=3), min_size=21, max_size=21).map(np.array)


@pytest.mark.property
@FAST
@given(mapping=st.sampled_from(list(mappings.MAPPINGS)),
       features=st.lists(st.one_of(st.none(), st.just(float("nan")), st.floats(-10, 10)), min_size=1,
                         max_size=80))
def test_calibration_gives_a_finite_neutral_and_a_floored_span(mapping, features) -> None:
    cal = Calibrator(1.0, mapping)
    for k, x in enumerate(features):
        cal.add(k / 30, x)
    if not any(x is not None and math.isfinite(x) for x in features):
        with pytest.raises(ValueError, match="no hand"):
            cal.result()
        return
    c = cal.result()
    assert math.isfinite(c.neutral) and c.span >= mappings.get(mapping).min_span
    assert c.normalise(c.neutral) == 0.0


@pytest.mark.property
@FAST
@given(neutral=finite, span=st.floats(1e-3, 1e3), v=st.floats(-5, 5))
def test_calibration_round_trips(neutral, span, v) -> None:
    c = Calibration(neutral, span)
    assert c.normalise(neutral + v * span) == pytest.approx(v, abs=1e-6 * (1 + abs(neutral) / span))


# Edges: The edges of the control layer that the mutation bench
# (bench/mutation.py) found untested: calibration's percentiles and both-sided span, its refusals, the
# hysteresis lines themselves, the choosers' output type, openness at its ends, and mirroring.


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
