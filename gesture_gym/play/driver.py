"""The game window's driver: one loop, `run(app, clock)`, on a wall clock or a video's clock.

Live (WallClock), capture runs on the source's own thread and tracking on a worker thread on the
newest frame only; the loop wakes for each tracked frame, steps the envs at their physical rate on
the wall clock and redraws at the env's render rate (30 to 60 fps). Headless from a clip
(`--headless --video FILE`, VideoClock), the same app runs on the clip's own clock, so it gives the
same per-step actions and scores as `gesture-gym replay` on that clip and seed. Only this module
reads the wall clock, polls pygame's events and asks for the display surface."""

from __future__ import annotations

import contextlib
import gc
import os
import sys
import time
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field, replace

from gesture_gym import atomic
from gesture_gym.errors import UserError
from gesture_gym.play.fit import fit_to_clip
from gesture_gym.play.game import GameApp
from gesture_gym.play.options import GameOptions
from gesture_gym.play.script import Script
from gesture_gym.play.ticks import SourceState, Tracked
from gesture_gym.ui.text import NO_CAMERA_NOTE
from gesture_gym.vision.frames import Frame, FrameSource, ImageSource, VideoSource, open_source
from gesture_gym.vision.tracker import HandFrame, HandTracker
from gesture_gym.vision.worker import TrackingWorker

FPS_CAP = 60


@dataclass(frozen=True)
class LiveOptions:
    """Everything `gesture-gym play` takes."""

    game: GameOptions = field(default_factory=GameOptions)
    camera: int | str | None = None  # an index or a stream URL; None: camera 0 if it opens, else keys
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
    mute: bool = False  # start with the sounds off (M toggles them)


def _open_source(opts: LiveOptions) -> tuple[FrameSource | None, str]:
    """The clip or camera, or (None, why) when camera 0 does not open: then the keys and mouse drive.

    A camera asked for by number (--camera N) that does not open is an error, not a fallback.
    """
    if opts.video is not None:
        return open_source(opts.video, mirror=opts.mirror), ""
    if opts.camera is not None:
        camera = opts.camera if isinstance(opts.camera, str) else int(opts.camera)
        return open_source(camera, mirror=opts.mirror), ""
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
             hook: Callable[[GameApp, float], None] | None = None) -> dict:
    """Open the window (or a headless one) and play until Esc, `opts.seconds` or the clip's end.

    Returns the game's report. `source` replaces the camera or clip (tests, benchmarks); `hook(app,
    now)` runs before every tick.
    """
    if opts.headless:
        os.environ["SDL_VIDEODRIVER"] = "dummy"
        os.environ.setdefault("SDL_AUDIODRIVER", "dummy")  # nobody listens: skip the sound device
    os.environ.setdefault("PYGAME_HIDE_SUPPORT_PROMPT", "1")
    import pygame

    from gesture_gym.game.scoreboard import Scoreboard
    from gesture_gym.quiet import quiet_native
    from gesture_gym.ui.sound import Sounds
    from gesture_gym.vision.model import load_model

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
    if clock == "video":
        game_opts, said = fit_to_clip(game_opts, clip_seconds(source))
        if said:
            sys.stderr.write(f"gesture-gym play: {said}\n")
    tracker = None
    try:
        if source is not None:
            # a second hand is looked for when two play, or to make gestures while one steers
            two = game_opts.match.players == 2 or game_opts.gestures
            tracker = HandTracker(load_model(opts.model), num_hands=2 if two else 1)
        with quiet_native():  # with no sound card, SDL's audio prints its complaints on stderr
            pygame.init()
        _set_icon(pygame)
        _open_window(pygame, opts)
        pygame.display.set_caption("gesture-gym")
        sounds = Sounds(muted=opts.mute)
        scoreboard = Scoreboard(opts.scoreboard)
        note = NO_CAMERA_NOTE
        if why:  # say which camera did not open, then how to steer
            note = "\n".join([why.split(":")[0], *NO_CAMERA_NOTE.split("\n")[1:]])
        aspect = source.width / source.height if source is not None else 16 / 9
        app = GameApp(game_opts, source is not None, aspect, scoreboard, camera_note=note, sounds=sounds)
        ticking = VideoClock(source, tracker) if clock == "video" else WallClock(source, tracker)
        try:
            ran_out = run(app, ticking, Script(opts.press), opts, hook)
        finally:
            ticking.close()
            app.finish(app.session.now)
            scoreboard.close()
        if opts.screenshot:
            with atomic.atomic_path(opts.screenshot) as tmp:
                pygame.image.save(pygame.display.get_surface(), str(tmp))
                atomic.check_image(tmp, opts.screenshot)
        report = app.report()
        report["clock"] = clock
        report["source"] = getattr(source, "name", None)
        if "partial" in report:
            report["partial"]["why"] = "the clip ended" if ran_out and clock == "video" else "stopped"
        if opts.results:
            atomic.write_json(opts.results, report)
        report["lesson"] = app.lesson_context()  # for the day's report, not the results file
        return report
    finally:
        if source is not None:
            source.close()
        if tracker is not None:
            tracker.close()
        pygame.quit()


