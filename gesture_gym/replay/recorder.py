"""The replay video: each frame drawn with the solo layout (gesture_gym/ui), encoded to an mp4 atomically."""

from __future__ import annotations

import os
import queue
import tempfile
import threading
from pathlib import Path

import numpy as np

from gesture_gym import atomic
from gesture_gym.errors import UserError
from gesture_gym.game.arena import Arena
from gesture_gym.game.controllers import Decision
from gesture_gym.quiet import quiet_native

VIDEO_SIZE = (960, 540)


class VideoRecorder:
    """Draws each frame with the solo layout and encodes it to an mp4, written atomically.

    Encoding runs on its own thread (OpenCV releases the GIL), overlapping the next frame's tracking.
    """

    def __init__(self, path: Path, fps: float, size: tuple[int, int] = VIDEO_SIZE) -> None:
        import cv2
        import pygame

        from gesture_gym.ui.solo_view import draw_solo

        self._cv2, self._pygame, self._draw = cv2, pygame, draw_solo
        pygame.init()
        self.surface = pygame.Surface(size)
        self.path, self.size = path, size
        fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.stem}.", suffix=path.suffix)
        os.close(fd)
        self.tmp = Path(tmp)
        self.writer = cv2.VideoWriter(str(self.tmp), cv2.VideoWriter_fourcc(*"mp4v"), fps, size)
        if not self.writer.isOpened():
            self.tmp.unlink(missing_ok=True)
            raise UserError(f"cannot encode mp4 video at {path}: check the OpenCV install (mp4v codec)")
        self.frames = 0  # frames encoded
        self._queue: queue.Queue[bytes | None] = queue.Queue(maxsize=4)
        self._error: BaseException | None = None
        self._thread = threading.Thread(target=self._encode, name="encoder", daemon=True)
        self._thread.start()

    def write(self, frame) -> None:
        """Draw `frame` (a SoloFrame) and queue it for encoding."""
        if self._error is not None:
            raise self._error
        self._draw(self.surface, frame)
        self._queue.put(self._pygame.image.tobytes(self.surface, "RGB"))

    def _encode(self) -> None:
        w, h = self.size
        while (data := self._queue.get()) is not None:
            if self._error is None:
                try:
                    rgb = np.frombuffer(data, np.uint8).reshape(h, w, 3)
                    with quiet_native():  # a failed write warns per frame; finish() checks the file
                        self.writer.write(self._cv2.cvtColor(rgb, self._cv2.COLOR_RGB2BGR))
                    self.frames += 1
                except BaseException as exc:  # handed to the main thread by write()/finish()
                    self._error = exc

    def finish(self, ok: bool) -> None:
        """Close the file; keep it under its real name only if the whole replay succeeded."""
        self._queue.put(None)
        self._thread.join()
        with quiet_native():
            self.writer.release()
        if ok and self._error is None:
            try:
                atomic.check_video(self.tmp, self.frames, self.path)  # a full disk writes no error
            except BaseException:
                self.tmp.unlink(missing_ok=True)
                raise
            atomic.publish(self.tmp, self.path)
        else:
            self.tmp.unlink(missing_ok=True)
            if ok and self._error is not None:
                raise self._error


def solo_frame(spec, rgb, hf, decision: Decision, arena: Arena, env_rgb, ghost=None):
    """The frame's picture; with a takeover's `ghost` past S, the agent's env beside the hand's."""
    from gesture_gym.ui.solo_view import SoloFrame

    ep = arena.episode
    second = ghost.picture() if ghost is not None else None
    extra = [] if second is None else [(ghost.agent, f"{ghost.ret:.1f} since {ghost.at:g} s")]
    return SoloFrame(
        title=f"{spec.name}  ·  hand replay",
        camera=rgb,
        hands=[h.landmarks for h in hf.hands],
        state=decision.state,
        env_rgb=env_rgb,
        value=decision.value,
        readout=spec.describe(decision.action),
        values=tuple(float(a) for a in np.ravel(decision.action)) if spec.axis_labels else (),
        labels=spec.axis_labels,
        score=[("Return", f"{ep.ret:.1f}"), ("Time", f"{hf.t:.1f} s"),
               ("Episode", str(len(arena.episodes))), *extra],
        second_rgb=second,
        second_label=f"{ghost.agent} from {ghost.at:g} s" if second is not None else "",
    )


