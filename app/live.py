"""The game window's drivers: the wall clock (a camera or a paced clip) or, headless, a video's clock.

Live, capture runs on the source's own thread and tracking on a worker thread on the newest frame
only; the main loop wakes for each tracked frame, steps the envs at their physical rate on the wall
clock and redraws at the env's render rate (30 to 60 fps). Headless from a clip (`--headless
--video FILE`), the same Game runs on the clip's own clock, so it gives the same per-step actions
and scores as `gesture-gym replay` on that clip and seed."""

from __future__ import annotations

import gc
import os
import sys
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass, field, replace

from app import atomic
from app.errors import UserError
from app.live_game import NO_CAMERA_NOTE, Game, GameOptions
from app.vision.frames import CameraStalled, Frame, FrameSource, ImageSource, VideoSource, open_source
from app.vision.tracker import HandFrame, HandTracker

FPS_CAP = 60


@dataclass(frozen=True)
class LiveOptions:
    """Everything `gesture-gym play` takes."""

    game: GameOptions = field(default_factory=GameOptions)
    camera: int | None = None  # None: camera 0 if it opens, else the keys and mouse
    video: str | None = None
    mirror: bool = True
    model: str | None = None
    fullscreen: bool = False
    size: tuple[int, int] = (1280, 720)
    headless: bool = False
    clock: str = "auto"  # auto: the video's clock for --headless --video, else the wall clock
    seconds: float | None = None  # stop after this long (demos, screenshots, tests)
    screenshot: str | None = None  # save the last frame drawn here
    results: str | None = None  # write what happened (settings, per-step records, outcome) as JSON
    scoreboard: str | None = None  # the scoreboard file (default: in the per-user data folder)
    press: tuple[str, ...] = ()  # scripted keys: "h@2", "right@1-3" (held), "type:Ada@9"
    draw: bool = True


class TrackerThread(threading.Thread):
    """Tracks the newest frame of a source and keeps only the newest result.

    Frame times are put on the loop clock (a camera's own clock is shifted by `offset`); clips and
    stills are paced to real time and, with `loop`, start again at the end.
    """

    def __init__(self, source: FrameSource, tracker: HandTracker, t0: float, pace: bool,
                 loop: bool = False, offset: float = 0.0) -> None:
        super().__init__(daemon=True, name="tracker")
        self.source, self.tracker, self.t0, self.pace, self.loop = source, tracker, t0, pace, loop
        self.offset = offset
        self.lock = threading.Lock()
        self.latest: tuple[Frame, HandFrame] | None = None
        self.seq = 0
        self.error: BaseException | None = None
        self.stalled = False
        self.done = False
        self.dropped = 0  # clip frames skipped because tracking ran late (a camera drops them too)
        self.stop = threading.Event()
        self.fresh = threading.Event()  # set when a new result is ready (wakes the main loop)

    def run(self) -> None:
        try:
            while not self.stop.is_set():
                last = None
                try:
                    for frame in self.source:
                        if self.stop.is_set():
                            return
                        frame = replace(frame, t=frame.t + self.offset)
                        last = frame
                        if self.pace:
                            wait = self.t0 + frame.t - time.monotonic()
                            if wait > 0:
                                time.sleep(wait)
                            elif -wait > 1.0 / self.source.fps:  # late: keep only the newest
                                self.dropped += 1
                                continue
                        hf = self.tracker.track(frame)
                        with self.lock:
                            self.latest, self.seq, self.stalled = (frame, hf), self.seq + 1, False
                        self.fresh.set()
                except CameraStalled:
                    self.stalled = True  # iterate again: frames may come back
                    continue
                if not self.loop:
                    self.done = True
                    return
                if last is not None:
                    self.offset = last.t + 1.0 / self.source.fps
        except BaseException as exc:  # handed to the main loop, which reports it
            self.error = exc

    def newest(self) -> tuple[int, tuple[Frame, HandFrame] | None]:
        with self.lock:
            return self.seq, self.latest


