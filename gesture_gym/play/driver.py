"""The game window's driver: one loop, `run(app, clock)`, on a wall clock or a video's clock.

Live (WallClock), capture runs on the source's own thread and tracking on a worker thread on the
newest frame only; the loop wakes for each tracked frame, steps the envs at their physical rate on
the wall clock and redraws at the env's render rate (30 to 60 fps). Headless from a clip
(`--headless --video FILE`, VideoClock), the same app runs on the clip's own clock, so it gives the
same per-step actions and scores as `gesture-gym replay` on that clip and seed. Only this module
reads the wall clock, polls pygame's events and asks for the display surface."""

from __future__ import annotations

import contextlib
import os
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from typing import TYPE_CHECKING

from gesture_gym import atomic
from gesture_gym.errors import UserError
from gesture_gym.play.options import GameOptions
from gesture_gym.play.script import Script
from gesture_gym.play.ticks import Tracked

if TYPE_CHECKING:  # the heavy parts (torch, MediaPipe) load behind the loading screen
    from gesture_gym.game.scoreboard import Scoreboard
    from gesture_gym.play.clocks import VideoClock, WallClock
    from gesture_gym.play.game import GameApp
    from gesture_gym.play.machine import MachineLog
    from gesture_gym.vision.frames import FrameSource
    from gesture_gym.vision.tracker import HandTracker

HAND_MODEL, GAME_PARTS = "the hand model", "the envs and the agent"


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
    landmarks_only: bool = False  # the screenshot keeps no camera picture (the skeleton on black)
    results: str | None = None  # write what happened (settings, per-step records, outcome) as JSON
    scoreboard: str | None = None  # the scoreboard file (default: in the per-user data folder)
    press: tuple[str, ...] = ()  # scripted keys: "h@2", "right@1-3" (held), "type:Ada@9"
    draw: bool = True
    mute: bool = False  # start with the sounds off (M toggles them)
    launched: float | None = None  # time.monotonic() at the command's start (default: run_live's)


def _open_source(opts: LiveOptions) -> tuple[FrameSource | None, str]:
    """The clip or camera, or (None, why) when camera 0 does not open: then the keys and mouse drive.

    A camera asked for by number (--camera N) that does not open is an error, not a fallback.
    """
    from gesture_gym.vision.camera import open_source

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
             hook: Callable[[GameApp, float], None] | None = None,
             tracker: HandTracker | None = None) -> dict:
    """Open the window (or a headless one) at once, load with a loading screen, then play until Esc,
    `opts.seconds` or the clip's end.

    Returns the game's report. `source` replaces the camera or clip and `tracker` the hand tracker
    (tests, benchmarks); `hook(app, now)` runs before every tick.
    """
    launched = opts.launched if opts.launched is not None else time.monotonic()
    if opts.headless:
        os.environ["SDL_VIDEODRIVER"] = "dummy"
        os.environ.setdefault("SDL_AUDIODRIVER", "dummy")  # nobody listens: skip the sound device
    os.environ.setdefault("PYGAME_HIDE_SUPPORT_PROMPT", "1")
    import pygame

    from gesture_gym.play.loading import Loading
    from gesture_gym.quiet import quiet_native

    with quiet_native():  # with no sound card, SDL's audio prints its complaints on stderr
        pygame.init()
    why = ""
    try:
        _set_icon(pygame)
        _open_window(pygame, opts)
        pygame.display.set_caption("gesture-gym")
        camera = "the clip" if opts.video is not None else "the camera"
        loading = Loading([camera, HAND_MODEL, GAME_PARTS], "the game starts when these are ready")
        loading.show()
        with loading.step(camera):
            if source is None:
                source, why = _open_source(opts)
                if why:
                    sys.stderr.write(f"gesture-gym play: {why.split(':')[0]}: steer with the arrow keys or "
                                     "the mouse\n")
        clock, game_opts = _clock_and_options(opts, source)
        with loading.step(HAND_MODEL):
            tracker = _tracker(opts, game_opts, source, tracker, warm=clock == "wall")
        with loading.step(GAME_PARTS):
            app, scoreboard = _game(opts, game_opts, source, why)
        return _play(app, scoreboard, opts, clock, source, tracker, hook, launched, loading)
    finally:
        if source is not None:
            source.close()
        if tracker is not None:
            tracker.close()
        pygame.quit()


def _clock_and_options(opts: LiveOptions, source: FrameSource | None) -> tuple[str, GameOptions]:
    """Which clock runs the game, and the game's options for it (a clip's rounds fitted to the clip)."""
    from gesture_gym.play.fit import fit_to_clip
    from gesture_gym.vision.frames import ImageSource, VideoSource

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
    return clock, game_opts


