"""Frame sources: a video file, a still image, or a camera, all yielding RGB `Frame`s with a time."""

from __future__ import annotations

import contextlib
import math
import threading
import time
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Protocol, runtime_checkable

import cv2
import numpy as np

from gesture_gym.errors import UserError
from gesture_gym.quiet import quiet_native
from gesture_gym.vision.stream import is_stream_url, redact

IMAGE_SUFFIXES = frozenset({".jpg", ".jpeg", ".png", ".bmp", ".webp"})


@dataclass(frozen=True)
class Frame:
    """One picture: HxWx3 uint8 RGB (mirrored if the source mirrors), its time in s, its index."""

    rgb: np.ndarray
    t: float
    index: int


class CameraStalled(Exception):
    """The camera sent no new frame within its timeout (unplugged, covered by another app...)."""


@runtime_checkable
class FrameSource(Protocol):
    """An iterable of `Frame`s that is also a context manager."""

    fps: float
    width: int
    height: int
    mirror: bool
    name: str
    frame_count: int | None

    def __iter__(self) -> Iterator[Frame]: ...
    def close(self) -> None: ...
    def __enter__(self) -> FrameSource: ...
    def __exit__(self, *exc: object) -> None: ...


def to_rgb(bgr: np.ndarray, mirror: bool) -> np.ndarray:
    """OpenCV's BGR picture as C-contiguous RGB, flipped left-right when `mirror`."""
    rgb = cv2.cvtColor(bgr, cv2.COLOR_BGR2RGB)
    return cv2.flip(rgb, 1) if mirror else rgb


class _Source:
    """Context-manager plumbing shared by the sources."""

    name: str

    def __enter__(self) -> Any:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def close(self) -> None:  # pragma: no cover - overridden
        pass

    def __repr__(self) -> str:
        return f"{type(self).__name__}({self.name!r})"


def _existing_file(path: str | Path, what: str) -> Path:
    path = Path(path).expanduser()
    if not path.exists():
        raise UserError(f"{what} {path} not found: check the path")
    if not path.is_file():
        raise UserError(f"{what} {path} is not a file: give the path of a {what}")
    return path


def _open_video(path: Path) -> tuple[cv2.VideoCapture, np.ndarray | None]:
    """Open `path` and read its first frame (None when it does not decode)."""
    with quiet_native():
        cap = cv2.VideoCapture(str(path))
        if not cap.isOpened():
            return cap, None
        ok, first = cap.read()
    return cap, (first if ok else None)


