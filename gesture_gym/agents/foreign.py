"""Another library's policy file (an SB3 zip, a CleanRL save) as a `Policy`: which format reads it
(gesture_gym.agents.formats), by its suffix and its first bytes."""

from __future__ import annotations

from pathlib import Path

from gesture_gym.agents import formats
from gesture_gym.agents.external import load_cleanrl, load_tensors, read_bytes
from gesture_gym.errors import UserError


def load_external(path: str | Path, env_name: str | None = None):
    """A file of another library's format as a `Policy` for the env `env_name`; one-line refusals."""
    path = Path(path)
    data = read_bytes(path)
    claimed = [f for f in formats.foreign() if path.suffix.lower() in f.suffixes]
    for fmt in claimed:
        if fmt.recognises(data):
            return fmt.read(path, data, env_name)
    if claimed and claimed[0].container:
        raise UserError(f"{path} is not {claimed[0].container}: {formats.supported()}")
    return next(f for f in formats.foreign() if f.fallback).read(path, data, env_name)


def read_torch_save(path: Path, data: bytes, env_name: str | None):
    """A torch file of tensors: a CleanRL save (our own actor without its manifest is refused)."""
    obj = load_tensors(data, path, "the file")
    if isinstance(obj, dict) and "net.0.weight" in obj and "action_offset" in obj:
        raise UserError(f"policy manifest {path.with_suffix('.json')} is missing: keep the .json that "
                        "`gesture-gym train` wrote beside the .pt")
    return load_cleanrl(path, env_name, obj)
