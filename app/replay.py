"""Headless replay: a recorded clip drives an env through the live pipeline; writes results and video.

source -> tracker -> mapper -> session (arena at its physical rate, on the video's clock) -> recorder.
"""

from __future__ import annotations

import contextlib
import os
import queue
import tempfile
import threading
from collections.abc import Iterator
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import numpy as np

from app import atomic, envs
from app.control.mapper import MapperConfig
from app.errors import UserError
from app.game.arena import Arena
from app.game.controllers import Decision, HandController
from app.game.match import HUMANS, Turn, close_arena, solo_turn
from app.progress import Progress
from app.vision.frames import CameraSource, Frame, FrameSource, open_source
from app.vision.model import load_model
from app.vision.tracker import HandFrame, HandTracker

VIDEO_SIZE = (960, 540)
PLAYER = HUMANS[0]


@dataclass(frozen=True)
class ReplayOptions:
    video: str
    env: str = "pendulum"
    mapping: str | None = None
    mapper: MapperConfig | None = None  # dead zone, gain, calibration, filter (None: defaults)
    calibrate: float | None = None  # seconds of hand frames to calibrate from
    seed: int = 0
    out: str = "out/replay"
    mirror: bool = True
    model: str | None = None
    write_video: bool = True
    progress: bool | None = None  # None: when stderr is a terminal


def check_out_dir(out: Path) -> None:
    """Create `out` if needed and make sure we can write there, or say what to do."""
    try:
        out.mkdir(parents=True, exist_ok=True)
        fd, probe = tempfile.mkstemp(dir=out, prefix=".probe.")
        os.close(fd)
        os.unlink(probe)
    except OSError as exc:
        raise UserError(f"cannot write to {out} ({exc.strerror}): choose another --out DIR") from None


class VideoRecorder:
    """Draws each frame with the solo layout and encodes it to an mp4, written atomically.

    Encoding runs on its own thread (OpenCV releases the GIL), overlapping the next frame's tracking.
    """

    def __init__(self, path: Path, fps: float, size: tuple[int, int] = VIDEO_SIZE) -> None:
        import cv2
        import pygame

        from app.ui.solo_view import draw_solo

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
                    self.writer.write(self._cv2.cvtColor(rgb, self._cv2.COLOR_RGB2BGR))
                except BaseException as exc:  # handed to the main thread by write()/finish()
                    self._error = exc

    def finish(self, ok: bool) -> None:
        """Close the file; keep it under its real name only if the whole replay succeeded."""
        self._queue.put(None)
        self._thread.join()
        self.writer.release()
        if ok and self._error is None:
            atomic.publish(self.tmp, self.path)
        else:
            self.tmp.unlink(missing_ok=True)
            if ok and self._error is not None:
                raise self._error


def tracked(source: FrameSource, tracker: HandTracker, ahead: int = 2) -> Iterator[tuple[Frame, HandFrame]]:
    """(frame, hand frame) in order, decoded and tracked on a worker thread up to `ahead` frames early.

    MediaPipe and OpenCV release the GIL, so tracking frame i + 1 overlaps drawing frame i.
    """
    results: queue.Queue = queue.Queue(maxsize=ahead)
    stop = threading.Event()
    done = object()

    def work() -> None:
        try:
            for frame in source:
                if stop.is_set():
                    return
                results.put((frame, tracker.track(frame)))
        except BaseException as exc:  # re-raised in the consumer
            results.put(exc)
        results.put(done)

    worker = threading.Thread(target=work, name="tracker", daemon=True)
    worker.start()
    try:
        while (item := results.get()) is not done:
            if isinstance(item, BaseException):
                raise item
            yield item
    finally:
        stop.set()
        while worker.is_alive():  # unblock a worker waiting on a full queue
            with contextlib.suppress(queue.Empty):
                results.get(timeout=0.05)
        worker.join()


