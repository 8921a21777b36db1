"""Another library's policy file (an SB3 zip, a CleanRL save) as a `Policy`: which reader takes it."""

from __future__ import annotations

from pathlib import Path

from gesture_gym.agents.external import SUPPORTED, load_cleanrl, load_tensors, read_bytes
from gesture_gym.agents.sb3 import load_sb3
from gesture_gym.errors import UserError


def load_external(path: str | Path, env_name: str | None = None):
    """An SB3 zip or a CleanRL save as a `Policy` for the env `env_name`; one-line refusals."""
    path = Path(path)
    data = read_bytes(path)
    if data[:2] == b"PK" and path.suffix.lower() == ".zip":
        return load_sb3(path, data, env_name)
    if data[:2] != b"PK" and path.suffix.lower() == ".zip":
        raise UserError(f"{path} is not a zip: {SUPPORTED}")
    obj = load_tensors(data, path, "the file")
    if isinstance(obj, dict) and "net.0.weight" in obj and "action_offset" in obj:
        raise UserError(f"policy manifest {path.with_suffix('.json')} is missing: keep the .json that "
                        "`gesture-gym train` wrote beside the .pt")
    return load_cleanrl(path, env_name, obj)
