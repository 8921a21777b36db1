"""Matches: modes, rounds, turns, lockstep stepping, scoring and who won. Pure logic, no pygame.

A match is a list of turns. In each turn one or more lanes (an env each) step together at the env's
physical rate, sample and hold: step k at time t0 + k * dt uses each human's decision from the newest
hand frame at or before it, and the agent's action on the lane's state. Every lane of a round starts
from the same seed, so human and agent face the same initial states.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import gymnasium as gym
import numpy as np

from gesture_gym import envs
from gesture_gym.control.mapper import clip_action
from gesture_gym.errors import UserError
from gesture_gym.game import families, modes
from gesture_gym.game.arena import Arena, StepRecord
from gesture_gym.game.clock import StepClock
from gesture_gym.game.controllers import Decision, action_as_list
from gesture_gym.game.modes import Mode, plan_turns
from gesture_gym.game.outcome import Outcome, decide
from gesture_gym.game.plans import AGENT, UNLIMITED_SECONDS, LanePlan, TurnPlan, is_agent
from gesture_gym.game.scoring import Score
from gesture_gym.game.transitions import Transitions


@dataclass
class Limits:
    """The one action contract for every player of an env: its Box bounds and a shared rate limit."""

    space: gym.Space
    max_rate: float | None = None  # normalised units a second, or None

    @property
    def discrete(self) -> bool:
        return isinstance(self.space, gym.spaces.Discrete)

    def clip(self, action, last=None, dt: float = 0.0):
        if self.discrete:
            return action
        return clip_action(action, self.space.low, self.space.high, last, self.max_rate, dt)

    def value(self, action) -> float:
        """An action as a value in [-1, 1] (for gauges; the first component)."""
        if self.discrete:  # choices 0..n-1 spread over [-1, 1]: 2 -> -1, +1; 3 -> -1, 0, +1
            return 2.0 * int(action) / (int(self.space.n) - 1) - 1.0
        low, high = float(self.space.low.flat[0]), float(self.space.high.flat[0])
        a = float(np.ravel(action)[0])
        return float(np.clip((2.0 * a - low - high) / (high - low), -1.0, 1.0))

    def values(self, action) -> tuple[float, ...]:
        """Each component of a Box action as a value in [-1, 1] (for a gauge of several values)."""
        if self.discrete:
            return (self.value(action),)
        a = np.ravel(np.asarray(action, dtype=np.float64))
        low, high = np.ravel(self.space.low), np.ravel(self.space.high)
        return tuple(float(v) for v in np.clip((2.0 * a - low - high) / (high - low), -1.0, 1.0))

    def centre(self):
        if self.discrete:
            return 0
        return ((self.space.low + self.space.high) / 2).astype(self.space.dtype)


class Lane:
    """One env of a turn: its arena, the drivers' latest actions, its score and step records."""

    def __init__(self, plan: LanePlan, arena: Arena, limits: Limits) -> None:
        self.plan = plan
        self.arena = arena
        self.limits = limits
        self.score = Score.for_env(arena.env_name, arena.dt)
        self.records: list[StepRecord] = []
        self.observations: list[list[float]] = []  # per step: the observation acted on (for plots)
        self.driver_actions: list[dict[str, list[float]]] = []  # per step: each driver's own action
        self.transitions = Transitions()  # every step at full precision, for datasets
        self.applied = limits.centre()  # the action last sent to the env
        # each driver's last (limited) action; the rate limit starts everyone from the centre
        self.last: dict[str, object] = {p: self.applied for p in plan.drivers}

    def value_of(self, player: str) -> float:
        """The driver's last action as a value in [-1, 1]."""
        return self.limits.value(self.last[player])


