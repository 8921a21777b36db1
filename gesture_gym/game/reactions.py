"""Each player's measured reaction (the reaction check's median), kept by name in the data folder.

reactions.json: {name: {"median_ms", "times_ms", "false_starts", "missed", "measured"}}, written
atomically; a file that is not such JSON is moved aside, never overwritten.
"""

from __future__ import annotations

import json
import time
from pathlib import Path
from typing import Any

from gesture_gym.atomic import write_json
from gesture_gym.errors import UserError
from gesture_gym.paths import data_dir

FILE_NAME = "reactions.json"


def reactions_file() -> Path:
    return data_dir() / FILE_NAME


def load(path: Path | None = None) -> dict[str, dict[str, Any]]:
    """The kept reactions by player name ({} when none); UserError if the file is damaged."""
    path = path or reactions_file()
    if not path.is_file():
        return {}
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
        if not isinstance(data, dict) or not all(isinstance(v, dict) and float(v["median_ms"]) >= 0
                                                 for v in data.values()):
            raise ValueError("not a table of reactions")
    except (OSError, ValueError, KeyError, TypeError) as exc:
        raise UserError(f"{path} is not a readable reactions file ({exc.__class__.__name__}): move it "
                        "away and measure again with `gesture-gym play --reaction`") from None
    return data


def keep(name: str, times_ms: list[float], false_starts: int = 0, missed: int = 0,
         path: Path | None = None) -> dict[str, Any]:
    """Store `name`'s reaction times (their median is what the game uses); returns the row."""
    import statistics

    path = path or reactions_file()
    try:
        table = load(path)
    except UserError:
        aside = path.with_name(f"{path.name}.damaged-{int(time.time())}")
        path.replace(aside)
        table = {}
    row = {"median_ms": round(statistics.median(times_ms), 1), "times_ms": [round(t, 1) for t in times_ms],
           "false_starts": false_starts, "missed": missed, "measured": round(time.time(), 3)}
    table[name] = row
    path.parent.mkdir(parents=True, exist_ok=True)
    write_json(path, table)
    return row


def median_ms(name: str, path: Path | None = None) -> float:
    """`name`'s kept median reaction in ms, or a one-line UserError saying how to measure it."""
    table = load(path)
    if name not in table:
        have = ", ".join(sorted(table)) or "nobody yet"
        raise UserError(f"--agent-delay me: no reaction kept for {name!r} (measured: {have}); "
                        f"measure it with `gesture-gym play --reaction --name {json.dumps(name)}`")
    return float(table[name]["median_ms"])
