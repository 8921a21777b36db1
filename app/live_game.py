"""The game as a state machine fed by a clock: hand frames in, pygame events in, screens out.

`Game.on_frame(t, rgb, hand_frame)` and `Game.tick(t)` are called by a driver (app/live.py): live on
the wall clock, or headless on a video's clock. Phases: countdown -> playing -> turn over -> ... ->
results (names typed) -> scoreboard. Pausing, a stalled camera, calibrating and the help screen
stop the simulated clock; slow motion slows it, for every player alike.
"""

from __future__ import annotations

import math
import time
from collections import deque
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np
import pygame

from app import envs
from app.control.calibration import Calibration
from app.control.mapper import MapperConfig
from app.errors import UserError
from app.game.controllers import Decision, HandController, KeyController
from app.game.match import AGENT, HUMANS, MODE_HELP, Match, MatchConfig, Turn, needs_agent
from app.game.opponents import Opponent, load_opponent
from app.game.scoreboard import Entry, Scoreboard, clean_name
from app.game.scoring import Score, kind_of
from app.game.timeline import SimClock
from app.ui import screens, theme
from app.ui.game_view import PLAYER2, TEAM, GameFrame, GaugeView, LaneView, draw_game, learning_curve

GAME_ENVS = ("pendulum", "cartpole", "pendulum-gentle", "cartpole-gentle")  # what Tab cycles
SLOWMO_STEPS = (1.0, 0.75, 0.5, 0.25)
STALL_AFTER = 0.6  # seconds without a new camera picture before the round pauses
CALIBRATE_SECONDS = 3.0
CALIBRATE_TIMEOUT = 8.0  # with the default seconds: how long to wait for a hand to calibrate from
COLOURS = {"p1": theme.HUMAN, "p2": PLAYER2, AGENT: theme.AGENT, "team": TEAM}
NO_CAMERA_NOTE = "No camera found\nSteer with the arrow keys\nor hold the mouse button\nand move left / right"
PRESET_NOTES = {
    "cartpole-gentle": "gentle physics: pole 3 m, g 4.9, track 7.2 m, falls at 24 deg",
    "pendulum-gentle": "gentle physics: g 4.0 instead of 9.81",
}
KEYS_P1 = {pygame.K_LEFT: -1, pygame.K_RIGHT: 1, pygame.K_a: -1, pygame.K_d: 1}
KEYS_2P = {"p1": {pygame.K_a: -1, pygame.K_d: 1}, "p2": {pygame.K_LEFT: -1, pygame.K_RIGHT: 1}}


@dataclass
class GameOptions:
    """What the game needs from the command line (the driver handles sources and windows)."""

    env: str = "pendulum"
    mode: str = "versus"
    rounds: int = 3
    players: int = 1
    seed: int = 0
    round_seconds: float | None = None
    slowmo: float = 1.0
    assist_share: float = 0.5
    max_rate: float | None = None
    mapping: str | None = None
    mapper: MapperConfig | None = None  # dead zone, gain, neutral and span, filter (None: defaults)
    calibrate: float | None = None  # seconds of hand frames to calibrate from when the match starts
    policy: str | None = None
    countdown: float = 3.0
    names: tuple[str, ...] = ()
    train_episodes: int = 60
    banner_seconds: float = 3.0  # how long a round's result shows before the next countdown


@dataclass
class Human:
    """A person at the table: their hand controller, their keys, and what drives now."""

    id: str
    hand: HandController | None
    keys: KeyController
    source: str = "KEYS"  # HAND | KEYS | MOUSE
    decision: Decision | None = None
    calibrator: Any = None
    calibrated: str = ""


@dataclass
class Metrics:
    """Measured while running, shown by F3: draw fps, tracking fps, capture-to-action latency."""

    draws: deque = field(default_factory=lambda: deque(maxlen=120))
    frames: deque = field(default_factory=lambda: deque(maxlen=120))
    latency_ms: deque = field(default_factory=lambda: deque(maxlen=300))
    all_latency_ms: list = field(default_factory=list)
    all_captured: list = field(default_factory=list)  # each frame's capture time (loop clock)
    steps: deque = field(default_factory=lambda: deque(maxlen=400))
    frames_total: int = 0
    draws_total: int = 0

    @staticmethod
    def rate(times: deque) -> float:
        if len(times) < 2 or times[-1] <= times[0]:
            return 0.0
        return (len(times) - 1) / (times[-1] - times[0])