class VideoSource(_Source):
    """A video file (mp4, avi, webm, mkv, mov); a frame's time is its index / fps."""

    def __init__(self, path: str | Path, mirror: bool = True):
        self.path = _existing_file(path, "video file")
        self.name = self.path.name
        self.mirror = mirror
        cap, first = _open_video(self.path)
        fps = cap.get(cv2.CAP_PROP_FPS) if first is not None else 0.0
        if first is None:
            cap.release()
            raise UserError(
                f"{self.path} is not a video OpenCV can decode (damaged, truncated or not a video): "
                "re-export it as mp4 (H.264) or pick another file"
            )
        if not math.isfinite(fps) or fps <= 0:
            cap.release()
            raise UserError(
                f"{self.path} does not say its frame rate: re-encode it with a fixed frame rate "
                "(e.g. `ffmpeg -i IN -r 30 OUT.mp4`)"
            )
        self.fps = float(fps)
        self.height, self.width = first.shape[:2]
        count = cap.get(cv2.CAP_PROP_FRAME_COUNT)
        self.frame_count: int | None = int(count) if math.isfinite(count) and count > 0 else None
        self._cap: cv2.VideoCapture | None = cap
        self._first: np.ndarray | None = first
        self._open: set[cv2.VideoCapture] = set()
        self.frames_read: int | None = None  # frames the last pass that reached the end decoded

    @property
    def partial(self) -> bool:
        """Whether the last full pass decoded fewer frames than the container lists (damage, cut).

        A frame or 1% short is allowed: some containers give the count from the duration."""
        if self.frames_read is None or self.frame_count is None:
            return False
        return self.frames_read < self.frame_count - max(1, self.frame_count // 100)

    def damage_line(self) -> str:
        """One line on a partial read: frames read against the container's count."""
        return (f"{self.path} is damaged or cut: decoding stopped after {self.frames_read} of the "
                f"{self.frame_count} frames its container lists (decoder messages hidden; "
                "GESTURE_GYM_VERBOSE=1 shows them)")

    def __iter__(self) -> Iterator[Frame]:
        """Every frame from the start; each call starts a new pass over the file."""
        if self._cap is not None:
            cap, first, self._cap, self._first = self._cap, self._first, None, None
        else:
            cap, first = _open_video(self.path)
            if first is None:
                cap.release()
                raise UserError(f"{self.path} no longer decodes: check the file")
        self._open.add(cap)
        return self._frames(cap, first)

    def _frames(self, cap: cv2.VideoCapture, first: np.ndarray) -> Iterator[Frame]:
        try:
            bgr, index = first, 0
            while True:
                yield Frame(to_rgb(bgr, self.mirror), index / self.fps, index)
                with quiet_native():  # a damaged stream makes FFmpeg talk at every frame
                    ok, bgr = cap.read()
                if not ok:
                    self.frames_read = index + 1
                    return
                index += 1
        finally:
            self._open.discard(cap)
            cap.release()

    def close(self) -> None:
        if self._cap is not None:
            self._cap.release()
            self._cap = self._first = None
        for cap in list(self._open):
            cap.release()
        self._open.clear()


class ImageSource(_Source):
    """A still image yielded `repeat` times at `fps` (its own copy each time, free to draw on)."""

    def __init__(self, path: str | Path, mirror: bool = True, fps: float = 30.0, repeat: int = 1):
        self.path = _existing_file(path, "image file")
        self.name = self.path.name
        self.mirror = mirror
        if not (math.isfinite(fps) and fps > 0):
            raise UserError(f"image frame rate must be a positive number, not {fps}")
        if repeat < 1:
            raise UserError(f"an image must be shown at least once, not {repeat} times")
        self.fps = float(fps)
        self.frame_count: int | None = int(repeat)
        with quiet_native():
            bgr = cv2.imread(str(self.path), cv2.IMREAD_COLOR)
        if bgr is None:
            raise UserError(
                f"{self.path} is not an image OpenCV can read: use a .jpg, .png, .bmp or .webp file"
            )
        self._rgb = to_rgb(bgr, mirror)
        self.height, self.width = self._rgb.shape[:2]

    def __iter__(self) -> Iterator[Frame]:
        for index in range(self.frame_count or 0):
            yield Frame(self._rgb.copy(), index / self.fps, index)

    def close(self) -> None:
        pass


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


IDLE_EVERY = 10  # while nobody tracks, a camera hands on one frame in this many (3 a second at 30 fps)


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
        self.idle = threading.Event()  # set: nobody tracks (T trains): 1 frame in IDLE_EVERY is decoded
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
            if self.idle.is_set() and index % IDLE_EVERY and self._cap.grab():
                index += 1  # taken off the stream, not converted nor handed on: the CPU (and the
                continue  # GIL) go to the training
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

    def _reopen(self) -> None:
        """Reopen an ended network stream (on the capture thread; tried again `reconnect` s later
        while it fails)."""
        with contextlib.suppress(Exception):
            self._cap.release()
        cap = _open_camera(self.index, 0, 0, self.timeout)
        if cap is not None:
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


def open_file(path: str | Path, mirror: bool = True) -> VideoSource | ImageSource:
    """A file only (never a camera, even for "5"): an ImageSource for an image suffix, else a video."""
    if Path(path).suffix.lower() in IMAGE_SUFFIXES:
        return ImageSource(path, mirror=mirror)
    return VideoSource(path, mirror=mirror)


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
