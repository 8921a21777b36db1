"""The doctor's measurements, each a few seconds of the real thing: the camera's frame rate, MediaPipe's
tracking time on its pictures, the game screen's drawing rate at the window size, and DDPG's training
rate on each env with its in-class settings."""

from __future__ import annotations

import statistics
import time
from dataclasses import asdict, dataclass

import numpy as np

from gesture_gym.errors import UserError


@dataclass(frozen=True)
class CameraFigures:
    """What the source delivered: `fps` frames a second over `seconds` (a file: its own rate)."""

    name: str
    width: int
    height: int
    frames: int
    seconds: float
    fps: float
    live: bool  # a camera or stream (its rate measured), not a file

    def to_dict(self) -> dict:
        return {k: round(v, 2) if isinstance(v, float) else v for k, v in asdict(self).items()}


@dataclass(frozen=True)
class TrackingFigures:
    """MediaPipe's time per frame on `frames` of the source's pictures."""

    frames: int
    ms_median: float
    ms_p95: float

    @property
    def fps(self) -> float:
        """Frames a second the tracker keeps up with (its median time)."""
        return 1000.0 / self.ms_median if self.ms_median > 0 else float("inf")

    def to_dict(self) -> dict:
        return {"frames": self.frames, "ms_median": round(self.ms_median, 1), "ms_p95": round(self.ms_p95, 1),
                "fps": round(self.fps, 1)}


@dataclass(frozen=True)
class DrawingFigures:
    """The game screen (versus: two lanes, the camera panel) drawn `frames` times at `size`."""

    size: tuple[int, int]
    frames: int
    fps: float
    ms_median: float

    def to_dict(self) -> dict:
        return {"size": list(self.size), "frames": self.frames, "fps": round(self.fps, 1),
                "ms_median": round(self.ms_median, 1)}


@dataclass(frozen=True)
class TrainingFigures:
    """DDPG with the env's in-class settings, updating from its first batch on: env steps a second,
    and how long one validation against the competence target takes."""

    env: str
    steps: int
    seconds: float
    steps_per_s: float
    validation_s: float

    def to_dict(self) -> dict:
        return {"env": self.env, "steps": self.steps, "seconds": round(self.seconds, 2),
                "steps_per_s": round(self.steps_per_s, 1), "validation_s": round(self.validation_s, 2)}


def camera_probe(spec: str | int, seconds: float, mirror: bool = True) -> tuple[CameraFigures, list]:
    """Read `spec` (a camera index, a stream URL or a file) for `seconds`; its figures and up to 90
    of its pictures (every third), for the tracking probe."""
    from gesture_gym.vision.camera import open_source
    from gesture_gym.vision.frames import CameraStalled, VideoSource

    source = open_source(spec, mirror=mirror)
    pictures, frames = [], 0
    try:
        start = time.monotonic()
        try:
            for frame in source:
                frames += 1
                if frames % 3 == 1 and len(pictures) < 90:
                    pictures.append(frame)
                if time.monotonic() - start >= seconds:
                    break
        except CameraStalled:
            pass  # the frames counted so far say how it went
        took = time.monotonic() - start
        live = not isinstance(source, VideoSource)
        fps = frames / took if live and took > 0 else float(source.fps)
        return CameraFigures(source.name, source.width, source.height, frames, took, fps, live), pictures
    finally:
        source.close()


def tracking_probe(pictures: list, model: str | None, num_hands: int = 1) -> TrackingFigures:
    """MediaPipe on each picture in turn (after one untimed frame: its first inference sets up)."""
    from dataclasses import replace

    from gesture_gym.vision.model import load_model
    from gesture_gym.vision.tracker import HandTracker

    if not pictures:
        raise UserError("no pictures to track: the camera sent none (try --video FILE)")
    times = []
    with HandTracker(load_model(model), num_hands=num_hands) as tracker:
        tracker.track(pictures[0])
        for k, frame in enumerate(pictures[1:], start=1):
            frame = replace(frame, t=k / 30)
            start = time.perf_counter()
            tracker.track(frame)
            times.append((time.perf_counter() - start) * 1000)
    times = times or [float("nan")]
    return TrackingFigures(len(times), statistics.median(times), float(np.percentile(times, 95)))


def drawing_probe(size: tuple[int, int], seconds: float, camera: np.ndarray | None) -> DrawingFigures:
    """The real game screen: a versus round on Pendulum, ticked and drawn for `seconds` on the
    display (SDL's dummy driver when there is none), with `camera` as the camera's picture."""
    import pygame

    from gesture_gym.game.match import MatchConfig
    from gesture_gym.play.game import GameApp
    from gesture_gym.play.options import GameOptions
    from gesture_gym.play.ticks import Tracked
    from gesture_gym.vision.tracker import HandFrame

    pygame.display.init()  # the screen and its fonts only: no sound device
    pygame.font.init()
    try:
        surf = pygame.display.set_mode(size)
        app = GameApp(GameOptions(MatchConfig(env="pendulum", mode="versus", rounds=1, round_seconds=600.0),
                                  countdown=0.0), has_camera=camera is not None)
        app.start(0.0)
        times = []
        start = time.monotonic()
        while (now := time.monotonic() - start) < seconds:
            frame = Tracked(camera, HandFrame(now, ()), now) if camera is not None else None
            app.tick(now, (), frame)
            t = time.perf_counter()
            app.draw(surf, now)
            pygame.display.flip()
            times.append((time.perf_counter() - t) * 1000)
        took = time.monotonic() - start
        app.finish(now)
    finally:
        pygame.quit()
    return DrawingFigures(size, len(times), len(times) / took, statistics.median(times))


def training_probe(env: str, seconds: float, seed: int = 0) -> TrainingFigures:
    """DDPG with `env`'s in-class settings but no warm-up for `seconds` (every step updates, as after
    the warm-up of a real run), then one validation on the env's competence starts."""
    from gesture_gym.agents.competence import class_config, target_of, validate
    from gesture_gym.agents.train import Trainer

    trainer = Trainer(env, class_config(env, warmup_steps=0), seed=seed, render_mode=None)
    start = time.monotonic()
    steps = 0  # counted here: an episode cut short is rolled back in the trainer's own count

    def on_step(t: Trainer) -> None:
        nonlocal steps
        steps += 1
        if time.monotonic() - start >= seconds:
            t.request_stop()

    try:
        while trainer.train_episode(on_step) is not None and not trainer.stopped:
            pass
        took = time.monotonic() - start
        t = time.monotonic()
        validate(trainer, target_of(env))
        validation = time.monotonic() - t
    finally:
        trainer.env.close()
    return TrainingFigures(env, steps, took, steps / took if took > 0 else 0.0, validation)