def run_replay(opts: ReplayOptions) -> dict[str, Any]:
    """Replay `opts.video`; write results.json (and replay.mp4) into `opts.out`; return the results."""
    os.environ.setdefault("SDL_VIDEODRIVER", "dummy")  # no window, no display needed
    os.environ.setdefault("SDL_AUDIODRIVER", "dummy")  # envs call pygame.init(): no sound device
    spec = envs.get_spec(opts.env)
    out = Path(opts.out)
    check_out_dir(out)
    source = open_source(opts.video, mirror=opts.mirror)
    if isinstance(source, CameraSource):
        source.close()
        raise UserError("replay takes a video file: for a camera use `gesture-gym play --camera N`")
    turn = solo_turn(spec.name, opts.seed)  # the game's own stepping: a replay is what a class saw
    arena = turn.lanes[0].arena
    controller = HandController(spec, arena.env.action_space, opts.mapping, opts.mapper,
                                aspect=source.width / source.height)
    if opts.calibrate is not None:
        controller.start_calibration(opts.calibrate)
    model = load_model(opts.model)
    recorder = VideoRecorder(out / "replay.mp4", source.fps) if opts.write_video else None
    frames = frames_with_hand = 0
    env_rgb, env_version = None, -1
    ok = False
    bar = Progress(source.frame_count, "replay", enabled=opts.progress)
    try:
        with HandTracker(model, num_hands=1) as tracker:
            # a worker thread pays off only when there is drawing and encoding to overlap
            pairs = tracked(source, tracker) if recorder else ((f, tracker.track(f)) for f in source)
            for frame, hf in pairs:
                hand = hf.hands[0].landmarks if hf.hands else None
                decision = controller.decide(hf.t, hand)
                turn.observe(hf.t, PLAYER, decision)
                frames += 1
                frames_with_hand += hand is not None
                if recorder is not None:
                    if arena.version != env_version:
                        env_rgb, env_version = arena.render(), arena.version
                    recorder.write(_solo_frame(spec, frame.rgb, hf, decision, arena, env_rgb))
                bar.update(1, ret=arena.episode.ret)
        if frames == 0:
            raise UserError(f"{opts.video} has no frames that decode: check the file, or record a new clip")
        ok = True
    finally:
        bar.close()
        source.close()
        close_arena(arena)
        if recorder is not None:
            recorder.finish(ok)
    results = _results(opts, spec, source.fps, turn, controller, frames, frames_with_hand)
    atomic.write_json(out / "results.json", results)
    return results


def _solo_frame(spec, rgb, hf, decision: Decision, arena: Arena, env_rgb):
    from app.ui.solo_view import SoloFrame

    ep = arena.episode
    return SoloFrame(
        title=f"{spec.name}  ·  hand replay",
        camera=rgb,
        hands=[h.landmarks for h in hf.hands],
        state=decision.state,
        env_rgb=env_rgb,
        value=decision.value,
        readout=spec.describe(decision.action),
        score=[("Return", f"{ep.ret:.1f}"), ("Time", f"{hf.t:.1f} s"),
               ("Episode", str(len(arena.episodes)))],
    )


def _results(opts: ReplayOptions, spec: envs.EnvSpec, fps: float, turn: Turn,
             controller: HandController, frames: int, frames_with_hand: int) -> dict[str, Any]:
    lane = turn.lanes[0]
    episodes = [e for e in lane.arena.episodes if e.steps]
    return {
        "video": opts.video,
        "env": spec.name,
        "env_id": spec.env_id,
        "env_kwargs": spec.kwargs,
        "mapping": controller.mapping,
        "calibration": {k: round(v, 6) for k, v in asdict(controller.mapper.calibration).items()},
        "mirror": opts.mirror,
        "seed": opts.seed,
        "fps": round(fps, 6),
        "dt": lane.arena.dt,
        "frames": frames,
        "frames_with_hand": frames_with_hand,
        "episode_return": round(episodes[0].ret, 6) if episodes else 0.0,
        "episodes": [e.as_dict() for e in episodes],
        "steps": [r.as_dict() for r in lane.records],
    }
