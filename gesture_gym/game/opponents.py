"""Who the human plays against: the shipped DDPG policy for the env, else a classic controller.

The game says which it is, and when a policy plays an env it was not trained on (a gentler preset).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np

from gesture_gym import envs
from gesture_gym.errors import UserError
from gesture_gym.game import families
from gesture_gym.game.ratings import Competitor, agent


@dataclass
class Opponent:
    """An agent: `act(obs) -> action` in the env's action space (deterministic)."""

    name: str  # what the screen calls it
    act: Callable[[np.ndarray], Any]
    note: str = ""  # e.g. "trained on cartpole: off its training conditions"
    trained_env: str | None = None
    who: Competitor | None = None  # its identity for the ratings (by file content); None: unrated


def classic_opponent(env_name: str) -> Opponent | None:
    """The hand-written controller for the env's family, or None when there is none."""
    spec = envs.get_spec(env_name)
    act = families.get(spec.family).classic(spec)
    if act is None:
        return None
    return Opponent("classic controller", act, "no trained policy found: a hand-written one",
                    who=Competitor(f"agent:classic:{spec.family}", "classic controller", "agent"))


def _policy_env(manifest: dict[str, Any]) -> str | None:
    """The short env name a policy manifest names (by name, or by id and kwargs)."""
    env = manifest.get("env")
    if not isinstance(env, dict):
        return None
    if env.get("name") in envs.ENVS and envs.ENVS[env["name"]].kwargs == (env.get("kwargs") or {}):
        return str(env["name"])
    for spec in envs.ENVS.values():
        if spec.env_id == env.get("id") and spec.kwargs == (env.get("kwargs") or {}):
            return spec.name
    return None


def policy_opponent(env_name: str, path: str | Path) -> Opponent:
    """The DDPG policy in `path` playing `env_name` (UserError if it cannot be loaded)."""
    from gesture_gym.agents.policy import load_policy

    policy = load_policy(path, env_name)
    path = getattr(policy, "path", None) or path  # a kept agent's bare name, resolved to its file
    probe = envs.spaces(env_name)
    obs_shape, space = probe.observation.shape, probe.action
    low = np.asarray(getattr(policy, "low", space.low))
    high = np.asarray(getattr(policy, "high", space.high))
    if getattr(policy, "obs_dim", obs_shape[0]) != obs_shape[0] or low.shape != space.low.shape \
            or not (np.allclose(low, space.low) and np.allclose(high, space.high)):
        raise UserError(_mismatch(path, env_name, policy))
    manifest = getattr(policy, "manifest", {}) or {}
    if "source" in manifest:  # an SB3 or CleanRL file: its env is the one the user named
        return Opponent(f"{manifest['label']} agent", policy.act, f"from {Path(path).name}", env_name,
                        agent(path, f"{manifest['label']} {Path(path).name}"))
    trained = _policy_env(manifest)
    note = f"trained on {trained}" if trained else "trained on an unknown env"
    if trained != envs.get_spec(env_name).name:  # `Pendulum-v1` is the pendulum preset
        note += f": off its training conditions on {env_name}"
    if manifest.get("algorithm") == "behaviour cloning":  # gesture-gym clone: the class's own play
        return Opponent("the class", policy.act, f"a clone of {manifest.get('clone', {}).get('dataset', '?')}",
                        trained, agent(path, f"class {Path(path).name}"))
    return Opponent("DDPG agent", policy.act, note, trained, agent(path, f"DDPG {Path(path).name}"))


def _mismatch(path: str | Path, env_name: str, policy: Any) -> str:
    """Why a policy's observation or action does not fit `env_name`, and what to do instead."""
    from gesture_gym.agents.delay import manifest_delay

    trained = _policy_env(getattr(policy, "manifest", {}) or {})
    steps = manifest_delay(getattr(policy, "manifest", {}) or {})
    if steps and trained is not None and envs.get_spec(trained).family == envs.get_spec(env_name).family:
        ms = steps * envs.spaces(env_name).dt * 1000
        return (f"{path} was trained under a delay of {ms:.0f} ms (it sees its actions in flight), so it "
                f"plays only with that delay: `gesture-gym play --env {env_name} --policy {path} "
                f"--agent-delay {ms:.0f}`")
    if trained is not None and trained != env_name:
        return f"{path} was trained on {trained}, not {env_name}: play it with --env {trained}"
    return (f"{path} does not fit {env_name} (another observation size or action range): give a "
            f"policy trained on {env_name}")


def family(env_name: str) -> str:
    """The env whose shipped policy a preset falls back on: 'cartpole-gentle' -> 'cartpole'."""
    return envs.get_spec(env_name).family


def default_policy(env_name: str) -> Path | None:
    """The shipped policy a game without --policy plays: the env's, else its family's (None)."""
    from gesture_gym.agents.policy import shipped_policy

    for name in dict.fromkeys((env_name, family(env_name))):
        if name not in envs.ENVS:
            continue
        try:
            path = Path(shipped_policy(name))
        except (UserError, OSError, KeyError, ValueError):
            continue
        if path.is_file():
            return path
    return None


def load_opponent(env_name: str, policy: str | Path | None = None) -> Opponent:
    """The agent for `env_name`: `policy` if given, else the shipped policy for the env (or for its
    family, off its training conditions), else a classic controller."""
    continuous = isinstance(envs.spaces(env_name).action, gym.spaces.Box)
    if not continuous:
        raise UserError(f"no agent can play {env_name} (a choice of moves, not a force): use --mode "
                        f"solo, or the continuous env")
    if policy is not None:
        return policy_opponent(env_name, policy)
    path = default_policy(env_name)
    if path is not None:
        return policy_opponent(env_name, path)
    classic = classic_opponent(env_name)
    if classic is None:
        raise UserError(f"no agent can play {env_name}: train one with `gesture-gym train --env "
                        f"{env_name}`, or use --mode solo")
    return classic
