"""The gesture mapper, calibration and hysteresis, on synthetic hands and on the recorded traces."""

from __future__ import annotations

import json
import math
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest

from gesture_gym.control import geometry, mappings
from gesture_gym.control.calibration import Calibration, Calibrator
from gesture_gym.control.geometry import palm_centre, synthetic_hand
from gesture_gym.control.mapper import GestureMapper, MapperConfig, clip_action, dead_zone
from gesture_gym.envs.choosers import Hysteresis
from gesture_gym.errors import UserError

FPS = 30.0
POS = Calibration(neutral=0.5, span=0.25)


def hand_at(x: float, roll_deg: float = 0.0) -> np.ndarray:
    """A hand whose palm centre is at image x (mirrored view)."""
    hand = synthetic_hand(wrist=(0.5, 0.75), roll_rad=math.radians(roll_deg), scale=0.15)
    hand[:, 0] += x - palm_centre(hand)[0]
    return hand


def hand_value(v: float) -> np.ndarray:
    """A hand whose normalised position value (under POS) is v."""
    return hand_at(POS.neutral + v * POS.span)


def settle(mapper: GestureMapper, hand: np.ndarray | None, t0: float = 0.0, seconds: float = 2.0):
    out = None
    for i in range(int(seconds * FPS)):
        out = mapper.update(t0 + i / FPS, hand)
    return out


def position_mapper(**kw) -> GestureMapper:
    return GestureMapper(-1.0, 1.0, MapperConfig(mapping="position", calibration=POS, **kw))


def test_zero_before_any_hand() -> None:
    space = gym.make("Pendulum-v1", g=9.81).action_space
    m = GestureMapper(space.low, space.high)
    out = m.update(0.0, None)
    assert out.value == 0.0 and out.state == "lost" and out.raw is None
    assert out.action.shape == space.shape and out.action.dtype == np.float32
    assert out.action[0] == 0.0
    assert m.update(5.0, None).value == 0.0


def test_dead_zone_without_jump() -> None:
    assert dead_zone(0.04, 0.05) == 0.0
    assert dead_zone(0.0501, 0.05) == pytest.approx(0.0, abs=1e-3)
    assert dead_zone(-1.0, 0.05) == -1.0
    m = position_mapper(dead_zone=0.1)
    assert settle(m, hand_value(0.08)).value == pytest.approx(0.0)
    m.reset()
    assert settle(m, hand_value(-0.55)).value == pytest.approx(-0.5, abs=1e-6)


def test_gain_and_clamp() -> None:
    m = position_mapper(dead_zone=0.0, gain=2.0)
    assert settle(m, hand_value(0.3)).value == pytest.approx(0.6, abs=1e-6)
    assert settle(m, hand_value(0.8), t0=10).value == 1.0
    m = position_mapper()
    assert settle(m, hand_at(0.98)).value == 1.0
    assert settle(m, hand_at(0.0), t0=10).value == -1.0


def test_pendulum_action_scaling() -> None:
    space = gym.make("Pendulum-v1", g=9.81).action_space
    m = GestureMapper(space.low, space.high, MapperConfig("position", POS, dead_zone=0.0))
    out = settle(m, hand_value(0.5))
    assert out.value == pytest.approx(0.5, abs=1e-6)
    assert out.action.shape == (1,) and out.action.dtype == np.float32
    assert out.action[0] == pytest.approx(1.0, abs=1e-5)  # half of the 2 N·m
    assert space.contains(out.action)
    lopsided = GestureMapper(np.array([0.0, 10.0]), np.array([10.0, 30.0]))
    assert lopsided.to_action(0.0).tolist() == [5.0, 20.0]
    assert lopsided.to_action(-1.0).tolist() == [0.0, 10.0]


@pytest.mark.parametrize("explicit", [{"grace": 0.3, "ease": 0.5}, {}], ids=["given", "the-default"])
def test_grace_then_ease_then_zero(explicit: dict) -> None:
    # The README: the last action holds for 0.3 s, then eases to zero over 0.5 s, by default.
    m = position_mapper(dead_zone=0.0, **explicit)
    held = settle(m, hand_value(0.6), seconds=1.0).value  # last frame at t = 29/30
    assert held == pytest.approx(0.6, abs=1e-6)
    last_seen = 29 / FPS
    seen = []
    for i in range(1, 40):
        t = last_seen + i / FPS
        out = m.update(t, None)
        seen.append((t - last_seen, out.state, out.value, out.raw))
    for elapsed, state, value, raw in seen:
        assert raw is None
        if elapsed <= 0.3 + 1e-9:
            assert (state, value) == ("holding", pytest.approx(held))
        elif elapsed < 0.8:
            assert state == "lost"
            assert value == pytest.approx(held * (1 - (elapsed - 0.3) / 0.5), abs=1e-9)
        else:
            assert (state, value) == ("lost", 0.0)
    assert m.state == "lost"


