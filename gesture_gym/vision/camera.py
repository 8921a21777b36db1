"""Cameras: a webcam or a network stream read on its own thread (the newest frame kept), the probe
that lists them, and `open_source`, which opens a camera or, for a path, a file."""

from __future__ import annotations

import contextlib
import math
import threading
import time
from collections.abc import Iterator
from pathlib import Path

import cv2

from gesture_gym.errors import UserError
from gesture_gym.quiet import quiet_native
from gesture_gym.vision.frames import CameraStalled, Frame, FrameSource, _Source, open_file, to_rgb
from gesture_gym.vision.stream import is_stream_url, redact


def _open_camera(index: int | str, width: int, height: int,
                 timeout: float = 2.0) -> cv2.VideoCapture | None:
    """The opened camera `index` asking for `width`x`height`, or a network stream URL (through
    OpenCV's FFmpeg, opening and reading given up after `timeout` s), or None (tests replace this)."""
    with quiet_native():
        if isinstance(index, str):
            ms = int(timeout * 1000)
            cap = cv2.VideoCapture(index, cv2.CAP_FFMPEG,
                                   [cv2.CAP_PROP_OPEN_TIMEOUT_MSEC, ms, cv2.CAP_PROP_READ_TIMEOUT_MSEC, ms])
        else:
            cap = cv2.VideoCapture(index)
        if not cap.isOpened():
            cap.release()
            return None
        if not isinstance(index, str):
            cap.set(cv2.CAP_PROP_FRAME_WIDTH, width)
            cap.set(cv2.CAP_PROP_FRAME_HEIGHT, height)
        cap.set(cv2.CAP_PROP_BUFFERSIZE, 1)
    return cap


CATCH_UP = 0.5  # s: after an idle spell, the most a webcam spends taking its queued frames off


class Idle:
    """Set while nobody tracks (T trains): the camera's thread reads nothing until it is cleared."""

    def __init__(self) -> None:
        self._cond = threading.Condition()
        self._on = False
        self.cleared_at = -math.inf  # time.monotonic() when last cleared

    def is_set(self) -> bool:
        return self._on

    def within(self, seconds: float) -> bool:
        """Idle now or in the last `seconds` s."""
        return self._on or time.monotonic() - self.cleared_at < seconds

    def set(self) -> None:
        with self._cond:
            self._on = True

    def clear(self) -> None:
        with self._cond:
            self._on = False
            self.cleared_at = time.monotonic()
            self._cond.notify_all()

    def wait_clear(self, timeout: float) -> bool:
        """Wait until cleared (or `timeout` s); True if no longer idle."""
        with self._cond:
            return self._cond.wait_for(lambda: not self._on, timeout)


