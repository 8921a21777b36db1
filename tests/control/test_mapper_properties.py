"""Tests of gesture_gym/control/mapper.py (a test's marker says its campaign: mutant, hardening, property)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from gesture_gym.control import mappings
from gesture_gym.control.mapper import GestureMapper, MapperConfig

# Properties: #30: property-based tests (Hypothesis) over the pure parts:
# the mapper, the One Euro filter, calibration, scoring and who won, the custom envs' step contract, the
# results and session schemas. No exception but the documented ones; outputs finite and inside their spaces;
# round trips exact.


FAST = settings(max_examples=60, deadline=None, database=None,  # no .hypothesis/ folder in the checkout
                suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])


coordinate = st.floats(-0.5, 1.5, allow_nan=False)


hand = st.lists(st.lists(coordinate, min_size=3, max_size=3), min_size=21, max_size=21).map(np.array)


frame = st.one_of(st.none(), hand, hand.map(lambda a: np.where(a > 1.2, np.nan, a)))


@pytest.mark.property
@FAST
@given(mapping=st.sampled_from(list(mappings.MAPPINGS)), frames=st.lists(frame, min_size=1, max_size=40),
       gaps=st.lists(st.floats(0.0, 0.5), min_size=40, max_size=40),
       gain=st.floats(0.1, 5.0), dead=st.floats(0.0, 0.5), rate=st.one_of(st.none(), st.floats(0.1, 50)))
def test_the_mapper_stays_in_its_range_whatever_the_hand(mapping, frames, gaps, gain, dead, rate) -> None:
    low, high = np.array([-2.0]), np.array([3.0])
    mapper = GestureMapper(low, high, MapperConfig(mapping=mapping, gain=gain, dead_zone=dead, max_rate=rate))
    t, last = 0.0, None
    for f, gap in zip(frames, gaps, strict=False):
        t += gap
        out = mapper.update(t, f)
        assert -1.0 <= out.value <= 1.0 and math.isfinite(out.value)
        assert np.all(np.isfinite(out.action)) and np.all(low <= out.action) and np.all(out.action <= high)
        assert out.state in ("tracking", "holding", "lost")
        if rate is not None and last is not None:
            assert abs(out.value - last) <= rate * gap + 1e-9  # the one rate limit
        last = out.value