def _tracker(opts: LiveOptions, game_opts: GameOptions, source: FrameSource | None,
             tracker: HandTracker | None, warm: bool) -> HandTracker | None:
    """The hand tracker for `source` (None without one); `warm`: its first, slow inference is done
    now, on a blank picture, not on the first frame a player sees."""
    if source is None:
        return tracker
    if tracker is None:
        from gesture_gym.vision.model import load_model
        from gesture_gym.vision.tracker import HandTracker

        # a second hand is looked for when two play, or to make gestures while one steers
        two = game_opts.match.players == 2 or game_opts.gestures
        tracker = HandTracker(load_model(opts.model), num_hands=2 if two else 1)
    if warm:
        import numpy as np

        from gesture_gym.vision.frames import Frame

        tracker.track(Frame(np.zeros((source.height, source.width, 3), np.uint8), 0.0, -1))
    return tracker


def _game(opts: LiveOptions, game_opts: GameOptions, source: FrameSource | None,
          why: str) -> tuple[GameApp, Scoreboard]:
    """The game: its envs and agent (the session), the scoreboard, the sounds."""
    from gesture_gym.game.scoreboard import Scoreboard
    from gesture_gym.play.game import GameApp
    from gesture_gym.ui.sound import Sounds
    from gesture_gym.ui.text import NO_CAMERA_NOTE

    sounds = Sounds(muted=opts.mute)
    scoreboard = Scoreboard(opts.scoreboard)
    note = NO_CAMERA_NOTE
    if why:  # say which camera did not open, then how to steer
        note = "\n".join([why.split(":")[0], *NO_CAMERA_NOTE.split("\n")[1:]])
    aspect = source.width / source.height if source is not None else 16 / 9
    try:
        return GameApp(game_opts, source is not None, aspect, scoreboard, camera_note=note,
                       sounds=sounds), scoreboard
    except BaseException:
        scoreboard.close()
        raise


def _play(app: GameApp, scoreboard: Scoreboard, opts: LiveOptions, clock: str, source, tracker, hook,
          launched: float, loading) -> dict:
    """Run the loop, then keep what the run leaves: the screenshot, the report (with what happened
    to the machine, on the wall clock)."""
    import pygame

    from gesture_gym.play.clocks import VideoClock, WallClock
    from gesture_gym.play.machine import MachineLog

    ticking = VideoClock(source, tracker) if clock == "video" else WallClock(source, tracker)
    machine = MachineLog()
    try:
        ran_out = run(app, ticking, Script(opts.press), opts, hook, machine)
    finally:
        ticking.close()
        app.finish(app.session.now)
        scoreboard.close()
    if opts.screenshot:
        if opts.landmarks_only:
            app.draw(pygame.display.get_surface(), app.session.now, picture=False)
        with atomic.atomic_path(opts.screenshot) as tmp:
            pygame.image.save(pygame.display.get_surface(), str(tmp))
            atomic.check_image(tmp, opts.screenshot)
    report = app.report()
    report["clock"] = clock
    report["source"] = getattr(source, "name", None)
    if "partial" in report:
        report["partial"]["why"] = "the clip ended" if ran_out and clock == "video" else "stopped"
    if clock == "wall":  # a clip's clock is the clip's: these are the machine's, so live only
        shown = None if loading.shown_at is None else loading.shown_at - launched
        report["machine"] = machine.report(ticking.t0 - launched, shown,
                                           [run.record() for run in app.trainings],
                                           list(zip(loading.labels, loading.took, strict=True)),
                                           app.session.metrics.all_latency_ms)
    if opts.results:
        atomic.write_json(opts.results, report)
    report["lesson"] = app.lesson_context()  # for the day's report, not the results file
    return report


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


def run(app: GameApp, clock: VideoClock | WallClock, script: Script, opts: LiveOptions,
        hook: Callable[[GameApp, float], None] | None = None, machine: MachineLog | None = None) -> bool:
    """The one loop: times and tracked frames from `clock`, events from pygame, the screen drawn; the
    app's effects (quit, fullscreen, text input, the redraw rate, tracking on or off) carried out, and
    what the machine did kept in `machine`.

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
        source = clock.state()
        effects = app.tick(now, pygame.event.get(), tracked, source,
                           surf.get_width() if surf is not None else 1280)
        if effects.text_input != text_on:  # letters type a name on the results screen
            text_on = effects.text_input
            (pygame.key.start_text_input if text_on else pygame.key.stop_text_input)()
        if effects.fullscreen:
            _toggle_fullscreen(pygame, windowed)
        clock.track(effects.track)
        if app.sounds is not None:
            app.sounds.rest(not effects.track)  # nobody steers (T trains): nothing sounds either
        fps = effects.draw_fps or app.session.render_fps
        drew = clock.draw_due(now, fps) and opts.draw
        if drew:
            app.draw(pygame.display.get_surface(), now)
            pygame.display.flip()
        if machine is not None:
            machine.loop(now, effects, source, drew, app.session.metrics)
        if effects.quit or (opts.seconds is not None and now >= opts.seconds):
            return False
        clock.wait(fps, idle=not effects.track)
    return True  # the clock ran out: the clip ended
