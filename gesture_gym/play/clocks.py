"""The driver's clocks: a clip's own clock (headless, every frame tracked) or the wall clock (live,
the newest frame tracked), each saying what it knows of the source (gesture_gym.play.ticks.SourceState)."""

from __future__ import annotations

import gc
import time
from collections.abc import Iterator

from gesture_gym.play.options import SLOW_TRACKING_FPS, STALL_AFTER
from gesture_gym.play.ticks import SourceState
from gesture_gym.vision.frames import Frame, FrameSource, ImageSource, VideoSource
from gesture_gym.vision.tracker import HandFrame, HandTracker
from gesture_gym.vision.worker import TrackingWorker

FPS_CAP = 60
IDLE_CAP = 10  # the loop's rate while nobody steers (T trains): keys answered within 0.1 s
Tick = tuple[float, "tuple[Frame, HandFrame] | None"]  # loop time, and a newly tracked frame or None


class VideoClock:
    """Headless from a clip: every frame is tracked (a frame or two ahead), the clip's time is the clock."""

    def __init__(self, source: FrameSource, tracker: HandTracker) -> None:
        self.worker = TrackingWorker(source, tracker, every=True)

    def __iter__(self) -> Iterator[Tick]:
        for frame, hf in self.worker:
            yield frame.t, (frame, hf)

    def state(self) -> SourceState:
        return SourceState()  # a clip never stalls: its clock waits for its frames

    def latency_ms(self, captured: float) -> float | None:
        return None  # nothing waits on a clip

    def draw_due(self, now: float, fps: float) -> bool:
        return True  # every frame is drawn

    def wait(self, fps: float, idle: bool = False) -> None:
        pass

    def track(self, on: bool) -> None:
        pass  # every frame of a clip is tracked

    def close(self) -> None:
        self.worker.close()


class WallClock:
    """Live: the wall clock; tracking of the newest frame on its own thread; redraws at `fps`.

    Loop time 0 is when the loop starts: only then does the worker take the source's frames (a clip
    starts then, not while the game was loading)."""

    def __init__(self, source: FrameSource | None, tracker: HandTracker | None) -> None:
        self.t0 = time.monotonic()
        self.source, self.tracker = source, tracker
        self.worker: TrackingWorker | None = None
        self.next_draw = 0.0

    def _start(self) -> None:
        self.t0 = time.monotonic()
        source = self.source
        if source is not None:
            pace = isinstance(source, (VideoSource, ImageSource))
            offset = getattr(source, "t0", self.t0) - self.t0 if not pace else 0.0  # a camera's clock
            self.worker = TrackingWorker(source, self.tracker, pace=pace, loop=pace, t0=self.t0,
                                         offset=offset)
            self.worker.start()

    def now(self) -> float:
        return time.monotonic() - self.t0

    def state(self) -> SourceState:
        """Stalled: the source raised CameraStalled or sent no frame for STALL_AFTER s; slow: frames
        arrive but fewer than SLOW_TRACKING_FPS of them a second get tracked (or one frame's tracking
        takes over STALL_AFTER s)."""
        w = self.worker
        if w is None:
            return SourceState(arrivals=self.source is None)
        if w.paused.is_set():  # a camera reads nothing then: nothing to judge until tracking resumes
            return SourceState(arrivals=True)
        now = time.monotonic()
        stalled = w.stalled or (w.arrived_at is not None and now - w.arrived_at > STALL_AFTER)
        fps = w.tracking_fps(now)
        busy = w.tracking_since
        late = busy is not None and now - busy > STALL_AFTER  # one frame takes longer than that
        slow = (not stalled and not w.paused.is_set() and w.arrived_at is not None
                and (late or (fps is not None and fps < SLOW_TRACKING_FPS)))
        return SourceState(stalled, slow, fps, arrivals=True)

    def __iter__(self) -> Iterator[Tick]:
        gc.collect()
        gc.freeze()  # the libraries' objects stay out of later collections: shorter pauses mid-round
        self._start()
        seen = 0
        while True:
            now = self.now()
            pair = None
            if self.worker is not None:
                if self.worker.error is not None:
                    raise self.worker.error
                seq, latest = self.worker.newest()
                if seq != seen and latest is not None:
                    seen, pair = seq, latest
            yield now, pair

    def latency_ms(self, captured: float) -> float:
        """How long since the camera took the picture (capture to action)."""
        return (self.now() - captured) * 1000

    def draw_due(self, now: float, fps: float) -> bool:
        due = now >= self.next_draw
        if due:
            self.next_draw = max(self.next_draw + 1.0 / fps, now)
        return due

    def wait(self, fps: float, idle: bool = False) -> None:
        """Sleep until the next redraw, but wake as soon as a tracked frame is ready (keys: >= 60 Hz;
        `idle`, nobody steers: >= 10 Hz, so a background training gets the CPU)."""
        wait = max(0.0, min(self.next_draw - self.now(), 1.0 / (IDLE_CAP if idle else FPS_CAP)))
        if self.worker is not None:
            if self.worker.fresh.wait(wait):
                self.worker.fresh.clear()
        else:
            time.sleep(wait)

    def track(self, on: bool) -> None:
        """Tracking on, or paused (a camera reads nothing meanwhile): the game gives way to training."""
        w = self.worker
        if w is None or on != w.paused.is_set():
            return
        w.pause(not on)

    def close(self) -> None:
        if self.worker is not None:
            self.worker.stop.set()
            self.worker.join(timeout=2.0)
