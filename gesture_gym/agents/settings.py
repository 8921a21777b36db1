"""Settings as dataclass fields with their help and range beside them (CleanRL's `Args` style).

`setting(default, help, lo=..., hi=...)` is a `dataclasses.field` whose metadata holds a `Setting`;
the `train` command generates its flags from these, the sweep checks its grid values with them, so
help, defaults, checks and the manifest cannot drift apart. Pure: no argparse, no torch.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

KEY = "setting"


def _text(v: float) -> str:
    return str(v) if isinstance(v, int) else f"{v:g}"


def range_text(lo: float | None, hi: float | None, lo_open: bool, hi_open: bool) -> str:
    """A range in words: 'from 0 to 1', 'positive', 'at least 1' (flags' and settings' checks)."""
    if lo == 0 and lo_open:  # "positive" says it plainly
        return "positive" + (f" and {'below' if hi_open else 'at most'} {_text(hi)}" if hi is not None else "")
    if lo is not None and hi is not None:
        return (f"{'above' if lo_open else 'from'} {_text(lo)} "
                f"{'and below' if hi_open else 'to'} {_text(hi)}")
    if lo is not None:
        return f"{'above' if lo_open else 'at least'} {_text(lo)}"
    if hi is not None:
        return f"{'below' if hi_open else 'at most'} {_text(hi)}"
    return "a finite number"


@dataclass(frozen=True)
class Setting:
    """One setting's flag, help and range; `parse(text)` reads a value as its flag does."""

    help: str
    kind: type = float  # int, float, bool or Path; a tuple field's items are of this kind
    lo: float | None = None
    hi: float | None = None
    lo_open: bool = False
    hi_open: bool = False
    many: bool = False  # a tuple of values (e.g. hidden sizes)
    flag: str | None = None  # default: --field-name
    shown: str | None = None  # the default as the help shows it (default: the field's default)
    metavar: str | None = None
    whole: bool = False  # a float spelled without ".0" when whole (--budget 60, not 60.0)

    def text(self, value: Any) -> str:
        """A value as a user types it (the recorded command)."""
        if isinstance(value, Path):
            return value.as_posix()
        if self.whole and isinstance(value, float) and value.is_integer():
            return str(int(value))
        return str(value)

    def want(self) -> str:
        """The range in words: 'from 0 to 1', 'positive', 'at least 1'."""
        return range_text(self.lo, self.hi, self.lo_open, self.hi_open)

    def parse(self, text: str) -> Any:
        """One value (one item of a `many` setting) from its text; ValueError says what to give."""
        if self.kind is Path:
            return Path(text)
        if self.kind is int:
            try:
                value: float = int(text, 10)
            except ValueError:
                raise ValueError(f"{text!r} is not a whole number (give one {self.want()})") from None
        else:
            try:
                value = float(text)
            except ValueError:
                raise ValueError(f"{text!r} is not a number (give one {self.want()})") from None
            if not math.isfinite(value):
                raise ValueError(f"{text} is not finite: give a number {self.want()}")
        if not self.inside(value):
            kind = "a whole number" if self.kind is int else "a number"
            raise ValueError(f"{text} is out of range: give {kind} {self.want()}")
        return value

    def inside(self, value: float) -> bool:
        low_bad = self.lo is not None and (value <= self.lo if self.lo_open else value < self.lo)
        high_bad = self.hi is not None and (value >= self.hi if self.hi_open else value > self.hi)
        return not (low_bad or high_bad)


def setting(default: Any, help: str, *, kind: type | None = None, **how: Any) -> Any:
    """A dataclass field with its Setting (kind defaults to the default's type)."""
    if kind is None:
        sample = default[0] if isinstance(default, tuple) and default else default
        kind = type(sample) if isinstance(sample, (bool, int, float)) else float
    meta = {KEY: Setting(help, kind, **how)}
    if isinstance(default, (list, dict)):
        return dataclasses.field(default_factory=lambda: type(default)(default), metadata=meta)
    return dataclasses.field(default=default, metadata=meta)


def settings_of(cls: type) -> list[tuple[dataclasses.Field, Setting]]:
    """The fields of a dataclass that are settings, in field order."""
    return [(f, f.metadata[KEY]) for f in dataclasses.fields(cls) if KEY in f.metadata]


def flag_of(field: dataclasses.Field, s: Setting) -> str:
    return s.flag or "--" + field.name.replace("_", "-")


def help_of(field: dataclasses.Field, s: Setting) -> str:
    """The help with its default, read from the field itself (so it cannot drift)."""
    if s.kind is bool or (field.default is None and s.shown is None):
        return s.help
    if s.shown is not None:
        shown = s.shown
    elif isinstance(field.default, tuple):
        shown = " ".join(str(v) for v in field.default)
    else:
        shown = _text(field.default) if isinstance(field.default, (int, float)) else str(field.default)
    return f"{s.help} (default {shown})"


def spell(cls: type, values: dict[str, Any]) -> list[str]:
    """The flags that give `values` (field name -> value), in field order, as a user types them."""
    parts: list[str] = []
    for f, s in settings_of(cls):
        if f.name not in values or values[f.name] is None:
            continue
        value = values[f.name]
        if s.kind is bool:
            parts += [flag_of(f, s)] if value else []
        elif s.many:
            parts += [flag_of(f, s), *(s.text(v) for v in value)]
        else:
            parts += [flag_of(f, s), s.text(value)]
    return parts