@dataclass(frozen=True)
class MatchConfig:
    """A match's settings (shown on screen): the env, mode, rounds, seed, players, pace, blend.

    Frozen: the runtime knobs (slow motion, the assist share) live in the session, which makes a
    config with `dataclasses.replace` at each match start."""

    env: str = "pendulum"
    mode: str = "versus"
    rounds: int = 3
    seed: int = 0
    players: int = 1
    round_seconds: float | None = None  # None: the env family's default
    slowmo: float = 1.0  # the simulation runs at this fraction of real time
    assist_share: float = 0.5  # the human's share of the blended action in assist mode
    max_rate: float | None = None  # a rate limit for every player (normalised units a second)
    agents: int = 1  # league: how many agents race (drivers agent:1 .. agent:N)

    def __post_init__(self) -> None:
        envs.get_spec(self.env)
        plan_turns(self.mode, self.rounds, self.seed, self.players, self.agents)
        if not 0.05 <= self.slowmo <= 1.0:
            raise UserError(f"slow motion must be between 0.05 and 1, not {self.slowmo}: e.g. --slowmo 0.5")
        if self.round_seconds is not None and not self.round_seconds > 0:
            raise UserError(f"a round must last more than 0 s, not {self.round_seconds}")
        object.__setattr__(self, "assist_share", float(np.clip(self.assist_share, 0.0, 1.0)))

    @property
    def game_mode(self) -> Mode:
        """The mode's rules."""
        return modes.get(self.mode)

    @property
    def seconds(self) -> float:
        if self.round_seconds is not None:
            return float(self.round_seconds)
        return families.of_env(self.env).round_seconds


AgentAct = Callable[[np.ndarray], object]
Agents = AgentAct | dict[str, AgentAct]  # one agent, or a league's by driver id


class Turn:
    """The lanes of one turn stepped in lockstep from one step clock (sample and hold)."""

    def __init__(self, plan: TurnPlan, config: MatchConfig, agent: Agents | None, t0: float = 0.0,
                 render_mode: str | None = "rgb_array") -> None:
        if any(is_agent(p) for p in plan.players) and agent is None:
            raise UserError(f"mode {config.mode} needs an agent: give --policy FILE or use --mode solo")
        self.plan, self.config, self.agent = plan, config, agent
        self.assist_share = config.assist_share  # a runtime knob: Up / Down change it mid-turn
        self.lanes: list[Lane] = []
        for lane_plan in plan.lanes:
            arena = Arena(config.env, seed=plan.seed, render_mode=render_mode)
            self.lanes.append(Lane(lane_plan, arena, Limits(arena.env.action_space, config.max_rate)))
        self.dt = self.lanes[0].arena.dt
        self.clock = StepClock(self.dt, t0)
        self.total_steps = max(1, round(config.seconds / self.dt))
        centre = self.lanes[0].limits.centre()
        self.decisions: dict[str, Decision] = {
            p: Decision(centre, 0.0, "lost", False) for p in plan.humans
        }
        if self.lanes[0].limits.discrete and any(is_agent(p) for p in plan.players):
            raise UserError(f"{config.env} has no agent (a two-way env): use --mode solo, or --env cartpole")

    @property
    def done(self) -> bool:
        return self.clock.k >= self.total_steps

    @property
    def elapsed(self) -> float:
        return self.clock.k * self.dt

    @property
    def time_left(self) -> float:
        return max(0.0, (self.total_steps - self.clock.k) * self.dt)

    def observe(self, t: float, player: str, decision: Decision) -> None:
        """A decision made on a hand frame at time t: earlier steps keep the old one, then it holds."""
        self.observe_all(t, {player: decision})

    def observe_all(self, t: float, decisions: dict[str, Decision]) -> None:
        """Several players' decisions from one frame at time t (two hands in one picture)."""
        self.advance(t, inclusive=False)
        for player, decision in decisions.items():
            self.use(player, decision)
        self.advance(t, inclusive=True)

    def use(self, player: str, decision: Decision) -> None:
        """`player` drives with `decision` from now on (keys, mouse, or a hand)."""
        if player in self.decisions:
            self.decisions[player] = decision

    def advance(self, t: float, inclusive: bool = True) -> int:
        """Take every step due by time t (and left in the turn); returns how many."""
        n = min(self.clock.due(t, inclusive), self.total_steps - self.clock.k)
        for _ in range(n):
            self._step()
        return n

    def _step(self) -> None:
        t_k = round(self.clock.step_time() - self.clock.t0, 6)
        share = self.assist_share
        for lane in self.lanes:
            actions = []
            for p in lane.plan.drivers:
                raw = self._act(p, lane.arena.obs) if is_agent(p) else self.decisions[p].action
                a = lane.limits.clip(raw, lane.last.get(p), self.dt)
                lane.last[p] = a
                actions.append((p, a))
            action = _combine(lane.plan.combine, actions, share, lane.limits)
            lane.applied = action
            if len(actions) > 1:
                lane.driver_actions.append({p: action_as_list(a) for p, a in actions})
            obs = lane.arena.obs
            episode = len(lane.arena.episodes) - 1
            seed = lane.arena.episode.seed
            reward, ended = lane.arena.step(action)
            terminated = ended and lane.arena.episodes[-2].terminated
            truncated = ended and not terminated
            lane.transitions.add(seed, obs, action, reward, terminated, truncated, lane.arena.stepped_obs)
            lane.score.add(obs, reward, terminated, lane.arena.info)
            lane.observations.append([float(v) for v in np.ravel(obs)])
            human = next((self.decisions[p] for p in lane.plan.drivers if not is_agent(p)), None)
            lane.records.append(StepRecord(
                t_k, bool(human and human.hand), action_as_list(action), round(reward, 6),
                human.state if human else AGENT, episode,
            ))
        self.clock.advance()

    def _act(self, player: str, obs: np.ndarray):
        return self.agent[player](obs) if isinstance(self.agent, dict) else self.agent(obs)

    def scores(self) -> dict[str, Score]:
        return {lane.plan.owner: lane.score for lane in self.lanes}

    def close(self) -> None:
        for lane in self.lanes:
            lane.arena.close()


