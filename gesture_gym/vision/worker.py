"""The one tracking worker: a thread that reads a frame source and tracks each frame with MediaPipe.

Two ways to take its results: every frame in order, tracked up to `ahead` frames early (replay and
the video clock: `for frame, hand_frame in worker`), or only the newest (the wall clock: `newest()`,
with `fresh` set when one is ready). Newest-only, a reader thread takes the source's frames as they
come and the worker tracks the newest of them when it is free: a slow tracker tracks fewer frames,
while the frames still arrive (`arrived_at`), so a late tracker is not taken for a dead camera.
`paused` stops tracking, and a camera stops reading (its `idle`). MediaPipe and OpenCV release the GIL, so
tracking overlaps the main thread's stepping and drawing.
"""

from __future__ import annotations

import contextlib
import queue
import threading
import time
from collections import deque
from collections.abc import Iterator
from dataclasses import replace

from gesture_gym.vision.frames import CameraStalled, Frame, FrameSource
from gesture_gym.vision.tracker import HandFrame, HandTracker

_DONE = object()


class TrackingWorker(threading.Thread):
    """Tracks `source` on its own thread. `every=True`: all frames in order; else the newest only.

    Newest-only: frame times go on the loop clock (a camera's own clock is shifted by `offset`); with
    `pace`, clips and stills are paced to real time from `t0` (time.monotonic()) and, with `loop`, start
    again at the end; a clip frame that comes late is counted (`dropped`) and is still the newest: the
    tracker takes whichever frame is newest when it is free, as with a camera.
    """

    def __init__(self, source: FrameSource, tracker: HandTracker, every: bool = False, ahead: int = 2,
                 pace: bool = False, loop: bool = False, t0: float = 0.0, offset: float = 0.0) -> None:
        super().__init__(daemon=True, name="tracker")
        self.source, self.tracker, self.every = source, tracker, every
        self.pace, self.loop, self.t0, self.offset = pace, loop, t0, offset
        self.lock = threading.Lock()
        self.latest: tuple[Frame, HandFrame] | None = None
        self.seq = 0
        self.error: BaseException | None = None
        self.stalled = False
        self.done = False
        self.dropped = 0  # clip frames that came late to the reader (decoding behind the clip's pace)
        self.stop = threading.Event()
        self.fresh = threading.Event()  # set when a new result is ready (wakes the main loop)
        self.paused = threading.Event()  # newest-only: set, nothing is tracked (nor read, from a camera)
        self.results: queue.Queue = queue.Queue(maxsize=ahead)
        self.arrived: Frame | None = None  # newest-only: the newest frame from the source
        self.arrived_at: float | None = None  # its time.monotonic() on arriving
        self.tracked_at: deque = deque(maxlen=60)  # time.monotonic() of each tracking done
        self.track_ms: deque = deque(maxlen=60)  # how long each took
        self.tracking_since: float | None = None  # when the tracking under way began (None: idle)
        self.resumed_at: float | None = None  # the first arrival after a gap (the rate counts from it)
        self._arrival = threading.Event()
        self._reading = False

    def run(self) -> None:
        try:
            if self.every:
                self._run()
            else:
                self._newest()
        except BaseException as exc:  # handed to the consumer, which reports it
            self.error = exc
            if self.every:
                self._put(exc)
        if self.every:
            self._put(_DONE)

    def _newest(self) -> None:
        """Track the newest frame the reader thread has, whenever one newer than the last is there."""
        reader = threading.Thread(target=self._read, daemon=True, name="frames")
        self._reading = True
        reader.start()
        tracked = None
        while not self.stop.is_set():
            if not self._arrival.wait(0.5 if self.paused.is_set() else 0.05):
                if not self._reading and self.arrived is tracked:
                    break  # the source ended and its last frame is tracked
                continue
            self._arrival.clear()
            if self.paused.is_set():
                continue
            with self.lock:
                frame = self.arrived
            if frame is None or frame is tracked:
                continue
            start = self.tracking_since = time.monotonic()
            pair = (frame, self.tracker.track(frame))
            done = time.monotonic()
            self.tracking_since = None
            self.track_ms.append((done - start) * 1000)
            self.tracked_at.append(done)
            tracked = frame
            with self.lock:
                self.latest, self.seq = pair, self.seq + 1
            self.fresh.set()
        reader.join(timeout=1.0)
        if self.error is not None:
            raise self.error

    def _read(self) -> None:
        try:
            self._run()
        except BaseException as exc:  # the worker raises it
            self.error = exc
        finally:
            self._reading = False
            self._arrival.set()

    def pause(self, on: bool) -> None:
        """Tracking paused (T trains) or resumed; a camera reads nothing while paused, so on resuming
        the frame from before is dropped and the stall clock starts afresh."""
        idle = getattr(self.source, "idle", None)
        if on:
            self.paused.set()
        else:
            now = time.monotonic()
            self.resumed_at = now  # the tracking rate counts afresh from here
            if idle is not None:
                with self.lock:
                    self.arrived = None  # taken before the pause: never tracked now
                    self.arrived_at = now if self.arrived_at is not None else None
            self.paused.clear()
        if idle is not None:
            (idle.set if on else idle.clear)()

    def tracking_fps(self, now: float, window: float = 2.0) -> float | None:
        """Tracked frames a second over the last `window` s since the frames last resumed (None with
        under a second of that to count from)."""
        since = max(now - window, self.resumed_at if self.resumed_at is not None else now)
        if now - since < 1.0:
            return None
        return sum(1 for t in list(self.tracked_at) if t >= since) / (now - since)

    def _put(self, item) -> None:
        while not self.stop.is_set():
            with contextlib.suppress(queue.Full):
                self.results.put(item, timeout=0.05)
                return

    def _run(self) -> None:
        while not self.stop.is_set():
            last = None
            try:
                for frame in self.source:
                    if self.stop.is_set():
                        return
                    frame = replace(frame, t=frame.t + self.offset)
                    last = frame
                    if self.pace:
                        wait = self.t0 + frame.t - time.monotonic()
                        if wait > 0:
                            time.sleep(wait)
                        elif -wait > 1.0 / self.source.fps:  # late: counted, and still the newest
                            self.dropped += 1
                    if not self.every:  # newest-only: the worker tracks it when it is free
                        now = time.monotonic()
                        if self.arrived_at is None or now - self.arrived_at > 0.5:
                            self.resumed_at = now  # after a gap: the tracking rate counts afresh
                        with self.lock:
                            self.arrived, self.arrived_at, self.stalled = frame, now, False
                        self._arrival.set()
                        continue
                    self._put((frame, self.tracker.track(frame)))
            except CameraStalled:
                self.stalled = True  # iterate again: frames may come back
                continue
            if not self.loop:
                self.done = True
                return
            if last is not None:
                self.offset = last.t + 1.0 / self.source.fps

    def newest(self) -> tuple[int, tuple[Frame, HandFrame] | None]:
        """(a sequence number that changes with each new result, the newest (frame, hand frame))."""
        with self.lock:
            return self.seq, self.latest

    def __iter__(self) -> Iterator[tuple[Frame, HandFrame]]:
        """Every (frame, hand frame) in order (`every=True`); the worker starts if it has not."""
        if self.ident is None:
            self.start()
        try:
            while (item := self.results.get()) is not _DONE:
                if isinstance(item, BaseException):
                    raise item
                yield item
        finally:
            self.close()

    def close(self, timeout: float = 2.0) -> None:
        """Stop the worker and wait for it, at most `timeout` s (one blocked on a full queue is let go)."""
        self.stop.set()
        deadline = time.monotonic() + timeout
        while self.is_alive() and time.monotonic() < deadline:
            with contextlib.suppress(queue.Empty):
                self.results.get(timeout=0.05)


def tracked(source: FrameSource, tracker: HandTracker, ahead: int = 2) -> Iterator[tuple[Frame, HandFrame]]:
    """(frame, hand frame) in order, decoded and tracked on a worker thread up to `ahead` frames early."""
    return iter(TrackingWorker(source, tracker, every=True, ahead=ahead))