class Script:
    """Scripted key presses (`--press`): 'h@2' taps H at 2 s, 'right@1-3' holds Right, 'type:Ada@9'."""

    def __init__(self, items: tuple[str, ...]) -> None:
        import pygame

        self.events: list[tuple[float, pygame.event.Event]] = []
        for item in items:
            what, _, when = item.rpartition("@")
            if not what:
                raise UserError(f"--press {item!r}: write KEY@SECONDS, KEY@FROM-TO or type:TEXT@SECONDS")
            try:
                start, _, end = when.partition("-")
                t0 = float(start)
                t1 = float(end) if end else None
            except ValueError:
                raise UserError(f"--press {item!r}: the time must be seconds, e.g. h@2.5") from None
            if what.startswith("type:"):
                self.events.append((t0, pygame.event.Event(pygame.TEXTINPUT, text=what[5:])))
                continue
            key = {"enter": "return", "esc": "escape"}.get(what.lower(), what.lower())
            try:
                code = pygame.key.key_code(key)
            except ValueError:
                raise UserError(f"--press {item!r}: unknown key {what!r} (e.g. h, space, right, f3)") from None
            down = pygame.event.Event(pygame.KEYDOWN, key=code, mod=0, unicode="")
            self.events.append((t0, down))
            self.events.append((t0 if t1 is None else t1, pygame.event.Event(pygame.KEYUP, key=code, mod=0)))
        self.events.sort(key=lambda e: e[0])

    def post_due(self, now: float) -> None:
        import pygame

        while self.events and self.events[0][0] <= now:
            pygame.event.post(self.events.pop(0)[1])


def _open_source(opts: LiveOptions) -> tuple[FrameSource | None, str]:
    """The clip or camera, or (None, why) when camera 0 does not open: then the keys and mouse drive.

    A camera asked for by number (--camera N) that does not open is an error, not a fallback.
    """
    if opts.video is not None:
        return open_source(opts.video, mirror=opts.mirror), ""
    if opts.camera is not None:
        return open_source(int(opts.camera), mirror=opts.mirror), ""
    try:
        return open_source(0, mirror=opts.mirror), ""
    except UserError as exc:
        return None, str(exc)


def has_display() -> bool:
    """Whether a window can be shown: on Linux and BSD an X11 or Wayland display must be set."""
    if os.environ.get("SDL_VIDEODRIVER") in ("dummy", "offscreen"):
        return False
    if sys.platform in ("win32", "darwin"):
        return True
    return bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))


def run_live(opts: LiveOptions, source: FrameSource | None = None,
             hook: Callable[[Game, float], None] | None = None) -> dict:
    """Open the window (or a headless one) and play until Esc, `opts.seconds` or the clip's end.

    Returns the game's report. `source` replaces the camera or clip (tests, benchmarks); `hook(game,
    now)` runs before every tick.
    """
    if opts.headless:
        os.environ["SDL_VIDEODRIVER"] = "dummy"
    os.environ.setdefault("SDL_AUDIODRIVER", "dummy")  # no sound is played; skip the sound device
    os.environ.setdefault("PYGAME_HIDE_SUPPORT_PROMPT", "1")
    import pygame

    from app.game.scoreboard import Scoreboard
    from app.vision.model import load_model

    why = ""
    if source is None:
        source, why = _open_source(opts)
        if why:
            sys.stderr.write(f"gesture-gym play: {why.split(':')[0]}: steer with the arrow keys or the mouse\n")
    clock = opts.clock
    if clock == "auto":
        clock = "video" if opts.headless and isinstance(source, VideoSource) else "wall"
    if clock == "video" and not isinstance(source, (VideoSource, ImageSource)):
        raise UserError("--clock video needs --video FILE: a camera has only the wall clock")
    game_opts = opts.game
    if clock == "video" and game_opts.countdown == GameOptions.countdown:
        game_opts = replace(game_opts, countdown=0.0)  # from a clip, a round starts with the clip
    tracker = None
    try:
        if source is not None:
            tracker = HandTracker(load_model(opts.model), num_hands=2 if game_opts.players == 2 else 1)
        pygame.init()
        _open_window(pygame, opts)
        pygame.display.set_caption("gesture-gym")
        scoreboard = Scoreboard(opts.scoreboard)
        note = NO_CAMERA_NOTE
        if why:  # say which camera did not open, then how to steer
            note = "\n".join([why.split(":")[0], *NO_CAMERA_NOTE.split("\n")[1:]])
        aspect = source.width / source.height if source is not None else 16 / 9
        game = Game(game_opts, source is not None, aspect, scoreboard, camera_note=note)
        script = Script(opts.press)
        try:
            if clock == "video":
                _video_clock(pygame, game, source, tracker, opts, script, hook)
            else:
                _wall_clock(pygame, game, source, tracker, opts, script, hook)
        finally:
            game.finish(game.now)
            scoreboard.close()
        if opts.screenshot:
            with atomic.atomic_path(opts.screenshot) as tmp:
                pygame.image.save(pygame.display.get_surface(), str(tmp))
        report = game.report()
        report["clock"] = clock
        report["source"] = getattr(source, "name", None)
        if opts.results:
            atomic.write_json(opts.results, report)
        return report
    finally:
        if source is not None:
            source.close()
        if tracker is not None:
            tracker.close()
        pygame.quit()


