"""A Stable-Baselines3 zip as a policy: `policy.pth` (tensors only) and the plain-JSON parts of `data`.

SB3's `data` embeds cloudpickles (":serialized:") of the spaces, schedules and policy class: they are
never decoded. The architecture comes from the state dict's shapes, the activation from the JSON text,
and the spaces from the env the user names, checked against the shapes and bounds the JSON spells out.
"""

from __future__ import annotations

import io
import re
import zipfile
from pathlib import Path
from typing import Any

import numpy as np
import torch

from gesture_gym.agents.bounded import (
    MEMBER_LIMITS,
    check_state,
    dimension,
    json_object,
    probe_actions,
    read_member,
)
from gesture_gym.agents.external import (
    ACTIVATIONS,
    MAX_BYTES,
    MLPActor,
    check_fit,
    env_spaces,
    linear_chain,
    load_tensors,
    manifest_for,
    numbered,
)
from gesture_gym.agents.formats import supported
from gesture_gym.agents.trained import Policy
from gesture_gym.errors import UserError

_NUMBER = re.compile(r"[-+]?(?:\d+\.?\d*(?:e[-+]?\d+)?|\.\d+(?:e[-+]?\d+)?|inf|nan)", re.IGNORECASE)
_CLASS = re.compile(r"<class '([\w.]+)'>")
# (kind, policy_class module): default activation, whether the actor squashes with tanh
FAMILIES = {
    "td3": ("stable_baselines3.td3.policies", "ReLU", True),
    "sac": ("stable_baselines3.sac.policies", "ReLU", True),
    "actor-critic": ("stable_baselines3.common.policies", "Tanh", False),
}


def _member(zf: zipfile.ZipFile, name: str, path: Path) -> bytes:
    try:
        info = zf.getinfo(name)
    except KeyError:
        raise UserError(f"{path} is a zip without {name!r}, so not a Stable-Baselines3 save: "
                        f"{supported()}") from None
    return read_member(zf, info, path, MEMBER_LIMITS.get(name, MAX_BYTES))


def _class_name(entry: Any) -> str:
    """'Box' from {":type:": "<class 'gymnasium.spaces.box.Box'>"}, read as text."""
    match = _CLASS.search(str(entry.get(":type:", ""))) if isinstance(entry, dict) else None
    return match.group(1).rsplit(".", 1)[-1] if match else ""


def _numbers(text: Any, size: int) -> np.ndarray | None:
    """The numbers numpy printed in `text` ('[-2.]', '-2.0'), broadcast to `size`; None if unreadable."""
    if not isinstance(text, str) or "..." in text:
        return None
    values = [float(v) for v in _NUMBER.findall(text)]
    if len(values) == 1:
        values = values * size
    return np.asarray(values, np.float64) if len(values) == size else None


def _space(meta: dict[str, Any], key: str, path: Path) -> dict[str, Any]:
    entry = meta.get(key)
    if not isinstance(entry, dict):
        raise UserError(f"{path}: the zip's data has no {key}, so not a Stable-Baselines3 save: {supported()}")
    return entry


def _check_spaces(meta: dict[str, Any], path: Path, spec, obs_dim: int, low: np.ndarray,
                  high: np.ndarray) -> None:
    """Refuse a zip whose JSON-spelled spaces are not the named env's."""
    obs, act = _space(meta, "observation_space", path), _space(meta, "action_space", path)
    space_class = _class_name(act)
    if space_class != "Box":
        raise UserError(f"{path} is an SB3 agent with {space_class or 'unknown'} actions (e.g. DQN): this game "
                        f"plays continuous forces; {supported()}")
    obs_shape = obs.get("_shape")
    if _class_name(obs) != "Box" or not isinstance(obs_shape, list) or len(obs_shape) != 1:
        raise UserError(f"{path} is an SB3 agent for {_class_name(obs) or 'unknown'} observations of shape "
                        f"{_short(obs_shape)} (an image or a dict policy): {supported()}")
    act_shape = act.get("_shape")
    trained_obs = dimension(obs_shape[0])
    trained_act = dimension(act_shape[0]) if isinstance(act_shape, list) and len(act_shape) == 1 else None
    if trained_obs is None or trained_act is None:
        raise UserError(f"{path}: the zip's data gives the spaces' _shape as {_short(obs_shape)} and "
                        f"{_short(act_shape)}, not whole sizes: a damaged save; save the model again")
    check_fit(path, spec, obs_dim, low.shape[0], trained_obs, trained_act)
    a_low, a_high = _numbers(act.get("low"), low.shape[0]), _numbers(act.get("high"), low.shape[0])
    if a_low is not None and a_high is not None and not (  # NaN bounds compare unequal: refused
            np.allclose(a_low, low, atol=1e-5) and np.allclose(a_high, high, atol=1e-5)):
        raise UserError(f"{path} was trained with actions in [{_short(act.get('low'))}, "
                        f"{_short(act.get('high'))}] but "
                        f"{spec.name} takes [{low}, {high}]: name the env it was trained on with --env")


