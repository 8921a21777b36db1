"""Acrobot-v1 behind a Box(-1, 1) action: a three-way chooser with hysteresis picks its torque.

Hand, keys and the DDPG agent all act through this one action space, so they play the same game:
value > +on -> torque +1, value < -on -> torque -1, |value| < off -> no torque, kept in between.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from gymnasium import spaces
from gymnasium.envs.classic_control.acrobot import AcrobotEnv

from gesture_gym.envs.choosers import ThreeWay

TORQUES = (-1.0, 0.0, 1.0)  # Acrobot-v1's AVAIL_TORQUE, by action index


class AcrobotContinuousEnv(AcrobotEnv):
    """Acrobot-v1 (same dynamics, reward, termination) with a Box(-1, 1, (1,)) action."""

    def __init__(self, render_mode: str | None = None, on: float = 0.4, off: float = 0.2) -> None:
        super().__init__(render_mode=render_mode)
        self.action_space = spaces.Box(-1.0, 1.0, (1,), np.float32)
        self.chooser = ThreeWay(on, off)

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        self.chooser.reset()
        return super().reset(seed=seed, options=options)

    def step(self, action):
        a = np.asarray(action, dtype=np.float64).reshape(-1)
        if a.shape != (1,) or not np.isfinite(a[0]):
            raise ValueError(f"expected one finite action value, got {action!r}")
        choice = self.chooser(float(np.clip(a[0], -1.0, 1.0)))
        obs, reward, terminated, truncated, info = super().step(choice)
        return obs, reward, terminated, truncated, {**info, "choice": choice,
                                                    "torque": TORQUES[choice]}
