"""The one place a policy manifest is built: the run's part (env, spaces, network, settings,
training, versions) and the policy's (how it was selected, its evaluation, its command)."""

from __future__ import annotations

import platform
import time
from typing import Any

import gymnasium as gym
import numpy as np
import torch

import gesture_gym


def versions() -> dict[str, str]:
    return {"gesture_gym": gesture_gym.__version__, "python": platform.python_version(),
            "torch": torch.__version__, "numpy": np.__version__, "gymnasium": gym.__version__}


def run_manifest(trainer: Any) -> dict[str, Any]:
    """Everything about a Trainer's run a policy manifest records."""
    cfg = trainer.config
    manifest = {
        "algorithm": "TD3" if cfg.td3 else "DDPG",
        "env": {"name": trainer.spec.name, "id": trainer.spec.env_id,
                "kwargs": dict(trainer.spec.kwargs)},
        "observation_dim": trainer.obs_dim,
        "action_low": trainer.low.tolist(),
        "action_high": trainer.high.tolist(),
        "network": {"hidden": list(cfg.hidden), "activation": "relu",
                    "output": "tanh * action_scale + action_offset"},
        "hyperparameters": cfg.to_dict(),
        "training": {
            "seed": trainer.seed, "episodes": trainer.episode, "steps": trainer.steps,
            "updates": trainer.agent.updates, "wall_seconds": round(trainer.wall, 3),
            "bootstrap": ("page bug: time limits treated as terminal" if cfg.truncation_as_terminal
                          else "masks terminated only (time limits bootstrap)"),
            "final_moving_avg": trainer.history[-1].moving_avg if trainer.history else None,
        },
        "versions": versions(),
    }
    if "init" in trainer.meta:  # the policy it started from (--init)
        manifest["training"]["init"] = trainer.meta["init"]
    return manifest


def policy_manifest(trainer: Any, *, selection: dict[str, Any] | None, evaluation: Any,
                    command: str, entries: dict[str, Any] | None = None) -> dict[str, Any]:
    """A written policy's manifest: the run's part, then `selection`, the `evaluation` (an
    EvalResult), the `command` that makes it, the time, and callbacks' `entries` on top."""
    manifest = run_manifest(trainer)
    if selection is not None:
        manifest["selection"] = selection
    manifest["evaluation"] = evaluation.to_dict()
    manifest["command"] = command
    manifest["created"] = time.strftime("%Y-%m-%dT%H:%M:%S%z")
    for key, value in (entries or {}).items():
        if key == "training":
            manifest["training"].update(value)
        else:
            manifest[key] = value
    return manifest
