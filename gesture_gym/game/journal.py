"""The day's session: what a class did today (leagues, matches), one JSON a record in the data folder,
so `gesture-gym report` can put the lesson on one page."""

from __future__ import annotations

import time
from pathlib import Path
from typing import Any

from gesture_gym.atomic import write_json
from gesture_gym.paths import data_dir
from gesture_gym.schema import READ_LIMIT, parse

FOLDER = "sessions"


def today() -> str:
    return time.strftime("%Y-%m-%d")


def day_dir(day: str | None = None) -> Path:
    """`<data folder>/sessions/YYYY-MM-DD`."""
    return data_dir() / FOLDER / (day or today())


def day_start(day: str | None = None) -> float:
    """The local midnight that starts `day` (default today), as a time."""
    return time.mktime(time.strptime(day or today(), "%Y-%m-%d"))


def record(kind: str, payload: dict[str, Any], when: float | None = None) -> Path:
    """Write `payload` as today's next `HHMMSS-kind.json` (atomically); returns its path."""
    when = time.time() if when is None else when
    folder = day_dir(time.strftime("%Y-%m-%d", time.localtime(when)))
    folder.mkdir(parents=True, exist_ok=True)
    stem = f"{time.strftime('%H%M%S', time.localtime(when))}-{kind}"
    path, n = folder / f"{stem}.json", 2
    while path.exists():
        path, n = folder / f"{stem}-{n}.json", n + 1
    write_json(path, {"kind": kind, **payload})
    return path


def records(day: str | None = None, kind: str | None = None,
            skipped: list[tuple[Path, str]] | None = None) -> list[tuple[Path, dict[str, Any]]]:
    """The day's readable records (of `kind`), oldest first; unreadable files are left out (and
    added to `skipped` with the reason, when given)."""
    folder = day_dir(day)
    out = []
    for path in sorted(folder.glob("*.json")) if folder.is_dir() else []:
        try:
            if path.stat().st_size > READ_LIMIT:
                raise ValueError(f"larger than {READ_LIMIT >> 20} MB")
            data = parse(path.read_bytes())
        except (OSError, ValueError) as exc:  # bad UTF-8, bad JSON, nested too deep: not a record
            if skipped is not None:
                skipped.append((path, str(exc)))
            continue
        if not isinstance(data, dict):
            if skipped is not None:
                skipped.append((path, "not a JSON object"))
        elif kind is None or data.get("kind") == kind:
            out.append((path, data))
    return out
