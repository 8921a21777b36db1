"""Faults that cannot be caused otherwise: a camera that goes quiet mid-round (raising CameraStalled as
CameraSource does) and a real tracker made slow, as on a starved machine."""

from __future__ import annotations

import time

from gesture_gym.vision.frames import CameraStalled, Frame
from gesture_gym.vision.tracker import HandTracker


class StallingCamera:
    """Real frames at `fps` on the wall clock; silent from `quiet[0]` to `quiet[1]` seconds."""

    def __init__(self, frames: list, fps: float = 30.0, quiet: tuple[float, float] = (1.0, 2.5),
                 timeout: float = 0.4) -> None:
        self.frames, self.fps, self.quiet, self.timeout = frames, fps, quiet, timeout
        self.height, self.width = frames[0].shape[:2]
        self.mirror, self.name, self.frame_count = True, "stalling camera", None
        self.t0 = time.monotonic()  # frame times are on this clock, as CameraSource's are
        self.index = 0
        self.closed = False
        self.started: float | None = None  # the quiet spell is timed from the first frame

    def since_start(self) -> float:
        if self.started is None:
            self.started = time.monotonic()
        return time.monotonic() - self.started

    def __iter__(self):
        while not self.closed:
            if self.quiet[0] <= self.since_start() < self.quiet[1]:
                time.sleep(self.timeout)
                if self.quiet[0] <= self.since_start() < self.quiet[1]:
                    raise CameraStalled("no frame")
                continue
            time.sleep(1.0 / self.fps)
            rgb = self.frames[self.index % len(self.frames)]
            self.index += 1
            yield Frame(rgb, time.monotonic() - self.t0, self.index)

    def close(self) -> None:
        self.closed = True

    def __enter__(self):
        return self

    def __exit__(self, *exc) -> None:
        self.close()


class SlowTracker:
    """A real tracker that takes `delay` s more for every frame, as on a starved machine."""

    def __init__(self, tracker: HandTracker, delay: float) -> None:
        self.tracker, self.delay = tracker, delay

    def track(self, frame):
        time.sleep(self.delay)
        return self.tracker.track(frame)

    def close(self) -> None:
        self.tracker.close()