def test_filter_resets_when_the_hand_returns() -> None:
    lost = position_mapper(dead_zone=0.0)
    settle(lost, hand_value(-0.8), seconds=1.0)
    settle(lost, None, t0=1.0, seconds=2.0)
    back = lost.update(3.0, hand_value(0.8))
    assert back.state == "tracking"
    assert back.value == pytest.approx(0.8, abs=1e-6)  # not dragged from -0.8 or from 0
    # The same jump without losing the hand is smoothed, which is what the reset avoids.
    kept = position_mapper(dead_zone=0.0)
    settle(kept, hand_value(-0.8), seconds=1.0)
    assert kept.update(1.0 + 1 / FPS, hand_value(0.8)).value < 0.7


def test_returning_inside_the_grace_resumes_tracking() -> None:
    m = position_mapper(dead_zone=0.0)
    settle(m, hand_value(0.4), seconds=1.0)
    assert m.update(1.0, None).state == "holding"
    out = m.update(1.1, hand_value(-0.2))
    assert out.state == "tracking" and out.value == pytest.approx(-0.2, abs=1e-6)


def test_rate_limit() -> None:
    m = position_mapper(dead_zone=0.0, max_rate=2.0)
    settle(m, hand_value(0.0), seconds=0.5)
    values = [m.update(i / FPS, hand_value(1.2)).value for i in range(15, 45)]
    steps = np.diff([0.0, *values])
    assert steps.max() <= 2.0 / FPS + 1e-6
    assert values[5] == pytest.approx(6 * 2.0 / FPS, abs=1e-6)
    assert values[-1] == 1.0
    # The limit also holds while easing out after a loss.
    eased = [m.update(2.0 + i / FPS, None).value for i in range(60)]
    assert np.all(np.abs(np.diff(eased)) <= 2.0 / FPS + 1e-6)


def test_clip_action_is_the_shared_limit() -> None:
    low, high = np.array([-2.0]), np.array([2.0])
    assert clip_action([5.0], low, high).tolist() == [2.0]
    # max_rate 1 normalised unit/s over 0.1 s = 0.1 * (high - low) / 2 = 0.2 N·m
    out = clip_action([2.0], low, high, last=np.array([0.5]), max_rate=1.0, dt=0.1)
    assert out.dtype == np.float32 and out[0] == pytest.approx(0.7)
    assert clip_action([-2.0], low, high, last=[0.5], max_rate=1.0, dt=0.1)[0] == pytest.approx(0.3)
    assert clip_action([1.0], low, high, last=[0.5], max_rate=1.0, dt=-1.0)[0] == 0.5
    assert clip_action([1.0], low, high, last=[0.5], max_rate=None, dt=0.1)[0] == 1.0


def test_calibration_maps_neutral_plus_minus_span_to_plus_minus_one() -> None:
    cal = Calibration(neutral=math.radians(20), span=math.radians(30))
    for dz in (0.0, 0.05):
        m = GestureMapper(-1.0, 1.0, MapperConfig("roll", cal, dead_zone=dz))
        assert settle(m, hand_at(0.5, 50)).value == pytest.approx(1.0, abs=1e-6)
        assert settle(m, hand_at(0.5, -10), t0=10).value == pytest.approx(-1.0, abs=1e-6)
        assert settle(m, hand_at(0.5, 20), t0=20).value == pytest.approx(0.0, abs=1e-6)
        assert settle(m, hand_at(0.5, 35), t0=30).value == pytest.approx(
            dead_zone(0.5, dz), abs=1e-6)
    m = position_mapper(dead_zone=0.0)
    m.calibrate(Calibration(neutral=0.3, span=0.1))
    assert settle(m, hand_at(0.4)).value == pytest.approx(1.0, abs=1e-6)


def test_roll_sign_and_default_span() -> None:
    m = GestureMapper(-2.0, 2.0, MapperConfig("roll", dead_zone=0.0))
    out = settle(m, hand_at(0.5, 22.5))  # counter-clockwise: positive torque
    assert out.value == pytest.approx(0.5, abs=1e-6)
    assert out.raw == pytest.approx(math.radians(22.5))
    assert out.action.shape == () and float(out.action) == pytest.approx(1.0, abs=1e-5)
    assert settle(m, hand_at(0.5, -45), t0=10).value == pytest.approx(-1.0, abs=1e-6)


