"""The one exception a user sees: a one-line message saying what is wrong and what to do."""

from __future__ import annotations

import shlex
from importlib import metadata
from pathlib import Path

DISTRIBUTION = "gesture-gym"


class UserError(Exception):
    """Bad input from the user: printed as one line by the CLI, exit status 2."""

    exit_code = 2


def install_hint(extra: str, checkout: bool | None = None) -> str:
    """The command that installs an optional extra: `pip install -e ".[X]"` in a checkout, else
    the extra's own requirements as pyproject.toml lists them (an installed wheel)."""
    if checkout is None:
        checkout = (Path(__file__).resolve().parent.parent / "pyproject.toml").is_file()
    marker = f'extra == "{extra}"'
    try:
        wanted = [r.split(";")[0].strip() for r in metadata.requires(DISTRIBUTION) or ()
                  if marker in r.replace("'", '"')]
    except metadata.PackageNotFoundError:
        wanted = []
    if checkout or not wanted:
        return f'pip install -e ".[{extra}]"'
    return "pip install " + " ".join(shlex.quote(w) for w in wanted)


_CONTROL = {c: f"\\x{c:02x}" for c in (*range(0x20), 0x7F, *range(0x80, 0xA0))}
LINE_MOST = 2000  # characters of one message line: a 100 kB URL is not echoed whole


def printable(text: object, most: int = LINE_MOST) -> str:
    """`text` safe for a terminal: control characters (ESC, BEL, CR, newlines...) written as \\xNN,
    so a file name cannot set the window title or clear the screen; cut to `most` characters."""
    s = str(text).translate(_CONTROL)
    return s if len(s) <= most else f"{s[:most]}... ({len(s) - most} more characters)"
