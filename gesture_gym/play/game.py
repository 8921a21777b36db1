"""The game window's app: global keys, then the scene stack over the session; fed by the driver.

The driver (gesture_gym/play/driver.py) calls `GameApp.tick(now, events, frame, source)` once a loop,
live on the wall clock or headless on a video's clock, and carries out the `Effects` it returns.
Base scenes: countdown -> playing -> turn over -> ... -> results (names typed) -> scoreboard, and
training. Overlays (paused, stalled, help, calibrating, debug, toast) each say whether they hold the
sim clock; it runs only while the base scene steps the sim and no overlay holds it. Slow motion
slows it, for every player alike.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import replace

import pygame

from gesture_gym.game import families
from gesture_gym.game.scoreboard import Scoreboard
from gesture_gym.play.agent_choice import AgentChoice
from gesture_gym.play.gesturing import GestureCommands
from gesture_gym.play.inputs import Command, Inputs, Text
from gesture_gym.play.machine import SourceWatch
from gesture_gym.play.options import CALIBRATE_SECONDS, GameOptions
from gesture_gym.play.own_commands import OwnCommands
from gesture_gym.play.pictures import save_kept_round
from gesture_gym.play.present import Presenter
from gesture_gym.play.report import lesson_context, report, save_results
from gesture_gym.play.scenes.base import Go, Pop, Push, Say, Transition
from gesture_gym.play.scenes.overlays import Calibrating
from gesture_gym.play.scenes.reaction import Reaction
from gesture_gym.play.scenes.round import Countdown, Playing, TurnOver
from gesture_gym.play.scenes.stack import SceneStack
from gesture_gym.play.scenes.training import train_fresh
from gesture_gym.play.session import Session
from gesture_gym.play.sounds import SoundCues
from gesture_gym.play.ticks import Effects, SourceState, Tracked
from gesture_gym.ui import panels, theme
from gesture_gym.ui.game_view import draw_game
from gesture_gym.ui.hands_free import draw_ring
from gesture_gym.ui.sound import Sounds
from gesture_gym.ui.text import NO_CAMERA_NOTE

QUIET = SourceState()  # no word from a source (tests, keys only)


class GameApp:
    """One window's game: the session, the scene stack, the inputs and the presenter.

    Its verbs that move the game to another scene (`begin_turn`, `end_turn`, `new_match`, ...) return
    the transition; what the app itself starts, it applies at once (`apply`)."""

    def __init__(self, opts: GameOptions, has_camera: bool, aspect: float = 16 / 9,
                 scoreboard: Scoreboard | None = None, camera_note: str = NO_CAMERA_NOTE,
                 render: bool = True, sounds: Sounds | None = None) -> None:
        theme.set_type_scale(theme.CLASSROOM_SCALE if opts.classroom else 1.0)  # one window at a time
        self.session = Session(opts, has_camera, aspect, scoreboard, render)
        self.sounds = sounds  # None: a game with no sound at all (tests, benchmarks)
        if sounds is not None:
            self.session.listeners.append(SoundCues(sounds))
        self.inputs = Inputs()
        self.presenter = Presenter(self.session, camera_note)
        self.stack = SceneStack(self.session, self.presenter, Countdown())
        self._quit = self._fullscreen = False  # asked for since the last tick's effects
        self.source = QUIET  # the source's state at the last tick (the tracking-slow notice reads it)
        self.watch = SourceWatch(self.session.note)
        self.trainings: list = []  # each T's TrainingRun (the results' machine record)
        self.hands_free = GestureCommands() if opts.gestures and has_camera else None  # --gestures
        self.agents = AgentChoice(self)  # L and E: which agent plays, how late it sees
        self.own = OwnCommands(self)  # what each of the game's own commands does

    # ---- the stack ----------------------------------------------------------------------------

    @property
    def base(self):
        return self.stack.base

    @property
    def phase(self) -> str:
        return self.stack.phase

    def has(self, name: str) -> bool:
        return self.stack.has(name)

    def holds(self, what: str = "clock") -> bool:
        return self.stack.holds(what)

    def apply(self, change: Transition, now: float) -> None:
        self.stack.apply(change, self, now)

    def toggle(self, name: str, now: float) -> bool:
        return self.stack.toggle(name, self, now)

    def sync_clock(self, now: float) -> None:
        self.session.set_clock(now, self.stack.clock_runs())

    @property
    def stepping(self) -> bool:
        """Whether hand decisions step the turn now (else they are held for when it runs)."""
        return self.base.steps_sim and self.session.sim.running

    @property
    def trainer(self):
        return getattr(self.base, "run", None)

    # ---- turns --------------------------------------------------------------------------------

    def start(self, now: float) -> None:
        """Begin the match at loop time `now`."""
        self.apply(self.opening(now), now)

    def opening(self, now: float) -> Transition:
        """A match's first turn (and the calibration --calibrate asks for)."""
        self.session.now = now
        first = self.begin_turn(now)
        opts = self.session.opts
        if opts.hand.calibrate and self.session.has_camera:
            changes = (first, self.calibrate(now, opts.hand.calibrate))
        else:
            changes = (first,)
        if opts.reaction:  # --reaction: the check first (once; its Enter starts the match)
            self.session.opts = replace(opts, reaction=False)
            changes = (*changes, Go(Reaction()))  # entering it closes the turn just begun
        return changes

    def begin_turn(self, now: float) -> Transition:
        turn = self.session.new_turn(now)
        self.presenter.new_turn(turn.plan.turn)
        if self.session.opts.countdown > 0:
            return Go(Countdown(now + self.session.opts.countdown))
        return Go(Playing())

    def end_turn(self, now: float) -> Transition:
        self.presenter.keep_lanes(self.session.turn.lanes)
        self.session.end_turn(now)
        save_kept_round(self.session, self.session.match.results[-1].plan.round)
        return Go(TurnOver(now + self.session.opts.banner_seconds))

    def restart_round(self, now: float) -> Transition:
        """Play the current turn again from its start."""
        self.say("round restarted", now)
        return Pop("paused"), self.begin_turn(now)

    def new_match(self, now: float) -> Transition:
        self.session.close_turn()
        self.session.setup(self.session.spec.name, keep_names=True)
        return self.opening(now)

    def next_student(self, now: float) -> Transition:
        """N: keep a finished match's scores, then a new match with the same settings, the next
        student's name typed first (over the day's leaderboard)."""
        from gesture_gym.play.scenes.next_student import NextStudent

        self.cancel_training(now)
        if self.session.match.finished:
            save_results(self.session, now)
        self.session.close_turn()
        self.session.setup(self.session.spec.name, keep_names=True)
        return Pop("paused"), Go(NextStudent())

    def change_env(self, name: str, now: float) -> None:
        self.cancel_training(now)
        self.session.close_turn()
        self.session.setup(name)
        self.say(f"now playing {name}", now)
        self.start(now)

    def switch_env(self, now: float) -> None:
        if self.session.config.game_mode.from_files:
            self.say("a league stays on the env its agents were given for", now)
            return
        names = families.tab_envs()
        i = names.index(self.session.spec.name) if self.session.spec.name in names else -1
        self.change_env(names[(i + 1) % len(names)], now)

    def cancel_training(self, now: float) -> None:
        if self.trainer is not None:
            self.base.stop()
            self.say("training stopped", now)

    def start_training(self, now: float) -> None:
        """T: train a fresh agent for this env in the background, then play against it."""
        change = train_fresh(self, now)
        if isinstance(change, Go):
            self.trainings.append(change.scene.run)
        self.apply(change, now)

    # ---- actions ------------------------------------------------------------------------------

    def say(self, message: str, now: float, seconds: float = 2.5) -> None:
        """A passing message at the bottom of the screen (and in the log)."""
        self.apply(Say(message, seconds), now)

    @property
    def toast(self) -> tuple[str, float] | None:
        t = self.stack.find("toast")
        return None if t is None else (t.message, t.end)

    def set_slowmo(self, now: float, rate: float) -> None:
        self.session.set_slowmo(now, rate)
        self.say(f"slow motion {rate:g}x for everyone" if rate < 1 else "real time", now)

    def calibrate(self, now: float, seconds: float = CALIBRATE_SECONDS) -> Transition:
        """C: measure each player's neutral and range over the next few seconds of hand frames (a
        second C cancels)."""
        s = self.session
        if not s.has_camera or not s.humans:
            self.say("no camera: nothing to calibrate" if s.humans else "nobody plays: nothing to "
                     "calibrate", now)
            return None
        if s.calibration.active:
            s.calibration.cancel()
            self.apply(Pop("calibrating"), now)
            self.say("calibration cancelled", now)
            return None
        return Push(Calibrating(s, seconds))

    # ---- input --------------------------------------------------------------------------------

    def _frame(self, now: float, frame: Tracked) -> None:
        """A tracked camera picture (its capture time and latency measured by the driver)."""
        hf = frame.hands
        self.session.track(now, frame.rgb, hf, frame.captured, self.stepping)
        if frame.latency_ms is not None:
            self.session.metrics.latency(frame.captured, frame.latency_ms)
        if self.hands_free is not None and hf is not None:
            s = self.session
            playing = self.phase == "playing" and not self.has("paused")
            steers = sum(h.hand is not None for h in s.humans)
            if (fired := self.hands_free.feed(now, hf, playing, s.aspect, steers)) is not None:
                s.note(now, f"gesture: {fired[0]}")
                self.command(fired[1], now)

    def handle(self, event: pygame.event.Event, now: float) -> None:
        """One pygame event."""
        cmd = self.inputs.feed(event)
        if cmd is not None:
            self.command(cmd, now)

    def command(self, cmd: Command | Text, now: float) -> None:
        """Global commands first, then the base scene's, then the game's own."""
        if cmd is Command.QUIT:
            self._quit = True
        elif cmd is Command.DEBUG:
            self.toggle("debug", now)
        elif cmd is Command.FULLSCREEN:
            self._fullscreen = True
        elif (used := self.base.command(self, cmd, now)) is not False:
            self.apply(used, now)
        elif isinstance(cmd, Command) and (own := self.own.get(cmd)) is not None:
            self.apply(own(now), now)

    def cancel(self, now: float) -> None:
        """A held fist: stop calibrating, else close the help, else resume a paused round."""
        if self.session.calibration.active:
            self.calibrate(now)  # a second C cancels
        elif self.has("help"):
            self.toggle("help", now)
        elif self.has("paused"):
            self.toggle("paused", now)

    # ---- the clock ----------------------------------------------------------------------------

    def tick(self, now: float, events: Iterable = (), frame: Tracked | None = None,
             source: SourceState = QUIET, width: int | None = None) -> Effects:
        """One loop at loop time `now`: a newly tracked `frame` if one came, then the `events`, then
        the scenes and the simulation move on; returns what the driver is to do."""
        s = self.session
        if frame is not None:
            self._frame(now, frame)
        if width is not None:
            self.inputs.width = width
        s.now = now
        for event in events:
            self.handle(event, now)
        s.steer(now, self.inputs.steering([h.id for h in s.humans]), self.stepping)
        if not (s.has_camera and self.base.tracks):  # nothing to say of a camera nobody uses now
            source = SourceState(arrivals=True)
        self.source = source
        self.apply(self.watch.changes(now, s.camera_stalled(now, source), source, self.has), now)
        for overlay in list(self.stack.overlays):
            self.apply(overlay.update(self, now), now)
        self.sync_clock(now)
        self.apply(self.base.update(self, now), now)
        effects = Effects(self._quit, self._fullscreen, self.base.wants_text, self.base.draw_fps,
                          self.base.tracks, self.has("stalled"), self.has("tracking_slow"),
                          s.camera is not None or not s.has_camera)
        self._quit = self._fullscreen = False
        return effects

    def draw(self, surf: pygame.Surface, now: float, picture: bool = True) -> None:
        """The game screen, then the base scene and the overlays in their layers; `picture=False`: the
        screen as kept under landmarks-only (no camera picture, the skeleton on black; not counted)."""
        frame = self.presenter.frame()
        if picture:
            m = self.session.metrics
            m.draws.append(now)
            m.draws_total += 1
        else:
            frame = replace(frame, camera=panels.no_picture(frame.camera))
        lay = draw_game(surf, frame)
        self.presenter.drawn_at(lay)
        for scene in self.stack.layers():
            scene.draw(self, surf, lay, now)
        camera = self.session.camera
        ring = self.hands_free.ring if self.hands_free is not None else None
        if ring is not None and camera is not None:
            picture = panels.fit((camera.shape[1], camera.shape[0]), lay.camera)
            draw_ring(surf, picture, ring, lay.unit)

    # ---- the end ------------------------------------------------------------------------------

    def finish(self, now: float) -> None:
        """Quitting: keep the scores of a finished match under the names typed so far."""
        if self.phase in ("results", "scoreboard"):
            save_results(self.session, now)
        if self.session.turn is not None:
            self.session.turn.close()  # kept: the report holds a turn cut short
        if self.session.kept_play is not None:
            self.session.kept_play.write()
        if self.session.kept_marks is not None:
            self.session.kept_marks.write()
        if self.trainer is not None:
            self.trainer.stop()

    def report(self) -> dict:
        return report(self.session, self.phase == "playing")

    def lesson_context(self) -> dict:
        return lesson_context(self.session, self.phase == "playing")
