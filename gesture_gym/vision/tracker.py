"""The hand tracker: MediaPipe HandLandmarker in VIDEO mode, landmarks as numpy arrays."""

from __future__ import annotations

import atexit
import contextlib
import threading
import weakref
from dataclasses import dataclass

import numpy as np
from mediapipe.tasks.python.core.base_options import BaseOptions
from mediapipe.tasks.python.vision import hand_landmarker as mp_hands
from mediapipe.tasks.python.vision.core.image import Image, ImageFormat
from mediapipe.tasks.python.vision.core.vision_task_running_mode import VisionTaskRunningMode

from gesture_gym.errors import UserError
from gesture_gym.quiet import quiet_native
from gesture_gym.vision.frames import Frame
from gesture_gym.vision.model import GET_A_MODEL


@dataclass(frozen=True)
class Hand:
    """One hand: 21 normalised image landmarks (x, y in [0, 1], z), 21 world ones in metres."""

    landmarks: np.ndarray  # (21, 3) float32, of the image as given (mirrored if the source mirrors)
    world: np.ndarray  # (21, 3) float32 metres
    handedness: str  # "Left" | "Right" as MediaPipe labels it (it assumes a mirrored image)
    score: float


@dataclass(frozen=True)
class HandFrame:
    """The hands seen at time `t`, sorted by wrist x, left to right in the image."""

    t: float
    hands: tuple[Hand, ...]
    index: int = -1


def _points(landmarks: list) -> np.ndarray:
    """MediaPipe landmark objects as a read-only (n, 3) float32 array."""
    out = np.array([(p.x, p.y, p.z) for p in landmarks], dtype=np.float32)
    out.flags.writeable = False
    return out


_open: weakref.WeakSet[HandTracker] = weakref.WeakSet()
_exit_hook = False


def _close_open_trackers() -> None:
    """Close the trackers still open at exit (MediaPipe's own cleanup fails once Python exits)."""
    for tracker in list(_open):
        with contextlib.suppress(Exception):
            tracker.close()


def _watch(tracker: HandTracker) -> None:
    """Close `tracker` at exit if nobody did, before MediaPipe's worker threads are shut down."""
    global _exit_hook
    _open.add(tracker)
    if not _exit_hook:
        # threading's exit hooks run before concurrent.futures shuts its executors (which
        # MediaPipe calls through); atexit would be too late. Last registered runs first.
        register = getattr(threading, "_register_atexit", atexit.register)
        with contextlib.suppress(RuntimeError):
            register(_close_open_trackers)
            _exit_hook = True


def _label(categories: list) -> tuple[str, float]:
    """MediaPipe's best handedness guess: ("Left" | "Right", score)."""
    if not categories:
        return "", 0.0
    best = categories[0]
    return best.category_name or "", float(best.score or 0.0)


class HandTracker:
    """MediaPipe HandLandmarker in VIDEO mode (tracks between frames); a context manager."""

    def __init__(self, model: bytes, num_hands: int = 1, min_detection_confidence: float = 0.5,
                 min_presence_confidence: float = 0.5, min_tracking_confidence: float = 0.5):
        if num_hands < 1:
            raise UserError(f"the tracker needs to look for at least one hand, not {num_hands}")
        self.num_hands = int(num_hands)
        self._last_ms: int | None = None
        self._landmarker: mp_hands.HandLandmarker | None = None
        if not isinstance(model, (bytes, bytearray, memoryview)) or not model:
            raise UserError(f"the hand model is empty: {GET_A_MODEL}")
        options = mp_hands.HandLandmarkerOptions(
            base_options=BaseOptions(model_asset_buffer=bytes(model)),
            running_mode=VisionTaskRunningMode.VIDEO,
            num_hands=self.num_hands,
            min_hand_detection_confidence=min_detection_confidence,
            min_hand_presence_confidence=min_presence_confidence,
            min_tracking_confidence=min_tracking_confidence,
        )
        try:
            with quiet_native():
                self._landmarker = mp_hands.HandLandmarker.create_from_options(options)
        except (RuntimeError, ValueError, OSError) as exc:
            detail = str(exc).splitlines()[0][:120] if str(exc) else type(exc).__name__
            raise UserError(
                f"the model is not a MediaPipe hand model bundle ({detail}): {GET_A_MODEL}"
            ) from None
        self._quiet_next = True  # the first detection prints setup chatter too
        _watch(self)

    def timestamp_ms(self, t: float) -> int:
        """VIDEO mode's strictly increasing timestamp for time `t` (s): round(t * 1000) or last + 1."""
        ms = round(t * 1000.0)
        if self._last_ms is not None and ms <= self._last_ms:
            ms = self._last_ms + 1
        self._last_ms = ms
        return ms

    def track(self, frame: Frame) -> HandFrame:
        """The hands in `frame` (tracked from the previous frame when MediaPipe can)."""
        if self._landmarker is None:
            raise RuntimeError("HandTracker is closed")
        rgb = frame.rgb
        if rgb.dtype != np.uint8 or rgb.ndim != 3 or rgb.shape[2] != 3:
            raise ValueError(f"frame.rgb must be HxWx3 uint8, got {rgb.dtype} {rgb.shape}")
        if not rgb.flags.c_contiguous:
            rgb = np.ascontiguousarray(rgb)
        image = Image(image_format=ImageFormat.SRGB, data=rgb)
        ms = self.timestamp_ms(frame.t)
        if self._quiet_next:
            with quiet_native():
                result = self._landmarker.detect_for_video(image, ms)
            self._quiet_next = False
        else:
            result = self._landmarker.detect_for_video(image, ms)
        hands = [
            Hand(_points(lms), _points(world), *_label(cats))
            for lms, world, cats in zip(
                result.hand_landmarks, result.hand_world_landmarks, result.handedness, strict=False
            )
        ]
        if len(hands) > 1:
            hands.sort(key=lambda h: float(h.landmarks[0, 0]))
        return HandFrame(frame.t, tuple(hands), frame.index)

    def close(self) -> None:
        if self._landmarker is not None:
            landmarker, self._landmarker = self._landmarker, None
            with quiet_native():
                landmarker.close()

    def __enter__(self) -> HandTracker:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def __del__(self) -> None:
        if getattr(self, "_landmarker", None) is not None:
            self.close()
