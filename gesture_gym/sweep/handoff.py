"""What the driver's Tune callback needs without Ray: where each sweep's runs report, a result's files."""

from __future__ import annotations

import base64
import json
from collections.abc import Callable
from pathlib import Path
from typing import Any

from gesture_gym.sweep.grid import Run
from gesture_gym.sweep.trial import NAME

SINKS: dict[int, Callable[[Run, dict[str, Any]], None]] = {}  # by sweep: called as each run finishes


def run_files(result: dict[str, Any], folder: Path) -> dict[str, bytes]:
    """The run's files, its manifest's commands naming the run's folder instead of the scratch."""
    files = {k: base64.b64decode(v) for k, v in result["files"].items()}
    manifest = f"{NAME}.json"
    if manifest in files:
        m = json.loads(files[manifest])
        scratch, here = result["scratch"], folder.as_posix()
        m["command"] = m["command"].replace(scratch, here)
        m["commands"] = [c.replace(scratch, here) for c in m.get("commands", [])]
        files[manifest] = json.dumps(m, indent=1, sort_keys=True).encode()
    return files
