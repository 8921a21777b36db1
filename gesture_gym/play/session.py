"""The match being played, without pygame: match, turn, sim clock, humans, opponent, metrics, log.

Everything a test needs to drive a game without a window. Scenes decide when the clock runs and
which screen shows; the session holds the state they act on and emits plain events (gesture_gym.play.events).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import replace
from typing import Any

import numpy as np

from gesture_gym import envs
from gesture_gym.control.geometry import palm_centre
from gesture_gym.errors import UserError
from gesture_gym.game.contest import reset_agent
from gesture_gym.game.controllers import Decision
from gesture_gym.game.ladder import Level, load_ladder
from gesture_gym.game.match import Match, MatchConfig, Turn
from gesture_gym.game.opponents import Opponent
from gesture_gym.game.plans import AGENT, HUMANS
from gesture_gym.game.scoreboard import Scoreboard, clean_name
from gesture_gym.game.timeline import SimClock
from gesture_gym.play import events
from gesture_gym.play.calibrating import Calibrations
from gesture_gym.play.events import Event
from gesture_gym.play.keep_play import MarksKept, PlayKept
from gesture_gym.play.lineup import Lineup
from gesture_gym.play.options import STALL_AFTER, GameOptions
from gesture_gym.play.players import Human, Metrics
from gesture_gym.play.round_record import RoundRecord, ValueMaps, turn_report
from gesture_gym.play.ticks import SourceState


def env_switched(session: Session, space) -> bool:
    """Whether the env is not the one the options asked for and its action is not two values."""
    return session.spec.name != session.opts.match.env and getattr(space, "shape", None) != (2,)


class Session:
    """One window's match: its players, the turn being played, the sim clock and what happened;
    its calibration (`calibration`) and its rounds' pictures (`rounds`) are collaborators it holds."""

    def __init__(self, opts: GameOptions, has_camera: bool, aspect: float = 16 / 9,
                 scoreboard: Scoreboard | None = None, render: bool = True) -> None:
        self.opts = opts
        self.has_camera = has_camera
        self.aspect = aspect
        self.scoreboard = scoreboard
        self.render_mode = "rgb_array" if render else None
        self.sim = SimClock(opts.match.slowmo)
        self.sim.pause(0.0)
        self.metrics = Metrics()
        self.log: list[tuple[float, str]] = []  # (loop time, what happened): for tests and --results
        self.listeners: list[Callable[[Event], None]] = []  # sounds, other presenters
        self.turns_played: list[dict] = []
        self.turns_context: list[dict] = []  # beside each played turn: its env, mode, agent, names
        self.camera: np.ndarray | None = None
        self.hands: tuple = ()
        self.steer_palm: tuple[float, float] | None = None  # one player: the steering palm last frame
        self.hand_state = "lost"
        self.last_frame_at: float | None = None
        self.now = 0.0
        self.trained: Opponent | None = None  # the agent trained in this window
        self.values = ValueMaps()  # the agent's value map (V, the phase portraits)
        env = envs.get_spec(opts.match.env).name
        self._levels: dict[str, int | None] = {env: opts.agent_level}  # per env: L changes it
        self.kept_play = PlayKept(opts.dataset, env) if opts.dataset else None  # play --dataset NAME
        self.kept_marks = MarksKept(opts.keep_landmarks, opts.mirror) if opts.keep_landmarks else None
        self.setup(opts.match.env)

    @property
    def agent_level(self) -> int | None:
        """The ladder level played on this env (None: the shipped agent); each env keeps its own."""
        return self._levels.get(self.spec.name)

    @agent_level.setter
    def agent_level(self, level: int | None) -> None:
        self._levels[self.spec.name] = level

    # ---- setting up ---------------------------------------------------------------------------

    def setup(self, env_name: str, keep_names: bool = False) -> None:
        """A new match on `env_name` (the config made afresh from the options and the knobs)."""
        opts = self.opts
        kept = dict(self.match.names) if keep_names else {}
        self.named: set[str] = set()  # the players who typed their name before this match
        self.spec = envs.get_spec(env_name)
        names = {h: clean_name(n, f"Player {i + 1}") for i, (h, n) in enumerate(zip(HUMANS, opts.names,
                                                                                   strict=False))}
        self.config: MatchConfig = replace(opts.match, env=env_name, slowmo=self.sim.rate)
        self.assist_share = self.config.assist_share
        self.match = Match(self.config, names)
        self.match.names.update(kept)
        lineup = Lineup.choose(opts, self.config, self.trained, self.agent_level)
        self.opponent: Opponent | None = lineup.opponent
        self.league: dict[str, Opponent] = lineup.league  # --mode league: the agents by driver id
        self.level: Level | None = lineup.level  # the ladder level played, if one
        self.match.names.update(lineup.names)
        self.rounds = RoundRecord(env_name)  # each round's tracks and plot data
        space = envs.spaces(env_name).action
        people = HUMANS[: self.config.players] if self.config.game_mode.humans_play else ()
        switched = env_switched(self, space)
        self.humans = [Human.of(h, self.spec, space, opts, self.aspect, self.config.players, self.has_camera,
                                switched) for h in people]
        self.calibration = Calibrations(self.humans, self.note)
        self.results_saved = False
        self.ratings_after: list = []  # the ratings this match gave, once saved (gesture_gym.game.ratings)
        self.league_file: str | None = None  # --mode league: the standings kept in the day's session
        self.board_highlight: set[int] = set()
        self.turn: Turn | None = None

    def note(self, now: float, what: str) -> None:
        self.log.append((round(now, 6), what))

    def emit(self, kind: str, now: float, **data: Any) -> None:
        event = Event(kind, now, data)
        for listen in self.listeners:
            listen(event)

    # ---- turns --------------------------------------------------------------------------------

    def new_turn(self, now: float) -> Turn:
        """Close the turn being played and set up the match's current one (its clock not started)."""
        self.close_turn()
        agent = self.opponent.act if self.opponent is not None else None
        reset_agent(agent)  # a delayed agent forgets what it saw last turn
        if self.league:
            agent = {driver: o.act for driver, o in self.league.items()}
        self.turn = self.match.start(agent, self.sim.sim(now), self.render_mode)
        self.turn.assist_share = self.assist_share
        for h in self.humans:
            if h.decision is not None:
                self.turn.use(h.id, h.decision)
        self.emit(events.TURN_STARTED, now, round=self.turn.plan.round, turn=self.turn.plan.turn)
        return self.turn

    def turn_context(self) -> dict:
        """What the results JSON does not say of a turn: the env, mode and agent it was played on (Tab
        and L change them between turns) and the players' typed names."""
        agent = None if self.opponent is None else self.opponent.name
        return {"env": self.spec.name, "mode": self.config.mode, "agent": agent,
                "names": dict(self.match.names)}

    def close_turn(self) -> None:
        if self.turn is not None:
            self.turn.close()
            self.turn = None

    def set_clock(self, now: float, running: bool) -> None:
        if running:
            self.sim.resume(now)
        else:
            self.sim.pause(now)

    def advance(self, now: float) -> None:
        """Step the turn up to the sim time of loop time `now`."""
        self._stepping(now, lambda: self.turn.advance(self.sim.sim(now)))

    def _stepping(self, now: float, step: Callable[[], Any]) -> None:
        """Run `step` (which steps the turn), count its env steps (F3) and emit what it made happen."""
        lanes, before = self.turn.lanes, self.turn.clock.k
        counts = [(lane.score.falls, lane.score.swing_ups, lane.score.knockdowns) for lane in lanes]
        step()
        for _ in range(self.turn.clock.k - before):  # a hand frame's steps count too
            self.metrics.steps.append(now)
        for lane, (falls, ups, downs) in zip(lanes, counts, strict=True):
            score, owner = lane.score, lane.plan.owner
            for kind, grew in ((events.FELL, score.falls > falls), (events.SWUNG_UP, score.swing_ups > ups),
                               (events.DROPPED, score.knockdowns > downs)):
                if grew:
                    self.emit(kind, now, owner=owner)

    def end_turn(self, now: float) -> None:
        """Record the finished turn (its report, its round's tracks) and say what it decided."""
        turn = self.turn
        self.turns_played.append(turn_report(turn))
        self.turns_context.append(self.turn_context())
        self.rounds.keep(turn, self.match)
        if self.kept_play is not None and self.spec.name == self.kept_play.env:
            mappings = {h.id: h.hand.mapping for h in self.humans if h.hand is not None}
            self.kept_play.add_turn(len(self.turns_played), turn, self.match.names, mappings)
        self.match.finish(turn)
        self.emit(events.TURN_OVER, now, round=turn.plan.round, turn=turn.plan.turn)
        r = turn.plan.round
        if len([x for x in self.match.results if x.plan.round == r]) == len(self.match.plans_of_round(r)):
            w = self.match.round_winner(r)
            kind = events.ROUND_DRAWN if w is None else events.ROUND_LOST if w == AGENT else events.ROUND_WON
            self.emit(kind, now, round=r, winner=w)
        if self.match.finished:
            self.emit(events.MATCH_OVER, now, winner=self.match.outcome().winner)

    def undo_turn(self) -> None:
        """Forget the turn just finished (R on its banner plays it again)."""
        self.match.index -= 1
        self.match.results.pop()
        if self.kept_play is not None:
            self.kept_play.undo(len(self.turns_played))
        self.turns_played.pop()
        self.turns_context.pop()

    # ---- input --------------------------------------------------------------------------------

    def track(self, now: float, rgb: np.ndarray | None, hf, captured: float, stepping: bool) -> None:
        """A tracked camera picture (`captured`: its capture time on the loop clock)."""
        self.now = now
        self.camera = rgb
        self.hands = tuple(h.landmarks for h in hf.hands)
        self.last_frame_at = now
        self.metrics.frames.append(now)
        self.metrics.frames_total += 1
        if self.kept_marks is not None:
            self.kept_marks.add(rgb, hf, captured)
        sim_t = self.sim.sim(captured)
        driving: dict[str, Decision] = {}
        for i, h in enumerate(self.humans):
            if h.hand is None:
                continue
            lm = self._hand_of(hf, i)
            d = h.hand.decide(captured, lm)  # filters and grace in real seconds, slow motion or not
            if i == 0:
                self.hand_state = d.state
            if h.source == "HAND":
                h.decision = driving[h.id] = d
        self.drive(sim_t, driving, stepping)

    def _hand_of(self, hf, index: int) -> np.ndarray | None:
        """Player `index`'s hand: with one player the one nearest where the steering hand was (a
        second hand in view only makes gestures); with two, the best hand in their half."""
        if not hf.hands:
            return None
        if self.config.players == 1:
            hands = [h.landmarks for h in hf.hands]
            if len(hands) > 1 and self.steer_palm is not None:
                last = self.steer_palm
                hands.sort(key=lambda lm: math.dist(palm_centre(lm), last))
            self.steer_palm = palm_centre(hands[0])
            return hands[0]
        side = [h for h in hf.hands if (float(h.landmarks[0, 0]) < 0.5) == (index == 0)]
        return max(side, key=lambda h: h.score).landmarks if side else None

    def drive(self, sim_t: float, decisions: dict[str, Decision], stepping: bool) -> None:
        """Hand the decisions to the turn: stepping up to sim_t while playing, else held for later."""
        if self.turn is None or not decisions:
            return
        if stepping:
            self._stepping(self.now, lambda: self.turn.observe_all(sim_t, decisions))
        else:
            for player, d in decisions.items():
                self.turn.use(player, d)

    def steer(self, now: float, steering: list[tuple[bool, bool, float | None]], stepping: bool) -> None:
        """Keys or the mouse drive a player while held (and always without a camera).

        `steering[i]` is player i's (left held, right held, mouse value in [-1, 1] or None)."""
        sim_t = self.sim.sim(now)
        driving: dict[str, Decision] = {}
        for h, (left, right, mouse) in zip(self.humans, steering, strict=False):
            if mouse is not None or left or right or h.hand is None:
                d = h.keys.decide(now, left, right, mouse)
                h.source = "MOUSE" if mouse is not None else "KEYS"
                h.decision = driving[h.id] = d
            else:
                h.keys.decide(now, False, False)
                if h.source != "HAND":
                    h.source = "HAND"
                    if h.hand.last is not None:
                        h.decision = driving[h.id] = h.hand.last
        self.drive(sim_t, driving, stepping)

    def camera_stalled(self, now: float, source: SourceState) -> bool:
        """Whether the camera counts as stopped: the source says no frames arrive or, where the driver
        cannot see frames arrive, no tracked picture came for STALL_AFTER s."""
        if not self.has_camera:
            return False
        if source.arrivals or source.stalled:
            return source.stalled
        quiet = self.last_frame_at is None or now - self.last_frame_at > STALL_AFTER
        return quiet and self.last_frame_at is not None

    # ---- knobs and the agent ------------------------------------------------------------------

    def set_slowmo(self, now: float, rate: float) -> None:
        self.sim.set_rate(now, rate)
        self.config = replace(self.config, slowmo=rate)

    def set_share(self, share: float) -> None:
        self.assist_share = round(float(np.clip(share, 0, 1)), 2)
        if self.turn is not None:
            self.turn.assist_share = self.assist_share

    @property
    def ladder_top(self) -> int | None:
        """The highest level of this env's agent ladder (None: it has none)."""
        try:
            return load_ladder(self.spec.name)[-1].level
        except UserError:
            return None

    def value_map(self):
        """(batched act, critic, the grid) of the agent's value map on Pendulum, else None."""
        return self.values.get(self.spec.name, self.level, self.opts.policy)

    @property
    def render_fps(self) -> float:
        """The env's own render rate (Pendulum 30, CartPole 50), kept within 30..60 redraws a second."""
        fps = 30.0
        if self.turn is not None:
            fps = float(self.turn.lanes[0].arena.env.metadata.get("render_fps", 30))
        return min(60.0, max(30.0, fps))

    def player_label(self, owner: str) -> str:
        """A player as the pictures and the report name them: the typed name, the agent's (its level)."""
        name = self.match.names.get(owner, owner)
        if owner == AGENT and self.level is not None:
            return f"{name} (level {self.level.level})"
        return name

    def name_of(self, owner: str, short: bool = False) -> str:
        if owner == "p1" and self.config.players == 1 and not short:
            return "YOU"
        return self.match.names.get(owner, owner).upper()
