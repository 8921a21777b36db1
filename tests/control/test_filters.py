"""The One Euro filter on synthetic signals and on the recorded hand traces."""

from __future__ import annotations

import json
import math
import re
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from gesture_gym.agents.ddpg import DDPG, DDPGConfig
from gesture_gym.control import mappings
from gesture_gym.control.calibration import Calibrator, default_calibration
from gesture_gym.control.filters import OneEuroFilter
from gesture_gym.game.clock import StepClock

FPS = 30.0


def run(f: OneEuroFilter, values, t0: float = 0.0) -> np.ndarray:
    return np.array([f(float(v), t0 + i / FPS) for i, v in enumerate(values)])


def test_constant_stays_constant() -> None:
    out = run(OneEuroFilter(1.0, 2.0), [0.37] * 100)
    assert np.allclose(out, 0.37, atol=1e-12)


def test_step_settles_without_overshoot() -> None:
    p = mappings.get("roll")
    out = run(OneEuroFilter(p.min_cutoff, p.beta), [0.0] * 10 + [1.0] * 60)
    after = out[10:]
    assert after[0] > 0.0  # it starts moving at once
    assert np.all(np.diff(after) >= 0) and after.max() <= 1.0
    assert after[int(0.5 * FPS)] > 0.98  # within 2% half a second after the step
    assert after[-1] == pytest.approx(1.0, abs=1e-3)


def test_jitter_is_reduced_on_noisy_data() -> None:
    rng = np.random.default_rng(0)
    raw = 0.3 + rng.normal(0.0, 0.02, 600)
    for p in mappings.MAPPINGS.values():
        out = run(OneEuroFilter(p.min_cutoff, p.beta), raw)[30:]
        assert np.std(out) < 0.5 * np.std(raw[30:])
        assert np.mean(out) == pytest.approx(0.3, abs=0.005)


def ramp_lag(f: OneEuroFilter, speed: float) -> float:
    """Seconds the output trails a ramp at `speed` units/s, once settled."""
    n = 60
    out = run(f, [speed * i / FPS for i in range(n)])
    return (speed * (n - 1) / FPS - out[-1]) / speed


def test_lag_on_a_fast_move_is_bounded_and_beta_is_what_bounds_it() -> None:
    p = mappings.get("roll")
    fast = ramp_lag(OneEuroFilter(p.min_cutoff, p.beta), speed=3.0)  # 3 spans a second
    assert 0.0 < fast < 0.04
    assert ramp_lag(OneEuroFilter(p.min_cutoff, 0.0), speed=3.0) > 0.1
    # A slow drift is smoothed harder, so it trails by more time than a fast move.
    assert ramp_lag(OneEuroFilter(p.min_cutoff, p.beta), speed=0.1) > fast


def test_non_increasing_time_returns_last_value_and_changes_nothing() -> None:
    f, g = OneEuroFilter(1.0, 0.5), OneEuroFilter(1.0, 0.5)
    assert f(1.0, 0.0) == g(1.0, 0.0) == 1.0
    v = f(2.0, 0.1)
    assert g(2.0, 0.1) == v
    assert f(50.0, 0.1) == v  # same time
    assert f(-50.0, 0.05) == v  # earlier time
    assert f(3.0, 0.2) == g(3.0, 0.2)


def test_reset_forgets_the_past() -> None:
    f = OneEuroFilter(1.0, 0.0)
    run(f, [0.0] * 10)
    f.reset()
    assert f.value is None
    assert f(5.0, 100.0) == 5.0


def test_bad_parameters_rejected() -> None:
    with pytest.raises(ValueError):
        OneEuroFilter(min_cutoff=0.0)
    with pytest.raises(ValueError):
        OneEuroFilter(beta=-1.0)


def trace_signal(media: Path, name: str, mapping: str) -> tuple[np.ndarray, np.ndarray]:
    frames = json.loads((media / "traces" / f"{name}.json").read_text())
    fps = {"one_hand_steady.mp4": 29.776, "one_hand_roll.mp4": 30.008}[name]
    cal = default_calibration(mapping)
    t, v = [], []
    for i, fr in enumerate(frames):
        if fr["k"]:
            feature = math.radians(fr["roll"]) if mapping == "roll" else 1.0 - fr["x"]
            t.append(i / fps)
            v.append(cal.normalise(feature))
    return np.array(t), np.array(v)


