"""What a replay reads: a clip tracked by MediaPipe, or a landmarks file already tracked (no model run)."""

from __future__ import annotations

from collections.abc import Iterator
from typing import Any

import numpy as np

from gesture_gym.errors import UserError
from gesture_gym.vision import landmarks
from gesture_gym.vision.tracker import HandFrame

Pair = tuple[np.ndarray | None, HandFrame]  # the picture (None: a landmarks file has none), its hands


class ClipInput:
    """A video file or still image, tracked frame by frame (on a worker thread when drawing overlaps)."""

    def __init__(self, video: str, mirror: bool, model: str | None) -> None:
        from gesture_gym.vision.frames import open_file
        from gesture_gym.vision.model import load_model
        from gesture_gym.vision.tracker import HandTracker

        try:
            self.source = open_file(video, mirror=mirror)  # a file only: "5" is not camera 5
        except UserError as exc:
            hint = "; for a camera use `gesture-gym play --camera N`" if video.strip().isdigit() else ""
            raise UserError(f"{exc}{hint}") from None
        try:
            self.tracker = HandTracker(load_model(model), num_hands=1)
        except BaseException:
            self.source.close()
            raise
        s = self.source
        self.fps, self.width, self.height, self.frame_count = s.fps, s.width, s.height, s.frame_count

    def pairs(self, overlap: bool) -> Iterator[Pair]:
        from gesture_gym.vision.worker import tracked

        # a worker thread pays off only when there is drawing and encoding to overlap
        track = self.tracker.track
        it = tracked(self.source, self.tracker) if overlap else ((f, track(f)) for f in self.source)
        return ((f.rgb, hf) for f, hf in it)

    @property
    def partial(self) -> bool:
        return bool(getattr(self.source, "partial", False))

    @property
    def frames_read(self) -> int | None:
        return getattr(self.source, "frames_read", None)

    def damage_line(self) -> str:
        return self.source.damage_line()

    def __enter__(self) -> ClipInput:
        return self

    def __exit__(self, *exc: object) -> None:
        self.tracker.close()
        self.source.close()


class LandmarksInput:
    """A landmarks file: the hand frames it keeps, on the clock they were tracked on; no picture."""

    def __init__(self, path: str, mirror: bool, model: str | None) -> None:
        self.path = path
        self.log = landmarks.load(path)
        if self.log.mirror != mirror:
            flag = "without --no-mirror" if self.log.mirror else "with --no-mirror"
            raise UserError(f"{path} was tracked {'mirrored' if self.log.mirror else 'unmirrored'}: "
                            f"replay it {flag} (its landmarks cannot be flipped exactly)")
        if model is not None:
            raise UserError(f"{path} holds landmarks already tracked: drop --model (it would not be used)")
        log = self.log
        self.fps, self.width, self.height, self.frame_count = log.fps, log.width, log.height, log.frame_count

    def pairs(self, overlap: bool) -> Iterator[Pair]:
        """Each hand frame; when drawn, on a black picture of the clip's size (no face was kept)."""
        blank = np.zeros((self.height, self.width, 3), np.uint8) if overlap else None
        return ((blank, hf) for hf in self.log.frames)

    @property
    def partial(self) -> bool:
        return self.log.frames_read is not None

    @property
    def frames_read(self) -> int | None:
        return self.log.frames_read

    def damage_line(self) -> str:
        return (f"{self.path} keeps the landmarks of a damaged or cut clip ({self.log.frames_read} of "
                f"the {self.log.frame_count} frames its container listed)")

    def __enter__(self) -> LandmarksInput:
        return self

    def __exit__(self, *exc: object) -> None:
        pass


def open_input(opts: Any) -> ClipInput | LandmarksInput:
    """The replay's input for `opts` (ReplayOptions): a landmarks file by its suffix, else a clip."""
    if landmarks.is_landmarks_file(opts.video):
        return LandmarksInput(opts.video, opts.mirror, opts.model)
    return ClipInput(opts.video, opts.mirror, opts.model)
