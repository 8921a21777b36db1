"""A trained actor with its manifest: what every policy file, ours or another library's, loads as."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
import torch

from gesture_gym.agents.networks import Actor
from gesture_gym.envs.checked import checked_env


class Policy:
    """A trained actor: `act(obs)` -> action in the env's action space (deterministic, no grad)."""

    def __init__(self, actor: Actor, manifest: dict[str, Any], path: Path | None = None) -> None:
        self.actor = actor.eval().requires_grad_(False)
        self.manifest = manifest
        self.path = path
        self.low = np.asarray(manifest["action_low"], np.float32)
        self.high = np.asarray(manifest["action_high"], np.float32)
        self.obs_dim = int(manifest["observation_dim"])

    @property
    def env_name(self) -> str:
        return str(self.manifest["env"]["name"])

    @property
    def env_id(self) -> str:
        return str(self.manifest["env"]["id"])

    @property
    def env_kwargs(self) -> dict[str, Any]:
        return dict(self.manifest["env"].get("kwargs", {}))

    def make_env(self, render_mode: str | None = None) -> gym.Env:
        """The env this policy was trained on (its manifest's, checked against the app's list)."""
        from gesture_gym.envs import make

        spec = checked_env(self.env_name, self.env_id, self.env_kwargs)
        env = make(spec.name, render_mode=render_mode, **self.env_kwargs)
        from gesture_gym.agents.delay import DelayedAction, manifest_delay

        steps = manifest_delay(self.manifest)
        return DelayedAction(env, steps) if steps else env

    def act(self, obs: np.ndarray) -> np.ndarray:
        """The action for one observation `(obs_dim,)`, or actions for rows `(n, obs_dim)`."""
        x = np.asarray(obs, dtype=np.float32)
        if x.shape[-1:] != (self.obs_dim,) or x.ndim > 2:
            raise ValueError(f"expected an observation of shape ({self.obs_dim},), got {x.shape}")
        with torch.inference_mode():
            a = self.actor(torch.from_numpy(x)).numpy()
        if not np.isfinite(a).all():
            from gesture_gym.agents.bounded import NonFiniteAction

            where = f"{self.path}" if self.path is not None else "the agent"
            raise NonFiniteAction(f"{where} gives a non-finite action (NaN or infinity) on an observation: "
                                  "it cannot play; retrain it or check its weights")
        return np.clip(a, self.low, self.high)
