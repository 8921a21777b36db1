"""The gesture mapper: hand landmarks per frame -> a normalised value in [-1, 1] -> an env action.

Pipeline per frame: feature (roll, palm-centre x or height, openness) -> (feature - neutral) / span
-> One Euro -> dead zone -> * gain -> clamp to [-1, 1] -> rate limit -> the env's action space.
Without a hand it holds the last value for `grace` seconds, then eases to zero over `ease` seconds.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

import numpy as np

from gesture_gym.control.calibration import Calibration, Calibrator, default_calibration
from gesture_gym.control.filters import OneEuroFilter
from gesture_gym.control.mappings import MAPPINGS
from gesture_gym.errors import UserError

HandState = Literal["tracking", "holding", "lost"]  # holding = inside the grace after a loss

_UNWRAP_LIMIT = 1.5 * math.pi  # roll is followed continuously past +/-pi up to this far
_WINDUP = 0.25  # normalised units the filter input may go past the point of full output


@dataclass(frozen=True)
class MapperConfig:
    """How a hand becomes a value; calibration, min_cutoff, beta None = the mapping's default."""

    mapping: str = "roll"
    calibration: Calibration | None = None
    dead_zone: float = 0.05  # normalised: |value| < dead_zone -> 0, the rest rescaled onto 0..1
    gain: float = 1.0
    min_cutoff: float | None = None  # One Euro, Hz (None: the mapping's, control/mappings.py)
    beta: float | None = None
    grace: float = 0.3  # seconds holding the last value after the hand is lost
    ease: float = 0.5  # seconds easing linearly from the held value to zero after the grace
    max_rate: float | None = None  # normalised units per second, the same for human and agent
    aspect: float = 1.0  # the image's width / height, so roll is the angle seen on screen

    def __post_init__(self) -> None:
        if self.mapping not in MAPPINGS:
            choices = ", ".join(MAPPINGS)
            raise UserError(f"unknown mapping {self.mapping!r}: choose one of {choices}")
        checks = (
            (0.0 <= self.dead_zone < 1.0, f"dead zone must be in [0, 1), got {self.dead_zone}"),
            (self.gain > 0, f"gain must be > 0, got {self.gain}"),
            (self.grace >= 0 and self.ease >= 0, "grace and ease must be >= 0 seconds"),
            (self.max_rate is None or self.max_rate > 0, "max rate must be > 0 per second"),
            (self.min_cutoff is None or self.min_cutoff > 0, "min cutoff must be > 0 Hz"),
            (self.beta is None or self.beta >= 0, "beta must be >= 0"),
            (self.aspect > 0, f"aspect must be > 0, got {self.aspect}"),
        )
        for ok, message in checks:
            if not ok:
                raise UserError(f"{message}: fix the mapper setting")

    @property
    def resolved_calibration(self) -> Calibration:
        return self.calibration or default_calibration(self.mapping)

    @property
    def filter_params(self) -> tuple[float, float]:
        """(min_cutoff, beta) after applying the mapping's defaults."""
        d = MAPPINGS[self.mapping]
        return (
            d.min_cutoff if self.min_cutoff is None else self.min_cutoff,
            d.beta if self.beta is None else self.beta,
        )


@dataclass(frozen=True)
class MapperOutput:
    value: float  # normalised in [-1, 1], after everything
    action: np.ndarray  # in the env's action space (float32, the space's shape)
    state: HandState
    raw: float | None  # this frame's raw feature (radians, x, height, openness), None without a hand


def clip_action(
    action: np.ndarray | float,
    low: np.ndarray | float,
    high: np.ndarray | float,
    last: np.ndarray | float | None = None,
    max_rate: float | None = None,
    dt: float = 0.0,
) -> np.ndarray:
    """`action` clipped to [low, high] and, with `last` and `max_rate` (normalised units a second,
    i.e. (high - low) / 2 a second per unit), moved at most max_rate * dt from `last`.

    Human (GestureMapper) and agent actions both go through this, so both get the same limits.
    """
    return _limit(action, low, high, last, max_rate, dt).astype(np.float32)


def _limit(action, low, high, last, max_rate: float | None, dt: float) -> np.ndarray:
    """clip_action in float64."""
    low_a = np.asarray(low, dtype=np.float64)
    high_a = np.asarray(high, dtype=np.float64)
    out = np.clip(np.asarray(action, dtype=np.float64), low_a, high_a)
    if max_rate is not None and not max_rate >= 0:  # negative or NaN: no such limit
        raise ValueError(f"max rate must be a number >= 0 per second, got {max_rate}")
    if last is not None and max_rate is not None:
        step = max_rate * max(dt, 0.0) * (high_a - low_a) / 2.0
        last_a = np.clip(np.asarray(last, dtype=np.float64), low_a, high_a)
        out = np.clip(out, last_a - step, last_a + step)
    return np.clip(out, low_a, high_a)  # whatever came before, never outside the space


def dead_zone(value: float, width: float) -> float:
    """0 inside +/-width, and the rest rescaled so +/-width -> 0 and +/-1 -> +/-1 (no jump)."""
    if abs(value) < width:
        return 0.0
    return math.copysign((abs(value) - width) / (1.0 - width), value)


