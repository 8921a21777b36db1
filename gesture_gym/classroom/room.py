"""A class: one lane per student, each a versus round against the agent, played by the desktop game's
own Match, Turn, mapper and scoring. Pure logic on a clock the caller gives (no web stack)."""

from __future__ import annotations

import functools
import math
import secrets
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np

from gesture_gym import atomic, envs
from gesture_gym.classroom.kept import LaneMatch, keep
from gesture_gym.classroom.protocol import HandMsg, Join, Refused
from gesture_gym.errors import UserError
from gesture_gym.game import families
from gesture_gym.game.controllers import HandController, action_as_list
from gesture_gym.game.ladder import Level, load_ladder, pick_level
from gesture_gym.game.match import Match, MatchConfig, Turn
from gesture_gym.game.opponents import default_policy, load_opponent
from gesture_gym.game.plans import AGENT, HUMANS, ROUND_SEED_STRIDE
from gesture_gym.game.scoreboard import Scoreboard

PLAYER = HUMANS[0]
CODE_LETTERS = "ACDEFHJKMNPRTUVWXY34679"  # none that read alike (0/O, 1/I/L, 5/S, 8/B, 2/Z)
MAX_STUDENTS = 60
PHASES = 5  # lanes step at one of this many offsets within a step period


def join_code(length: int = 5) -> str:
    """A short code to type on a phone."""
    return "".join(secrets.choice(CODE_LETTERS) for _ in range(length))


@dataclass
class Student:
    """One student's lane: their controller, this round's match and turn, their finished rounds."""

    name: str
    token: str
    lane: int
    controller: HandController
    aspect: float = 4 / 3  # the camera picture's width / height, as the page said
    online: bool = True
    match: Match | None = None
    turn: Turn | None = None
    rounds: list[dict[str, Any]] = field(default_factory=list)
    last_t: float = -math.inf  # the page's last frame time (must not go back)
    frames: int = 0  # hand frames received (with a hand or not)
    hand_frames: int = 0  # of them, those with a hand


