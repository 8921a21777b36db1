"""Landmarks, not faces: the tracked hands of a clip or a camera kept with their times, never the picture.

A landmarks file (`.npz`, numpy arrays only, no pickle) holds each frame's time and index and each
hand's 21 image landmarks, handedness and score, exactly as the tracker gave them, plus the picture's
size and frame rate. Replaying it gives the same hand frames as tracking the clip again. The world
landmarks (the hand's shape in metres) are not kept: nothing in the game reads them, and a school
keeps less of a child; a replayed hand's `world` is NaN.
"""

from __future__ import annotations

import io
import json
import zipfile
from collections.abc import Iterable, Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from gesture_gym import atomic
from gesture_gym.errors import UserError
from gesture_gym.vision.tracker import Hand, HandFrame

FORMAT = "gesture-gym-landmarks/1"
SUFFIX = ".npz"
_HANDEDNESS = ("", "Left", "Right")


@dataclass
class LandmarksLog:
    """Hand frames as they are tracked, with what a replay needs of the picture (size, rate, mirror)."""

    fps: float
    width: int
    height: int
    mirror: bool
    source: str = ""  # where the landmarks came from (a clip's name, a camera's)
    frame_count: int | None = None  # what the clip's container lists (a damaged clip reads fewer)
    frames_read: int | None = None  # set when the clip was damaged or cut (as replay's "partial")
    extra: dict[str, Any] = field(default_factory=dict)
    frames: list[HandFrame] = field(default_factory=list)

    def add(self, hf: HandFrame) -> None:
        self.frames.append(hf)

    def meta(self) -> dict[str, Any]:
        return {"format": FORMAT, "fps": self.fps, "width": self.width, "height": self.height,
                "mirror": self.mirror, "source": self.source, "frame_count": self.frame_count,
                "frames_read": self.frames_read, **self.extra}

    def arrays(self) -> dict[str, np.ndarray]:
        """The log as flat arrays: per frame t, index, hand count; per hand landmarks, world, label, score."""
        hands = [h for hf in self.frames for h in hf.hands]
        empty = np.zeros((0, 21, 3), np.float32)
        return {
            "meta": np.frombuffer(json.dumps(self.meta(), sort_keys=True).encode(), np.uint8),
            "t": np.array([hf.t for hf in self.frames], np.float64),
            "index": np.array([hf.index for hf in self.frames], np.int64),
            "count": np.array([len(hf.hands) for hf in self.frames], np.uint8),
            "landmarks": np.stack([h.landmarks for h in hands]).astype(np.float32) if hands else empty,
            "handedness": np.array([_HANDEDNESS.index(h.handedness) if h.handedness in _HANDEDNESS
                                    else 0 for h in hands], np.uint8),
            "score": np.array([h.score for h in hands], np.float64),
        }

    def save(self, path: str | Path) -> Path:
        """Write the log to `path` (.npz) atomically; returns the path."""
        path = Path(path)
        buf = io.BytesIO()
        np.savez_compressed(buf, **self.arrays())
        atomic.write_bytes(path, buf.getvalue())
        return path


def is_landmarks_file(path: str | Path) -> bool:
    """Whether `path` names a landmarks file (by its suffix; its contents are checked on reading)."""
    return Path(path).suffix.lower() == SUFFIX


def _bad(path: Path, why: str) -> UserError:
    return UserError(f"{path} is not a gesture-gym landmarks file ({why}): make one with "
                     "`gesture-gym record --landmarks-only`")


def load(path: str | Path) -> LandmarksLog:
    """Read a landmarks file; a damaged or foreign file is a one-line UserError."""
    path = Path(path).expanduser()
    if not path.is_file():
        raise UserError(f"landmarks file {path} not found: check the path")
    try:
        with np.load(path, allow_pickle=False) as z:
            data = {k: z[k] for k in z.files}
        meta = json.loads(bytes(data["meta"]).decode())
    except (OSError, ValueError, KeyError, zipfile.BadZipFile, UnicodeDecodeError, EOFError) as exc:
        raise _bad(path, type(exc).__name__) from None
    if not isinstance(meta, dict) or meta.get("format") != FORMAT:
        raise _bad(path, f"format {meta.get('format') if isinstance(meta, dict) else meta!r}")
    try:
        return _from_arrays(meta, data)
    except (KeyError, ValueError, IndexError, TypeError) as exc:
        raise _bad(path, f"inconsistent arrays: {type(exc).__name__}") from None


def _from_arrays(meta: dict[str, Any], data: dict[str, np.ndarray]) -> LandmarksLog:
    known = {"format", "fps", "width", "height", "mirror", "source", "frame_count", "frames_read"}
    log = LandmarksLog(float(meta["fps"]), int(meta["width"]), int(meta["height"]), bool(meta["mirror"]),
                       str(meta.get("source", "")), meta.get("frame_count"), meta.get("frames_read"),
                       {k: v for k, v in meta.items() if k not in known})
    t, index, count = data["t"], data["index"], data["count"]
    lms, labels, score = data["landmarks"], data["handedness"], data["score"]
    if not (len(t) == len(index) == len(count)) or int(count.sum()) != len(lms):
        raise ValueError("lengths differ")
    if lms.shape[1:] != (21, 3) or not len(labels) == len(lms) == len(score):
        raise ValueError("hand arrays")
    if not log.fps > 0 or (len(t) and np.any(np.diff(t) < 0)):
        raise ValueError("times")
    unknown = _frozen(np.full((21, 3), np.nan, np.float32))
    k = 0
    for i in range(len(t)):
        hands = []
        for _ in range(int(count[i])):
            hands.append(Hand(_frozen(lms[k]), unknown, _HANDEDNESS[int(labels[k])], float(score[k])))
            k += 1
        log.frames.append(HandFrame(float(t[i]), tuple(hands), int(index[i])))
    return log


def _frozen(a: np.ndarray) -> np.ndarray:
    out = np.ascontiguousarray(a, dtype=np.float32)
    out.flags.writeable = False
    return out


def record(pairs: Iterable[tuple[object, HandFrame]], log: LandmarksLog) -> Iterator[tuple[object, HandFrame]]:
    """Pass (frame, hand frame) pairs through, adding each hand frame to `log`."""
    for frame, hf in pairs:
        log.add(hf)
        yield frame, hf


def track_file(video: str | Path, mirror: bool = True, model: str | None = None,
               num_hands: int = 1) -> LandmarksLog:
    """Track every frame of a clip (as replay does) into a log; the picture is not kept."""
    from gesture_gym.vision.frames import VideoSource, open_file
    from gesture_gym.vision.model import load_model
    from gesture_gym.vision.tracker import HandTracker

    source = open_file(video, mirror=mirror)
    log = LandmarksLog(source.fps, source.width, source.height, mirror, Path(video).name,
                       source.frame_count, extra={"num_hands": num_hands})
    try:
        with HandTracker(load_model(model), num_hands=num_hands) as tracker:
            for frame in source:
                log.add(tracker.track(frame))
    finally:
        source.close()
    if isinstance(source, VideoSource) and source.partial:
        log.frames_read = source.frames_read
    return log
