"""Two values from one hand (gesture_gym/control/two_axis.py): synthetic hands, then real tracked clips."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from gesture_gym.control import mappings
from gesture_gym.control.geometry import mirror, palm_centre, synthetic_hand
from gesture_gym.control.mapper import MapperConfig
from gesture_gym.control.two_axis import TwoAxisConfig, TwoAxisMapper
from gesture_gym.errors import UserError
from gesture_gym.vision.camera import open_source
from tests.tracks import clip_path, trace, track_clip

FPS = 30.0
LANDER_LOW, LANDER_HIGH = np.array([-1.0, -1.0]), np.array([1.0, 1.0])


def hand(x: float = 0.5, y: float = 0.5, lean_deg: float = 0.0, open_: float = 1.0) -> np.ndarray:
    """A hand with its palm centre at (x, y), leant `lean_deg` clockwise on screen."""
    h = synthetic_hand(roll_rad=-math.radians(lean_deg), scale=0.12, open_=open_)
    cx, cy = palm_centre(h)
    h[:, 0] += x - cx
    h[:, 1] += y - cy
    return h


def mapper(mapping: str, order: tuple[int, int] = (0, 1), **kw) -> TwoAxisMapper:
    return TwoAxisMapper(LANDER_LOW, LANDER_HIGH, TwoAxisConfig.like(mapping, MapperConfig(**kw)), order)


def settle(m: TwoAxisMapper, h: np.ndarray | None, t0: float = 0.0, seconds: float = 2.0):
    out = None
    for i in range(int(seconds * FPS)):
        out = m.update(t0 + i / FPS, h)
    return out


def test_roll_and_height_are_read_apart() -> None:
    m = mapper("roll+height", dead_zone=0.0)
    out = settle(m, hand(y=0.5 - 0.125, lean_deg=22.5))  # half-way up, leant half-way right
    assert out.values == pytest.approx((0.5, 0.5), abs=0.01)
    assert out.state == "tracking" and out.raw[1] == pytest.approx(0.625)
    out = settle(m, hand(y=0.5 + 0.125, lean_deg=22.5), t0=10)  # lower: only the height moves
    assert out.values == pytest.approx((0.5, -0.5), abs=0.01)
    out = settle(m, hand(y=0.5 + 0.125, lean_deg=-45.0), t0=20)  # leant left: only the roll moves
    assert out.values == pytest.approx((-1.0, -0.5), abs=0.01)


def test_openness_is_the_lift_of_roll_and_openness() -> None:
    m = mapper("roll+openness")
    assert settle(m, hand(open_=1.0)).values[1] == pytest.approx(1.0)
    assert settle(m, hand(open_=0.0), t0=10).values[1] == pytest.approx(-1.0)
    assert settle(m, hand(open_=0.0, lean_deg=45), t0=20).values == pytest.approx((1.0, -1.0), abs=0.01)


def test_position_and_height_and_the_lander_order() -> None:
    m = mapper("position+height", order=(1, 0), dead_zone=0.0)
    out = settle(m, hand(x=0.5 + 0.25, y=0.5 - 0.0625))  # right, a quarter up
    assert out.values == pytest.approx((1.0, 0.25), abs=0.01)
    # LunarLander: action[0] (main engine) from the lift, action[1] (side engines) from the steering
    assert out.action == pytest.approx([0.25, 1.0], abs=0.01) and out.action.dtype == np.float32


def test_action_spans_the_space() -> None:
    m = TwoAxisMapper(np.array([0.0, -2.0]), np.array([1.0, 2.0]),
                      TwoAxisConfig.like("position+height", MapperConfig(dead_zone=0.0)))
    out = settle(m, hand(x=0.25, y=0.5))
    assert out.action == pytest.approx([0.0, 0.0], abs=0.01)


def test_hand_lost_holds_then_eases_both_axes_together() -> None:
    m = mapper("roll+height", grace=0.3, ease=0.5)
    settle(m, hand(y=0.25, lean_deg=45))
    held = m.update(2.1, None)
    assert held.state == "holding" and held.values == pytest.approx((1.0, 1.0))
    assert held.raw is None
    mid = m.update(2.0 + 0.3 + 0.25, None)
    assert mid.state == "lost" and mid.values[0] == pytest.approx(mid.values[1])
    assert 0.3 < mid.values[0] < 0.7
    assert m.update(3.0, None).values == (0.0, 0.0)


def test_per_axis_settings() -> None:
    first = MapperConfig(mapping="roll", dead_zone=0.0, gain=2.0)
    second = MapperConfig(mapping="height", dead_zone=0.5)
    m = TwoAxisMapper(LANDER_LOW, LANDER_HIGH, TwoAxisConfig("roll+height", (first, second)))
    out = settle(m, hand(y=0.5 - 0.1, lean_deg=11.25))
    assert out.values == pytest.approx((0.5, 0.0), abs=0.01)  # gain 2 on roll; height inside its zone
    with pytest.raises(UserError, match="needs the axes"):
        TwoAxisConfig("roll+height", (second, first))
    with pytest.raises(UserError, match="unknown two-axis mapping"):
        TwoAxisConfig.like("roll+position")


def test_per_axis_calibration() -> None:
    m = mapper("position+height", dead_zone=0.0)
    cal = m.calibrator(seconds=1.0)
    for i in range(31):  # over 1 s the hand sweeps x 0.3..0.5 and y 0.6..0.8 (height 0.2..0.4)
        s = i / 30
        cal.add(i / FPS, m.feature(hand(x=0.3 + 0.2 * s, y=0.6 + 0.2 * s)))
    cal.add(2.0, None)
    assert cal.done and cal.progress == 1.0
    x_cal, h_cal = cal.result()
    assert x_cal.neutral == pytest.approx(0.4, abs=0.01) and h_cal.neutral == pytest.approx(0.3, abs=0.01)
    m.calibrate((x_cal, h_cal))
    out = settle(m, hand(x=0.4, y=0.7), t0=5)
    assert out.values == pytest.approx((0.0, 0.0), abs=0.02)
    assert m.calibration == (x_cal, h_cal)


def test_a_one_value_space_is_refused() -> None:
    with pytest.raises(UserError, match="two-value action"):
        TwoAxisMapper(np.array([-2.0]), np.array([2.0]), TwoAxisConfig.like("roll+height"))


def test_with_aspect_reaches_both_axes() -> None:
    cfg = TwoAxisConfig.like("roll+openness").with_aspect(16 / 9)
    assert [c.aspect for c in cfg.axes] == [16 / 9, 16 / 9]
    assert cfg == replace(cfg)


def _corr(a, b) -> float:
    return float(np.corrcoef(np.asarray(a, float), np.asarray(b, float))[0, 1])


def _run(name: str, mapping: str) -> tuple[np.ndarray, list[int]]:
    frames = track_clip(name)  # unmirrored, as the other tests track it; mirrored below
    with open_source(clip_path(name)) as src:
        aspect = src.width / src.height
    m = mapper(mapping, aspect=aspect)
    values, seen = [], []
    for i, hf in enumerate(frames):
        out = m.update(hf.t, mirror(hf.hands[0].landmarks) if hf.hands else None)
        if hf.hands:
            values.append(out.values)
            seen.append(i)
    return np.array(values), seen


def test_real_sweep_position_and_height_follow_the_hand(media, model_path) -> None:
    values, seen = _run("one_hand_sweep.mp4", "position+height")
    tr = trace("one_hand_sweep.mp4")
    x = [1.0 - tr[i]["x"] for i in seen]  # the app mirrors; the trace does not
    height = [1.0 - tr[i]["y"] for i in seen]
    assert _corr(values[:, 0], x) > 0.9
    assert _corr(values[:, 1], height) > 0.9
    assert np.ptp(values[:, 0]) > 1.0 and np.ptp(values[:, 1]) > 1.0


def test_real_open_close_opens_and_closes_the_lift(media, model_path) -> None:
    values, _ = _run("one_hand_open_close.mp4", "roll+openness")
    lift = values[:, 1]
    assert lift.min() < -0.7 and lift.max() > 0.95  # fists and open palms reach both ends
    assert set(mappings.PAIRS) == {"roll+height", "roll+openness", "position+height"}


def _args(*flags: str):
    from gesture_gym.cli import build_parser

    return build_parser().parse_args(["replay", "x.mp4", *flags])


def test_flags_take_one_value_for_both_axes_or_one_each() -> None:
    from gesture_gym.commands.mapper_args import mapper_config

    cfg = mapper_config(_args("--span", "30,0.2", "--dead-zone", "0.1", "--gain", "2,1.5"), "roll+height")
    assert isinstance(cfg, TwoAxisConfig) and cfg.mapping == "roll+height"
    roll, height = cfg.axes
    assert roll.calibration.span == pytest.approx(math.radians(30)) and roll.calibration.neutral == 0.0
    assert height.calibration.span == 0.2 and height.calibration.neutral == 0.5
    assert (roll.dead_zone, height.dead_zone, roll.gain, height.gain) == (0.1, 0.1, 2.0, 1.5)
    one = mapper_config(_args("--gain", "2"), "roll")
    assert isinstance(one, MapperConfig) and one.gain == 2.0
    with pytest.raises(UserError, match="--gain takes one number here"):
        mapper_config(_args("--gain", "2,3"), "roll")
    with pytest.raises(SystemExit):
        _args("--span", "1,2,3")


def test_the_hand_controller_flies_the_lander_with_two_values() -> None:
    gym = pytest.importorskip("gymnasium")
    from gesture_gym.envs import get_spec
    from gesture_gym.game.controllers import HandController

    spec = get_spec("lunarlander")
    space = gym.spaces.Box(-1.0, 1.0, (2,), np.float32)  # LunarLanderContinuous' action space
    ctl = HandController(spec, space, "roll+openness", MapperConfig(dead_zone=0.0), aspect=1.0)
    d = None
    for i in range(60):  # a closed fist leant right: no main engine, side engines right
        d = ctl.decide(i / FPS, hand(open_=0.0, lean_deg=45))
    assert d.values == pytest.approx((1.0, -1.0), abs=0.01)
    assert d.action == pytest.approx([-1.0, 1.0], abs=0.01)  # [main, lateral]
    assert spec.describe(d.action) == "main -1.00  side +1.00"
    ctl.start_calibration(1.0)
    for i in range(40):
        ctl.decide(3 + i / FPS, hand(open_=0.5, lean_deg=10))
    assert ctl.calibrator is None
    assert ctl.mapper.calibration[0].neutral == pytest.approx(math.radians(-10), abs=0.01)
    with pytest.raises(UserError, match="two-value action"):
        HandController(get_spec("pendulum"), gym.spaces.Box(-2.0, 2.0, (1,), np.float32), "roll+height")
