"""A mapped value in [-1, 1] -> a two-way choice (CartPole-v1: 0 push left, 1 push right)."""

from __future__ import annotations


class Hysteresis:
    """A Schmitt trigger around zero: the choice goes to 1 once value > +on and to 0 once
    value < -on, and is kept in between, so jitter around zero does not make it chatter.

    The first call (and the first after reset) picks 1 if value >= 0 else 0. `off` marks the
    centre band: `centred` is True while |value| <= off (for a HUD); it never changes the choice.
    Defaults: the band +/-0.2 is about 20 times the filtered frame-to-frame jitter of a still hand
    (0.0065-0.0088, bench/filter_tune.py) and four times the default dead zone (0.05).
    """

    def __init__(self, on: float = 0.2, off: float = 0.1) -> None:
        if not 0.0 <= off <= on < 1.0:
            raise ValueError(f"Hysteresis needs 0 <= off <= on < 1, got on={on}, off={off}")
        self.on = on
        self.off = off
        self.reset()

    def reset(self) -> None:
        self.choice: int | None = None
        self.centred = True

    def __call__(self, value: float) -> int:
        if self.choice is None:
            self.choice = 1 if value >= 0 else 0
        elif value > self.on:
            self.choice = 1
        elif value < -self.on:
            self.choice = 0
        self.centred = abs(value) <= self.off
        return self.choice
