"""Seeded evaluation: episode i starts from `reset(seed=seed + i)`."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import gymnasium as gym
import numpy as np


@dataclass(frozen=True)
class EvalResult:
    episodes: int
    seed: int
    returns: tuple[float, ...]

    @property
    def mean(self) -> float:
        return float(np.mean(self.returns))

    @property
    def std(self) -> float:
        return float(np.std(self.returns))

    @property
    def min(self) -> float:
        return float(np.min(self.returns))

    @property
    def max(self) -> float:
        return float(np.max(self.returns))

    def to_dict(self, with_returns: bool = True) -> dict[str, object]:
        d: dict[str, object] = {"episodes": self.episodes, "seed": self.seed, "mean": self.mean,
                                "std": self.std, "min": self.min, "max": self.max}
        if with_returns:
            d["returns"] = [round(r, 4) for r in self.returns]
        return d

    def line(self) -> str:
        return (f"mean {self.mean:.1f} +/- {self.std:.1f}, min {self.min:.1f}, max {self.max:.1f} "
                f"over {self.episodes} episodes (seeds {self.seed}-{self.seed + self.episodes - 1})")


def evaluate(
    act: Callable[[np.ndarray], np.ndarray], make_env: Callable[[], gym.Env],
    episodes: int = 100, seed: int = 1000, on_reset: Callable[[], None] | None = None,
) -> EvalResult:
    """Undiscounted returns of the deterministic `act`, one observation at a time (as in play);
    `on_reset()` runs at each episode's start (an agent with a memory forgets)."""
    if episodes < 1:
        raise ValueError("evaluate at least one episode")
    env = make_env()
    returns = []
    try:
        for i in range(episodes):
            obs, _ = env.reset(seed=seed + i)
            if on_reset is not None:
                on_reset()
            total, done = 0.0, False
            while not done:
                obs, r, terminated, truncated, _ = env.step(act(obs))
                total += float(r)
                done = terminated or truncated
            returns.append(total)
    finally:
        env.close()
    return EvalResult(episodes, seed, tuple(returns))
