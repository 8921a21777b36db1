"""The one tracking worker: a thread that reads a frame source and tracks each frame with MediaPipe.

Two ways to take its results: every frame in order, tracked up to `ahead` frames early (replay and
the video clock: `for frame, hand_frame in worker`), or only the newest (the wall clock: `newest()`,
with `fresh` set when one is ready). MediaPipe and OpenCV release the GIL, so tracking overlaps the
main thread's stepping and drawing.
"""

from __future__ import annotations

import contextlib
import queue
import threading
import time
from collections.abc import Iterator
from dataclasses import replace

from gesture_gym.vision.frames import CameraStalled, Frame, FrameSource
from gesture_gym.vision.tracker import HandFrame, HandTracker

_DONE = object()


class TrackingWorker(threading.Thread):
    """Tracks `source` on its own thread. `every=True`: all frames in order; else the newest only.

    Newest-only: frame times go on the loop clock (a camera's own clock is shifted by `offset`); with
    `pace`, clips and stills are paced to real time from `t0` (time.monotonic()) and, with `loop`, start
    again at the end; a clip frame that comes late is dropped, as a camera drops it.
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
        self.dropped = 0  # clip frames skipped because tracking ran late (a camera drops them too)
        self.stop = threading.Event()
        self.fresh = threading.Event()  # set when a new result is ready (wakes the main loop)
        self.results: queue.Queue = queue.Queue(maxsize=ahead)

    def run(self) -> None:
        try:
            self._run()
        except BaseException as exc:  # handed to the consumer, which reports it
            self.error = exc
            if self.every:
                self._put(exc)
        if self.every:
            self._put(_DONE)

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
                        elif -wait > 1.0 / self.source.fps:  # late: keep only the newest
                            self.dropped += 1
                            continue
                    pair = (frame, self.tracker.track(frame))
                    if self.every:
                        self._put(pair)
                        continue
                    with self.lock:
                        self.latest, self.seq, self.stalled = pair, self.seq + 1, False
                    self.fresh.set()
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