def clip_seconds(source: FrameSource | None) -> float | None:
    """How long a clip runs on its own clock (None when its container does not say)."""
    count = getattr(source, "frame_count", None)
    return count / source.fps if count else None


def _set_icon(pygame) -> None:
    """The window icon (assets/icon.png); a missing or unreadable one is no reason not to play."""
    from gesture_gym.resources import ICON, assets_dir

    with contextlib.suppress(pygame.error, OSError):
        pygame.display.set_icon(pygame.image.load(str(assets_dir() / ICON)))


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


Tick = tuple[float, "tuple[Frame, HandFrame] | None"]  # loop time, and a newly tracked frame or None


class VideoClock:
    """Headless from a clip: every frame is tracked (a frame or two ahead), the clip's time is the clock."""

    stalled = False

    def __init__(self, source: FrameSource, tracker: HandTracker) -> None:
        self.worker = TrackingWorker(source, tracker, every=True)

    def __iter__(self) -> Iterator[Tick]:
        for frame, hf in self.worker:
            yield frame.t, (frame, hf)

    def latency_ms(self, captured: float) -> float | None:
        return None  # nothing waits on a clip

    def draw_due(self, now: float, fps: float) -> bool:
        return True  # every frame is drawn

    def wait(self, fps: float) -> None:
        pass

    def close(self) -> None:
        self.worker.close()


class WallClock:
    """Live: the wall clock; tracking of the newest frame on its own thread; redraws at `fps`."""

    def __init__(self, source: FrameSource | None, tracker: HandTracker | None) -> None:
        self.t0 = time.monotonic()
        self.worker = None
        if source is not None:
            pace = isinstance(source, (VideoSource, ImageSource))
            offset = getattr(source, "t0", self.t0) - self.t0 if not pace else 0.0  # a camera's clock
            self.worker = TrackingWorker(source, tracker, pace=pace, loop=pace, t0=self.t0, offset=offset)
            self.worker.start()
        self.next_draw = 0.0

    def now(self) -> float:
        return time.monotonic() - self.t0

    @property
    def stalled(self) -> bool:
        return self.worker is not None and self.worker.stalled

    def __iter__(self) -> Iterator[Tick]:
        gc.collect()
        gc.freeze()  # the libraries' objects stay out of later collections: shorter pauses mid-round
        seen = 0
        while True:
            now = self.now()
            pair = None
            if self.worker is not None:
                if self.worker.error is not None:
                    raise self.worker.error
                seq, latest = self.worker.newest()
                if seq != seen and latest is not None:
                    seen, pair = seq, latest
            yield now, pair

    def latency_ms(self, captured: float) -> float:
        """How long since the camera took the picture (capture to action)."""
        return (self.now() - captured) * 1000

    def draw_due(self, now: float, fps: float) -> bool:
        due = now >= self.next_draw
        if due:
            self.next_draw = max(self.next_draw + 1.0 / fps, now)
        return due

    def wait(self, fps: float) -> None:
        """Sleep until the next redraw, but wake as soon as a tracked frame is ready (keys: >= 60 Hz)."""
        wait = max(0.0, min(self.next_draw - self.now(), 1.0 / FPS_CAP))
        if self.worker is not None:
            if self.worker.fresh.wait(wait):
                self.worker.fresh.clear()
        else:
            time.sleep(wait)

    def close(self) -> None:
        if self.worker is not None:
            self.worker.stop.set()
            self.worker.join(timeout=2.0)


def run(app: GameApp, clock: VideoClock | WallClock, script: Script, opts: LiveOptions,
        hook: Callable[[GameApp, float], None] | None = None) -> bool:
    """The one loop: times and tracked frames from `clock`, events from pygame, the screen drawn; the
    app's effects (quit, fullscreen, text input) carried out.

    True when the clock ran out (a clip's end), False when the game quit or --seconds passed."""
    import pygame

    app.start(0.0)
    windowed: list = []
    text_on = False
    for now, pair in clock:
        script.post_due(now)
        if hook is not None:
            hook(app, now)
        tracked = None
        if pair is not None:
            frame, hf = pair
            tracked = Tracked(frame.rgb, hf, frame.t, clock.latency_ms(frame.t))
        surf = pygame.display.get_surface()
        effects = app.tick(now, pygame.event.get(), tracked, SourceState(clock.stalled),
                           surf.get_width() if surf is not None else 1280)
        if effects.text_input != text_on:  # letters type a name on the results screen
            text_on = effects.text_input
            (pygame.key.start_text_input if text_on else pygame.key.stop_text_input)()
        if effects.fullscreen:
            _toggle_fullscreen(pygame, windowed)
        if clock.draw_due(now, app.session.render_fps) and opts.draw:
            app.draw(pygame.display.get_surface(), now)
            pygame.display.flip()
        if effects.quit or (opts.seconds is not None and now >= opts.seconds):
            return False
        clock.wait(app.session.render_fps)
    return True  # the clock ran out: the clip ended
