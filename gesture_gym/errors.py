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
