"""What the driver hands the app each loop (a tracked frame, the source's state) and what it gets
back (effects the driver carries out: fullscreen, text input, quit), as plain values."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from gesture_gym.vision.tracker import HandFrame


@dataclass(frozen=True)
class Tracked:
    """A camera picture and its hands; `captured` on the loop clock, `latency_ms` capture to now (None
    on a video's clock, where nothing waits)."""

    rgb: np.ndarray | None
    hands: HandFrame
    captured: float
    latency_ms: float | None = None


@dataclass(frozen=True)
class SourceState:
    """What the driver knows of the source: `stalled`, it sent no frame within its timeout."""

    stalled: bool = False


@dataclass(frozen=True)
class Effects:
    """What the app asks of the driver after a tick: quit, toggle fullscreen, text input on or off."""

    quit: bool = False
    fullscreen: bool = False
    text_input: bool = False