def _activation(meta: dict[str, Any], default: str, path: Path) -> str:
    kwargs = meta.get("policy_kwargs")
    if not isinstance(kwargs, dict):
        return default
    extractor = _CLASS.search(str(kwargs.get("features_extractor_class", "")))
    if extractor and not extractor.group(1).endswith(".FlattenExtractor"):
        raise UserError(f"{path} uses the feature extractor {extractor.group(1)}: {supported()}")
    if "activation_fn" not in kwargs:
        return default
    match = _CLASS.search(str(kwargs["activation_fn"]))
    name = match.group(1) if match else str(kwargs["activation_fn"])
    short = name.rsplit(".", 1)[-1]
    if not name.startswith("torch.nn.") or short not in ACTIVATIONS:
        raise UserError(f"{path} uses the activation {name}, which this game does not rebuild: "
                        f"use one of {', '.join(ACTIVATIONS)}")
    return short


def _family(meta: dict[str, Any], state: dict[str, torch.Tensor], path: Path) -> tuple[str, str, list[str]]:
    """(family, algorithm label, Linear layer prefixes of the deterministic actor)."""
    keys = set(state)
    if any(k.startswith("q_net.") for k in keys):
        raise UserError(f"{path} is an SB3 DQN (discrete actions): {supported()}")
    if any("features_extractor." in k for k in keys):
        raise UserError(f"{path} is an SB3 image (CNN) or custom-extractor policy: {supported()}")
    module = str(meta.get("policy_class", {}).get("__module__", "")) \
        if isinstance(meta.get("policy_class"), dict) else ""
    if meta.get("use_sde"):
        raise UserError(f"{path} uses gSDE exploration (use_sde=True), which this game does not rebuild: "
                        f"{supported()}")
    if "actor.mu.0.weight" in keys and module == FAMILIES["td3"][0]:
        kwargs = meta.get("policy_kwargs") if isinstance(meta.get("policy_kwargs"), dict) else {}
        ddpg = meta.get("policy_delay") == 1 and kwargs.get("n_critics") == 1
        return "td3", "DDPG" if ddpg else "TD3", numbered(state, "actor.mu.")
    if "actor.mu.weight" in keys and "actor.log_std.weight" in keys and module == FAMILIES["sac"][0]:
        return "sac", "SAC", [*numbered(state, "actor.latent_pi."), "actor.mu."]
    if "action_net.weight" in keys and module == FAMILIES["actor-critic"][0]:
        algo = "PPO" if "clip_range" in meta else "A2C"
        return "actor-critic", algo, [*numbered(state, "mlp_extractor.policy_net."), "action_net."]
    raise UserError(f"{path} is a zip of an agent this game does not know ({module or 'no policy class'}):"
                    f" {supported()}")


def load_sb3(path: Path, data: bytes, env_name: str | None):
    """The deterministic actor of an SB3 TD3/DDPG/SAC/PPO/A2C zip, playing `env_name`."""
    try:
        zf = zipfile.ZipFile(io.BytesIO(data))
    except zipfile.BadZipFile:
        raise UserError(f"{path} is not a readable zip (truncated or corrupt): save the model again") from None
    with zf:
        meta = json_object(_member(zf, "data", path), path, "the zip's data")
        state = check_state(load_tensors(_member(zf, "policy.pth", path), path, "policy.pth"), path,
                            "policy.pth")
        version = _member(zf, "_stable_baselines3_version", path).decode("utf-8", "replace").strip()[:40] \
            if "_stable_baselines3_version" in zf.namelist() else "unknown"
    family, algo, prefixes = _family(meta, state, path)
    _, activation_default, squash = FAMILIES[family]
    activation = _activation(meta, activation_default, path)
    spec, obs_dim, low, high = env_spaces(env_name, path, f"Stable-Baselines3 {algo} zip")
    _check_spaces(meta, path, spec, obs_dim, low, high)
    try:
        layers = linear_chain(state, prefixes)
    except (KeyError, ValueError) as exc:
        raise UserError(f"{path}: the {algo} actor in policy.pth is incomplete ({exc}): save the model "
                        "again") from None
    check_fit(path, spec, obs_dim, low.shape[0], layers[0][0].shape[1], layers[-1][0].shape[0],
              " (by its weights)")
    actor = MLPActor(layers, activation, squash, low, high)
    steps = meta.get("num_timesteps")
    source = {"kind": "sb3", "algo": algo, "file": path.name, "sb3_version": version,
              "num_timesteps": steps if isinstance(steps, int) and not isinstance(steps, bool) else None}
    torch.set_num_threads(1)
    policy = Policy(actor, manifest_for(spec, obs_dim, low, high, actor, source, f"SB3 {algo}", activation),
                    path)
    probe_actions(policy, path)
    return policy


def _short(value: Any, most: int = 60) -> str:
    """A value from the file for a message: its repr, cut to `most` characters."""
    text = value if isinstance(value, str) else repr(value)
    return text if len(text) <= most else text[:most] + "..."
