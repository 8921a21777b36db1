"""The Arena: one env stepped at its physical rate, its episodes reset and counted, seeded."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from gesture_gym import envs


@dataclass(frozen=True)
class StepRecord:
    """One env step as results files keep it: time, hand seen, action, reward, hand state, episode."""

    t: float
    hand: bool
    action: list[float]
    reward: float
    state: str
    episode: int

    def as_dict(self) -> dict:
        return {"t": self.t, "hand": self.hand, "action": self.action, "reward": self.reward,
                "state": self.state, "episode": self.episode}


@dataclass
class Episode:
    """One finished (or running) episode: its seed, return and length."""

    seed: int
    ret: float = 0.0
    steps: int = 0
    terminated: bool = False
    truncated: bool = False

    def as_dict(self) -> dict[str, Any]:
        return {
            "seed": self.seed, "return": round(self.ret, 6), "steps": self.steps,
            "terminated": self.terminated, "truncated": self.truncated,
        }


@dataclass
class Arena:
    """Steps `env_name` with given actions; episode j starts from `reset(seed=seed + j)`."""

    env_name: str
    seed: int = 0
    render_mode: str | None = "rgb_array"
    overrides: dict[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        self.spec = envs.get_spec(self.env_name)
        self.env = envs.make(self.env_name, render_mode=self.render_mode, **self.overrides)
        self.dt = envs.step_period(self.env)
        self.episodes: list[Episode] = []
        self._new_episode()

    def _new_episode(self) -> None:
        seed = self.seed + len(self.episodes)
        self.obs, self.info = self.env.reset(seed=seed)
        self.episodes.append(Episode(seed))
        self.version = getattr(self, "version", 0) + 1  # bumps whenever the state changes

    @property
    def episode(self) -> Episode:
        return self.episodes[-1]

    def step(self, action: np.ndarray | int) -> tuple[float, bool]:
        """Step once; if the episode ends, start the next one. Returns (reward, episode_ended)."""
        self.obs, reward, terminated, truncated, self.info = self.env.step(action)
        self.stepped_obs = self.obs  # what the step gave, before a reset replaces self.obs
        ep = self.episode
        ep.ret += float(reward)
        ep.steps += 1
        ep.terminated, ep.truncated = bool(terminated), bool(truncated)
        self.version += 1
        if terminated or truncated:
            self._new_episode()
            return float(reward), True
        return float(reward), False

    def render(self) -> np.ndarray:
        return self.env.render()

    def close(self) -> None:
        """Close the env without taking a live window down with it."""
        envs.close_under_window(self.env)