def test_roll_unwraps_through_pointing_down() -> None:
    m = GestureMapper(-1.0, 1.0, MapperConfig("roll"))
    angles = [*range(90, 181, 10), *range(-170, -99, 10)]  # ccw past 180: wraps to -170 ...
    values = [m.update(i / FPS, hand_at(0.5, a)).value for i, a in enumerate(angles)]
    assert values[-1] == 1.0 and min(values[3:]) == 1.0  # stays saturated, no flip to -1
    fresh = GestureMapper(-1.0, 1.0, MapperConfig("roll"))
    assert fresh.update(0.0, hand_at(0.5, -170)).value == -1.0


def test_nan_landmarks_count_as_no_hand_and_bad_shapes_raise() -> None:
    m = position_mapper()
    settle(m, hand_value(0.5), seconds=0.5)
    nan = hand_value(0.5)
    nan[3, 0] = np.nan
    assert m.update(0.5, nan).state == "holding"
    with pytest.raises(ValueError, match="21"):
        m.update(2.0, np.zeros((5, 3)))


def test_reset_and_bad_config() -> None:
    m = position_mapper()
    settle(m, hand_value(0.5), seconds=0.5)
    assert m.state == "tracking" and m.value > 0
    m.reset()
    assert m.state == "lost" and m.value == 0.0
    for kwargs in ({"mapping": "tilt"}, {"dead_zone": 1.0}, {"gain": 0.0}, {"max_rate": 0.0}):
        with pytest.raises(UserError):
            MapperConfig(**kwargs)


def test_calibrator_uses_median_and_robust_half_range() -> None:
    c = Calibrator(seconds=2.0, min_span=0.01)
    rng = np.random.default_rng(1)
    xs = 0.6 + 0.2 * np.sin(np.linspace(0, 6 * math.pi, 90)) + rng.normal(0, 0.002, 90)
    for i, x in enumerate(xs):
        c.add(i / FPS, float(x))
        c.add(i / FPS, None)  # frames without a hand are skipped
    assert c.done and c.progress == 1.0
    c.add(100.0, 50.0)  # ignored once done
    cal = c.result()
    assert cal.neutral == pytest.approx(0.6, abs=0.02)
    assert cal.span == pytest.approx(0.2, abs=0.02)
    with pytest.raises(ValueError):
        Calibrator().result()
    assert Calibrator(mapping="position").min_span == mappings.get("position").min_span
    assert Calibrator.for_mapping("roll").min_span == mappings.get("roll").min_span


def load_trace(media: Path, manifest: dict, name: str) -> tuple[float, list[dict]]:
    return manifest[name]["fps"], json.loads((media / "traces" / f"{name}.json").read_text())


def trace_hand(frame: dict) -> np.ndarray | None:
    """A synthetic hand at the trace's wrist and roll, in the mirrored (selfie) view."""
    if not frame["k"]:
        return None
    return synthetic_hand((1.0 - frame["x"], frame["y"]), math.radians(frame["roll"]), 0.15)


def test_calibrator_on_the_still_hand_gives_the_floor(media: Path, manifest: dict) -> None:
    fps, frames = load_trace(media, manifest, "one_hand_steady.mp4")
    for mapping in ("roll", "position"):
        m = GestureMapper(-1.0, 1.0, MapperConfig(mapping))
        c = m.calibrator(seconds=3.0)
        used = []
        for i, fr in enumerate(frames):
            hand = trace_hand(fr)
            if hand is not None and not c.done:
                used.append(m.feature(hand))
                c.add(i / fps, used[-1])
        cal = c.result()
        # the floor is the right answer only because the still hand's own spread is smaller
        spread = max(np.percentile(used, 95) - np.median(used), np.median(used) - np.percentile(used, 5))
        assert 0 < spread < 0.6 * mappings.get(mapping).min_span
        assert c.done and cal.span == pytest.approx(mappings.get(mapping).min_span)
        median = (math.radians(np.median([f["roll"] for f in frames])) if mapping == "roll"
                  else float(np.median([palm_centre(trace_hand(f))[0] for f in frames])))
        tolerance = math.radians(3.0) if mapping == "roll" else 0.02
        assert cal.neutral == pytest.approx(median, abs=tolerance)
        assert cal.neutral == pytest.approx(float(np.median(used)))


