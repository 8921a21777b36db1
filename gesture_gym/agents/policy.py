"""Policy files: a torch state dict of the actor (`NAME.pt`) with a JSON manifest (`NAME.json`).

`load_policy(path)` refuses a missing, truncated, corrupt or mismatched pair with one line;
`Policy.act(obs)` is the deterministic action, `shipped_policy(env)` the one in policies/.
"""

from __future__ import annotations

import hashlib
import io
import json
from pathlib import Path
from typing import Any

import numpy as np
import torch

from gesture_gym.agents import formats
from gesture_gym.agents.bounded import (
    MAX_DIM,
    check_state,
    check_torch_archive,
    dimension,
    finite_numbers,
    probe_actions,
)
from gesture_gym.agents.external import read_bytes
from gesture_gym.agents.foreign import load_external
from gesture_gym.agents.networks import Actor
from gesture_gym.agents.trained import Policy
from gesture_gym.atomic import write_bytes, write_json
from gesture_gym.envs.checked import checked_env
from gesture_gym.errors import UserError

FORMAT = "gesture-gym-policy"
FORMAT_VERSION = 1
MANIFEST_LIMIT = 4 << 20  # a manifest is a few kB (a curve of thousands of returns at most)


def _sha256(data: bytes) -> str:
    return hashlib.sha256(data).hexdigest()


def manifest_path(path: str | Path) -> Path:
    return Path(path).with_suffix(".json")


def save_policy(path: str | Path, state: dict[str, torch.Tensor], manifest: dict[str, Any]) -> Path:
    """Write `path` (.pt) and its manifest (.json) atomically; returns the .pt path."""
    path = Path(path).with_suffix(".pt")
    path.parent.mkdir(parents=True, exist_ok=True)
    buf = io.BytesIO()
    torch.save({k: v.detach().cpu().contiguous().clone() for k, v in state.items()}, buf)
    data = buf.getvalue()
    full = {**manifest, "format": FORMAT, "format_version": FORMAT_VERSION,
            "weights": path.name, "weights_sha256": _sha256(data)}
    write_bytes(path, data)
    write_json(manifest_path(path), full)
    return path


def _read_manifest(path: Path) -> dict[str, Any]:
    mpath = manifest_path(path)
    if not mpath.is_file():
        raise UserError(f"policy manifest {mpath} is missing: keep the .json that "
                        "`gesture-gym train` wrote beside the .pt")
    try:
        if mpath.stat().st_size > MANIFEST_LIMIT:
            raise UserError(f"policy manifest {mpath} is {mpath.stat().st_size >> 20} MB, far too big for a "
                            "manifest: restore it or retrain the policy")
        manifest = json.loads(mpath.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, json.JSONDecodeError, RecursionError) as exc:
        raise UserError(f"policy manifest {mpath} is not readable JSON ({exc.__class__.__name__}):"
                        " restore it or retrain the policy") from None
    if not isinstance(manifest, dict) or manifest.get("format") != FORMAT:
        raise UserError(f"{mpath} is not a gesture-gym policy manifest: "
                        "give a policy written by `gesture-gym train`")
    if manifest.get("format_version") != FORMAT_VERSION:
        raise UserError(f"{mpath} has policy format version {manifest.get('format_version')!r}, "
                        f"this gesture-gym reads {FORMAT_VERSION}: retrain the policy")
    try:
        env = manifest.get("env") or {}
        checked_env(env.get("name"), env.get("id"), env.get("kwargs", {}))
    except (AttributeError, ValueError) as exc:
        raise UserError(f"policy manifest {mpath} names an env gesture-gym does not offer ({exc}):"
                        " use a policy trained by `gesture-gym train`") from None
    try:
        _check_fields(manifest)
    except (KeyError, TypeError, ValueError, OverflowError) as exc:
        raise UserError(f"policy manifest {mpath} is incomplete ({exc}): retrain the policy") \
            from None
    return manifest


