"""Simulated time from a loop clock: slow motion (a rate) and pauses, the same for every player."""

from __future__ import annotations

import math


class SimClock:
    """Simulated seconds from loop seconds: runs at `rate` times real time, stands still when paused.

    Loop times before the latest change (a pause, a resume, a new rate) map to the time of that
    change, so a late hand frame never lands before a step already taken.
    """

    def __init__(self, rate: float = 1.0, t: float = 0.0) -> None:
        self._check(rate)
        self.rate = rate
        self._loop0 = t
        self._sim0 = 0.0
        self.running = True

    @staticmethod
    def _check(rate: float) -> None:
        if not (math.isfinite(rate) and rate > 0):
            raise ValueError(f"the simulation rate must be a positive number, got {rate}")

    def sim(self, t: float) -> float:
        """The simulated time at loop time t."""
        if not self.running:
            return self._sim0
        return self._sim0 + max(0.0, t - self._loop0) * self.rate

    def _anchor(self, t: float) -> None:
        self._sim0 = self.sim(t)
        self._loop0 = max(t, self._loop0)

    def pause(self, t: float) -> None:
        if self.running:
            self._anchor(t)
            self.running = False

    def resume(self, t: float) -> None:
        if not self.running:
            self._loop0 = max(t, self._loop0)
            self.running = True

    def set_rate(self, t: float, rate: float) -> None:
        """From loop time t on, run at `rate` times real time."""
        self._check(rate)
        self._anchor(t)
        self.rate = rate
