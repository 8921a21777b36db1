"""The one output rule of every command: a file it writes is never one of its inputs, and never a
target that exists and is not a regular file (a device such as /dev/full, a FIFO, a folder, a symlink).

`check_output` runs before long work starts; `atomic.atomic_path` applies the second half again at the
moment of writing, so a default path (the day's report, out/play/...) is held to it too.
"""

from __future__ import annotations

import os
import stat
import tempfile
from collections.abc import Iterable
from pathlib import Path

from gesture_gym.errors import UserError

_KINDS = ((stat.S_ISLNK, "a symbolic link"), (stat.S_ISDIR, "a folder"), (stat.S_ISFIFO, "a FIFO (named pipe)"),
          (stat.S_ISCHR, "a device"), (stat.S_ISBLK, "a device"), (stat.S_ISSOCK, "a socket"))


def special_kind(path: str | Path) -> str | None:
    """What `path` is when it exists and is not a regular file ("a FIFO (named pipe)", ...), else None."""
    try:
        mode = os.lstat(path).st_mode
    except (OSError, ValueError):
        return None
    return next((name for test, name in _KINDS if test(mode)), None)


def refuse_special(path: str | Path, flag: str = "") -> None:
    """UserError when `path` exists and is not a regular file: it is never replaced by one."""
    kind = special_kind(path)
    where = f"{flag} {path}" if flag else str(path)
    if kind == "a folder":
        raise UserError(f"{where} is a folder: give a file name, e.g. {Path(path) / 'out'}{Path(path).suffix}")
    if kind is not None:
        raise UserError(f"{where} is {kind}, not a regular file: nothing was written; give the name of "
                        "a new or ordinary file")


def _same(a: Path, b: Path) -> bool:
    try:
        if a.resolve() == b.resolve():
            return True
        return a.exists() and b.exists() and os.path.samefile(a, b)  # hard links, bind mounts
    except (OSError, ValueError, RuntimeError):
        return False


def check_output(path: str | Path | None, flag: str, inputs: Iterable[str | Path | None] = (),
                 folder_made: bool = False) -> Path | None:
    """Before long work: `path` is writable, not special, and none of `inputs`; else UserError.

    `folder_made`: the command creates the missing folder itself (else a missing folder is refused)."""
    if path is None:
        return None
    target = Path(path)
    refuse_special(target, flag)
    for given in inputs:
        if given is not None and _same(target, Path(given)):
            raise UserError(f"{flag} {path} is also an input of this command ({given}): it would be "
                            f"overwritten; choose another {flag}")
    folder = target.parent
    if not folder.is_dir():
        if folder_made and not folder.exists():
            return target
        raise UserError(f"{flag} {path}: the folder {folder} does not exist: create it or choose another path")
    try:
        fd, probe = tempfile.mkstemp(dir=folder, prefix=".write-test-")
        os.close(fd)
        os.unlink(probe)
    except OSError as exc:
        raise UserError(f"{flag} {path}: cannot write in {folder} ({exc.strerror}): choose another "
                        "folder") from None
    return target


def agent_inputs(files: Iterable[str | Path]) -> list[Path]:
    """The files an agent file brings with it: our .pt reads the .json manifest beside it."""
    out: list[Path] = []
    for f in files:
        p = Path(f)
        out.append(p)
        if p.suffix == ".pt":
            out.append(p.with_suffix(".json"))
    return out
