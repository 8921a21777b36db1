"""The One Euro filter (Casiez, Roussel, Vogel, CHI 2012): smooth when still, quick when moving."""

from __future__ import annotations

import math
from dataclasses import dataclass


@dataclass(frozen=True)
class OneEuroParams:
    min_cutoff: float  # Hz: the cutoff when the signal is still (lower = less jitter, more lag)
    beta: float  # cutoff grows by beta * |speed| (speed in the signal's units per second)
    d_cutoff: float = 1.0  # Hz: the cutoff of the speed estimate


def _alpha(cutoff: float, dt: float) -> float:
    tau = 1.0 / (2.0 * math.pi * cutoff)
    return 1.0 / (1.0 + tau / dt)


class OneEuroFilter:
    """A first-order low-pass whose cutoff rises with the signal's speed; call once per sample."""

    def __init__(self, min_cutoff: float = 1.0, beta: float = 0.05, d_cutoff: float = 1.0) -> None:
        if min_cutoff <= 0 or d_cutoff <= 0 or beta < 0:
            raise ValueError("One Euro needs min_cutoff > 0, d_cutoff > 0 and beta >= 0")
        self.min_cutoff = min_cutoff
        self.beta = beta
        self.d_cutoff = d_cutoff
        self.reset()

    def reset(self) -> None:
        """Forget the past: the next sample passes through unfiltered."""
        self._x: float | None = None
        self._dx = 0.0
        self._t = 0.0

    def __call__(self, x: float, t: float) -> float:
        """The filtered value of sample `x` taken at time `t` (seconds); a repeated or earlier `t`
        returns the last value unchanged."""
        if self._x is None:
            self._x, self._dx, self._t = float(x), 0.0, t
            return self._x
        dt = t - self._t
        if not dt > 0:
            return self._x
        dx = (x - self._x) / dt
        self._dx += _alpha(self.d_cutoff, dt) * (dx - self._dx)
        cutoff = self.min_cutoff + self.beta * abs(self._dx)
        self._x += _alpha(cutoff, dt) * (x - self._x)
        self._t = t
        return self._x

    @property
    def value(self) -> float | None:
        """The last filtered value, or None before the first sample."""
        return self._x
