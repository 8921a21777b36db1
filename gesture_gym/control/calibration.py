"""Where a hand feature's neutral is and how far from it means full action, and measuring both."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from gesture_gym.control import mappings


@dataclass(frozen=True)
class Calibration:
    """value = (feature - neutral) / span: neutral +/- span maps to +/-1."""

    neutral: float
    span: float

    def __post_init__(self) -> None:
        if not (math.isfinite(self.neutral) and math.isfinite(self.span) and self.span > 0):
            raise ValueError(f"calibration needs a finite neutral and a span > 0, got {self}")

    def normalise(self, feature: float) -> float:
        return (feature - self.neutral) / self.span


def default_calibration(mapping: str) -> Calibration:
    """The mapping's default neutral and span (gesture_gym.control.mappings)."""
    m = mappings.get(mapping)
    return Calibration(m.neutral, m.span)


class Calibrator:
    """Collects a feature for `seconds` (the hand moving over its comfortable range), then gives
    neutral = median and span = the larger distance from the median to p05 or p95, at least
    `min_span` (None = the mapping's floor, gesture_gym.control.mappings)."""

    def __init__(
        self, seconds: float = 3.0, mapping: str = "roll", min_span: float | None = None
    ) -> None:
        min_span = mappings.get(mapping).min_span if min_span is None else min_span
        if seconds <= 0 or min_span <= 0:
            raise ValueError("Calibrator needs seconds > 0 and min_span > 0")
        self.seconds = seconds
        self.mapping = mapping
        self.min_span = min_span
        self._t0: float | None = None
        self._last_t: float | None = None
        self._values: list[float] = []

    @classmethod
    def for_mapping(cls, mapping: str, seconds: float = 3.0) -> Calibrator:
        """A Calibrator with that mapping's span floor."""
        return cls(seconds, mapping)

    def add(self, t: float, feature: float | None) -> None:
        """One frame's feature at time `t`; None or NaN (no hand) is skipped, all is once done."""
        if self.done or feature is None or not math.isfinite(feature):
            return
        if self._t0 is None:
            self._t0 = t
        self._last_t = t
        self._values.append(float(feature))

    @property
    def done(self) -> bool:
        """True once `seconds` have passed since the first feature."""
        return self._t0 is not None and self._last_t - self._t0 >= self.seconds

    @property
    def progress(self) -> float:
        """0 .. 1: the share of `seconds` collected so far."""
        if self._t0 is None:
            return 0.0
        return min(1.0, (self._last_t - self._t0) / self.seconds)

    @property
    def count(self) -> int:
        return len(self._values)

    def result(self) -> Calibration:
        """The calibration from the features so far (ValueError if there are none)."""
        if not self._values:
            raise ValueError("no hand was seen while calibrating")
        values = np.asarray(self._values)
        median = float(np.median(values))
        p05, p95 = np.percentile(values, [5, 95])
        span = max(abs(p95 - median), abs(median - p05), self.min_span)
        return Calibration(neutral=median, span=float(span))
