"""Agents from the ecosystem: Stable-Baselines3 zips and CleanRL DDPG/TD3 saves, read without pickles.

Only tensors (`torch.load(weights_only=True)`) and plain JSON are read; the network is rebuilt from
the state dict's shapes and the env's spaces are taken from the env the user names (`--env`).
"""

from __future__ import annotations

import io
import itertools
import pickle
import warnings
from pathlib import Path
from typing import Any

import numpy as np
import torch
from torch import nn

from gesture_gym.agents.bounded import check_state, check_torch_archive, probe_actions
from gesture_gym.agents.formats import supported
from gesture_gym.agents.trained import Policy
from gesture_gym.errors import UserError

MAX_BYTES = 256 * 1024 * 1024  # a policy for these envs is a few MB: refuse anything far bigger
ACTIVATIONS: dict[str, type[nn.Module]] = {
    "ReLU": nn.ReLU, "Tanh": nn.Tanh, "ELU": nn.ELU, "LeakyReLU": nn.LeakyReLU, "GELU": nn.GELU,
    "SiLU": nn.SiLU, "Sigmoid": nn.Sigmoid, "Softplus": nn.Softplus, "Identity": nn.Identity,
}


class MLPActor(nn.Module):
    """Linear/activation layers, a last Linear, then tanh rescaled to [low, high] (or left raw)."""

    def __init__(self, layers: Layers, activation: str, squash: bool,
                 low: np.ndarray, high: np.ndarray) -> None:
        super().__init__()
        mods: list[nn.Module] = []
        for i, (w, b) in enumerate(layers):
            lin = nn.Linear(w.shape[1], w.shape[0])
            with torch.no_grad():
                lin.weight.copy_(w)
                lin.bias.copy_(b)
            mods.append(lin)
            if i < len(layers) - 1:
                mods.append(ACTIVATIONS[activation]())
        self.net = nn.Sequential(*mods)
        self.squash = squash
        low_t, high_t = torch.as_tensor(low, dtype=torch.float32), torch.as_tensor(high, dtype=torch.float32)
        self.register_buffer("action_scale", (high_t - low_t) / 2)
        self.register_buffer("action_offset", (high_t + low_t) / 2)

    @property
    def hidden(self) -> list[int]:
        return [m.out_features for m in self.net if isinstance(m, nn.Linear)][:-1]

    def forward(self, obs: torch.Tensor) -> torch.Tensor:
        out = self.net(obs)
        return torch.tanh(out) * self.action_scale + self.action_offset if self.squash else out


Layers = list[tuple[torch.Tensor, torch.Tensor]]


def linear_chain(state: dict[str, torch.Tensor], prefixes: list[str]) -> Layers:
    """The (weight, bias) pairs under `prefixes` in order; KeyError/ValueError if they do not chain."""
    layers = [(state[f"{p}weight"], state[f"{p}bias"]) for p in prefixes]
    for p, (w, b) in zip(prefixes, layers, strict=True):  # every layer a matrix and its bias vector
        if w.ndim != 2 or b.ndim != 1 or b.shape != (w.shape[0],) or min(w.shape) < 1:
            raise ValueError(f"{p}weight of shape {tuple(w.shape)} with a bias of {tuple(b.shape)}")
    for (w, _), (w_next, _) in itertools.pairwise(layers):
        if w_next.shape[1] != w.shape[0]:
            raise ValueError("layer shapes do not chain")
    if not all(bool(torch.isfinite(t).all()) for pair in layers for t in pair):
        raise ValueError("non-finite weights")
    return layers


def numbered(state: dict[str, torch.Tensor], prefix: str) -> list[str]:
    """`prefix` + '0.', '2.', ... for the Linear layers of an nn.Sequential saved under `prefix`."""
    idx = sorted({int(k[len(prefix):].split(".")[0]) for k in state
                  if k.startswith(prefix) and k[len(prefix):].split(".")[0].isdigit()})
    return [f"{prefix}{i}." for i in idx]


def env_spaces(env_name: str | None, path: Path, kind: str):
    """(spec, obs_dim, low, high) of the env the user named; one-line refusals."""
    from gesture_gym import envs

    if env_name is None:
        raise UserError(f"{path} is a {kind}, which does not say which env it was trained on: "
                        f"name it with --env (one of {', '.join(envs.ENVS)})")
    spec = envs.get_spec(env_name)
    probe = envs.spaces(spec.name)
    obs_space, act_space = probe.observation, probe.action
    import gymnasium as gym

    if not isinstance(act_space, gym.spaces.Box) or len(obs_space.shape or ()) != 1:
        raise UserError(f"{spec.name} has no continuous action (or a flat observation) for a {kind} to "
                        "play: use a continuous env such as pendulum or cartpole")
    return spec, int(obs_space.shape[0]), act_space.low.astype(np.float32), \
        act_space.high.astype(np.float32)


