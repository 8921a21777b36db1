"""Sample-and-hold stepping: an env steps at its physical rate from whatever clock drives it."""

from __future__ import annotations

import math

_EPS = 1e-9


class StepClock:
    """Step k happens at time k * dt; `due(t)` says how many steps are now due at clock time t."""

    def __init__(self, dt: float, t0: float = 0.0) -> None:
        if not (dt > 0 and math.isfinite(dt)):
            raise ValueError(f"dt must be a positive number, got {dt}")
        self.dt = dt
        self.t0 = t0
        self.k = 0  # steps taken so far

    def step_time(self, k: int | None = None) -> float:
        """Time of step k (default: the next step)."""
        return self.t0 + (self.k if k is None else k) * self.dt

    def due(self, t: float, inclusive: bool = True) -> int:
        """Number of steps not yet taken whose time is at or before t (strictly before if not inclusive)."""
        span = (t - self.t0) / self.dt
        last = math.floor(span + _EPS) if inclusive else math.ceil(span - _EPS) - 1
        return max(0, last + 1 - self.k)

    def advance(self, n: int = 1) -> None:
        self.k += n
