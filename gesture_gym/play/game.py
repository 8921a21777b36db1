"""The game window's app: global keys, then the scene stack over the session; fed by the driver.

`GameApp.on_frame(now, rgb, hand_frame)` and `GameApp.tick(now, events)` are called by the driver
(gesture_gym/play/driver.py): live on the wall clock, or headless on a video's clock. Base scenes: countdown
-> playing -> turn over -> ... -> results (names typed) -> scoreboard, and training. Overlays (paused,
stalled, help, calibrating, debug, toast) each say whether they hold the sim clock; it runs only while
the base scene steps the sim and no overlay holds it. Slow motion slows it, for every player alike.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pygame

from gesture_gym.control.gestures import COMMANDS, DOES, LABELS, HandsFree
from gesture_gym.errors import UserError
from gesture_gym.game import families
from gesture_gym.game.scoreboard import Scoreboard
from gesture_gym.play import events
from gesture_gym.play.inputs import Command, Inputs, Text
from gesture_gym.play.options import CALIBRATE_SECONDS, SLOWMO_STEPS, GameOptions
from gesture_gym.play.present import Presenter
from gesture_gym.play.report import lesson_context, report, save_results
from gesture_gym.play.scenes import SCENES
from gesture_gym.play.scenes.stack import SceneStack
from gesture_gym.play.session import Session
from gesture_gym.play.sounds import SoundCues
from gesture_gym.ui import panels, theme
from gesture_gym.ui.game_view import draw_game
from gesture_gym.ui.hands_free import RingView, draw_ring
from gesture_gym.ui.sound import Sounds
from gesture_gym.ui.text import NO_CAMERA_NOTE


class GameApp(SceneStack):
    """One window's game: the session, the scene stack, the inputs and the presenter."""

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
        self.base = SCENES["countdown"]()
        self.overlays = []
        self.quit = False
        self.fullscreen_request = False
        self.source_stalled = False  # the driver's word: the source says the camera stopped
        self.hands_free = HandsFree() if opts.gestures and has_camera else None
        self.ring: RingView | None = None  # a gesture being held, drawn over the camera picture

    # ---- turns --------------------------------------------------------------------------------

    def start(self, now: float) -> None:
        """Begin the match at loop time `now`."""
        self.session.now = now
        self.begin_turn(now)
        opts = self.session.opts
        if opts.hand.calibrate and self.session.has_camera:
            self.calibrate(now, opts.hand.calibrate)
        if opts.reaction:  # --reaction: the check first (once; its Enter starts the match)
            self.session.opts = replace(opts, reaction=False)
            self.session.close_turn()
            self.go("reaction", now)

    def begin_turn(self, now: float) -> None:
        self.session.new_turn(now)
        self.presenter.forget_images()
        if self.session.opts.countdown > 0:
            self.go("countdown", now, now + self.session.opts.countdown)
        else:
            self.start_playing(now)

    def start_playing(self, now: float) -> None:
        self.go("playing", now)
        self.sync_clock(now)
        self.session.turn.clock.t0 = self.session.sim.sim(now)
        self.session.emit(events.PLAY_STARTED, now)

    def end_turn(self, now: float) -> None:
        self.session.end_turn(now, lambda lane, i: self.presenter.lane_view(lane, live=False, key=i))
        self.save_pictures(self.session.match.results[-1].plan.round)
        self.go("turn_over", now, now + self.session.opts.banner_seconds)

    def save_pictures(self, r: int) -> None:
        """Round r's plots beside the results JSON (RESULTS-roundR.png, -phase.png, .json, .csv)."""
        from gesture_gym.play.pictures import save_round

        s = self.session
        if s.opts.results and r in s.round_plots:
            save_round(s, r, s.opts.results)

    def change_level(self, now: float, level: int | None = None) -> None:
        """L: play the agent ladder's next level (or `level`), from a new match."""
        from gesture_gym.game.ladder import cycle_level
        from gesture_gym.play.rated import matched_level

        s = self.session
        top = s.ladder_top
        if top is None or s.opponent is None:
            self.say(f"no agent ladder for {s.spec.name}", now)
            return
        if level is None and s.match.finished and (matched := matched_level(s)) is not None:
            level = matched.level  # after a match: the level predicted nearest an even match,
            s.opts = replace(s.opts, agent_delay_ms=matched.delay_ms)  # with its handicap
        s.agent_level = cycle_level(s.agent_level, top) if level is None else level
        self.new_match(now)
        late = f", seeing {s.opts.agent_delay_ms:.0f} ms late" if s.opts.agent_delay_ms else ""
        self.say(f"agent {s.level.label}{late}" if s.level else "the shipped agent", now, 4.0)

    def restart_round(self, now: float) -> None:
        """Play the current turn again from its start."""
        self.pop("paused")
        self.say("round restarted", now)
        self.begin_turn(now)

    def new_match(self, now: float) -> None:
        self.session.close_turn()
        self.session.setup(self.session.spec.name, keep_names=True)
        self.start(now)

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
            self.trainer.stop()
            self.base.run = None
            self.say("training stopped", now)

    def start_training(self, now: float) -> None:
        """T: train a fresh agent for this env in the background, then play against it."""
        if self.trainer is not None:
            self.say("already training", now)
            return
        if self.session.config.game_mode.from_files:
            self.say("a league plays the agents from their files: train with `gesture-gym train`", now)
            return
        from gesture_gym.play.training import TrainingRun

        s = self.session
        try:
            run = TrainingRun(s.spec.name, s.opts.train_budget, seed=s.config.seed)
        except UserError as exc:
            self.say(str(exc), now, 5.0)
            return
        s.close_turn()
        self.go("training", now, run)
        self.sync_clock(now)

    # ---- actions ------------------------------------------------------------------------------

    def say(self, message: str, now: float, seconds: float = 2.5) -> None:
        self.pop("toast")
        self.push(SCENES["toast"](message, now + seconds), now)
        self.session.note(now, f"say: {message}")

    @property
    def toast(self) -> tuple[str, float] | None:
        t = next((o for o in self.overlays if o.name == "toast"), None)
        return None if t is None else (t.message, t.end)

    def toggle_sound(self, now: float) -> None:
        """M: sound off or on (a word on screen either way, and why there is none if so)."""
        if self.sounds is None or not self.sounds.available:
            why = self.sounds.reason if self.sounds is not None else "sound is off in this run"
            self.say(f"no sound: {why}", now)
            return
        self.say("sound off (M)" if self.sounds.toggle_mute() else "sound on", now)

    def set_slowmo(self, now: float, rate: float) -> None:
        self.session.set_slowmo(now, rate)
        self.say(f"slow motion {rate:g}x for everyone" if rate < 1 else "real time", now)

    def restart(self, now: float) -> None:
        """R: play the current round again from its start (or a new match from the results)."""
        self.command(Command.RESTART, now)

    def calibrate(self, now: float, seconds: float = CALIBRATE_SECONDS) -> None:
        """C: measure each player's neutral and range over the next few seconds of hand frames."""
        s = self.session
        if not s.has_camera or not s.humans:
            self.say("no camera: nothing to calibrate" if s.humans else "nobody plays: nothing to "
                     "calibrate", now)
            return
        if s.calibrating:
            s.cancel_calibration()
            self.pop("calibrating")
            self.say("calibration cancelled", now)
            return
        s.start_calibration(now, seconds)
        self.push(SCENES["calibrating"](s), now)

    # ---- input --------------------------------------------------------------------------------

    def on_frame(self, now: float, rgb: np.ndarray | None, hf, captured: float | None = None) -> None:
        """A tracked camera picture; `captured` is its capture time on the loop clock."""
        self.session.track(now, rgb, hf, now if captured is None else captured, self.stepping)
        if self.hands_free is not None and hf is not None:
            self._gesture(now, hf)

    def _gesture(self, now: float, hf) -> None:
        """Held gestures -> the commands keys give; while a round plays only a hand that does not steer."""
        s = self.session
        playing = self.phase == "playing" and not self.has("paused")
        steers = sum(h.hand is not None for h in s.humans)
        state = self.hands_free.update(now, [h.landmarks for h in hf.hands], playing, s.aspect, steers)
        hold = state.hold
        self.ring = None
        if hold.gesture is not None and state.palm is not None and hold.progress >= 0.1:
            label = f"{LABELS[hold.gesture]}: {DOES[COMMANDS[hold.gesture]]}"
            self.ring = RingView(*state.palm, hold.progress, label, hold.progress >= 1.0)
        if hold.fired:
            s.note(now, f"gesture: {hold.fired}")
            self.command(Command(hold.command), now)

    def handle(self, event: pygame.event.Event, now: float) -> None:
        """One pygame event."""
        cmd = self.inputs.feed(event)
        if cmd is not None:
            self.command(cmd, now)

    def command(self, cmd: Command | Text, now: float) -> None:
        """Global commands first, then the base scene's, then the game's own."""
        if cmd is Command.QUIT:
            self.quit = True
        elif cmd is Command.DEBUG:
            self.toggle("debug", now)
        elif cmd is Command.FULLSCREEN:
            self.fullscreen_request = True
        elif self.base.command(self, cmd, now):
            pass
        elif cmd is Command.HELP:
            self.toggle("help", now)
        elif cmd is Command.NEXT_ENV:
            self.switch_env(now)
        elif cmd is Command.SLOWMO:
            rate = self.session.sim.rate
            i = SLOWMO_STEPS.index(rate) if rate in SLOWMO_STEPS else -1
            self.set_slowmo(now, SLOWMO_STEPS[(i + 1) % len(SLOWMO_STEPS)])
        elif cmd is Command.TRAIN:
            self.start_training(now)
        elif cmd in (Command.SHARE_UP, Command.SHARE_DOWN) and self.session.config.game_mode.shares:
            s = self.session
            s.set_share(s.assist_share + (0.1 if cmd is Command.SHARE_UP else -0.1))
            self.say(f"your share: {s.assist_share:.0%}", now)
        elif cmd is Command.CALIBRATE:
            self.calibrate(now)
        elif cmd is Command.MUTE:
            self.toggle_sound(now)
        elif cmd is Command.LEVEL:
            self.change_level(now)
        elif cmd is Command.VALUE:
            if self.session.value_map() is None:
                self.say("the value map is Pendulum's (an agent with a critic)", now)
            else:
                self.toggle("value", now)
        elif cmd is Command.CANCEL:
            self.cancel(now)
        elif cmd is Command.REACTION:
            self.session.close_turn()
            self.go("reaction", now)
        elif cmd is Command.RESTART:
            self.restart_round(now)

    def cancel(self, now: float) -> None:
        """A held fist: stop calibrating, else close the help, else resume a paused round."""
        if self.session.calibrating:
            self.calibrate(now)  # a second C cancels
        elif self.has("help"):
            self.toggle("help", now)
        elif self.has("paused"):
            self.toggle("paused", now)

    # ---- the clock ----------------------------------------------------------------------------

    def tick(self, now: float, events: list | tuple = ()) -> None:
        """Handle events, then move the scenes and the simulation on to loop time `now`."""
        s = self.session
        s.now = now
        for event in events:
            self.handle(event, now)
        s.steer(now, self.inputs.steering([h.id for h in s.humans]), self.stepping)
        stalled = s.camera_stalled(now, self.source_stalled)
        if stalled != self.has("stalled"):
            self.toggle("stalled", now)
            s.note(now, "stalled" if stalled else "camera back")
        for overlay in list(self.overlays):
            overlay.update(self, now)
        self.sync_clock(now)
        self.base.update(self, now)

    def draw(self, surf: pygame.Surface, now: float) -> None:
        """The game screen, then the base scene and the overlays in their layers."""
        m = self.session.metrics
        m.draws.append(now)
        m.draws_total += 1
        lay = draw_game(surf, self.presenter.frame())
        for scene in sorted([self.base, *self.overlays], key=lambda sc: sc.layer):
            scene.draw(self, surf, lay, now)
        camera = self.session.camera
        if self.ring is not None and camera is not None:
            picture = panels.fit((camera.shape[1], camera.shape[0]), lay.camera)
            draw_ring(surf, picture, self.ring, lay.unit)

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
