"""Envs named by a file (a policy manifest): only from ENVS, with kwargs checked before `gym.make`.

Gymnasium imports the `module:` part of an env id, so an id read from a file is never passed on as
it is: it must be one of ours, and each kwarg a parameter of that env with a value of its type.
"""

from __future__ import annotations

import inspect
import math
from typing import Any

import gymnasium as gym

from gesture_gym.envs import ENVS, EnvSpec

_SCALARS = (bool, int, float, str, type(None))


def _parameters(env_id: str) -> dict[str, inspect.Parameter] | None:
    """The keyword parameters of the env class behind `env_id` (None if it cannot be loaded)."""
    try:
        entry = gym.spec(env_id).entry_point
        cls = gym.envs.registration.load_env_creator(entry) if isinstance(entry, str) else entry
        params = inspect.signature(cls).parameters
    except Exception:  # e.g. Box2D not installed: make() then says what to install
        return None
    return {k: p for k, p in params.items()
            if k != "render_mode" and p.kind in (p.POSITIONAL_OR_KEYWORD, p.KEYWORD_ONLY)}


def _type_ok(value: Any, default: Any) -> bool:
    if not isinstance(value, _SCALARS):
        return False
    if isinstance(value, float) and not math.isfinite(value):
        return False
    if default is inspect.Parameter.empty or default is None:
        return True
    if isinstance(default, bool) or isinstance(value, bool):
        return isinstance(value, bool) and isinstance(default, bool)
    if isinstance(default, (int, float)):
        return isinstance(value, (int, float)) and (isinstance(default, float) or isinstance(value, int))
    return isinstance(value, type(default))


def checked_env(name: Any, env_id: Any, kwargs: Any) -> EnvSpec:
    """The EnvSpec a file names, or ValueError saying what is wrong (unknown env, bad kwarg)."""
    if not isinstance(name, str) or name not in ENVS:
        raise ValueError(f"env {name!r} is not one of gesture-gym's envs ({', '.join(ENVS)})")
    spec = ENVS[name]
    if env_id != spec.env_id:
        raise ValueError(f"env id {env_id!r} is not {name}'s ({spec.env_id})")
    if not isinstance(kwargs, dict):
        raise ValueError("env kwargs must be an object")
    params = _parameters(spec.env_id)
    for key, value in kwargs.items():
        if params is None:
            if spec.kwargs.get(key, object()) != value:
                raise ValueError(f"env kwarg {key!r} cannot be checked here: only {name}'s own are taken")
            continue
        if key not in params:
            raise ValueError(f"{name} has no parameter {key!r}")
        if not _type_ok(value, params[key].default):
            raise ValueError(f"{name}'s {key} cannot be {value!r} (expects a value like "
                             f"{params[key].default!r})")
    return spec
