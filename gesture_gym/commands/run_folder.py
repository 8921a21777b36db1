"""A training's --out folder: checked before training, locked while it runs, tidied if it fails.

`RunFolder(out)` creates the folder (remembering what it created), proves it can write there, and
takes an exclusive lock, so two trainings cannot write one run; `move_aside` keeps an old run whole.
"""

from __future__ import annotations

import contextlib
import os
import tempfile
import time
from pathlib import Path

from gesture_gym.errors import UserError

try:
    import fcntl
except ImportError:  # Windows: no advisory locks; the folder check still runs
    fcntl = None  # type: ignore[assignment]

LOCK_NAME = ".gesture-gym-train.lock"


def check_name(name: str) -> str:
    """A --name is a plain file-name stem: it cannot reach outside --out."""
    if not name or name in (".", "..") or any(c in name for c in "/\\\0") or name.startswith("."):
        raise UserError(f"--name {name!r} must be a plain file name (no '/', '\\', or leading '.'): "
                        "choose the folder with --out")
    return name


class RunFolder:
    """Enter: create and check `out`, lock it. Exit: unlock; on error remove what was created empty."""

    def __init__(self, out: Path) -> None:
        self.out = out
        self.created: list[Path] = []
        self._lock: int | None = None

    def __enter__(self) -> RunFolder:
        out = self.out
        if out.exists() and not out.is_dir():
            raise UserError(f"--out {out} is a file: give a folder (it is created if missing)")
        missing = [p for p in (out, *out.parents) if not p.exists()]
        try:
            for path in reversed(missing):
                path.mkdir()
                self.created.append(path)
            fd, probe = tempfile.mkstemp(prefix=".write-test-", dir=out)
            os.close(fd)
            os.unlink(probe)
        except OSError as exc:
            self._remove_created()
            raise UserError(f"cannot write in --out {out} ({exc.strerror}): choose a folder you "
                            "can write to") from None
        self._take_lock()
        return self

    def _take_lock(self) -> None:
        if fcntl is None:
            return
        fd = os.open(self.out / LOCK_NAME, os.O_RDWR | os.O_CREAT, 0o644)
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            os.close(fd)
            raise UserError(f"another training is writing to {self.out}: wait for it to finish or "
                            "choose another --out") from None
        self._lock = fd

    def __exit__(self, exc_type: object, *rest: object) -> None:
        if self._lock is not None:
            with contextlib.suppress(OSError):
                os.unlink(self.out / LOCK_NAME)
            os.close(self._lock)  # closing releases the lock
            self._lock = None
        if exc_type is not None:
            self._remove_created()

    def _remove_created(self) -> None:
        for path in reversed(self.created):  # innermost first; only if still empty
            with contextlib.suppress(OSError):
                path.rmdir()
        self.created = []


def move_aside(out: Path, name: str, files: list[Path]) -> Path | None:
    """Move an old run's files into `out/NAME.old-TIME/` before --force starts anew (None if none)."""
    present = [f for f in files if f.exists()]
    if not present:
        return None
    aside = out / f"{name}.old-{time.strftime('%Y%m%d-%H%M%S')}"
    n = 1
    while aside.exists():
        n += 1
        aside = out / f"{name}.old-{time.strftime('%Y%m%d-%H%M%S')}-{n}"
    aside.mkdir()
    for f in present:
        os.replace(f, aside / f.name)
    return aside
