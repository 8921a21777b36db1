"""Frame sources: what every source yields (RGB `Frame`s with a time), a video file and a still image
(the cameras are in `vision.camera`)."""

from __future__ import annotations

import math
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Protocol, runtime_checkable

import cv2
import numpy as np

from gesture_gym.errors import UserError
from gesture_gym.quiet import quiet_native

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


def open_file(path: str | Path, mirror: bool = True) -> VideoSource | ImageSource:
    """A file only (never a camera, even for "5"): an ImageSource for an image suffix, else a video."""
    if Path(path).suffix.lower() in IMAGE_SUFFIXES:
        return ImageSource(path, mirror=mirror)
    return VideoSource(path, mirror=mirror)
