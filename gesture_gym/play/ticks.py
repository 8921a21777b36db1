"""What the driver hands the app each loop (a tracked frame, the source's state) and what it gets
back (effects the driver carries out: fullscreen, text input, quit), as plain values."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

if TYPE_CHECKING:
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
    """What the driver knows of the source: `stalled`, no frames arrive; `slow`, they arrive but few
    get tracked (`tracking_fps` a second); `arrivals`, whether the driver sees frames arrive at all
    (the wall clock does: then only `stalled` stops a round; else a quiet spell of tracked frames does)."""

    stalled: bool = False
    slow: bool = False
    tracking_fps: float | None = None
    arrivals: bool = False


@dataclass(frozen=True)
class Effects:
    """What the app asks of the driver after a tick: quit, toggle fullscreen, text input on or off,
    how often to redraw (None: the env's render rate) and whether to track hands at all; and what the
    screen shows of the source: the camera stopped, tracking slow, the camera's picture (or no camera)."""

    quit: bool = False
    fullscreen: bool = False
    text_input: bool = False
    draw_fps: float | None = None
    track: bool = True
    stalled: bool = False
    slow: bool = False
    picture: bool = False
