"""The live window: camera (or a clip, or keys) drives an env in real time, drawn with pygame.

Capture runs on the source's own thread; tracking runs on a worker thread on the newest frame only;
the main loop steps the env at its physical rate on the wall clock and redraws at the render rate.
"""

from __future__ import annotations

import os
import threading
import time
from dataclasses import dataclass

from app import envs
from app.errors import UserError
from app.game.arena import Arena
from app.game.controllers import HandController, KeyController
from app.game.session import HandSession
from app.replay import readout
from app.vision.frames import Frame, FrameSource, open_source
from app.vision.tracker import HandFrame, HandTracker


NO_CAMERA_NOTE = "No camera found\nSteer with the arrow keys\nor hold the mouse button\nand move left / right"


@dataclass(frozen=True)
class LiveOptions:
    env: str = "pendulum"
    mapping: str | None = None
    camera: int | None = 0
    video: str | None = None
    seed: int = 0
    mirror: bool = True
    model: str | None = None
    fullscreen: bool = False
    size: tuple[int, int] = (1280, 720)
    seconds: float | None = None  # stop after this long (for demos and screenshots)
    screenshot: str | None = None  # save the last frame drawn here

class TrackerThread(threading.Thread):
    """Tracks the newest frame of a source; keeps only the newest result. Paces files to real time."""

    def __init__(self, source: FrameSource, tracker: HandTracker, t0: float, pace: bool) -> None:
        super().__init__(daemon=True, name="tracker")
        self.source, self.tracker, self.t0, self.pace = source, tracker, t0, pace
        self.lock = threading.Lock()
        self.latest: tuple[Frame, HandFrame] | None = None
        self.seq = 0
        self.error: BaseException | None = None
        self.stop = threading.Event()
        self.latency_ms: list[float] = []

    def run(self) -> None:
        try:
            for frame in self.source:
                if self.stop.is_set():
                    return
                if self.pace and (wait := self.t0 + frame.t - time.monotonic()) > 0:
                    time.sleep(wait)
                hf = self.tracker.track(frame)
                self.latency_ms.append((time.monotonic() - self.t0 - frame.t) * 1000)
                with self.lock:
                    self.latest, self.seq = (frame, hf), self.seq + 1
        except BaseException as exc:  # handed to the main loop, which reports it
            self.error = exc

    def newest(self) -> tuple[int, tuple[Frame, HandFrame] | None]:
        with self.lock:
            return self.seq, self.latest

def run_live(opts: LiveOptions) -> int:
    """Open the window and run until Esc (or `opts.seconds`)."""
    os.environ.setdefault("SDL_AUDIODRIVER", "dummy")  # no sound is played; skip the sound device
    import pygame

    from app.ui.solo_view import SoloFrame, draw_solo

    spec = envs.get_spec(opts.env)
    arena = Arena(spec.name, seed=opts.seed)
    hand = HandController(spec, arena.env.action_space, opts.mapping)
    keys = KeyController(spec, arena.env.action_space)
    source, worker, note = _open_input(opts)
    pygame.init()
    try:
        flags = pygame.RESIZABLE | (pygame.FULLSCREEN if opts.fullscreen else 0)
        screen = pygame.display.set_mode((0, 0) if opts.fullscreen else opts.size, flags)
    except pygame.error as exc:
        raise UserError(f"cannot open a window ({exc}): on a machine without a display use "
                        "`gesture-gym replay VIDEO --out DIR`") from None
    pygame.display.set_caption(f"gesture-gym · {spec.name}")
    t0 = time.monotonic()
    if worker is not None:
        worker.t0 = t0
        worker.start()
    session = HandSession(arena, hand, t0=0.0)
    clock = pygame.time.Clock()
    seen, camera, hf = 0, None, None
    env_rgb, env_version, paused, running = None, -1, False, True
    try:
        while running:
            now = time.monotonic() - t0
            for event in pygame.event.get():
                if event.type == pygame.QUIT or (event.type == pygame.KEYDOWN
                                                 and event.key == pygame.K_ESCAPE):
                    running = False
                elif event.type == pygame.KEYDOWN and event.key == pygame.K_SPACE:
                    paused = not paused
                elif event.type == pygame.KEYDOWN and event.key == pygame.K_r:
                    arena = Arena(spec.name, seed=opts.seed)
                    session = HandSession(arena, hand, t0=now)
                elif event.type == pygame.KEYDOWN and event.key == pygame.K_F11:
                    pygame.display.toggle_fullscreen()
            if worker is not None:
                if worker.error is not None:
                    raise worker.error
                seq, latest = worker.newest()
                if seq != seen and latest is not None:
                    seen, (frame, hf) = seq, latest
                    camera = frame.rgb
                    lm = hf.hands[0].landmarks if hf.hands else None
                    if not paused:
                        session.observe(hf.t, lm)
            pressed = pygame.key.get_pressed()
            left, right = pressed[pygame.K_LEFT], pressed[pygame.K_RIGHT]
            mouse = pygame.mouse.get_pressed()[0]
            if left or right or mouse or session.decision.state == "lost":
                pointer = None
                if mouse:
                    pointer = pygame.mouse.get_pos()[0] / screen.get_width() * 2 - 1
                key_decision = keys.decide(now, left, right, pointer)
                if left or right or mouse or worker is None:
                    session.use(key_decision)
            if not paused:
                session.advance(now)
            if arena.version != env_version:
                env_rgb, env_version = arena.render(), arena.version
            d = session.decision
            label = "HAND" if d.hand or (worker is not None and d.state != "lost") else (
                "MOUSE" if mouse else "KEYS (arrows)")
            ep = arena.episode
            draw_solo(screen, SoloFrame(
                title=f"{spec.name}  ·  {note}" + ("  ·  PAUSED" if paused else ""),
                camera=camera, hands=[h.landmarks for h in hf.hands] if hf else [],
                state=d.state if worker is not None else "tracking", env_rgb=env_rgb,
                value=d.value, readout=readout(spec, d), input_label=label,
                camera_note=NO_CAMERA_NOTE,
                score=[("Return", f"{ep.ret:.1f}"), ("Time", f"{ep.steps * arena.dt:.1f} s"),
                       ("Episode", str(len(arena.episodes)))],
            ))
            pygame.display.flip()
            clock.tick(60)
            if opts.seconds is not None and now >= opts.seconds:
                running = False
        if opts.screenshot:
            pygame.image.save(screen, opts.screenshot)
    finally:
        if worker is not None:
            worker.stop.set()
        if source is not None:
            source.close()
        arena.close()
        pygame.quit()
    return 0

def _open_input(opts: LiveOptions) -> tuple[FrameSource | None, TrackerThread | None, str]:
    """The clip or camera and its tracking thread; with no camera, (None, None, why) for keys."""
    from app.vision.model import load_model

    if opts.video is not None:
        source = open_source(opts.video, mirror=opts.mirror)
        note = "clip"
    else:
        try:
            source = open_source(int(opts.camera or 0), mirror=opts.mirror)
        except UserError:
            return None, None, "keyboard"
        note = f"camera {opts.camera}"
    tracker = HandTracker(load_model(opts.model), num_hands=1)
    return source, TrackerThread(source, tracker, 0.0, pace=opts.video is not None), note

