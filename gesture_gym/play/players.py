"""The people at the table and what the window measures while they play."""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass, field

from gesture_gym.game.controllers import Decision, HandController, KeyController


@dataclass
class Human:
    """A person at the table: their hand controller, their keys, and what drives now."""

    id: str
    hand: HandController | None
    keys: KeyController
    source: str = "KEYS"  # HAND | KEYS | MOUSE
    decision: Decision | None = None
    calibrating: bool = False  # their hand controller measures their range now


@dataclass
class Metrics:
    """Measured while running, shown by F3: draw fps, tracking fps, capture-to-action latency."""

    draws: deque = field(default_factory=lambda: deque(maxlen=120))
    frames: deque = field(default_factory=lambda: deque(maxlen=120))
    latency_ms: deque = field(default_factory=lambda: deque(maxlen=300))
    all_latency_ms: list = field(default_factory=list)
    all_captured: list = field(default_factory=list)  # each frame's capture time (loop clock)
    steps: deque = field(default_factory=lambda: deque(maxlen=400))
    frames_total: int = 0
    draws_total: int = 0

    @staticmethod
    def rate(times: deque) -> float:
        if len(times) < 2 or times[-1] <= times[0]:
            return 0.0
        return (len(times) - 1) / (times[-1] - times[0])

    def latency(self, captured: float, ms: float) -> None:
        """One frame's capture-to-action latency (measured by the driver on the wall clock)."""
        self.latency_ms.append(ms)
        self.all_latency_ms.append(ms)
        self.all_captured.append(captured)
