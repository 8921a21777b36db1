"""Scores a class reads: the return, time upright (Pendulum) or balanced (CartPole), a 0-100 score.

A round may span several episodes (a fallen CartPole restarts at once), so CartPole is scored by
its longest balance, and the falls are counted.

Pendulum's normalised score puts doing nothing (about -1210 an episode, ../shared/ANCHORS.md) at 0 and
near the best possible (about -150) at 100, per 200-step episode, so rounds of any length compare.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from gesture_gym import envs

PENDULUM_NOTHING = -1210.0  # zero torque, random starts, g = 9.81 (mean episode return)
PENDULUM_BEST = -150.0  # near the best possible on average
# (doing nothing, near the best) per Pendulum preset. g = 4, measured here over seeds 0-199: zero
# torque -1088.7, the energy-pump + PD controller (gesture_gym.game.opponents) -84.2 (at g = 9.81 the same
# measurement gives -1225.5 and -149.8, in line with the reference figures above).
PENDULUM_ANCHORS = {"pendulum": (PENDULUM_NOTHING, PENDULUM_BEST), "pendulum-gentle": (-1089.0, -84.0)}
PENDULUM_EPISODE_STEPS = 200
UPRIGHT_DEG = 20.0  # the pendulum counts as upright within this many degrees of the top


def pendulum_score(ret: float, steps: int, nothing: float = PENDULUM_NOTHING,
                   best: float = PENDULUM_BEST) -> float:
    """0 = doing nothing, 100 = near the best possible; the return scaled to a 200-step episode."""
    if steps <= 0:
        return 0.0
    per_episode = ret / steps * PENDULUM_EPISODE_STEPS
    return 100.0 * (per_episode - nothing) / (best - nothing)


SCORED_FAMILIES = ("pendulum", "cartpole", "hvac")  # families with scores of their own; the rest: the return


def kind_of(env_name: str) -> str:
    """'pendulum', 'cartpole' or 'other': which score rules apply to the env (by its family)."""
    family = envs.get_spec(env_name).family
    return family if family in SCORED_FAMILIES else "other"


def is_upright(kind: str, obs: np.ndarray) -> bool:
    """Pendulum within UPRIGHT_DEG of the top (obs = cos, sin, speed); a CartPole that is alive."""
    if kind == "pendulum":
        return float(obs[0]) >= math.cos(math.radians(UPRIGHT_DEG))
    return True


@dataclass
class Score:
    """A player's tally over one round (it may span several episodes)."""

    kind: str
    dt: float
    anchors: tuple[float, float] = (PENDULUM_NOTHING, PENDULUM_BEST)  # Pendulum's 0 and 100
    ret: float = 0.0
    steps: int = 0
    upright_steps: int = 0
    falls: int = 0  # episodes that ended by failing (CartPole's pole or cart out of bounds)
    knockdowns: int = 0  # times the pendulum went from upright to not (the disturb mode's count)
    swing_ups: int = 0  # times the pendulum went from not upright to upright (a sound cue)
    streak: int = 0  # steps since the last fall
    best_streak: int = 0  # the longest run of steps without a fall, this one included
    discomfort_kh: float = 0.0  # HVAC: K*h outside the comfort band
    energy_kwh: float = 0.0  # HVAC: the heat pump's electricity
    cost: float = 0.0  # HVAC: that electricity at its time-of-use price
    _was_upright: bool = field(default=False, repr=False)

    @classmethod
    def for_env(cls, env_name: str, dt: float) -> Score:
        return cls(kind_of(env_name), dt, PENDULUM_ANCHORS.get(env_name, PENDULUM_ANCHORS["pendulum"]))

    def add(self, obs: np.ndarray, reward: float, terminated: bool, info: dict | None = None) -> None:
        """One env step: the observation it acted on, its reward, whether it failed, and its info."""
        self.ret += float(reward)
        if self.kind == "hvac" and info:
            self.discomfort_kh += float(info["discomfort_kh"])
            self.energy_kwh += float(info["energy_kwh"])
            self.cost += float(info["cost"])
        self.steps += 1
        up = not terminated and is_upright(self.kind, obs)
        self.upright_steps += up
        if self.kind == "pendulum" and self._was_upright and not up:
            self.knockdowns += 1
        if self.kind == "pendulum" and up and not self._was_upright:
            self.swing_ups += 1
        self._was_upright = up
        self.streak += 1
        self.best_streak = max(self.best_streak, self.streak)
        if terminated:
            self.falls += 1
            self.streak = 0

    @property
    def seconds(self) -> float:
        return self.steps * self.dt

    @property
    def upright_s(self) -> float:
        """Seconds upright (Pendulum), or the longest balance without a fall (CartPole)."""
        if self.kind == "cartpole":
            return self.best_streak * self.dt
        return self.upright_steps * self.dt

    @property
    def normalised(self) -> float | None:
        """The 0-100 Pendulum score, None for other envs."""
        return pendulum_score(self.ret, self.steps, *self.anchors) if self.kind == "pendulum" else None

    @property
    def points(self) -> float:
        """What decides who won (higher is better): the return; for CartPole, whose return only
        counts steps (a fallen pole restarts), the longest balance."""
        return self.upright_s if self.kind == "cartpole" else self.ret

    @property
    def board_score(self) -> float | None:
        """The scoreboard's figure: the 0-100 score (Pendulum), the longest balance (CartPole), the
        return (HVAC: minus discomfort and cost, so higher is better as everywhere)."""
        if self.kind == "pendulum":
            return self.normalised
        if self.kind == "hvac":
            return self.ret
        return self.upright_s if self.kind == "cartpole" else None

    @classmethod
    def total(cls, scores: list[Score]) -> Score:
        """Several rounds' scores added up (for CartPole: the sum of each round's longest balance)."""
        out = cls(scores[0].kind, scores[0].dt, scores[0].anchors)
        for s in scores:
            out.ret += s.ret
            out.steps += s.steps
            out.upright_steps += s.upright_steps
            out.falls += s.falls
            out.knockdowns += s.knockdowns
            out.best_streak += s.best_streak
            out.discomfort_kh += s.discomfort_kh
            out.energy_kwh += s.energy_kwh
            out.cost += s.cost
        return out

    def as_dict(self) -> dict:
        out = {"return": round(self.ret, 6), "steps": self.steps, "falls": self.falls,
               "upright_s": round(self.upright_s, 6), "knockdowns": self.knockdowns}
        if self.kind == "pendulum":
            out["score"] = round(float(self.normalised), 3)
        if self.kind == "hvac":
            out.update(discomfort_kh=round(self.discomfort_kh, 6), energy_kwh=round(self.energy_kwh, 6),
                       cost=round(self.cost, 6))
        return out
