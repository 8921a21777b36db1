"""Critic files (for value maps); the ladder's snapshots are written by the training service.

A critic file `NAME-critic.pt` is a plain state dict of the critic MLP on concat(obs, action),
named in the policy manifest's "critic" entry with its layer sizes and checksum.
"""

from __future__ import annotations

import hashlib
import io
from pathlib import Path
from typing import Any

import numpy as np
import torch

from gesture_gym.agents.mlp import MLP
from gesture_gym.atomic import write_bytes
from gesture_gym.errors import UserError


def critic_path(policy_path: str | Path) -> Path:
    p = Path(policy_path)
    return p.with_name(f"{p.stem}-critic.pt")


def save_critic(policy_path: str | Path, trainer: Any, state: dict[str, torch.Tensor] | None = None
                ) -> dict[str, Any]:
    """Write the trainer's critic (or `state`) beside `policy_path`; returns its manifest entry."""
    if state is None:
        best = trainer.best
        state = best["critic"] if best and "critic" in best else trainer.agent.critic.state_dict()
    buf = io.BytesIO()
    torch.save({k: v.detach().cpu().contiguous().clone() for k, v in state.items()}, buf)
    path = critic_path(policy_path)
    write_bytes(path, buf.getvalue())
    return {"weights": path.name, "sha256": hashlib.sha256(buf.getvalue()).hexdigest(),
            "sizes": list(trainer.agent.critic.sizes), "input": "concat(observation, action)"}


def load_critic(policy_path: str | Path, manifest: dict[str, Any]) -> MLP:
    """The critic a policy manifest names, checked against its checksum (UserError if absent)."""
    entry = manifest.get("critic")
    if not isinstance(entry, dict):
        raise UserError(f"{policy_path} has no critic beside it: train with --with-critic")
    path = Path(policy_path).with_name(str(entry["weights"]))
    try:
        data = path.read_bytes()
    except OSError:
        raise UserError(f"critic file {path} is missing: keep it beside its policy") from None
    if hashlib.sha256(data).hexdigest() != entry["sha256"]:
        raise UserError(f"{path} does not match its policy manifest: use the files written together")
    state = torch.load(io.BytesIO(data), map_location="cpu", weights_only=True)
    critic = MLP(entry["sizes"])
    critic.load_state_dict(state)
    return critic


def q_values(critic: MLP, obs: np.ndarray, actions: np.ndarray) -> np.ndarray:
    """Q(s, a) for rows of observations and actions, shape (n,)."""
    x = np.concatenate([np.asarray(obs, np.float32), np.asarray(actions, np.float32)], axis=1)
    return critic(x)[:, 0]
