"""Reading another person's agent file within bounds: every zip member read to a limit, every JSON
parse depth-safe, every tensor of a real float type, of a bounded shape and backed by its storage.

A policy for these envs is a few MB at most; a tiny file that asks for gigabytes is refused before the
memory is asked for, in one line.
"""

from __future__ import annotations

import io
import json
import math
import zipfile
from pathlib import Path
from typing import Any

import torch

from gesture_gym.errors import UserError

MEMBER_LIMITS = {"data": 8 << 20, "policy.pth": 64 << 20, "_stable_baselines3_version": 1 << 10}
TORCH_LIMIT = 64 << 20  # all the records of one torch file, unpacked
MAX_ELEMENTS = 16 << 20  # one tensor: 64 MB of float32 (the biggest shipped policy has 0.2 M)
MAX_DIM = 1 << 16  # one layer's width, one observation's size
FLOATS = (torch.float16, torch.bfloat16, torch.float32, torch.float64)


def read_member(zf: zipfile.ZipFile, info: zipfile.ZipInfo, path: Path, limit: int) -> bytes:
    """The member's bytes, reading at most `limit` (a header's size can lie; the stream cannot)."""
    if info.file_size > limit:
        raise UserError(f"{path}: {info.filename} unpacks to {_mb(info.file_size)}, more than the "
                        f"{_mb(limit)} an agent's {info.filename} may have: not a policy this game reads")
    try:
        with zf.open(info) as f:
            data = f.read(limit + 1)
    except (zipfile.BadZipFile, OSError, EOFError, ValueError, NotImplementedError) as exc:
        raise UserError(f"{path} is a damaged or truncated zip ({exc.__class__.__name__} in "
                        f"{info.filename}): save the model again") from None
    if len(data) > limit:
        raise UserError(f"{path}: {info.filename} unpacks past {_mb(limit)} (its header says less): "
                        "refused unread")
    return data


def check_torch_archive(data: bytes, path: Path, what: str) -> None:
    """A torch file is a zip of records: their unpacked sizes together stay within TORCH_LIMIT."""
    if data[:2] != b"PK":
        return  # the legacy pickle format: its size is the file's, bounded already
    try:
        with zipfile.ZipFile(io.BytesIO(data)) as zf:
            total = sum(i.file_size for i in zf.infolist())
    except (zipfile.BadZipFile, OSError, EOFError, ValueError) as exc:
        raise UserError(f"{path}: {what} is not a readable torch file (truncated or corrupt: "
                        f"{exc.__class__.__name__}): save it again") from None
    if total > TORCH_LIMIT:
        raise UserError(f"{path}: {what} unpacks to {_mb(total)}, more than the {_mb(TORCH_LIMIT)} a "
                        "policy may have: refused unread")


def check_tensor(name: str, t: Any, path: Path, what: str) -> None:
    """A real float tensor, of at most MAX_ELEMENTS, whose storage holds every element it claims."""
    if not isinstance(t, torch.Tensor):
        raise UserError(f"{path}: {what} has {name!r} that is not a tensor: not a policy this game reads")
    if t.dtype not in FLOATS:
        raise UserError(f"{path}: {what} has {name!r} of type {str(t.dtype).removeprefix('torch.')}, "
                        "not real floating point numbers: not weights this game reads")
    if t.numel() > MAX_ELEMENTS or any(s > MAX_ELEMENTS for s in t.shape):
        raise UserError(f"{path}: {what} has {name!r} of shape {tuple(t.shape)}, far bigger than any policy "
                        "for these envs: refused")
    storage = t.untyped_storage().nbytes()
    last = t.storage_offset() + sum((n - 1) * st for n, st in zip(t.shape, t.stride(), strict=True))
    if t.numel() and (t.numel() * t.element_size() > storage or (last + 1) * t.element_size() > storage):
        raise UserError(f"{path}: {what} has {name!r} of shape {tuple(t.shape)} that its storage "
                        f"({storage} bytes) does not hold: save real weights")


def check_state(state: Any, path: Path, what: str) -> dict[str, torch.Tensor]:
    """`state` as a dict of checked tensors, or UserError."""
    if not isinstance(state, dict) or not state:
        raise UserError(f"{path}: {what} is not a state dict of tensors: not a policy this game reads")
    for name, t in state.items():
        if not isinstance(name, str):
            raise UserError(f"{path}: {what} has a key {name!r} that is not a name: not a policy this "
                            "game reads")
        check_tensor(name, t, path, what)
    return state


def json_object(raw: bytes, path: Path, what: str) -> dict[str, Any]:
    """Parse `raw` as a JSON object; a nesting too deep, bad UTF-8 or another type is a one-line refusal."""
    try:
        value = json.loads(raw.decode("utf-8"))
    except (UnicodeDecodeError, json.JSONDecodeError):
        raise UserError(f"{path}: {what} is not JSON: not a file this game reads") from None
    except RecursionError:
        raise UserError(f"{path}: {what} is JSON nested too deep to be a save: refused") from None
    if not isinstance(value, dict):
        raise UserError(f"{path}: {what} is not a JSON object: not a file this game reads")
    return value


def dimension(value: Any) -> int | None:
    """A size written in a file: a whole number 1..MAX_DIM (not 3.7, '3', null or true), else None."""
    if isinstance(value, bool) or not isinstance(value, int) or not 1 <= value <= MAX_DIM:
        return None
    return value


def finite_numbers(values: Any) -> bool:
    """Every entry of a flat list is a finite number (not a bool, a string or NaN)."""
    return isinstance(values, list) and all(
        isinstance(v, int | float) and not isinstance(v, bool) and -1e300 < v < 1e300  # no float(10**400)
        and not (isinstance(v, float) and math.isnan(v)) for v in values)


def _mb(n: int) -> str:
    return f"{n / (1 << 20):.0f} MB" if n >= 1 << 20 else f"{n} bytes"


class NonFiniteAction(UserError):
    """An agent gave an action that is not a finite number: it cannot play (never a NaN figure)."""


def probe_actions(policy: Any, path: Path) -> None:
    """Refuse an agent whose actions on plain observations (zeros, +-1, seeded normals) are not finite."""
    import numpy as np

    rng = np.random.default_rng(0)
    n = policy.obs_dim
    rows = np.vstack([np.zeros(n), np.ones(n), -np.ones(n), rng.normal(size=(4, n)),
                      10 * rng.normal(size=(4, n))])
    policy.act(rows.astype(np.float32))  # raises NonFiniteAction
