"""A player's tally over one round: the return, steps, falls, time upright; its family's rules
(gesture_gym.game.families) read it: points, the board's figure, a 0-100 score where there is one."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from gesture_gym.game import families
from gesture_gym.game.families import Family


def kind_of(env_name: str) -> str:
    """The name of the family whose rules score the env ('other': scored by its return)."""
    return families.of_env(env_name).name


def is_upright(kind: str, obs: np.ndarray) -> bool:
    """Whether the family called `kind` counts the state as upright."""
    return families.get(kind).upright(obs)


@dataclass
class Score:
    """A player's tally over one round (it may span several episodes), read by its family's rules."""

    rules: Family | str  # a family's rules, or its name
    dt: float
    anchors: tuple[float, float] | None = None  # a normalised score's 0 and 100 (None: the family's)
    ret: float = 0.0
    steps: int = 0
    upright_steps: int = 0
    falls: int = 0  # episodes that ended by failing (CartPole's pole or cart out of bounds)
    knockdowns: int = 0  # times it went from upright to not (if the family counts crossings)
    swing_ups: int = 0  # times it went from not upright to upright (a sound cue)
    streak: int = 0  # steps since the last fall
    best_streak: int = 0  # the longest run of steps without a fall, this one included
    sums: dict[str, float] = field(default_factory=dict)  # the family's info sums (HVAC's bill)
    _was_upright: bool = field(default=False, repr=False)

    def __post_init__(self) -> None:
        if isinstance(self.rules, str):
            self.rules = families.get(self.rules)
        if self.anchors is None:
            self.anchors = self.rules.anchors(None)
        self.sums = {k: float(self.sums.get(k, 0.0)) for k in self.rules.info_sums}

    @classmethod
    def for_env(cls, env_name: str, dt: float) -> Score:
        rules = families.of_env(env_name)
        return cls(rules, dt, rules.anchors(env_name))

    @property
    def kind(self) -> str:
        """The name of the family whose rules score this."""
        return self.rules.name

    def add(self, obs: np.ndarray, reward: float, terminated: bool, info: dict | None = None) -> None:
        """One env step: the observation it acted on, its reward, whether it failed, and its info."""
        self.ret += float(reward)
        if info:
            for k in self.sums:
                self.sums[k] += float(info[k])
        self.steps += 1
        up = not terminated and self.rules.upright(obs)
        self.upright_steps += up
        if self.rules.counts_crossings and self._was_upright and not up:
            self.knockdowns += 1
        if self.rules.counts_crossings and up and not self._was_upright:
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
        return self.rules.upright_s(self)

    @property
    def normalised(self) -> float | None:
        """The 0-100 score, None for a family without one."""
        return self.rules.normalised(self)

    @property
    def points(self) -> float:
        """What decides who won (higher is better): the family's (the return, CartPole's balance)."""
        return self.rules.points(self)

    @property
    def board_score(self) -> float | None:
        """The scoreboard's figure (higher is better), None for a family without one."""
        return self.rules.board_score(self)

    @classmethod
    def total(cls, scores: list[Score]) -> Score:
        """Several rounds' scores added up (for CartPole: the sum of each round's longest balance)."""
        out = cls(scores[0].rules, scores[0].dt, scores[0].anchors)
        for s in scores:
            out.ret += s.ret
            out.steps += s.steps
            out.upright_steps += s.upright_steps
            out.falls += s.falls
            out.knockdowns += s.knockdowns
            out.best_streak += s.best_streak
            for k in out.sums:
                out.sums[k] += s.sums.get(k, 0.0)
        return out

    def as_dict(self) -> dict:
        out = {"return": round(self.ret, 6), "steps": self.steps, "falls": self.falls,
               "upright_s": round(self.upright_s, 6), "knockdowns": self.knockdowns}
        out.update(self.rules.extra(self))
        return out