def _check_fields(m: dict[str, Any]) -> None:
    env = m["env"]
    if not isinstance(env["name"], str) or not isinstance(env["id"], str):
        raise ValueError("env name and id must be strings")
    if not isinstance(env.get("kwargs", {}), dict):
        raise ValueError("env kwargs must be an object")
    if not (finite_numbers(m["action_low"]) and finite_numbers(m["action_high"])):
        raise ValueError("action bounds must be lists of finite numbers")
    low, high = np.asarray(m["action_low"], float), np.asarray(m["action_high"], float)
    if low.ndim != 1 or not 1 <= low.size <= MAX_DIM or low.shape != high.shape or not np.all(high > low):
        raise ValueError("bad action bounds")
    hidden = m["network"]["hidden"]
    if dimension(m["observation_dim"]) is None or not isinstance(hidden, list) or len(hidden) > 16 \
            or not all(dimension(h) is not None for h in hidden):
        raise ValueError(f"network sizes must be whole numbers from 1 to {MAX_DIM}")
    if not isinstance(m["weights_sha256"], str):
        raise ValueError("weights_sha256 must be a string")


def load_policy(path: str | Path, env: str | None = None) -> Policy:
    """Load `NAME.pt` (or `NAME.json`, or the name of a kept agent) and its manifest, checking
    that they belong together; an SB3 zip or a CleanRL save (no manifest) goes to
    gesture_gym.agents.external, playing the env named `env`."""
    from gesture_gym.agents.kept import resolve

    path = resolve(path)  # a bare name: an agent kept in the data folder (`eval --list`)
    if path.suffix == ".json":
        path = path.with_suffix(".pt")
    foreign = path.suffix.lower() in formats.foreign_suffixes()
    if foreign or (path.is_file() and not manifest_path(path).is_file()):
        return load_external(path, env)
    if not path.is_file():
        raise UserError(f"policy file {path} not found: give a .pt written by `gesture-gym train`")
    manifest = _read_manifest(path)
    data = read_bytes(path)  # within MAX_BYTES
    check_torch_archive(data, path, "the weights")
    try:
        state = torch.load(io.BytesIO(data), map_location="cpu", weights_only=True)
    except Exception as exc:  # torch raises many kinds for a damaged zip or pickle
        raise UserError(f"{path} is not a readable policy file (truncated or corrupt: "
                        f"{exc.__class__.__name__}): restore it or retrain the policy") from None
    if _sha256(data) != manifest["weights_sha256"]:
        raise UserError(f"{path} does not match its manifest {manifest_path(path).name} "
                        "(checksum differs): use the .pt and .json written together")
    check_state(state, path, "the weights")
    net = manifest["network"]
    actor = Actor(int(manifest["observation_dim"]), len(manifest["action_low"]), net["hidden"],
                  manifest["action_low"], manifest["action_high"])
    try:
        actor.load_state_dict(state, strict=True)
    except RuntimeError as exc:
        first = str(exc).strip().splitlines()
        detail = first[1].strip() if len(first) > 1 else first[0]
        raise UserError(f"{path} does not fit the network its manifest describes ({detail}): "
                        "retrain the policy") from None
    if not all(bool(torch.isfinite(v).all()) for v in state.values()):
        raise UserError(f"{path} holds non-finite weights: retrain the policy")
    torch.set_num_threads(1)  # one small matrix per action: a second thread only adds overhead
    policy = Policy(actor, manifest, path)
    probe_actions(policy, path)
    return policy


def policies_dir() -> Path:
    """The shipped policies: policies/ in the repository, gesture_gym.policies once installed."""
    from gesture_gym.resources import policies_dir as shipped

    return shipped()


def shipped_policy(env_name: str) -> Path:
    """policies/<env>.pt for a short env name (or a Gymnasium id), or a UserError if absent."""
    from gesture_gym.envs import get_spec

    name = get_spec(env_name).name
    path = policies_dir() / f"{name}.pt"
    if not path.is_file() or not manifest_path(path).is_file():
        raise UserError(f"no shipped policy for {name!r} in {policies_dir()}: "
                        f"train one with `gesture-gym train --env {name}`")
    return path

