"""A run that starts from a trained policy (`gesture-gym train --init POLICY`): its actor, and its
critic if `--with-critic` wrote one beside it, become the networks and targets the run begins with.

The buffer, optimisers and schedule start fresh: this polishes a policy, it does not resume a run.
An undelayed policy may start a run under `--delay-steps D`: the first-layer weights on the D
actions in flight (appended to the observation) start at zero, so it begins as the undelayed policy
acting on a state D steps old, and learns to use what is in flight.
"""

from __future__ import annotations

import hashlib
from pathlib import Path
from typing import Any

import torch

from gesture_gym.agents.ddpg import DDPGConfig
from gesture_gym.agents.mlp import MLP
from gesture_gym.errors import UserError


def _hidden(manifest: dict[str, Any]) -> tuple[int, ...]:
    return tuple(int(h) for h in manifest["network"]["hidden"])


def check_init(path: Path, env_name: str, config: DDPGConfig) -> dict[str, Any]:
    """The init policy's manifest, once it is known to fit this run (a one-line UserError if
    not: missing, unreadable, another env, other layer sizes or another delay)."""
    from gesture_gym.agents.policy import load_policy

    if path.suffix != ".pt":
        raise UserError(f"--init {path}: give a policy .pt written by `gesture-gym train`")
    manifest = load_policy(path).manifest
    trained_on = manifest["env"]["name"]
    if trained_on != env_name:
        raise UserError(f"--init {path} was trained on {trained_on}, not {env_name}: "
                        f"give a {env_name} policy or --env {trained_on}")
    if not _hidden(manifest):  # a class clone may be a linear map (or the constant)
        raise UserError(f"--init {path} is a linear policy (no hidden layers): DDPG cannot start from it; "
                        "train without --init")
    if _hidden(manifest) != config.hidden:
        sizes = " ".join(str(h) for h in _hidden(manifest))
        raise UserError(f"--init {path} has hidden layers {sizes}: add --hidden {sizes}")
    delay = int(manifest.get("hyperparameters", {}).get("delay_steps", 0))
    if delay not in (0, config.delay_steps):
        raise UserError(f"--init {path} was trained with --delay-steps {delay}: "
                        f"give --delay-steps {delay}, or an undelayed policy")
    if isinstance(manifest.get("critic"), dict):
        from gesture_gym.agents.snapshots import load_critic

        load_critic(path, manifest)  # present and matching its checksum, or a UserError now
    return manifest


def _widen(state: dict[str, torch.Tensor], at: int, extra: int) -> dict[str, torch.Tensor]:
    """`state` with `extra` zero input columns inserted at column `at` of the first layer."""
    w = state["net.0.weight"]
    if extra == 0:
        return state
    zeros = torch.zeros(w.shape[0], extra, dtype=w.dtype)
    return {**state, "net.0.weight": torch.cat([w[:, :at], zeros, w[:, at:]], dim=1)}


def warm_start(trainer: Any, path: Path, manifest: dict[str, Any]) -> dict[str, Any]:
    """Load the actor (and critic, if there is one) of policy `path` into `trainer`'s agent and
    its targets; returns what the run's manifest records about it."""
    from gesture_gym.agents.snapshots import load_critic

    data = path.read_bytes()
    agent = trainer.agent
    src_obs = int(manifest["observation_dim"])
    in_flight = agent.obs_dim - src_obs  # 0 unless an undelayed policy starts a delayed run
    state = _widen(torch.load(path, map_location="cpu", weights_only=True), src_obs, in_flight)
    try:
        agent.actor.load_state_dict(state)
    except (KeyError, ValueError) as exc:
        raise UserError(f"--init {path} does not fit this run ({exc}): give a policy with the "
                        "same env and layer sizes") from None
    agent.actor_target.copy_from(agent.actor)
    entry: dict[str, Any] = {"policy": path.as_posix(),
                             "weights_sha256": hashlib.sha256(data).hexdigest(), "critic": None,
                             "in_flight_inputs_zeroed": in_flight}
    if isinstance(manifest.get("critic"), dict):
        critic = load_critic(path, manifest)
        if in_flight:
            wide = MLP((critic.sizes[0] + in_flight, *critic.sizes[1:]))
            wide.load_state_dict(_widen(critic.state_dict(), src_obs, in_flight))
            critic = wide
        if critic.sizes != agent.critic.sizes:
            raise UserError(f"--init {path}: its critic has layers {list(critic.sizes)}, this run "
                            f"{list(agent.critic.sizes)}: give a policy with the same layer sizes")
        agent.critic.copy_from(critic)
        agent.critic_target.copy_from(agent.critic)
        entry["critic"] = manifest["critic"]["sha256"]
    return entry
