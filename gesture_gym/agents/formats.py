"""The agent file formats, by name: their suffixes, how a file is recognised, which function reads
it safely (tensors and plain JSON only), and how the help and the refusals name them.

A new format is a reader function (path, bytes, env name) -> Policy in a module of its own, and one
`register(AgentFormat(...))` naming it.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

Reader = Callable[[Path, bytes, str | None], Any]


@dataclass(frozen=True)
class AgentFormat:
    """One kind of agent file."""

    name: str
    suffixes: tuple[str, ...]  # lower case, with the dot
    label: str  # how its files are listed: '.pt + .json', '.zip'
    short: str  # in a flag's help: 'an SB3 .zip'
    reads: str  # what of it is read, in the 'gesture-gym reads ...' sentence
    reader: str | Reader | None  # 'module:function' or the function; None: our own (a manifest beside it)
    magic: bytes = b""  # how its files start (empty: any bytes)
    container: str = ""  # what a file with its suffix but not its magic is not: 'a zip'
    needs_env: bool = True  # the file does not say which env it plays: the user names it (--env)
    fallback: bool = False  # also reads a file of no known suffix without a manifest

    def recognises(self, data: bytes) -> bool:
        return data.startswith(self.magic)

    def read(self, path: Path, data: bytes, env_name: str | None) -> Any:
        """The file as a Policy (one-line UserErrors for what it cannot play)."""
        reader = self.reader
        if isinstance(reader, str):
            module, _, name = reader.partition(":")
            reader = getattr(importlib.import_module(module), name)
        if reader is None:
            raise ValueError(f"the {self.name} format is read by gesture_gym.agents.policy.load_policy")
        return reader(path, data, env_name)


FORMATS: dict[str, AgentFormat] = {}


def register(fmt: AgentFormat) -> AgentFormat:
    """Add (or replace) a format under its name; returns it."""
    FORMATS[fmt.name] = fmt
    return fmt


def foreign() -> list[AgentFormat]:
    """The formats of other libraries (read without a manifest), in the order they are tried."""
    return [f for f in FORMATS.values() if f.reader is not None]


def suffixes() -> tuple[str, ...]:
    """Every agent file suffix, ours first."""
    return tuple(dict.fromkeys(s for f in FORMATS.values() for s in f.suffixes))


def foreign_suffixes() -> tuple[str, ...]:
    return tuple(dict.fromkeys(s for f in foreign() for s in f.suffixes))


def suffix_text() -> str:
    """'.pt + .json, .zip, .cleanrl_model, .pth'."""
    return ", ".join(f.label for f in FORMATS.values())


def short_text() -> str:
    """'our .pt, an SB3 .zip or a CleanRL save'."""
    return _either([f.short for f in FORMATS.values()])


def supported() -> str:
    """What the game reads, said in refusals: 'gesture-gym reads its own .pt + .json, ... and ...'."""
    return "gesture-gym reads " + _either([f.reads for f in FORMATS.values()], " and ")


def _either(items: list[str], last: str = " or ") -> str:
    return items[0] if len(items) == 1 else ", ".join(items[:-1]) + last + items[-1]


for _fmt in (
    AgentFormat("gesture-gym", (".pt",), ".pt + .json", "our .pt", "its own .pt + .json", None,
                needs_env=False),
    AgentFormat("sb3", (".zip",), ".zip", "an SB3 .zip",
                "Stable-Baselines3 zips of TD3, DDPG, SAC, PPO or A2C (MLP policy, continuous actions)",
                "gesture_gym.agents.sb3:load_sb3", magic=b"PK", container="a zip"),
    AgentFormat("cleanrl", (".cleanrl_model", ".pth"), ".cleanrl_model, .pth", "a CleanRL save",
                "CleanRL DDPG/TD3 saves (fc1, fc2, fc_mu)", "gesture_gym.agents.foreign:read_torch_save",
                fallback=True),
):
    register(_fmt)