def _open_window(pygame, opts: LiveOptions):
    try:
        if opts.fullscreen:
            return pygame.display.set_mode((0, 0), pygame.FULLSCREEN)
        return pygame.display.set_mode(opts.size, pygame.RESIZABLE)
    except pygame.error as exc:
        raise UserError(f"cannot open a window ({exc}): on a machine without a display add --headless, "
                        "or use `gesture-gym replay VIDEO --out DIR`") from None


def _toggle_fullscreen(pygame, windowed: list) -> None:
    """F11: desktop fullscreen and back to the window size it had."""
    surf = pygame.display.get_surface()
    if surf.get_flags() & pygame.FULLSCREEN:
        pygame.display.set_mode(windowed[0] if windowed else (1280, 720), pygame.RESIZABLE)
    else:
        windowed[:] = [surf.get_size()]
        pygame.display.set_mode((0, 0), pygame.FULLSCREEN)


def _video_clock(pygame, game: Game, source, tracker, opts: LiveOptions, script: Script, hook) -> None:
    """Headless from a clip: every frame is tracked, the clip's time is the clock."""
    game.start(0.0)
    for frame in source:
        now = frame.t
        script.post_due(now)
        if hook is not None:
            hook(game, now)
        hf = tracker.track(frame)
        game.on_frame(now, frame.rgb, hf)
        game.tick(now)
        if opts.draw:
            game.draw(pygame.display.get_surface(), now)
            pygame.display.flip()
        if game.quit or (opts.seconds is not None and now >= opts.seconds):
            break


def _wall_clock(pygame, game: Game, source, tracker, opts: LiveOptions, script: Script, hook) -> None:
    """Live: the wall clock; tracking on its own thread; redraw at the env's render rate."""
    t0 = time.monotonic()
    worker = None
    if source is not None:
        pace = isinstance(source, (VideoSource, ImageSource))
        offset = getattr(source, "t0", t0) - t0 if not pace else 0.0  # a camera's clock
        worker = TrackerThread(source, tracker, t0, pace=pace, loop=pace, offset=offset)
        worker.start()
    game.wall0 = t0
    game.start(0.0)
    gc.collect()
    gc.freeze()  # the libraries' objects stay out of later collections: shorter pauses mid-round
    seen = 0
    windowed: list = []
    next_draw = 0.0
    try:
        while not game.quit:
            now = time.monotonic() - t0
            script.post_due(now)
            if hook is not None:
                hook(game, now)
            if worker is not None:
                if worker.error is not None:
                    raise worker.error
                seq, latest = worker.newest()
                if seq != seen and latest is not None:
                    seen = seq
                    frame, hf = latest
                    game.on_frame(now, frame.rgb, hf, captured=frame.t)
                game.source_stalled = worker.stalled
            game.tick(now)
            if game.fullscreen_request:
                game.fullscreen_request = False
                _toggle_fullscreen(pygame, windowed)
            if now >= next_draw:
                if opts.draw:
                    game.draw(pygame.display.get_surface(), now)
                    pygame.display.flip()
                next_draw = max(next_draw + 1.0 / game.render_fps, now)
            if opts.seconds is not None and now >= opts.seconds:
                break
            # sleep until the next redraw, but wake as soon as a tracked frame is ready
            wait = max(0.0, min(next_draw - (time.monotonic() - t0), 1.0 / FPS_CAP))  # keys: >= 60 Hz
            if worker is not None:
                if worker.fresh.wait(wait):
                    worker.fresh.clear()
            else:
                time.sleep(wait)
    finally:
        if worker is not None:
            worker.stop.set()
            worker.join(timeout=2.0)