class CameraSource(_Source):
    """A webcam, or a network camera (a URL), read on its own daemon thread that keeps only the
    newest frame.

    Iterating yields each new frame once, waiting up to `timeout` s for it, else raises
    `CameraStalled`; iterate again to carry on. `latest()` never waits. A network stream that ends
    (the phone app stopped, the Wi-Fi dropped) is reopened every `reconnect` s until it comes back.
    """

    def __init__(self, index: int | str = 0, mirror: bool = True, width: int = 640, height: int = 360,
                 timeout: float = 2.0, reconnect: float = 0.5):
        self.url = index.strip() if is_stream_url(index) else None
        self.index: int | str = self.url or int(index)
        self.name = f"camera {redact(self.url) if self.url else self.index}"
        self.mirror = mirror
        self.timeout = float(timeout)
        self.reconnect = float(reconnect)
        self.reconnects = 0  # how many times a network stream was reopened after it ended
        self.frame_count: int | None = None
        cap = _open_camera(self.index, width, height, self.timeout) if self.url else \
            _open_camera(self.index, width, height)
        if cap is None:
            if self.url:
                raise UserError(
                    f"{self.name} did not open within {self.timeout:g} s: check the phone app is "
                    "streaming, the URL (e.g. http://PHONE-IP:8080/video) and that both are on one network"
                )
            raise UserError(
                f"camera {self.index} did not open: run `gesture-gym cameras` to list the cameras "
                "that work, or use --video FILE"
            )
        self._cap = cap
        fps = cap.get(cv2.CAP_PROP_FPS)
        self.fps = float(fps) if math.isfinite(fps) and 0 < fps <= 240 else 30.0
        self._cond = threading.Condition()
        self._latest: Frame | None = None
        self._yielded = -1  # index of the last frame iteration handed out
        self._stop = threading.Event()
        self.idle = Idle()  # set: nobody tracks (T trains): nothing is read, the CPU goes to the training
        self.t0 = time.monotonic()  # frame times are seconds since this time.monotonic()
        self._thread = threading.Thread(target=self._capture, name=self.name, daemon=True)
        self._thread.start()
        first = self._wait_newer(-1, self.timeout)
        if first is None:
            self.close()
            raise UserError(
                f"{self.name} opened but sent no picture within {self.timeout:g} s: close "
                "other apps using it, or run `gesture-gym cameras` to list the cameras that work"
            )
        self.height, self.width = first.rgb.shape[:2]

    def _capture(self) -> None:
        index = 0
        failed_since: float | None = None
        while not self._stop.is_set():
            if self.idle.is_set():
                self._idle()
                continue
            ok, bgr = self._cap.read()
            t = time.monotonic() - self.t0
            if not ok or bgr is None:
                now = time.monotonic()
                failed_since = now if failed_since is None else failed_since
                if self.url and now - failed_since >= self.reconnect:
                    self._reopen()
                    failed_since = None
                else:
                    time.sleep(0.01)  # a dropped read: try again; iteration reports a stall
                continue
            failed_since = None
            frame = Frame(to_rgb(bgr, self.mirror), t, index)
            index += 1
            with self._cond:
                self._latest = frame
                self._cond.notify_all()

    def _idle(self) -> None:
        """Nobody tracks: read nothing until wanted again. A stream is closed meanwhile and opened
        afresh after (no backlog of frames sent in between); a webcam's queued frames are dropped."""
        if self.url:
            self._release()
        while not self._stop.is_set() and not self.idle.wait_clear(0.5):
            pass
        if self._stop.is_set():
            return
        if self.url:
            self._reopen(ended=False)
        else:
            self._catch_up()

    def _catch_up(self) -> None:
        """Take the frames a webcam queued while idle off it, until one has to be waited for, so the
        next frame read is a live one."""
        deadline = time.monotonic() + CATCH_UP
        while not self._stop.is_set() and time.monotonic() < deadline:
            start = time.monotonic()
            if not self._cap.grab() or time.monotonic() - start >= 0.5 / self.fps:
                return

    def _release(self) -> None:
        with contextlib.suppress(Exception):
            self._cap.release()
        self._cap = _ClosedCapture()

    def _reopen(self, ended: bool = True) -> None:
        """Reopen a network stream that ended (counted in `reconnects`) or was closed while idle (on
        the capture thread; one that does not open is tried again `reconnect` s later)."""
        self._release()
        cap = _open_camera(self.index, 0, 0, self.timeout)
        if cap is not None and ended:
            self.reconnects += 1
        self._cap = cap or _ClosedCapture()

    def _wait_newer(self, after: int, timeout: float) -> Frame | None:
        deadline = time.monotonic() + timeout
        with self._cond:
            while self._latest is None or self._latest.index <= after:
                left = deadline - time.monotonic()
                if left <= 0 or self._stop.is_set():
                    return None
                self._cond.wait(left)
            return self._latest

    def latest(self) -> Frame | None:
        """The newest frame, or None before the first one; never blocks."""
        return self._latest

    def __iter__(self) -> Iterator[Frame]:
        while not self._stop.is_set():
            frame = self._wait_newer(self._yielded, self.timeout)
            if frame is None:
                if self._stop.is_set():
                    return
                if self.idle.within(self.timeout):
                    continue  # nothing was read while idle: no frame then is not a stall
                raise CameraStalled(f"{self.name} sent no frame for {self.timeout:g} s")
            self._yielded = frame.index
            yield frame

    def close(self) -> None:
        self._stop.set()
        with self._cond:
            self._cond.notify_all()
        thread = getattr(self, "_thread", None)
        if thread is not None and thread is not threading.current_thread():
            thread.join(timeout=1.0)
            if thread.is_alive():
                return  # stuck in a read: releasing under it could crash; the daemon dies at exit
        with contextlib.suppress(Exception):
            self._cap.release()


class _ClosedCapture:
    """Stands in for a stream that did not reopen: every read fails, so the thread tries again."""

    def read(self) -> tuple[bool, None]:
        return False, None

    def grab(self) -> bool:
        time.sleep(0.01)
        return False

    def release(self) -> None:
        pass


def open_source(spec: str | int | Path, mirror: bool = True) -> FrameSource:
    """A camera for an int, a digit string or a stream URL, an ImageSource for an image suffix,
    else a video."""
    if isinstance(spec, bool):
        raise UserError(f"not a camera index, image or video: {spec!r}")
    if isinstance(spec, int) or is_stream_url(spec):
        return CameraSource(spec, mirror=mirror)
    if isinstance(spec, str) and spec.strip().isdigit():
        return CameraSource(int(spec), mirror=mirror)
    return open_file(spec, mirror)


def probe_camera(index: int) -> tuple[int, int] | None:
    """(width, height) of camera `index` if it opens and delivers a frame, else None."""
    cap = _open_camera(index, 640, 360)
    if cap is None:
        return None
    try:
        with quiet_native():
            for _ in range(5):  # some cameras send a few empty reads while warming up
                ok, bgr = cap.read()
                if ok and bgr is not None:
                    return int(bgr.shape[1]), int(bgr.shape[0])
        return None
    finally:
        cap.release()


def list_cameras(max_index: int = 8) -> list[int]:
    """Camera indices in [0, max_index) that open and deliver a frame."""
    return [i for i in range(max_index) if probe_camera(i) is not None]
