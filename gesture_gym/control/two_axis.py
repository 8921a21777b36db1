"""Two values from one hand: two one-axis mappers on the same landmarks, one two-value env action.

Each axis is a full GestureMapper (its own calibration, One Euro filter, dead zone, gain and rate
limit) over [-1, 1]; both see the same hand, so they hold and ease together when it is lost. The
first axis steers (roll or palm x) and is positive to the right: the palm moved right, or the hand
leant right (clockwise on screen, so roll's own sign is turned); the second lifts (palm height or
openness), positive up / open.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from gesture_gym.control.calibration import Calibration, Calibrator
from gesture_gym.control.mapper import GestureMapper, HandState, MapperConfig
from gesture_gym.control.mappings import MAPPINGS, PAIRS
from gesture_gym.errors import UserError


def is_two_axis(mapping: str | None) -> bool:
    return mapping in PAIRS


@dataclass(frozen=True)
class TwoAxisConfig:
    """A two-axis mapping and one MapperConfig per axis (their `mapping` is the axis' feature)."""

    mapping: str
    axes: tuple[MapperConfig, MapperConfig]

    def __post_init__(self) -> None:
        if self.mapping not in PAIRS:
            raise UserError(f"unknown two-axis mapping {self.mapping!r}: choose one of {', '.join(PAIRS)}")
        features = tuple(c.mapping for c in self.axes)
        if features != PAIRS[self.mapping].axes:
            raise UserError(f"{self.mapping} needs the axes {PAIRS[self.mapping].axes}, got {features}")

    @classmethod
    def like(cls, mapping: str, base: MapperConfig | None = None) -> TwoAxisConfig:
        """Both axes with `base`'s dead zone, gain, filter, grace, ease, rate and aspect; each
        axis its own default calibration (base's calibration is per axis, so it is dropped)."""
        if mapping not in PAIRS:
            raise UserError(f"unknown two-axis mapping {mapping!r}: choose one of {', '.join(PAIRS)}")
        base = base or MapperConfig()
        return cls(mapping, tuple(  # type: ignore[arg-type]
            replace(base, mapping=feature, calibration=None) for feature in PAIRS[mapping].axes
        ))

    def with_aspect(self, aspect: float) -> TwoAxisConfig:
        return replace(self, axes=tuple(replace(c, aspect=aspect) for c in self.axes))


@dataclass(frozen=True)
class TwoAxisOutput:
    values: tuple[float, float]  # each normalised in [-1, 1], after everything
    action: np.ndarray  # in the env's action space (float32)
    state: HandState
    raw: tuple[float, float] | None  # this frame's raw features, None without a hand

    @property
    def value(self) -> float:
        """The first (steering) value, for what reads one number."""
        return self.values[0]


class PairCalibrator:
    """A Calibrator per axis fed together: add(t, (first, second)); result() gives both."""

    def __init__(self, seconds: float, features: tuple[str, str]) -> None:
        self.parts = tuple(Calibrator(seconds, f) for f in features)

    def add(self, t: float, features: tuple[float, float] | None) -> None:
        for part, value in zip(self.parts, features or (None, None), strict=True):
            part.add(t, value)

    @property
    def done(self) -> bool:
        return all(p.done for p in self.parts)

    @property
    def progress(self) -> float:
        return min(p.progress for p in self.parts)

    @property
    def count(self) -> int:
        return min(p.count for p in self.parts)

    def result(self) -> tuple[Calibration, Calibration]:
        first, second = (p.result() for p in self.parts)
        return first, second


class TwoAxisMapper:
    """One hand's landmarks per frame -> two values -> an action in a two-value Box [low, high].

    `order[i]` is the value that drives action component i (LunarLander: (1, 0), main engine from
    the lifting axis, side engines from the steering one).
    """

    def __init__(self, low: np.ndarray, high: np.ndarray, config: TwoAxisConfig,
                 order: tuple[int, int] = (0, 1)) -> None:
        self.low = np.asarray(low, dtype=np.float64).ravel()
        self.high = np.asarray(high, dtype=np.float64).ravel()
        if self.low.shape != (2,) or self.high.shape != (2,):
            raise UserError(f"{config.mapping} gives two values: the env needs a two-value action, "
                            f"not shape {np.shape(low)}")
        if not (np.all(np.isfinite(self.low)) and np.all(np.isfinite(self.high))):
            raise ValueError("the action space must be bounded to map a hand onto it")
        if sorted(order) != [0, 1]:
            raise ValueError(f"order must be (0, 1) or (1, 0), got {order}")
        self.config = config
        self.order = tuple(order)
        self.axes = tuple(GestureMapper(-1.0, 1.0, c) for c in config.axes)
        self.signs = (MAPPINGS[config.axes[0].mapping].steer_sign, 1.0)

    @property
    def calibration(self) -> tuple[Calibration, Calibration]:
        first, second = (a.calibration for a in self.axes)
        return first, second

    @property
    def state(self) -> HandState:
        return self.axes[0].state

    @property
    def values(self) -> tuple[float, float]:
        """The last output values (steering, lifting), 0 before any hand."""
        return self.signs[0] * self.axes[0].value, self.axes[1].value

    @property
    def value(self) -> float:
        return self.values[0]

    def reset(self) -> None:
        for axis in self.axes:
            axis.reset()

    def calibrate(self, calibration: tuple[Calibration, Calibration]) -> None:
        for axis, cal in zip(self.axes, calibration, strict=True):
            axis.calibrate(cal)

    def calibrator(self, seconds: float = 3.0) -> PairCalibrator:
        return PairCalibrator(seconds, PAIRS[self.config.mapping].axes)

    def feature(self, landmarks: np.ndarray) -> tuple[float, float]:
        first, second = (a.feature(landmarks) for a in self.axes)
        return first, second

    def to_action(self, values: tuple[float, float]) -> np.ndarray:
        v = np.array([values[i] for i in self.order], dtype=np.float64)
        return (self.low + (v + 1.0) / 2.0 * (self.high - self.low)).astype(np.float32)

    def update(self, t: float, landmarks: np.ndarray | None) -> TwoAxisOutput:
        """The output for the frame at time `t` with this hand, or None without one."""
        outs = [a.update(t, landmarks) for a in self.axes]
        values = (self.signs[0] * outs[0].value, outs[1].value)
        raw = None if outs[0].raw is None else (outs[0].raw, outs[1].raw)
        return TwoAxisOutput(values, self.to_action(values), outs[0].state, raw)  # type: ignore[arg-type]