def manifest_for(spec, obs_dim: int, low: np.ndarray, high: np.ndarray, actor: MLPActor,
                 source: dict[str, Any], label: str, activation: str) -> dict[str, Any]:
    """A manifest in our own form for a file from elsewhere (what the game and eval read)."""
    return {"format": f"external-{source['kind']}", "label": label, "source": source,
            "env": {"name": spec.name, "id": spec.env_id, "kwargs": dict(spec.kwargs)},
            "observation_dim": obs_dim, "action_low": low.tolist(), "action_high": high.tolist(),
            "network": {"hidden": actor.hidden, "activation": activation, "squash": actor.squash}}


def read_bytes(path: Path) -> bytes:
    if not path.is_file():
        raise UserError(f"policy file {path} not found: {supported()}")
    try:
        if path.stat().st_size > MAX_BYTES:
            raise UserError(f"{path} is {path.stat().st_size >> 20} MB, far too big for a policy: "
                            f"{supported()}")
        return path.read_bytes()
    except OSError as exc:
        raise UserError(f"cannot read {path} ({exc.strerror}): check its permissions") from None


def load_tensors(data: bytes, path: Path, what: str) -> Any:
    """`torch.load(weights_only=True)`: tensors and plain containers only, never code."""
    check_torch_archive(data, path, what)
    try:
        with warnings.catch_warnings():  # torch warns about pickle protocols: the refusal says enough
            warnings.simplefilter("ignore")
            return torch.load(io.BytesIO(data), map_location="cpu", weights_only=True)
    except pickle.UnpicklingError:
        raise UserError(f"{path}: {what} is not plain tensors (a pickle that names code), refused unread:"
                        f" {supported()}") from None
    except Exception as exc:  # torch raises many kinds for a damaged zip or pickle
        raise UserError(f"{path}: {what} is not a readable torch file ({exc.__class__.__name__}): "
                        f"{supported()}") from None


def check_fit(path: Path, spec, obs_dim: int, act_dim: int, trained_obs: int, trained_act: int,
              extra: str = "") -> None:
    if (trained_obs, trained_act) != (obs_dim, act_dim):
        raise UserError(f"{path} takes {trained_obs} observations and gives {trained_act} actions, but "
                        f"{spec.name} has {obs_dim} and {act_dim}{extra}: name the env it was trained "
                        "on with --env")


def load_cleanrl(path: Path, env_name: str | None, obj: Any):
    """A CleanRL `ddpg_continuous_action.py` / `td3_continuous_action.py` save: (actor, qf1[, qf2])."""
    actor_state = obj[0] if isinstance(obj, tuple | list) and obj else obj
    if not isinstance(actor_state, dict) or "fc_mu.weight" not in actor_state:
        raise UserError(f"{path} is not a policy this game reads: {supported()}")
    check_state(actor_state, path, "the actor")
    spec, obs_dim, low, high = env_spaces(env_name, path, "CleanRL save")
    try:
        layers = linear_chain(actor_state, ["fc1.", "fc2.", "fc_mu."])
        scale = actor_state["action_scale"].float().reshape(-1).numpy()
        bias = actor_state["action_bias"].float().reshape(-1).numpy()
    except (KeyError, ValueError, RuntimeError, AttributeError) as exc:
        raise UserError(f"{path} is not a whole CleanRL DDPG/TD3 actor ({exc}): {supported()}") from None
    check_fit(path, spec, obs_dim, low.shape[0], layers[0][0].shape[1], layers[-1][0].shape[0])
    if scale.shape != low.shape or not (np.allclose(scale, (high - low) / 2, atol=1e-5)
                                        and np.allclose(bias, (high + low) / 2, atol=1e-5)):
        raise UserError(f"{path} acts in [{_fmt(bias - scale)}, {_fmt(bias + scale)}] but {spec.name} takes "
                        f"[{_fmt(low)}, {_fmt(high)}]: name the env it was trained on with --env")
    actor = MLPActor(layers, "ReLU", True, low, high)
    algo = "TD3" if isinstance(obj, tuple | list) and len(obj) >= 3 else "DDPG"
    source = {"kind": "cleanrl", "algo": algo, "file": path.name}
    torch.set_num_threads(1)
    policy = Policy(actor, manifest_for(spec, obs_dim, low, high, actor, source, f"CleanRL {algo}", "ReLU"),
                    path)
    probe_actions(policy, path)
    return policy


def _fmt(v: np.ndarray) -> str:
    return " ".join(f"{x:g}" for x in np.ravel(v))