class Room:
    """The class's lanes, rounds and results; `now` is the round clock (it stops while paused)."""

    def __init__(self, env: str = "pendulum", round_seconds: float | None = None, seed: int = 0,
                 policy: str | None = None, out: Path | None = None, code: str | None = None,
                 board: Scoreboard | None = None) -> None:
        self.spec = envs.get_spec(env)
        self.family = families.of_env(self.spec.name)
        self.opponent = load_opponent(self.spec.name, policy)
        self.seconds_given = round_seconds
        self.round_seconds = round_seconds or self.family.round_seconds
        self.level: Level | None = None  # the agent ladder's level played (None: `policy` or the shipped one)
        self.board = board  # the desktop game's scoreboard: every finished round, rated, goes there too
        self.seed, self.out = seed, out
        self.code = code or join_code()
        self.students: dict[str, Student] = {}  # by token
        self.round = 0  # the last round started (0: none yet)
        self.playing = False
        self.paused = False
        self.now = 0.0
        self.results: list[dict[str, Any]] = []  # every finished lane-round, in order
        self._agent_moves: dict[bytes, Any] = {}  # this round's agent actions by state
        self.steps = 0  # lane steps the clock has taken (each steps a student's env and the agent's)

    # --- joining -------------------------------------------------------------------------------
    def join(self, msg: Join) -> Student:
        """The student's lane (the same one again on a rejoin with its token), or Refused."""
        if msg.code != self.code:
            raise Refused("wrong join code: check the code on the projector")
        if msg.token is not None:
            student = self.students.get(msg.token)
            if student is None or student.name != msg.name:
                raise Refused("that rejoin token is not this class's: join again without it")
            student.online = True
            return student
        if any(s.name == msg.name for s in self.students.values()):
            raise Refused(f"the name {msg.name!r} is taken: choose another")
        if len(self.students) >= MAX_STUDENTS:
            raise Refused(f"the class is full ({MAX_STUDENTS} lanes)")
        space = envs.spaces(self.spec.name).action
        student = Student(msg.name, secrets.token_urlsafe(16), len(self.students) + 1,
                          HandController(self.spec, space, aspect=msg.aspect), msg.aspect)
        self.students[student.token] = student
        if self.playing:
            self._start_lane(student)
        return student

    # --- rounds --------------------------------------------------------------------------------
    def start_round(self) -> int:
        """Every lane starts the next round from the same seed; returns its number."""
        if self.playing:
            raise Refused("a round is already running")
        self.round += 1
        self.playing, self.paused = True, False
        self._agent_moves.clear()
        for student in self.students.values():
            self._start_lane(student)
        return self.round

    def _start_lane(self, student: Student) -> None:
        seed = self.seed + ROUND_SEED_STRIDE * (self.round - 1)
        config = MatchConfig(env=self.spec.name, mode="versus", rounds=1, seed=seed,
                             round_seconds=self.round_seconds)
        student.match = Match(config, names={PLAYER: student.name})
        student.turn = student.match.start(self._agent, t0=self.now + self._phase(student),
                                           render_mode=None)
        student.controller.mapper.reset()

    def _phase(self, student: Student) -> float:
        """When in the env's step period this lane steps: the lanes are spread over PHASES offsets
        so that a tick steps a share of them, not every lane at once (a lane starts at most one
        step period late, its round as long)."""
        return ((student.lane - 1) % PHASES + 0.5) * envs.spaces(self.spec.name).dt / PHASES

    def _agent(self, obs: np.ndarray) -> Any:
        """The agent's action; every lane's agent starts from the same seed and the agent is
        deterministic, so one state's action is computed once a round, not once a lane."""
        key = np.asarray(obs).tobytes()
        if key not in self._agent_moves:
            if len(self._agent_moves) > 100_000:
                self._agent_moves.clear()
            self._agent_moves[key] = self.opponent.act(obs)
        return self._agent_moves[key]

    def setup(self, env: str, level: int | None = None) -> None:
        """The next rounds' env and agent: a ladder level, or None for the shipped agent (between
        rounds only; Refused with the reason otherwise)."""
        if self.playing:
            raise Refused("a round is running: change the env or the agent when it is over")
        try:
            spec = envs.get_spec(env)
            rung = None if level is None else pick_level(spec.name, level)
            opponent = load_opponent(spec.name, None if rung is None else rung.policy)
        except UserError as exc:
            raise Refused(str(exc)) from None
        self.spec, self.family, self.opponent, self.level = spec, families.of_env(spec.name), opponent, rung
        self.round_seconds = self.seconds_given or self.family.round_seconds
        space = envs.spaces(spec.name).action
        for student in self.students.values():
            student.controller = HandController(spec, space, aspect=student.aspect)

    @property
    def level_number(self) -> int | None:
        return None if self.level is None else self.level.level

    def pause(self, paused: bool) -> None:
        self.paused = paused and self.playing

    def tick(self, dt: float) -> list[dict[str, Any]]:
        """Move the round clock on by dt (unless paused) and step every lane; returns finished rounds."""
        if not self.playing or self.paused:
            return []
        self.now += max(0.0, dt)
        finished = []
        for student in self.students.values():
            turn = student.turn
            if turn is None:
                continue
            self.steps += turn.advance(self.now)
            if turn.done:
                finished.append(self._finish(student))
        if all(s.turn is None for s in self.students.values()):
            self.playing = False
        if finished:
            self._save()
        return finished

    def _finish(self, student: Student) -> dict[str, Any]:
        match, turn = student.match, student.turn
        assert match is not None and turn is not None
        match.finish(turn)
        turn.close()
        student.turn = None
        scores = match.round_results(1)
        winner = match.round_winner(1)
        mine, agent = scores[PLAYER], scores[AGENT]
        result = {"round": self.round, "seed": turn.plan.seed, "name": student.name, "lane": student.lane,
                  "env": self.spec.name, "level": self.level_number, "agent_name": self.opponent.name,
                  "score": mine.as_dict(), "agent": agent.as_dict(),
                  "points": round(float(mine.points), 6),
                  "winner": {PLAYER: student.name, AGENT: "agent", None: None}[winner],
                  "headline": " ".join(self.family.headline(mine))}
        if self.board is not None:
            rating = keep(self.board, LaneMatch(match, match.config, self.spec, self.opponent, self.level),
                          student.name)
            result["rating"] = None if rating is None else round(rating.ordinal, 3)
        student.rounds.append(result)
        self.results.append(result)
        return result

    def _save(self) -> None:
        """Every finished round, kept atomically (a server killed mid-round keeps the ones before)."""
        if self.out is not None:
            atomic.write_json(self.out / "class-rounds.json", {
                "env": self.spec.name, "code": self.code, "agent": self.opponent.name,
                "rounds": self.results})

    # --- hands ---------------------------------------------------------------------------------
    def hand(self, student: Student, msg: HandMsg) -> dict[str, Any]:
        """A hand frame from the student's page: the mapper decides at the page's frame time, the
        lane uses it from the round clock's now on. Returns what the page is told."""
        if msg.t < student.last_t:
            raise Refused("hand frame times must not go back")
        student.last_t = msg.t
        student.frames += 1
        student.hand_frames += msg.landmarks is not None
        decision = student.controller.decide(msg.t, msg.landmarks)
        if student.turn is not None and not self.paused:
            student.turn.observe(self.now, PLAYER, decision)
        return {"type": "lane", "t": msg.t, "value": round(float(decision.value), 6),
                "action": action_as_list(decision.action), "state": decision.state,
                **self.lane_view(student)}

    # --- views ---------------------------------------------------------------------------------
    def lane_view(self, student: Student) -> dict[str, Any]:
        """A lane as the pages draw it: the env's state, the round's time left and the score so far."""
        turn = student.turn
        view: dict[str, Any] = {"name": student.name, "lane": student.lane, "online": student.online,
                                "env": self.spec.name, "family": self.family.name, "drawer": self.family.drawer,
                                "goal": self.family.goal,
                                "frames": student.frames, "hand_frames": student.hand_frames,
                                "round": self.round, "playing": turn is not None, "paused": self.paused}
        if turn is not None:
            mine = turn.lanes[0]
            view.update(obs=_floats(mine.arena.obs), agent_obs=_floats(turn.lanes[1].arena.obs),
                        time_left=round(turn.time_left, 3),
                        headline=" ".join(self.family.headline(mine.score)) if mine.score.steps else "")
        elif student.rounds:
            view["headline"] = student.rounds[-1]["headline"]
        if student.rounds:
            view["rating"] = student.rounds[-1].get("rating")  # the game's rating after the last round
        return view

    def leaderboard(self) -> list[dict[str, Any]]:
        """Students by their mean points over finished rounds (the family's own points), best first."""
        rows = []
        for s in self.students.values():
            here = [r for r in s.rounds if r["env"] == self.spec.name]  # points compare within an env
            pts = [r["points"] for r in here]
            wins = sum(r["winner"] == s.name for r in here)
            rows.append({"name": s.name, "lane": s.lane, "rounds": len(pts), "wins": wins,
                         "rating": here[-1].get("rating") if here else None,
                         "points": round(sum(pts) / len(pts), 3) if pts else None})
        return sorted(rows, key=lambda r: (r["points"] is None, -(r["points"] or 0.0), r["lane"]))

    def snapshot(self) -> dict[str, Any]:
        """The teacher's view: every lane, the leaderboard, the round."""
        return {"type": "class", "code": self.code, "env": self.spec.name, "family": self.family.name,
                "drawer": self.family.drawer, "round": self.round, "playing": self.playing,
                "paused": self.paused,
                "agent": self.opponent.name, "level": self.level_number, "choices": choices(),
                "lanes": [self.lane_view(s) for s in self.students.values()],
                "leaderboard": self.leaderboard()}


@functools.cache
def choices() -> dict[str, list[int]]:
    """The envs a class can play against an agent (a shipped one), each with its ladder's levels."""
    out = {}
    for name in envs.ENVS:
        if not isinstance(envs.spaces(name).action, gym.spaces.Box) or default_policy(name) is None:
            continue  # an agent plays a force, not a choice of moves
        try:
            out[name] = [lv.level for lv in load_ladder(name)]
        except UserError:
            out[name] = []
    return out


def _floats(obs: np.ndarray) -> list[float]:
    return [round(float(v), 5) for v in np.ravel(obs)]
