"""Where a hand feature's neutral is and how far from it means full action, and measuring both."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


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


# Defaults, from the recorded traces in ../shared/media (manifest.json, traces/*.json):
# - roll: upright is neutral; full torque at 45 degrees. one_hand_roll.mp4 rolls from its rest pose
#   (-5..-10 degrees) to -75..-85 degrees, so a deliberate roll is ~70 degrees and 45 leaves room;
#   a "still" hand wanders by about +/-6 degrees (one_hand_steady.mp4, 15..28 degrees outside its
#   tilt), which stays under 0.15 of the range.
# - position: the image's centre is neutral; full action at a quarter of the width either side.
#   one_hand_sweep.mp4 sweeps 0.42 of the width (wrist x p05..p95), so +/-0.25 is the whole of a
#   comfortable sweep without reaching the frame's edges, where the tracker loses the hand.
# - height (1 - palm centre y): the picture's middle is neutral, full action a quarter of the
#   height above or below it, as for position; the sweep clip's wrist rises and falls over 0.38-0.94.
# - openness (0 fist .. 1 open palm, geometry.openness): half-open is neutral, full action at 0.1
#   (closed) and 0.9 (open): on the clips a fist reads 0-0.2 (p05 0.2 on one_hand_open_close.mp4,
#   0 on one_hand_roll.mp4 and two_hands.mp4) and an open palm 0.9-1.
DEFAULT_CALIBRATIONS: dict[str, Calibration] = {
    "roll": Calibration(neutral=0.0, span=math.radians(45.0)),
    "position": Calibration(neutral=0.5, span=0.25),
    "height": Calibration(neutral=0.5, span=0.25),
    "openness": Calibration(neutral=0.5, span=0.4),
}

# The smallest span a Calibrator returns: a still hand must not give a huge gain. Both are above
# the half-range of a still hand over 3 s (one_hand_steady.mp4: roll ~6 degrees, x ~0.02).
MIN_SPANS: dict[str, float] = {
    "roll": math.radians(20.0), "position": 0.08, "height": 0.08, "openness": 0.2,
}


class Calibrator:
    """Collects a feature for `seconds` (the hand moving over its comfortable range), then gives
    neutral = median and span = the larger distance from the median to p05 or p95, at least
    `min_span` (None = the mapping's MIN_SPANS entry)."""

    def __init__(
        self, seconds: float = 3.0, mapping: str = "roll", min_span: float | None = None
    ) -> None:
        if mapping not in MIN_SPANS:
            raise ValueError(f"unknown mapping {mapping!r}: choose one of {', '.join(MIN_SPANS)}")
        min_span = MIN_SPANS[mapping] if min_span is None else min_span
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
        """A Calibrator with that mapping's span floor (MIN_SPANS)."""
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
