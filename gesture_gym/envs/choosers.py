"""Choosers with hysteresis: a value in [-1, 1] -> a two-way choice (CartPole-v1: 0 push left,
1 push right) or a three-way one (Acrobot-v1: torque -1, 0, +1)."""

from __future__ import annotations

import numpy as np


class _Chooser:
    """Hysteresis thresholds `on` > `off` around zero, and the choice they keep between calls."""

    def __init__(self, on: float, off: float) -> None:
        if not 0.0 <= off <= on < 1.0:
            raise ValueError(f"{type(self).__name__} needs 0 <= off <= on < 1, got on={on}, off={off}")
        self.on = on
        self.off = off
        self.reset()

    def reset(self) -> None:
        self.choice: int | None = None
        self.centred = True

    def __call__(self, value: float) -> int:
        raise NotImplementedError

    def over(self, values: np.ndarray) -> np.ndarray:
        """The choices for a sequence of values, in order (state carried along; int64)."""
        return np.array([self(v) for v in np.ravel(values)], dtype=np.int64)


class Hysteresis(_Chooser):
    """A Schmitt trigger around zero: the choice goes to 1 once value > +on and to 0 once
    value < -on, and is kept in between, so jitter around zero does not make it chatter.

    The first call (and the first after reset) picks 1 if value >= 0 else 0. `off` marks the
    centre band: `centred` is True while |value| <= off (for a HUD); it never changes the choice.
    Defaults: the band +/-0.2 is about 20 times the filtered frame-to-frame jitter of a still hand
    (0.0065-0.0088, bench/filter_tune.py) and four times the default dead zone (0.05).
    """

    def __init__(self, on: float = 0.2, off: float = 0.1) -> None:
        super().__init__(on, off)

    def __call__(self, value: float) -> int:
        if self.choice is None:
            self.choice = 1 if value >= 0 else 0
        elif value > self.on:
            self.choice = 1
        elif value < -self.on:
            self.choice = 0
        self.centred = abs(value) <= self.off
        return self.choice


class ThreeWay(_Chooser):
    """Two Schmitt triggers, one each side of zero: value in [-1, 1] -> 0, 1 or 2 (Acrobot-v1:
    torque -1, 0, +1).

    The choice goes to 2 once value > +on and to 0 once value < -on; it comes back to 1 once
    |value| < off, and is kept in between, so a hand resting near a boundary does not chatter.
    The first call (and the first after reset) picks the nearest zone, boundaries at +/-(on+off)/2.
    Defaults: bands 0.2 wide (as Hysteresis'), the middle choice held while |value| < 0.2.
    """

    def __init__(self, on: float = 0.4, off: float = 0.2) -> None:
        super().__init__(on, off)

    def __call__(self, value: float) -> int:
        v = float(value)
        if self.choice is None:
            mid = (self.on + self.off) / 2.0
            self.choice = 2 if v > mid else 0 if v < -mid else 1
        elif v > self.on:
            self.choice = 2
        elif v < -self.on:
            self.choice = 0
        elif abs(v) < self.off:
            self.choice = 1
        self.centred = self.choice == 1
        return self.choice


def chooser(n: int) -> Hysteresis | ThreeWay:
    """The hysteresis chooser for a Discrete(n) env: two-way or three-way."""
    if n == 2:
        return Hysteresis()
    if n == 3:
        return ThreeWay()
    raise ValueError(f"a hand can choose between 2 or 3 actions, not {n}")
