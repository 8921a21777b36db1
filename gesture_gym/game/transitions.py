"""Every step of a lane as offline-RL data keeps it: observation, action, reward, end flags, at full precision.

The results files round actions and rewards for reading; a dataset (gesture_gym/datasets) needs what
the env really got and gave, and the observation an episode ended on (the arena resets at once).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


@dataclass
class EpisodeSteps:
    """One episode of a lane: its seed, the observations acted on, and what each step did."""

    seed: int
    observations: list[np.ndarray] = field(default_factory=list)
    actions: list[np.ndarray] = field(default_factory=list)
    rewards: list[float] = field(default_factory=list)
    terminated: bool = False
    truncated: bool = False
    final_observation: np.ndarray | None = None  # set when the env ended the episode

    @property
    def ended(self) -> bool:
        return self.final_observation is not None


class Transitions:
    """A lane's episodes, step by step (Turn._step adds each step)."""

    def __init__(self) -> None:
        self.episodes: list[EpisodeSteps] = []

    def add(self, seed: int, obs, action, reward: float, terminated: bool, truncated: bool,
            next_obs) -> None:
        """One step from `obs` with `action`; `next_obs` is where the env left it (kept if it ended)."""
        if not self.episodes or self.episodes[-1].ended or self.episodes[-1].seed != seed:
            self.episodes.append(EpisodeSteps(seed))
        ep = self.episodes[-1]
        ep.observations.append(np.array(obs, copy=True))
        ep.actions.append(np.array(action, copy=True))
        ep.rewards.append(float(reward))
        if terminated or truncated:
            ep.terminated, ep.truncated = bool(terminated), bool(truncated)
            ep.final_observation = np.array(next_obs, copy=True)