def _wrap(angle: float) -> float:
    """The same angle in (-pi, pi]."""
    return angle - 2.0 * math.pi * math.ceil((angle - math.pi) / (2.0 * math.pi))


class GestureMapper:
    """Turns one hand's landmarks per frame into an action for a Box space [low, high]."""

    def __init__(
        self,
        low: np.ndarray | float,
        high: np.ndarray | float,
        config: MapperConfig = MapperConfig(),  # frozen, so sharing it is safe
    ) -> None:
        self.low = np.asarray(low, dtype=np.float64)
        self.high = np.asarray(high, dtype=np.float64)
        self.shape = np.broadcast_shapes(self.low.shape, self.high.shape)
        if not (np.all(np.isfinite(self.low)) and np.all(np.isfinite(self.high))):
            raise ValueError("the action space must be bounded to map a hand onto it")
        if np.any(self.high < self.low):
            raise ValueError("the action space needs low <= high")
        self.config = config
        self._calibration = config.resolved_calibration
        self._filter = OneEuroFilter(*config.filter_params)
        self.reset()

    @property
    def calibration(self) -> Calibration:
        return self._calibration

    @property
    def state(self) -> HandState:
        return self._state

    @property
    def value(self) -> float:
        """The last output value (0 before any hand)."""
        return self._value

    def reset(self) -> None:
        """Back to the start: no hand seen, value 0 (a calibrate()d calibration is kept)."""
        self._filter.reset()
        self._state: HandState = "lost"
        self._value = 0.0
        self._held = 0.0
        self._last_t: float | None = None
        self._last_seen: float | None = None
        self._prev_angle: float | None = None

    def calibrate(self, calibration: Calibration) -> None:
        """Use this neutral and span from now on (the filter restarts in the new units)."""
        self._calibration = calibration
        self._filter.reset()
        self._prev_angle = None

    def calibrator(self, seconds: float = 3.0) -> Calibrator:
        """A Calibrator for this mapping: feed it `feature(landmarks)`, then calibrate(result())."""
        return Calibrator(seconds, self.config.mapping)

    def feature(self, landmarks: np.ndarray) -> float:
        """The mapping's raw feature: roll in radians, palm-centre x, height, or openness."""
        return MAPPINGS[self.config.mapping].feature(landmarks, self.config.aspect)

    def to_action(self, value: float) -> np.ndarray:
        """low + (value + 1) / 2 * (high - low), float32 in the space's shape."""
        action = self.low + (value + 1.0) / 2.0 * (self.high - self.low)
        return np.broadcast_to(action, self.shape).astype(np.float32)

    def update(self, t: float, landmarks: np.ndarray | None) -> MapperOutput:
        """The output for the frame at time `t` (seconds) with this hand, or None without one."""
        hand = self._valid(landmarks)
        raw: float | None = None
        if hand is not None:
            raw = self.feature(hand)
            if self._state != "tracking":
                self._filter.reset()
                self._prev_angle = None
            target = self._tracked(raw, t)
            self._state = "tracking"
            self._last_seen = t
        else:
            if self._state == "tracking":
                self._held = self._value
            target = self._without_hand(t)
        dt = 0.0 if self._last_t is None else t - self._last_t
        last = None if self._last_t is None else self._value
        self._value = float(_limit(target, -1.0, 1.0, last, self.config.max_rate, dt))
        self._last_t = t if self._last_t is None else max(t, self._last_t)
        return MapperOutput(self._value, self.to_action(self._value), self._state, raw)

    def _valid(self, landmarks: np.ndarray | None) -> np.ndarray | None:
        if landmarks is None:
            return None
        arr = np.asarray(landmarks, dtype=np.float64)
        if arr.ndim != 2 or arr.shape[0] != 21 or arr.shape[1] < 2:
            raise ValueError(f"landmarks must be a (21, 2|3) array, got shape {arr.shape}")
        return arr if np.all(np.isfinite(arr[:, :2])) else None

    def _tracked(self, raw: float, t: float) -> float:
        cal, cfg = self._calibration, self.config
        if MAPPINGS[cfg.mapping].angle:
            angle = _wrap(raw - cal.neutral)
            if self._prev_angle is not None:  # follow the hand continuously past pointing down
                followed = self._prev_angle + _wrap(angle - self._prev_angle)
                if abs(followed) <= _UNWRAP_LIMIT:
                    angle = followed
            self._prev_angle = angle
            x = angle / cal.span
        else:
            x = cal.normalise(raw)
        # Clamp a little past where the output saturates, so the filter does not wind up far
        # outside (nor reaches full output only asymptotically).
        bound = cfg.dead_zone + (1.0 - cfg.dead_zone) / cfg.gain + _WINDUP
        x = self._filter(float(np.clip(x, -bound, bound)), t)
        return float(np.clip(dead_zone(x, cfg.dead_zone) * cfg.gain, -1.0, 1.0))

    def _without_hand(self, t: float) -> float:
        if self._last_seen is None:
            self._state = "lost"
            return 0.0
        elapsed = t - self._last_seen
        cfg = self.config
        if elapsed <= cfg.grace:
            self._state = "holding"
            return self._held
        self._state = "lost"
        if cfg.ease > 0 and elapsed < cfg.grace + cfg.ease:
            return self._held * (1.0 - (elapsed - cfg.grace) / cfg.ease)
        return 0.0