@pytest.mark.parametrize("mapping", ["roll", "position"])
def test_defaults_halve_jitter_of_the_still_hand(media: Path, mapping: str) -> None:
    t, raw = trace_signal(media, "one_hand_steady.mp4", mapping)
    t, raw = t[:200], raw[:200]  # before the clip's tilt
    p = mappings.get(mapping)
    f = OneEuroFilter(p.min_cutoff, p.beta)
    out = np.array([f(x, ti) for x, ti in zip(raw, t, strict=True)])
    assert np.std(np.diff(out)) < 0.7 * np.std(np.diff(raw))


def test_defaults_follow_the_real_roll_within_a_frame(media: Path) -> None:
    t, raw = trace_signal(media, "one_hand_roll.mp4", "roll")
    p = mappings.get("roll")
    f = OneEuroFilter(p.min_cutoff, p.beta)
    out = np.array([f(x, ti) for x, ti in zip(raw, t, strict=True)])
    lags = np.arange(0.0, 0.2, 0.002)
    err = [np.mean((out - np.interp(t - d, t, raw)) ** 2) for d in lags]
    assert lags[int(np.argmin(err))] < 1.0 / 30.0


def one_euro_reference(xs, ts, min_cutoff: float, beta: float, d_cutoff: float = 1.0) -> np.ndarray:
    """The 1€ filter as the paper's pseudo-code writes it: smoothing factor r / (r + 1), r = 2 pi fc Te."""

    def smoothing(te: float, fc: float) -> float:
        r = 2.0 * math.pi * fc * te
        return r / (r + 1.0)

    out, x_hat, dx_hat, t_prev = [], None, 0.0, 0.0
    for x, t in zip(xs, ts, strict=True):
        if x_hat is None:
            x_hat, t_prev = x, t
        else:
            te = t - t_prev
            a_d = smoothing(te, d_cutoff)
            dx_hat = a_d * (x - x_hat) / te + (1.0 - a_d) * dx_hat
            a = smoothing(te, min_cutoff + beta * abs(dx_hat))
            x_hat = a * x + (1.0 - a) * x_hat
            t_prev = t
        out.append(x_hat)
    return np.array(out)


def wobbly_signal(n: int = 300, seed: int = 1) -> tuple[np.ndarray, np.ndarray]:
    """A random walk with jitter, at uneven frame times (a real camera's)."""
    rng = np.random.default_rng(seed)
    ts = np.cumsum(rng.uniform(0.02, 0.05, n))
    xs = np.clip(np.cumsum(rng.normal(0, 0.03, n)) + rng.normal(0, 0.01, n), -0.85, 0.85)
    return xs, ts


@pytest.mark.parametrize("params", [(1.0, 0.0), (1.0, 2.0), (0.5, 3.0), (2.5, 0.7)])
def test_the_filter_is_the_papers_one_euro(params) -> None:
    xs, ts = wobbly_signal()
    f = OneEuroFilter(*params)
    ours = np.array([f(float(x), float(t)) for x, t in zip(xs, ts, strict=True)])
    np.testing.assert_allclose(ours, one_euro_reference(xs, ts, *params), rtol=0, atol=1e-12)


def test_a_still_filter_step_rises_as_its_cutoff_says() -> None:
    # beta 0: a first-order low-pass at min_cutoff, so n frames after a step 1 - (1 - a)^n.
    for cutoff in (1.0, 4.0):
        out = run(OneEuroFilter(cutoff, 0.0), [0.0] + [1.0] * 30)
        a = 1.0 / (1.0 + 1.0 / (2.0 * math.pi * cutoff / FPS))
        np.testing.assert_allclose(out[1:], 1.0 - (1.0 - a) ** np.arange(1, 31), rtol=1e-12)
    # at 1 Hz and 30 fps, 0.172 of the way after one frame, 0.9 after 12 frames (0.4 s)
    out = run(OneEuroFilter(1.0, 0.0), [0.0] + [1.0] * 12)
    assert out[1] == pytest.approx(0.1732, abs=1e-4) and out[12] == pytest.approx(0.9, abs=0.01)