def test_calibrating_on_a_rolling_hand_measures_its_range_from_the_trace(media: Path, manifest: dict) -> None:
    fps, frames = load_trace(media, manifest, "one_hand_roll.mp4")
    first = [math.radians(f["roll"]) for i, f in enumerate(frames[: int(3 * fps) + 1]) if f["k"]]
    median = float(np.median(first))
    p05, p95 = np.percentile(first, [5, 95])
    m = GestureMapper(-1.0, 1.0, MapperConfig("roll", dead_zone=0.0))
    c = m.calibrator(seconds=3.0)
    for i, fr in enumerate(frames):
        if not c.done and fr["k"]:
            c.add(i / fps, m.feature(trace_hand(fr)))
    cal = c.result()
    assert cal.neutral == pytest.approx(median, abs=math.radians(2))
    assert cal.span == pytest.approx(max(p95 - median, median - p05), abs=math.radians(2))
    assert cal.span > 1.5 * mappings.get("roll").min_span  # a real roll, well past the floor
    m.calibrate(cal)
    values = [m.update(i / fps, trace_hand(fr)).value for i, fr in enumerate(frames)]
    assert min(values) == -1.0  # the calibrated roll reaches full torque one way
    assert abs(np.median(values[: int(3 * fps)])) < 0.25  # and its median pose is near none


def test_sweep_under_position_spans_and_follows_the_hand(media: Path, manifest: dict) -> None:
    fps, frames = load_trace(media, manifest, "one_hand_sweep.mp4")
    m = GestureMapper(-1.0, 1.0, MapperConfig("position"))
    values, xs = [], []
    for i, fr in enumerate(frames):
        out = m.update(i / fps, trace_hand(fr))
        if fr["k"]:
            values.append(out.value)
            xs.append(1.0 - fr["x"])  # where the hand is on the mirrored screen
    assert max(values) - min(values) >= 1.0
    assert np.corrcoef(values, xs)[0, 1] > 0.9


def test_roll_trace_under_roll_follows_in_the_right_sign(media: Path, manifest: dict) -> None:
    fps, frames = load_trace(media, manifest, "one_hand_roll.mp4")
    space = gym.make("Pendulum-v1", g=9.81).action_space
    m = GestureMapper(space.low, space.high, MapperConfig("roll"))
    values, rolls = [], []
    for i, fr in enumerate(frames):
        out = m.update(i / fps, trace_hand(fr))
        values.append(out.value)
        rolls.append(fr["roll"])
    assert np.corrcoef(values, rolls)[0, 1] > 0.9
    # Trace roll -80 (clockwise-positive, camera image) is the fingers turned 80 degrees towards
    # the camera image's left: towards the mirrored screen's right, clockwise as the user sees it,
    # so full clockwise (negative) torque wherever the hand has stayed past the 45 degree span.
    held = [i for i in range(5, len(rolls)) if max(rolls[i - 5 : i + 1]) < -60]
    assert len(held) > 30
    assert all(values[i] == -1.0 for i in held)
    assert all(v > -0.5 for v, r in zip(values, rolls, strict=True) if r > -12)


def test_hysteresis_does_not_chatter() -> None:
    h = Hysteresis()
    assert h(0.0) == 1  # first call: 1 if value >= 0
    rng = np.random.default_rng(2)
    assert {h(float(v)) for v in rng.uniform(-0.19, 0.19, 500)} == {1}
    assert h(-0.25) == 0
    assert {h(float(v)) for v in rng.uniform(-0.19, 0.19, 500)} == {0}
    assert h(0.21) == 1
    h.reset()
    assert h(-0.01) == 0
    assert h.centred and not (h(0.5), h.centred)[1]
    with pytest.raises(ValueError):
        Hysteresis(on=0.1, off=0.2)


# Mutants: Tests written to kill the survivors of the mutation bench
# (bench/mutation.py; the README lists the ones left, with why each is equivalent): settings' edges, defaults
# a user relies on, shapes and clamps of the mapper, the choosers' lines, the continuous CartPole's spaces,
# DDPG's refusals.


def hand(x: float = 0.5, roll_deg: float = 0.0) -> np.ndarray:
    h = geometry.synthetic_hand(wrist=(0.5, 0.75), roll_rad=math.radians(roll_deg), scale=0.15)
    h[:, 0] += x - geometry.palm_centre(h)[0]
    return h


@pytest.mark.mutant
@pytest.mark.parametrize(("kwargs", "ok"), [
    ({"grace": 0.0}, True), ({"ease": 0.0}, True), ({"grace": -0.1}, False), ({"ease": -0.1}, False),
    ({"max_rate": 0.5}, True), ({"max_rate": 0.0}, False), ({"min_cutoff": 0.5}, True),
    ({"min_cutoff": 0.0}, False), ({"beta": 0.0}, True), ({"beta": 0.5}, True), ({"beta": -0.1}, False),
    ({"aspect": 0.0}, False), ({"aspect": 0.5}, True),
])
def test_mapper_settings_edges(kwargs, ok):
    if ok:
        MapperConfig(**kwargs)
    else:
        with pytest.raises(UserError, match=r": fix the mapper setting$"):
            MapperConfig(**kwargs)


