"""argparse flags generated from a config dataclass's settings (gesture_gym.agents.settings): one
flag per field, its help and default read from the field, its value checked by the field's range."""

from __future__ import annotations

import argparse
from collections.abc import Callable
from typing import Any

from gesture_gym.agents.settings import Setting, flag_of, help_of, settings_of


def arg_type(s: Setting) -> Callable[[str], Any]:
    """An argparse type from a Setting: its refusal is argparse's one line (exit 2)."""

    def parse(text: str) -> Any:
        try:
            return s.parse(text)
        except ValueError as exc:
            raise argparse.ArgumentTypeError(str(exc)) from None

    parse.__name__ = "integer" if s.kind is int else "number"
    return parse


def dest_of(cls: type, name: str) -> str:
    """The argparse dest of a field: the field's name (a polish setting's with `polish_`)."""
    return f"polish_{name}" if cls.__name__ == "PolishConfig" else name


def add_flags(p: argparse.ArgumentParser, cls: type, skip: tuple[str, ...] = ()) -> None:
    """One flag per setting of `cls`, default None (so a given value can be told from none)."""
    for f, s in settings_of(cls):
        if f.name in skip:
            continue
        kw: dict[str, Any] = {"dest": dest_of(cls, f.name), "default": None,
                              "help": help_of(f, s).replace("%", "%%")}
        if s.kind is bool:
            p.add_argument(flag_of(f, s), action="store_true", **kw)
            continue
        if s.many:
            kw["nargs"] = "+"
        if s.metavar:
            kw["metavar"] = s.metavar
        p.add_argument(flag_of(f, s), type=arg_type(s), **kw)


def given(args: argparse.Namespace, cls: type) -> dict[str, Any]:
    """The settings of `cls` the user gave (field name -> value; tuples for many-valued ones)."""
    out: dict[str, Any] = {}
    for f, s in settings_of(cls):
        value = getattr(args, dest_of(cls, f.name), None)
        if value is None or (s.kind is bool and not value):
            continue
        out[f.name] = tuple(value) if s.many else value
    return out
