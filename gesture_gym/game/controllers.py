"""Controllers turn what the arena's player does (a hand, keys, a policy) into the env's action."""

from __future__ import annotations

from dataclasses import dataclass, replace

import gymnasium as gym
import numpy as np

from gesture_gym.control.calibration import Calibrator
from gesture_gym.control.mapper import GestureMapper, MapperConfig
from gesture_gym.control.two_axis import PairCalibrator, TwoAxisConfig, TwoAxisMapper, is_two_axis
from gesture_gym.envs import EnvSpec
from gesture_gym.envs.choosers import Hysteresis, ThreeWay, chooser
from gesture_gym.errors import UserError


@dataclass(frozen=True)
class Decision:
    """What a controller chose this frame: the env action, its value in [-1, 1], and the hand state."""

    action: np.ndarray | int
    value: float
    state: str
    hand: bool
    values: tuple[float, ...] = ()  # a two-axis mapping's two values (value is the first)


def config_for(mapping: str, config: MapperConfig | TwoAxisConfig | None,
               aspect: float) -> MapperConfig | TwoAxisConfig:
    """`config`'s settings for `mapping` (one- or two-axis); a calibration made for another
    feature is dropped."""
    if is_two_axis(mapping):
        if isinstance(config, TwoAxisConfig) and config.mapping == mapping:
            return config.with_aspect(aspect)
        base = config.axes[0] if isinstance(config, TwoAxisConfig) else config
        return TwoAxisConfig.like(mapping, base).with_aspect(aspect)
    base = config.axes[0] if isinstance(config, TwoAxisConfig) else config or MapperConfig()
    keep = base.calibration if base.mapping == mapping else None
    return replace(base, mapping=mapping, aspect=aspect, calibration=keep)


class HandController:
    """A hand drives the env: the gesture mapper, then hysteresis for a Discrete(2) or (3) env.

    `aspect` is the picture's width / height, so roll is the angle the player sees.
    """

    def __init__(self, spec: EnvSpec, action_space: gym.Space, mapping: str | None = None,
                 config: MapperConfig | TwoAxisConfig | None = None, aspect: float = 1.0) -> None:
        self.mapping = mapping = mapping or spec.default_mapping
        config = config_for(mapping, config, aspect)
        self.discrete = isinstance(action_space, gym.spaces.Discrete)
        self.mapper: GestureMapper | TwoAxisMapper
        if isinstance(config, TwoAxisConfig):
            if self.discrete:
                raise UserError(f"{mapping} gives two values: {spec.name} takes one; use roll or position")
            self.mapper = TwoAxisMapper(action_space.low, action_space.high, config, spec.axis_order)
            self.hysteresis = None
        elif self.discrete:
            self.mapper = GestureMapper(-1.0, 1.0, config)
            self.hysteresis: Hysteresis | ThreeWay | None = chooser(int(action_space.n))
        else:
            self.mapper = GestureMapper(action_space.low, action_space.high, config)
            self.hysteresis = None
        self.last: Decision | None = None
        self.calibrated = None  # the last calibration measured from the hand
        self.calibrator: Calibrator | PairCalibrator | None = None

    def start_calibration(self, seconds: float = 3.0) -> None:
        """Measure neutral and span from the next `seconds` of hand frames (the old ones apply meanwhile)."""
        if not seconds > 0:
            raise UserError(f"calibration needs a positive number of seconds, got {seconds}")
        self.calibrator = self.mapper.calibrator(seconds)

    def finish_calibration(self):
        """Apply what the calibrator measured (done or not); None, the old setting kept, if it saw no
        hand. The result is also kept in `calibrated`."""
        cal, self.calibrator = self.calibrator, None
        if cal is None or cal.count == 0:
            return None
        self.calibrated = cal.result()
        self.mapper.calibrate(self.calibrated)
        return self.calibrated

    def decide(self, t: float, landmarks: np.ndarray | None) -> Decision:
        """Map one hand frame (landmarks of the driving hand, or None) to a decision."""
        if self.calibrator is not None and landmarks is not None:
            self.calibrator.add(t, self.mapper.feature(landmarks))
            if self.calibrator.done:
                self.finish_calibration()
        out = self.mapper.update(t, landmarks)
        action: np.ndarray | int = out.action
        if self.hysteresis is not None:
            action = self.hysteresis(out.value)
        values = out.values if isinstance(self.mapper, TwoAxisMapper) else ()
        self.last = Decision(action, out.value, out.state, landmarks is not None, values)
        return self.last


def action_as_list(action: np.ndarray | int) -> list[float]:
    """An action as a JSON-friendly list of floats (a Discrete action becomes [0.0] or [1.0])."""
    return [round(float(a), 6) for a in np.atleast_1d(np.asarray(action, dtype=np.float64))]


class KeyController:
    """Arrow keys or a mouse drive the value: held keys ramp it to +/-1, released it eases back to 0."""

    def __init__(self, spec: EnvSpec, action_space: gym.Space, ramp: float = 4.0) -> None:
        self.space = action_space
        self.ramp = ramp  # units of value per second
        self.value = 0.0
        self.t: float | None = None
        discrete = isinstance(action_space, gym.spaces.Discrete)
        self.hysteresis = chooser(int(action_space.n)) if discrete else None

    def decide(self, t: float, left: bool, right: bool, pointer: float | None = None) -> Decision:
        """Keys held now (or a pointer position in [-1, 1], which wins) -> a decision."""
        dt = 0.0 if self.t is None else max(0.0, t - self.t)
        self.t = t
        if pointer is not None:
            self.value = float(np.clip(pointer, -1.0, 1.0))
        else:
            target = float(right) - float(left)
            step = self.ramp * dt
            self.value += float(np.clip(target - self.value, -step, step))
        return Decision(self.to_action(self.value), self.value, "tracking", False)

    def to_action(self, value: float) -> np.ndarray | int:
        if self.hysteresis is not None:
            return self.hysteresis(value)
        low, high = self.space.low, self.space.high
        return (low + (value + 1.0) / 2.0 * (high - low)).astype(self.space.dtype)