@pytest.mark.mutant
def test_an_unknown_mapping_lists_the_choices():
    choices = "choose one of roll, position, height, openness"
    with pytest.raises(UserError, match=f"unknown mapping 'wave': {choices}"):
        MapperConfig(mapping="wave")


@pytest.mark.mutant
def test_clip_action_without_time_does_not_move_and_clamps_both_ends():
    assert clip_action(1.0, -1.0, 1.0, last=0.25, max_rate=2.0)[()] == 0.25  # dt defaults to 0
    assert clip_action(-5.0, -2.0, 2.0)[()] == -2.0 and clip_action(5.0, -2.0, 2.0)[()] == 2.0
    assert clip_action(np.array([-3.0, 3.0]), np.array([-1.0, 0.0]), np.array([1.0, 2.0])).tolist() == [-1, 2]


@pytest.mark.mutant
def test_mapper_spaces_broadcast_and_are_checked():
    assert GestureMapper(np.array([-1.0, -2.0]), 3.0).to_action(0.0).tolist() == [1.0, 0.5]
    assert GestureMapper(-1.0, np.array([1.0, 3.0])).to_action(1.0).tolist() == [1.0, 3.0]
    assert GestureMapper(0.5, 0.5).to_action(0.3).tolist() == 0.5  # a fixed action is allowed
    for low, high in ((-1.0, math.inf), (-math.inf, 1.0), (1.0, -1.0)):
        with pytest.raises(ValueError):
            GestureMapper(low, high)


@pytest.mark.mutant
def test_recalibrating_while_tracking_restarts_the_roll_cleanly():
    m = GestureMapper(-1.0, 1.0, MapperConfig("roll", dead_zone=0.0))
    for i in range(10):
        m.update(i / 30, hand(roll_deg=10.0))
    m.calibrate(Calibration(neutral=math.radians(10.0), span=math.radians(20.0)))
    assert m.update(10 / 30, hand(roll_deg=20.0)).value == pytest.approx(0.5, abs=1e-6)
    assert m.calibrator().seconds == 3.0


@pytest.mark.mutant
def test_the_first_frame_is_not_rate_limited_and_late_frames_do_not_widen_the_limit():
    m = GestureMapper(-1.0, 1.0, MapperConfig("position", Calibration(0.5, 0.25), dead_zone=0.0, max_rate=1.0))
    assert m.update(1.0, hand(x=0.7)).value == pytest.approx(0.8, abs=1e-6)
    m.update(0.5, hand(x=0.3))  # a frame from the past: nothing may move
    out = m.update(1.05, hand(x=0.3))
    assert out.value >= 0.8 - 1.0 * 0.05 - 1e-9


@pytest.mark.mutant
def test_landmarks_with_two_columns_count_and_a_missing_depth_does_not_lose_the_hand():
    m = GestureMapper(-1.0, 1.0, MapperConfig("position", Calibration(0.5, 0.25), dead_zone=0.0))
    assert m.update(0.0, hand(x=0.6)[:, :2]).state == "tracking"
    h = hand(x=0.6)
    h[:, 2] = np.nan
    assert m.update(0.1, h).state == "tracking"


@pytest.mark.mutant
def test_the_filter_input_is_held_just_past_full_output():
    m = GestureMapper(-1.0, 1.0, MapperConfig("position", Calibration(0.5, 0.25), dead_zone=0.05, gain=2.0))
    for i in range(30):
        m.update(i / 30, hand(x=0.99))  # x = 2 spans past neutral
    bound = 0.05 + (1 - 0.05) / 2.0 + 0.25
    assert m._filter.value == pytest.approx(bound, abs=1e-3)
    for i in range(30, 90):
        m.update(i / 30, hand(x=0.01))
    assert m._filter.value == pytest.approx(-bound, abs=1e-3)


@pytest.mark.mutant
def test_at_exactly_the_grace_the_hand_is_still_held():
    m = GestureMapper(-1.0, 1.0, MapperConfig("position", Calibration(0.5, 0.25), dead_zone=0.0, grace=0.25))
    m.update(1.0, hand(x=0.6))
    assert m.update(1.25, None).state == "holding"
    assert m.update(1.26, None).state == "lost"