@pytest.mark.parametrize("mapping", ["roll", "position"])
def test_the_mappers_default_filter_is_the_documented_one(mapping: str) -> None:
    # docs/reference/commands.md: One Euro --min-cutoff 1.0, --beta 2.0 for roll, 3.0 for position.
    from gesture_gym.control.mapper import GestureMapper, MapperConfig

    beta = {"roll": 2.0, "position": 3.0}[mapping]
    xs, ts = wobbly_signal(seed=2)
    cal = default_calibration(mapping)
    m = GestureMapper(-1.0, 1.0, MapperConfig(mapping=mapping, dead_zone=0.0))
    got = []
    for x, t in zip(xs, ts, strict=True):
        feature = cal.neutral + x * cal.span
        landmarks = _hand_with(mapping, feature)
        got.append(m.update(float(t), landmarks).value)
    np.testing.assert_allclose(got, one_euro_reference(xs, ts, 1.0, beta), atol=1e-6)


def _hand_with(mapping: str, feature: float) -> np.ndarray:
    """A synthetic hand whose roll (radians) or palm-centre x is `feature`."""
    from gesture_gym.control.geometry import palm_centre, synthetic_hand

    if mapping == "roll":
        return synthetic_hand(wrist=(0.5, 0.75), roll_rad=feature, scale=0.15)
    hand = synthetic_hand(wrist=(0.5, 0.75), roll_rad=0.0, scale=0.15)
    hand[:, 0] += feature - palm_centre(hand)[0]
    return hand


# Mutants: Tests written to kill the survivors of the mutation bench
# (bench/mutation.py; the README lists the ones left, with why each is equivalent): settings' edges, defaults
# a user relies on, shapes and clamps of the mapper, the choosers' lines, the continuous CartPole's spaces,
# DDPG's refusals.


@pytest.mark.mutant
def test_one_euro_refuses_a_zero_speed_cutoff():
    with pytest.raises(ValueError, match="d_cutoff > 0"):
        OneEuroFilter(1.0, 0.0, d_cutoff=0.0)


# Mutants: The refusals' words (killing the mutation bench's "error
# message text" survivors): a user's flag error names the setting and its limit and ends "fix the mapper
# setting"; a programmer's ValueError names what was given wrong. Each whole message is matched, case and all.


def whole(message: str) -> str:
    return "^" + re.escape(message) + "$"


@pytest.mark.mutant
def test_filter_calibrator_clock_and_ddpg_refusals_say_what_is_wrong():
    with pytest.raises(ValueError, match=whole("One Euro needs min_cutoff > 0, d_cutoff > 0 and beta >= 0")):
        OneEuroFilter(min_cutoff=0.0)
    for kwargs in ({"seconds": 0.0}, {"min_span": 0.0}):
        with pytest.raises(ValueError, match=whole("Calibrator needs seconds > 0 and min_span > 0")):
            Calibrator(**kwargs)
    with pytest.raises(ValueError, match=whole("no hand was seen while calibrating")):
        Calibrator(1.0).result()
    with pytest.raises(ValueError, match=whole("dt must be a positive number, got 0.0")):
        StepClock(0.0)
    with pytest.raises(ValueError, match=whole("DDPG needs a bounded continuous (Box) action space")):
        DDPG(3, np.array([-np.inf]), np.array([1.0]), DDPGConfig(), np.random.default_rng(0))


# Properties: #30: property-based tests (Hypothesis) over the pure parts:
# the mapper, the One Euro filter, calibration, scoring and who won, the custom envs' step contract, the
# results and session schemas. No exception but the documented ones; outputs finite and inside their spaces;
# round trips exact.


FAST = settings(max_examples=60, deadline=None, database=None,  # no .hypothesis/ folder in the checkout
                suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])


finite = st.floats(-1e6, 1e6, allow_nan=False, allow_infinity=False)


@pytest.mark.property
@FAST
@given(xs=st.lists(finite, min_size=1, max_size=60), gaps=st.lists(st.floats(1e-3, 1.0), min_size=60,
                                                                        max_size=60),
       cutoff=st.floats(0.01, 30.0), beta=st.floats(0.0, 5.0))
def test_the_one_euro_filter_never_leaves_the_range_of_its_inputs(xs, gaps, cutoff, beta) -> None:
    f, t = OneEuroFilter(cutoff, beta), 0.0
    for x, gap in zip(xs, gaps, strict=False):
        t += gap
        y = f(x, t)
        assert math.isfinite(y)
        assert min(xs) - 1e-6 * (1 + abs(min(xs))) <= y <= max(xs) + 1e-6 * (1 + abs(max(xs)))