class Game:
    """One window's game: a match of the chosen mode, its players, screens and keys."""

    def __init__(self, opts: GameOptions, has_camera: bool, aspect: float = 16 / 9,
                 scoreboard: Scoreboard | None = None, camera_note: str = NO_CAMERA_NOTE,
                 render: bool = True) -> None:
        self.opts = opts
        self.has_camera = has_camera
        self.aspect = aspect
        self.scoreboard = scoreboard
        self.camera_note = camera_note
        self.render_mode = "rgb_array" if render else None
        self.sim = SimClock(opts.slowmo)
        self.sim.pause(0.0)
        self.metrics = Metrics()
        self.log: list[tuple[float, str]] = []  # (loop time, what happened): for tests and --results
        self.turns_played: list[dict] = []
        self.held: set[int] = set()
        self.mouse_down = False
        self.mouse_x = 0.5
        self.paused = self.stalled = self.help = self.debug = False
        self.source_stalled = False
        self.quit = False
        self.fullscreen_request = False
        self.toast: tuple[str, float] | None = None
        self.camera: np.ndarray | None = None
        self.hands: tuple = ()
        self.hand_state = "lost"
        self.last_frame_at: float | None = None
        self.now = 0.0
        self.trainer: Any = None
        self.trained: Opponent | None = None
        self.wall0: float | None = None  # the loop clock's origin on time.monotonic(), when live
        self._env_cache: dict[int, tuple[int, Any]] = {}
        self._setup(opts.env)

    # ---- setting up ---------------------------------------------------------------------------

    def _setup(self, env_name: str) -> None:
        opts = self.opts
        self.spec = envs.get_spec(env_name)
        names = {h: clean_name(n, f"Player {i + 1}") for i, (h, n) in enumerate(zip(HUMANS, opts.names,
                                                                                   strict=False))}
        self.config = MatchConfig(env_name, opts.mode, opts.rounds, opts.seed, opts.players,
                                  opts.round_seconds, self.sim.rate, opts.assist_share, opts.max_rate)
        self.match = Match(self.config, names)
        self.opponent: Opponent | None = None
        if self.trained is not None and self.trained.trained_env == env_name:
            self.opponent = self.trained  # the agent trained in this window, until the env changes
        elif needs_agent(opts.mode):
            policy = opts.policy if env_name == opts.env else None
            self.opponent = load_opponent(env_name, policy)
        probe = envs.make(env_name)
        space = probe.action_space
        probe.close()
        people = HUMANS[: opts.players] if opts.mode != "watch" else ()  # watch: nobody plays
        self.humans = [self._human(h, space) for h in people]
        self.snapshots: dict[str, LaneView] = {}
        self.results_saved = False
        self.naming: list[str] = []
        self.typed = ""
        self.board_highlight: set[int] = set()
        self.turn: Turn | None = None
        self.phase = "countdown"
        self.phase_end = 0.0

    def _human(self, hid: str, space) -> Human:
        hand = None
        if self.has_camera:
            mapping = self.opts.mapping or self.spec.default_mapping
            # the rate limit is the Turn's, one for all
            config = replace(self.opts.mapper or MapperConfig(), mapping=mapping)
            if self.opts.players == 2 and mapping == "position":
                centre = 0.25 if hid == "p1" else 0.75  # each player's own half of the picture
                config = replace(config, calibration=Calibration(centre, 0.125))
            hand = HandController(self.spec, space, mapping, config, aspect=self.aspect)
        return Human(hid, hand, KeyController(self.spec, space), "HAND" if hand else "KEYS")

    def start(self, now: float) -> None:
        """Begin the match at loop time `now`."""
        self.now = now
        self._begin_turn(now)
        if self.opts.calibrate and self.has_camera:
            self.calibrate(now, self.opts.calibrate)

    def _agent_act(self):
        return self.opponent.act if self.opponent is not None else None

    def _begin_turn(self, now: float) -> None:
        if self.turn is not None:
            self.turn.close()
        plan = self.match.plan
        if plan.turn == 1:
            self.snapshots = {}
        self.turn = self.match.start(self._agent_act(), self.sim.sim(now), self.render_mode)
        self._env_cache.clear()
        for h in self.humans:
            if h.decision is not None:
                self.turn.use(h.id, h.decision)
        if self.opts.countdown > 0:
            self._set_phase("countdown", now, now + self.opts.countdown)
        else:
            self._start_playing(now)

    def _start_playing(self, now: float) -> None:
        self._set_phase("playing", now)
        self._sync_clock(now)
        self.turn.clock.t0 = self.sim.sim(now)

    def _set_phase(self, phase: str, now: float, end: float = 0.0) -> None:
        self.phase, self.phase_end = phase, end
        self.log.append((round(now, 6), phase))

    # ---- input ---------------------------------------------------------------------------------

    def on_frame(self, now: float, rgb: np.ndarray | None, hf, captured: float | None = None) -> None:
        """A tracked camera picture; `captured` is its capture time on the loop clock."""
        captured = now if captured is None else captured
        self.now = now
        self.camera = rgb
        self.hands = tuple(h.landmarks for h in hf.hands)
        self.last_frame_at = now
        self.metrics.frames.append(now)
        self.metrics.frames_total += 1
        sim_t = self.sim.sim(captured)
        driving: dict[str, Decision] = {}
        for i, h in enumerate(self.humans):
            if h.hand is None:
                continue
            lm = self._hand_of(hf, i)
            if h.calibrator is not None and lm is not None:
                h.calibrator.add(captured, h.hand.mapper.feature(lm))
            d = h.hand.decide(captured, lm)  # filters and grace in real seconds, slow motion or not
            if i == 0:
                self.hand_state = d.state
            if h.source == "HAND":
                h.decision = driving[h.id] = d
        self._drive_all(sim_t, driving)
        if self.wall0 is not None:  # live: how long since the camera took the picture
            lat = (time.monotonic() - self.wall0 - captured) * 1000
            self.metrics.latency_ms.append(lat)
            self.metrics.all_latency_ms.append(lat)
            self.metrics.all_captured.append(captured)

    def _hand_of(self, hf, index: int) -> np.ndarray | None:
        """Player `index`'s hand: the only one with one player; with two, the best hand in their half."""
        if not hf.hands:
            return None
        if self.opts.players == 1:
            return hf.hands[0].landmarks
        side = [h for h in hf.hands if (float(h.landmarks[0, 0]) < 0.5) == (index == 0)]
        return max(side, key=lambda h: h.score).landmarks if side else None

    def _drive_all(self, sim_t: float, decisions: dict[str, Decision]) -> None:
        """Hand the decisions to the turn: stepping up to sim_t while playing, else held for later."""
        if self.turn is None or not decisions:
            return
        if self.phase == "playing" and self.sim.running:
            self.turn.observe_all(sim_t, decisions)
        else:
            for player, d in decisions.items():
                self.turn.use(player, d)

    def handle(self, event: pygame.event.Event, now: float) -> None:
        """One pygame event."""
        if event.type == pygame.QUIT:
            self.quit = True
        elif event.type == pygame.KEYDOWN:
            self.held.add(event.key)
            self._key(event.key, now)
        elif event.type == pygame.KEYUP:
            self.held.discard(event.key)
        elif event.type == pygame.TEXTINPUT and self.naming:
            self.typed = (self.typed + event.text)[:24]
        elif event.type == pygame.MOUSEBUTTONDOWN and event.button == 1:
            self.mouse_down = True
            self._mouse(event.pos)
        elif event.type == pygame.MOUSEBUTTONUP and event.button == 1:
            self.mouse_down = False
        elif event.type == pygame.MOUSEMOTION:
            self._mouse(event.pos)

    def _mouse(self, pos) -> None:
        surf = pygame.display.get_surface()
        width = surf.get_width() if surf is not None else 1280
        self.mouse_x = float(np.clip(pos[0] / max(1, width), 0.0, 1.0))

    def _key(self, key: int, now: float) -> None:
        if key == pygame.K_ESCAPE:
            self.quit = True
        elif key == pygame.K_F3:
            self.debug = not self.debug
        elif key == pygame.K_F11:
            self.fullscreen_request = True
        elif self.naming:  # letters type the name (TEXTINPUT), so they are no commands here
            self._name_key(key, now)
        elif key == pygame.K_h:
            self.help = not self.help
        elif key == pygame.K_TAB:
            self.switch_env(now)
        elif key == pygame.K_s:
            i = SLOWMO_STEPS.index(self.sim.rate) if self.sim.rate in SLOWMO_STEPS else -1
            self.set_slowmo(now, SLOWMO_STEPS[(i + 1) % len(SLOWMO_STEPS)])
        elif key == pygame.K_t:
            self.start_training(now)
        elif key in (pygame.K_UP, pygame.K_DOWN) and self.config.mode == "assist":
            step = 0.1 if key == pygame.K_UP else -0.1
            self.config.assist_share = round(float(np.clip(self.config.assist_share + step, 0, 1)), 2)
            self.say(f"your share: {self.config.assist_share:.0%}", now)
        elif key == pygame.K_c:
            self.calibrate(now)
        elif key == pygame.K_r:
            self.restart(now)
        elif key == pygame.K_SPACE:
            if self.phase == "playing":
                self.paused = not self.paused
                self.log.append((round(now, 6), "paused" if self.paused else "resumed"))
            elif self.phase == "turn_over":
                self.phase_end = now
        elif key in (pygame.K_RETURN, pygame.K_KP_ENTER):
            if self.phase == "turn_over":
                self.phase_end = now
            elif self.phase in ("results", "scoreboard"):
                self._after_results(now)

    def _name_key(self, key: int, now: float) -> None:
        if key == pygame.K_BACKSPACE:
            self.typed = self.typed[:-1]
        elif key in (pygame.K_RETURN, pygame.K_KP_ENTER):
            hid = self.naming.pop(0)
            self.match.names[hid] = clean_name(self.typed, self.match.names[hid])
            self.typed = ""
            if not self.naming:
                pygame.key.stop_text_input()
                self.save_results(now)
                self._set_phase("scoreboard", now)

    def _after_results(self, now: float) -> None:
        if self.phase == "results":
            self.save_results(now)
            self._set_phase("scoreboard", now)
        else:
            self.new_match(now)

    def _update_inputs(self, now: float) -> None:
        """Keys or the mouse drive a player while held (and always without a camera)."""
        sim_t = self.sim.sim(now)
        driving: dict[str, Decision] = {}
        for i, h in enumerate(self.humans):
            keys = KEYS_P1 if self.opts.players == 1 else KEYS_2P[h.id]
            left = any(k in self.held for k, s in keys.items() if s < 0)
            right = any(k in self.held for k, s in keys.items() if s > 0)
            mouse = i == 0 and self.mouse_down
            if mouse or left or right or h.hand is None:
                d = h.keys.decide(now, left, right, self.mouse_x * 2 - 1 if mouse else None)
                h.source = "MOUSE" if mouse else "KEYS"
                h.decision = driving[h.id] = d
            else:
                h.keys.decide(now, False, False)
                if h.source != "HAND":
                    h.source = "HAND"
                    if h.hand.last is not None:
                        h.decision = driving[h.id] = h.hand.last
        self._drive_all(sim_t, driving)

    # ---- actions ------------------------------------------------------------------------------

    def say(self, message: str, now: float, seconds: float = 2.5) -> None:
        self.toast = (message, now + seconds)
        self.log.append((round(now, 6), f"say: {message}"))

    def set_slowmo(self, now: float, rate: float) -> None:
        self.sim.set_rate(now, rate)
        self.config.slowmo = rate
        self.say(f"slow motion {rate:g}x for everyone" if rate < 1 else "real time", now)

    def switch_env(self, now: float) -> None:
        names = [n for n in GAME_ENVS if n in envs.ENVS]
        i = names.index(self.spec.name) if self.spec.name in names else -1
        self.change_env(names[(i + 1) % len(names)], now)

    def _cancel_training(self, now: float) -> None:
        if self.trainer is not None:
            self.trainer.stop()
            self.trainer = None
            self.say("training stopped", now)

    def change_env(self, name: str, now: float) -> None:
        self._cancel_training(now)
        if self.turn is not None:
            self.turn.close()
            self.turn = None
        self._setup(name)
        self.say(f"now playing {name}", now)
        self.start(now)

    def restart(self, now: float) -> None:
        """R: play the current round again from its start (or a new match from the results)."""
        if self.phase in ("results", "scoreboard"):
            self.new_match(now)
            return
        if self.phase == "training":
            self._cancel_training(now)
            self._begin_turn(now)
            return
        if self.phase == "turn_over":
            self.match.index -= 1
            self.match.results.pop()
            self.turns_played.pop()
        self.paused = False
        self.say("round restarted", now)
        self._begin_turn(now)

    def new_match(self, now: float) -> None:
        names = dict(self.match.names)
        self._setup(self.spec.name)
        self.match.names.update(names)
        self.start(now)

    def calibrate(self, now: float, seconds: float = CALIBRATE_SECONDS) -> None:
        """C: measure each player's neutral and range over the next few seconds of hand frames."""
        if not self.has_camera or not self.humans:
            self.say("no camera: nothing to calibrate" if self.humans else "nobody plays: nothing to "
                     "calibrate", now)
            return
        if any(h.calibrator is not None for h in self.humans):
            for h in self.humans:
                h.calibrator = None
            self.say("calibration cancelled", now)
            return
        for h in self.humans:
            h.calibrator = h.hand.mapper.calibrator(seconds)
        self._calib_start = now
        self._calib_timeout = CALIBRATE_TIMEOUT - CALIBRATE_SECONDS + seconds  # hand may come late
        self.log.append((round(now, 6), "calibrating"))

    def _finish_calibration(self, now: float) -> None:
        msgs = []
        for h in self.humans:
            cal = h.calibrator
            if cal is None:
                continue
            h.calibrator = None
            if cal.count == 0:
                msgs.append(f"{h.id.upper()}: no hand seen, kept the old setting")
                continue
            result = cal.result()
            h.hand.mapper.calibrate(result)
            if h.hand.mapping == "roll":
                msgs.append(f"{h.id.upper()}: upright at {math.degrees(result.neutral):+.0f} deg, "
                            f"full at +/-{math.degrees(result.span):.0f} deg")
            else:
                msgs.append(f"{h.id.upper()}: centre at {result.neutral:.2f}, full at +/-{result.span:.2f}")
        self.log.append((round(now, 6), "calibrated"))
        self.say("calibrated " + "; ".join(msgs), now, 4.0)

    @property
    def render_fps(self) -> float:
        """The env's own render rate (Pendulum 30, CartPole 50), kept within 30..60 redraws a second."""
        fps = 30.0
        if self.turn is not None:
            fps = float(self.turn.lanes[0].arena.env.metadata.get("render_fps", 30))
        return min(60.0, max(30.0, fps))

    @property
    def calibrating(self) -> bool:
        return any(h.calibrator is not None for h in self.humans)

    def start_training(self, now: float) -> None:
        """T: train a fresh agent for this env in the background, then play against it."""
        from app.live_training import TrainingRun

        if self.trainer is not None:
            self.say("already training", now)
            return
        try:
            self.trainer = TrainingRun(self.spec.name, self.opts.train_episodes, seed=self.opts.seed)
        except UserError as exc:
            self.say(str(exc), now, 5.0)
            return
        if self.turn is not None:
            self.turn.close()
            self.turn = None
        self._set_phase("training", now)
        self._sync_clock(now)

    def _training_tick(self, now: float) -> None:
        run = self.trainer
        if run.error is not None:
            self.say(f"training failed: {run.error}", now, 6.0)
            run.stop()
            self.trainer = None
            self._begin_turn(now)
        elif run.finished:
            self.trained = run.opponent()
            run.stop()
            self.trainer = None
            if self.opts.mode in ("solo", "watch"):
                self.opts.mode = "versus"  # the point of training: a challenger
            names = dict(self.match.names)
            self._setup(self.spec.name)  # picks up the trained agent for this env
            self.match.names.update(names)
            self.say(f"your turn: beat the agent trained for {run.episodes_done} episodes", now, 5.0)
            self.start(now)

    # ---- the clock -----------------------------------------------------------------------------

    def _sync_clock(self, now: float) -> None:
        running = (self.phase == "playing" and not self.paused and not self.stalled
                   and not self.help and not self.calibrating)
        if running:
            self.sim.resume(now)
        else:
            self.sim.pause(now)

    def tick(self, now: float, events: list | None = None) -> None:
        """Handle events, then move the phases and the simulation on to loop time `now`."""
        self.now = now
        for event in pygame.event.get() if events is None else events:
            self.handle(event, now)
        self._update_inputs(now)
        self._check_stall(now)
        if self.calibrating and (all(h.calibrator is None or h.calibrator.done for h in self.humans)
                                 or now - self._calib_start > self._calib_timeout):
            self._finish_calibration(now)
        self._sync_clock(now)
        if self.phase == "countdown" and now >= self.phase_end and not self.stalled and not self.help:
            self._start_playing(now)
        if self.phase == "playing":
            before = self.turn.clock.k
            self.turn.advance(self.sim.sim(now))
            for _ in range(self.turn.clock.k - before):
                self.metrics.steps.append(now)
            if self.turn.done:
                self._end_turn(now)
        elif self.phase == "turn_over" and now >= self.phase_end:
            if self.match.finished:
                self._show_results(now)
            else:
                self._begin_turn(now)
        elif self.phase == "training":
            self._training_tick(now)
        if self.toast is not None and now >= self.toast[1]:
            self.toast = None

    def _check_stall(self, now: float) -> None:
        if not self.has_camera:
            return
        quiet = self.last_frame_at is None or now - self.last_frame_at > STALL_AFTER
        stalled = self.source_stalled or (quiet and self.last_frame_at is not None)
        if stalled != self.stalled:
            self.stalled = stalled
            self.log.append((round(now, 6), "stalled" if stalled else "camera back"))

    def _end_turn(self, now: float) -> None:
        turn = self.turn
        self.turns_played.append(self._turn_report(turn))
        for i, lane in enumerate(turn.lanes):
            self.snapshots[lane.plan.owner] = self._lane_view(lane, live=False, key=i)
        self.match.finish(turn)
        self._set_phase("turn_over", now, now + self.opts.banner_seconds)

    def _show_results(self, now: float) -> None:
        self._set_phase("results", now)
        played = {p for res in self.match.results for p in res.plan.humans}
        self.naming = [h.id for h in self.humans if h.id in played and self.config.mode != "watch"]
        self.typed = ""
        if self.naming:
            pygame.key.start_text_input()

    # ---- results -------------------------------------------------------------------------------

    def entries(self) -> list[Entry]:
        """The scoreboard rows of this match: one per human, their return per round."""
        out = self.match.outcome()
        mode = self.config.mode
        rows = []
        for hid in dict.fromkeys(p for res in self.match.results for p in res.plan.humans):
            owned = [res.scores[hid] for res in self.match.results if hid in res.scores]
            if mode == "disturb":
                owned = [res.scores[AGENT] for res in self.match.results]
            elif mode == "assist":
                owned = [res.scores["team"] for res in self.match.results]
            if not owned:
                continue
            n = len(owned)
            result = "-"
            if out.winner is not None:
                won = out.winner == hid or (out.winner == "humans" and mode == "disturb")
                result = "won" if won else "lost"
            elif len(out.rounds_won) or mode in ("turns", "versus"):
                result = "draw"
            board = [s.board_score for s in owned if s.board_score is not None]
            rows.append(Entry(self.match.names[hid], self.spec.name, mode, n, self.config.seed,
                              self.config.slowmo, sum(s.ret for s in owned) / n,
                              sum(board) / n if board else None, sum(s.upright_s for s in owned) / n,
                              result))
        return rows

    def save_results(self, now: float) -> None:
        """Store this match's entries on the scoreboard (once)."""
        if self.results_saved or not self.match.results:
            return
        self.results_saved = True
        rows = self.entries()
        if self.scoreboard is not None and rows:
            self.scoreboard.add_many(rows)
            top = self.scoreboard.top(self.spec.name, modes=_board_modes(self.config.mode))
            self.board_highlight = {i for i, e in enumerate(top)
                                    if any(e.name == r.name and abs(e.ret - r.ret) < 1e-9 for r in rows)}
        self.log.append((round(now, 6), f"saved {len(rows)} scores"))

    def finish(self, now: float) -> None:
        """Quitting: keep the scores of a finished match under the names typed so far."""
        if self.phase in ("results", "scoreboard"):
            self.save_results(now)
        if self.turn is not None:
            self.turn.close()
        if self.trainer is not None:
            self.trainer.stop()

    def report(self) -> dict:
        """What happened: settings, each turn's lanes with their per-step records, and the outcome."""
        turns = list(self.turns_played)
        if self.turn is not None and self.phase == "playing" and self.turn.clock.k:
            turns.append(self._turn_report(self.turn, finished=False))
        out = self.match.outcome()
        return {
            "env": self.spec.name, "env_id": self.spec.env_id, "env_kwargs": self.spec.kwargs,
            "mode": self.config.mode, "rounds": self.config.rounds, "players": self.config.players,
            "seed": self.config.seed, "slowmo": self.config.slowmo,
            "agent": None if self.opponent is None else {"name": self.opponent.name,
                                                          "note": self.opponent.note},
            "turns": turns, "outcome": {"headline": out.headline, "winner": out.winner,
                                        "rounds_won": out.rounds_won},
            "log": [list(e) for e in self.log],
        }

    def _turn_report(self, turn: Turn, finished: bool = True) -> dict:
        return {
            "round": turn.plan.round, "turn": turn.plan.turn, "seed": turn.plan.seed,
            "finished": finished,
            "lanes": [{"owner": lane.plan.owner, "drivers": list(lane.plan.drivers),
                       "combine": lane.plan.combine, "score": lane.score.as_dict(),
                       "episode_seeds": [e.seed for e in lane.arena.episodes if e.steps],
                       "steps": [r.as_dict() for r in lane.records],
                       "driver_actions": lane.driver_actions} for lane in turn.lanes],
        }

    # ---- drawing -------------------------------------------------------------------------------

    def name_of(self, owner: str, short: bool = False) -> str:
        if owner == "p1" and self.opts.players == 1 and not short:
            return "YOU"
        return self.match.names.get(owner, owner).upper()

    def _env_image(self, key: int, arena) -> Any:
        cached = self._env_cache.get(key)
        if cached is None or cached[0] != arena.version:
            if self.render_mode is None:
                return None
            cached = (arena.version, arena.render())
            self._env_cache[key] = cached
        return cached[1]

    def _lane_view(self, lane, live: bool = True, key: int = 0) -> LaneView:
        owner = lane.plan.owner
        colour = COLOURS.get(owner, theme.TEXT)
        if lane.plan.combine == "add":
            title = "AGENT + " + ("YOUR PUSH" if self.opts.players == 1 else "PUSHES")
        elif lane.plan.combine == "blend":
            title = f"{self.name_of('p1')} + AGENT"
        else:
            title = self.name_of(owner)
        s = lane.score
        big, label = _headline(s)
        image = self._env_image(key, lane.arena) if live else self._env_cache.get(key, (0, None))[1]
        badge, badge_colour = ("PLAYING", (25, 27, 34)) if live else ("DONE", (90, 95, 110))
        if live and self.phase == "countdown":
            badge, badge_colour = ("READY", (90, 95, 110))
        elif live and self.phase == "playing" and not self.sim.running:
            badge, badge_colour = ("PAUSED", theme.BAD)
        if live and s.kind == "cartpole" and lane.arena.episode.steps == 0 and s.falls:
            badge, badge_colour = ("FELL", theme.BAD)
        return LaneView(title, colour, image, big, label, s.lines(headline=False), badge, badge_colour)

    def frame(self) -> GameFrame:
        """The game screen's content now."""
        turn, cfg = self.turn, self.config
        lanes: list[LaneView] = []
        if turn is not None:
            live = {lane.plan.owner: (i, lane) for i, lane in enumerate(turn.lanes)}
            order = list(live)
            if cfg.mode == "turns":
                order = [*HUMANS[: cfg.players], AGENT]
            for owner in order:
                if owner in live:
                    i, lane = live[owner]
                    lanes.append(self._lane_view(lane, key=i))
                elif owner in self.snapshots:
                    lanes.append(self.snapshots[owner])
                else:
                    lanes.append(LaneView(self.name_of(owner), COLOURS[owner], None, "-",
                                          "waits for its turn", [], "NEXT", (90, 95, 110),
                                          note="plays next, from the same start"))
        elif self.trainer is not None:
            t = self.trainer
            rets = t.returns
            best = f"{max(rets):.0f}" if rets else "-"
            avg = f"{np.mean(rets[-10:]):.0f}" if rets else "-"
            lanes.append(LaneView("AGENT LEARNING", theme.AGENT, t.picture(), f"{t.episodes_done}",
                                  f"of {t.episodes} episodes", [("Last", f"{t.last_return:.0f}"),
                                                                  ("Best", best)], "TRAINING", theme.GOOD,
                                  note="starting..."))
            kind = kind_of(self.spec.name)
            low, high = ((-1600.0, 0.0) if kind == "pendulum" else (0.0, 500.0) if kind == "cartpole"
                         else (None, None))
            curve = learning_curve(rets, (640, 480), t.episodes, low, high)
            lanes.append(LaneView("LEARNING CURVE", theme.WARN, curve, avg, "return, last 10 on average",
                                  []))
        return GameFrame(
            mode=cfg.mode, env_title=_env_title(self.spec.name), info=self._info(),
            round_text=self._round_text(), time_text=self._time_text(), turn_text=self._turn_text(),
            inputs=[(h.id.upper(), h.source, theme.GOOD if h.source == "HAND" else theme.WARN)
                    for h in self.humans],
            camera=self.camera, hands=self.hands if self.has_camera else (),
            hand_colours=[COLOURS["p1"], COLOURS["p2"]] if cfg.players == 2 else [theme.SKELETON],
            hand_state=self.hand_state if self.has_camera and self.humans else "tracking",
            camera_note=self.camera_note, split=cfg.players == 2, gauges=self._gauges(), lanes=lanes,
            tips=self._tips(),
        )

    def _tips(self) -> list[str]:
        """How to play, in a line or three, for this env, mode and input."""
        mapping = self.opts.mapping or self.spec.default_mapping
        kind = kind_of(self.spec.name)
        goal = {"pendulum": "Swing it up, keep it upright", "cartpole": "Keep the pole from falling",
                "cstr": "Hold the reactor on its setpoint", "mountaincar": "Rock the car up to the flag",
                "acrobot": "Swing the tip above the line", "lunarlander": "Land softly between the flags",
                "bipedalwalker": "Walk as far as you can"}
        kind = kind if kind in goal else self.spec.name.removesuffix("-discrete")
        lines = []
        if self.config.mode == "watch":
            return ["Watch the agent play", "T: train a fresh one, then play it"]
        if self.config.mode == "disturb":
            lines.append("Push the agent's pendulum over!" if kind == "pendulum" else
                         "Push the agent's pole over!")
        elif kind in goal:
            lines.append(goal[kind])
        if self.has_camera:
            lines.append("Turn your hand like a knob" if mapping == "roll" else
                         "Move your hand left and right")
            if self.opts.players == 2:
                lines.append("P1 left half, P2 right half")
        if self.opts.players == 2:
            lines.append("Keys: P1 A / D, P2 arrows")
        else:
            lines.append("No hand? Arrows or mouse steer" if self.has_camera else
                         "Arrows (or A / D) steer")
        return lines

    def _gauges(self) -> list[GaugeView]:
        out = []
        turn = self.turn
        limits = turn.lanes[0].limits if turn is not None else None
        for h in self.humans:
            d = h.decision or Decision(0, 0.0, "lost", False)
            value = limits.value(d.action) if limits is not None and h.decision is not None else 0.0
            out.append(GaugeView(f"{self.name_of(h.id, short=True)}  {h.source}", COLOURS[h.id], value,
                                 self.spec.describe(d.action) if h.decision is not None else ""))
        if self.opponent is not None and turn is not None:
            lane = next((la for la in turn.lanes if AGENT in la.plan.drivers), None)
            a = lane.last.get(AGENT) if lane is not None else None
            label = "AGENT" if lane is not None else "AGENT (waits)"
            out.append(GaugeView(label, theme.AGENT, 0.0 if a is None else lane.limits.value(a),
                                 "" if a is None else self.spec.describe(a)))
            if lane is not None and lane.plan.combine in ("add", "blend"):
                applied = lane.applied
                out.append(GaugeView("APPLIED (sum)" if lane.plan.combine == "add" else "APPLIED (blend)",
                                     TEAM, lane.limits.value(applied),
                                     self.spec.describe(applied)))
        return out

    def _info(self) -> str:
        rate = self.sim.rate
        parts = [f"slow motion {rate:g}x, for everyone" if rate < 1 else "real time"]
        if self.spec.name in PRESET_NOTES:
            parts.append(PRESET_NOTES[self.spec.name])
        if self.trainer is not None:
            parts.append(f"a fresh DDPG agent learns for {self.trainer.episodes} episodes, then you play it")
        elif self.opponent is not None:
            o = self.opponent
            parts.append(f"agent: {o.name}" + (f" ({o.note})" if o.note else ""))
        if self.config.mode == "assist":
            parts.append(f"your share {self.config.assist_share:.0%} (Up / Down)")
        elif len(parts) < 3:
            parts.append(MODE_HELP[self.config.mode])
        return "   |   ".join(parts)

    def _round_text(self) -> str:
        plan, cfg = self.match.plan, self.config
        text = f"Round {plan.round}/{cfg.rounds}"
        per_round = len(self.match.plans_of_round(plan.round))
        if per_round > 1:
            text += f"  turn {plan.turn}/{per_round}"
        return text

    def _time_text(self) -> str:
        if self.trainer is not None:
            return f"learning for {time.monotonic() - self.trainer.started:.0f} s"
        if self.turn is None:
            return ""
        return f"{self.turn.time_left:4.1f} s left"

    def _turn_text(self) -> str:
        plan, mode = self.match.plan, self.config.mode
        if self.phase == "training":
            return "the agent is learning"
        if mode == "turns":
            p = plan.players[0]
            return "AGENT'S TURN" if p == AGENT else (
                "YOUR TURN" if self.opts.players == 1 else f"{self.match.names[p].upper()}'S TURN")
        return {"solo": "your go" if self.opts.players == 1 else "both players at once",
                "watch": "watch the agent", "versus": "everyone at once, same start",
                "disturb": "knock the agent over!", "assist": "you and the agent together"}[mode]

    def draw(self, surf: pygame.Surface, now: float) -> None:
        """The game screen and whichever overlay the phase needs."""
        self.metrics.draws.append(now)
        self.metrics.draws_total += 1
        lay = draw_game(surf, self.frame())
        plan = self.match.plan
        if self.phase == "countdown":
            left = max(0.0, self.phase_end - now)
            who = self._turn_text()
            screens.countdown(surf, lay, str(max(1, math.ceil(left))), f"Round {plan.round}: {who}",
                              f"same start for everyone (seed {plan.seed})")
        elif self.phase == "turn_over" and self.match.results:
            self._round_banner(surf, lay)
        if self.phase == "playing" and self.stalled:
            screens.banner(surf, lay, "CAMERA STOPPED", "round paused: it goes on when pictures come back",
                           theme.BAD)
        elif self.phase == "playing" and self.paused:
            screens.banner(surf, lay, "PAUSED", "Space to go on")
        if self.calibrating:
            cal = [h.calibrator for h in self.humans if h.calibrator is not None]
            frac = min(c.progress for c in cal) if cal else 1.0
            mapping = self.humans[0].hand.mapping if self.humans[0].hand else "roll"
            how = "roll your hand fully left and right" if mapping == "roll" else \
                "move your hand fully left and right"
            screens.progress(surf, lay, "CALIBRATING", how, frac)
        if self.phase == "results":
            screens.results(surf, self._results_view())
        elif self.phase == "scoreboard":
            screens.scoreboard(surf, self._board_view())
        if self.help:
            screens.help_screen(surf, "the round is paused while this shows")
        if self.debug:
            screens.debug(surf, self.debug_lines())
        if self.toast is not None:
            screens.toast(surf, self.toast[0])

    def _round_banner(self, surf: pygame.Surface, lay) -> None:
        res = self.match.results[-1]
        r = res.plan.round
        done = len([x for x in self.match.results if x.plan.round == r]) == len(self.match.plans_of_round(r))
        if not done:
            nxt = self.match.plan.players[0]
            screens.banner(surf, lay, f"Turn over: {_headline_text(res.scores)}",
                           f"next: {self.name_of(nxt)} from the same start", theme.WARN)
            return
        w = self.match.round_winner(r)
        if w is None:
            title = f"Round {r} over"
        elif w == "humans":
            title = f"Round {r}: you knocked it over!"
        else:
            title = f"Round {r}: {self.name_of(w).title()} wins" if w != "p1" or self.opts.players > 1 \
                else f"Round {r}: you win!"
        scores = self.match.round_results(r)
        sub = "   ".join(f"{self.name_of(o, short=True).title()} {_headline(s)[0]}" for o, s in scores.items())
        screens.banner(surf, lay, title, sub, COLOURS.get(w, theme.WARN) if w else theme.WARN)

    def _results_view(self) -> screens.ResultsView:
        out = self.match.outcome()
        kind = kind_of(self.spec.name)
        if kind == "pendulum":
            columns = ["", "Score", "Upright", "Return", "Rounds won"]
        elif kind == "cartpole":
            columns = ["", "Longest balance", "Falls", "Return", "Rounds won"]
        else:
            columns = ["", "Return", "Rounds won"]
        totals: dict[str, list[Score]] = {}
        for res in self.match.results:
            for owner, s in res.scores.items():
                totals.setdefault(owner, []).append(s)
        rows = []
        for owner, scores in totals.items():
            n = len(scores)
            ret = f"{sum(s.ret for s in scores) / n:.0f}"
            up = f"{sum(s.upright_s for s in scores) / n:.1f} s"
            if kind == "pendulum":
                cells = [f"{sum(s.normalised for s in scores) / n:.0f}", up, ret]
            elif kind == "cartpole":
                cells = [up, str(sum(s.falls for s in scores)), ret]
            else:
                cells = [ret]
            rows.append(screens.ResultRow(self.name_of(owner, short=True).title(),
                                          COLOURS.get(owner, theme.TEXT),
                                          [*cells, str(out.rounds_won.get(owner, 0))]))
        prompt = ""
        if self.naming:
            prompt = f"Name for {self.match.names[self.naming[0]]} (type, then Enter):"
        lines = [*out.lines[:1]] if out.lines and out.lines[0].startswith("Over all") else []
        lines.append(f"figures per round; every player started from the same states (seed "
                     f"{self.config.seed})")
        view = screens.ResultsView(out.headline, COLOURS.get(out.winner, theme.WARN), columns, rows,
                                   lines, prompt, self.typed)
        if self.naming:
            view.footer = "Enter: save the name   Backspace: correct   Esc: quit"
        return view

    def _board_view(self) -> screens.BoardView:
        kind = kind_of(self.spec.name)
        modes = _board_modes(self.config.mode)
        top = self.scoreboard.top(self.spec.name, modes=modes) if self.scoreboard is not None else []
        rows = []
        for i, e in enumerate(top):
            score = "-" if e.score is None else (f"{e.score:.0f}" if kind == "pendulum" else f"{e.score:.1f} s")
            rows.append([f"{i + 1}. {e.name}", f"{e.ret:.0f}", score,
                         e.mode, f"{e.slowmo:g}x", time.strftime("%d %b", time.localtime(e.created))])
        col3 = "Score" if kind == "pendulum" else "Longest"
        which = {"disturb": "disturbers (lowest agent return first)", "assist": "teams with the agent"}
        title = f"SCOREBOARD  {self.spec.name}  " + which.get(self.config.mode, "best hands")
        note = self.scoreboard.note if self.scoreboard is not None else "no scoreboard"
        agent = [res.scores[AGENT] for res in self.match.results if AGENT in res.scores]
        if agent and not note and self.config.mode != "disturb":
            a, n = Score.total(agent), len(agent)
            figure = (f"{a.normalised:.0f} / 100" if kind == "pendulum" else
                      f"{a.upright_s / n:.1f} s" if kind == "cartpole" else f"{a.ret / n:.0f}")
            note = f"for comparison, the agent this match: {figure}"
        return screens.BoardView(title, ["", "Return", col3, "Mode", "Speed", "Date"], rows,
                                 self.board_highlight, note=note)

    def debug_lines(self) -> list[str]:
        m = self.metrics
        lat = sorted(m.latency_ms)
        p50 = lat[len(lat) // 2] if lat else float("nan")
        p95 = lat[min(len(lat) - 1, int(0.95 * len(lat)))] if lat else float("nan")
        dt = self.turn.dt if self.turn is not None else float("nan")
        return [
            f"draw {Metrics.rate(m.draws):5.1f} fps",
            f"tracking {Metrics.rate(m.frames):5.1f} fps",
            f"capture->action p50 {p50:5.1f} ms  p95 {p95:5.1f} ms",
            f"env {Metrics.rate(m.steps):5.1f} steps/s (target {self.sim.rate / dt:.1f})",
            f"phase {self.phase}  sim {self.sim.sim(self.now):.2f} s",
        ]


def _board_modes(mode: str) -> tuple[str, ...]:
    """Modes whose scores compare on one board: a human alone (solo, turns, versus), or the same mode."""
    return ("solo", "turns", "versus") if mode in ("solo", "turns", "versus") else (mode,)


def _headline(s: Score) -> tuple[str, str]:
    if s.kind == "pendulum":
        return f"{s.normalised:.0f}", "score / 100"
    if s.kind == "cartpole":
        return f"{s.upright_s:.1f} s", "longest balance"
    return f"{s.ret:.1f}", "return"


def _headline_text(scores: dict[str, Score]) -> str:
    return ", ".join(f"{_headline(s)[0]} {_headline(s)[1]}" for s in scores.values())


def _env_title(name: str) -> str:
    spec = envs.get_spec(name)
    pretty = {"Pendulum-v1": "Pendulum", envs.CARTPOLE_CONTINUOUS_ID: "CartPole"}.get(spec.env_id, name)
    if spec.env_id == "Pendulum-v1":
        pretty += f"  g {spec.kwargs.get('g', 10.0):g}"
    if name.endswith("-gentle"):
        pretty += "  (gentle)"
    return pretty