def solo_turn(env: str, seed: int = 0) -> Turn:
    """One person alone on `env` with no time limit: what a replay of a recorded clip runs."""
    config = MatchConfig(env=env, mode="solo", rounds=1, seed=seed, round_seconds=UNLIMITED_SECONDS)
    return Turn(plan_turns("solo", 1, seed)[0], config, agent=None)


def _combine(how: str, actions: Sequence[tuple[str, object]], share: float, limits: Limits):
    """The action sent to a lane's env from its drivers' (already limited) actions."""
    if how == "single":
        return actions[0][1]
    agent = np.asarray(next(a for p, a in actions if p == AGENT), dtype=np.float64)
    humans = [np.asarray(a, dtype=np.float64) for p, a in actions if p != AGENT]
    if how == "add":
        return limits.clip((agent + sum(humans)).astype(limits.space.dtype))
    total = share * np.mean(humans, axis=0) + (1.0 - share) * agent  # blend
    return limits.clip(total.astype(limits.space.dtype))


@dataclass
class TurnResult:
    plan: TurnPlan
    scores: dict[str, Score]

    def as_dict(self) -> dict:
        return {"round": self.plan.round, "turn": self.plan.turn, "seed": self.plan.seed,
                "scores": {k: v.as_dict() for k, v in self.scores.items()}}


class Match:
    """The turns of a match in order, and their results; decides rounds and who won."""

    def __init__(self, config: MatchConfig, names: dict[str, str] | None = None) -> None:
        self.config = config
        self.plans = plan_turns(config.mode, config.rounds, config.seed, config.players, config.agents)
        self.index = 0
        self.results: list[TurnResult] = []
        self.names = {"p1": "Player 1", "p2": "Player 2", AGENT: "Agent", "team": "Team"}
        self.names.update(names or {})

    @property
    def plan(self) -> TurnPlan:
        return self.plans[min(self.index, len(self.plans) - 1)]

    @property
    def finished(self) -> bool:
        return self.index >= len(self.plans)

    @property
    def family(self) -> families.Family:
        """The env family's rules."""
        return families.of_env(self.config.env)

    def start(self, agent: Agents | None, t0: float = 0.0, render_mode: str | None = "rgb_array") -> Turn:
        """The current turn, ready to step from time t0."""
        return Turn(self.plan, self.config, agent, t0, render_mode)

    def finish(self, turn: Turn) -> TurnResult:
        """Record a played turn and move on to the next."""
        result = TurnResult(turn.plan, turn.scores())
        self.results.append(result)
        self.index += 1
        return result

    def round_results(self, r: int) -> dict[str, Score]:
        """Every score of round r, by owner."""
        out: dict[str, Score] = {}
        for res in self.results:
            if res.plan.round == r:
                out.update(res.scores)
        return out

    def round_winner(self, r: int) -> str | None:
        """Who won round r: the best return of its competitors (None for a tie or no contest)."""
        scores = {k: v for k, v in self.round_results(r).items() if k != "team"}
        complete = sum(1 for res in self.results if res.plan.round == r) >= len(self.plans_of_round(r))
        return self.config.game_mode.round_winner(scores, complete, self.family)

    def plans_of_round(self, r: int) -> list[TurnPlan]:
        return [p for p in self.plans if p.round == r]

    def outcome(self) -> Outcome:
        """Who won the match and by how much, in numbers (gesture_gym.ui.text says it in words)."""
        return decide(self.results, self.round_winner, self.config.game_mode)
