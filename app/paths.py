"""Per-user folders: a cache for downloaded models, a data folder for what users keep."""

from __future__ import annotations

import os
import sys
from pathlib import Path


def cache_dir() -> Path:
    """`$GESTURE_GYM_CACHE`, else `$XDG_CACHE_HOME/gesture-gym`, else `~/.cache/gesture-gym`."""
    if env := os.environ.get("GESTURE_GYM_CACHE"):
        return Path(env)
    if sys.platform == "win32":
        base = Path(os.environ.get("LOCALAPPDATA", Path.home() / "AppData" / "Local"))
    elif sys.platform == "darwin":
        base = Path.home() / "Library" / "Caches"
    else:
        base = Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache")
    return base / "gesture-gym"


def data_dir() -> Path:
    """`$GESTURE_GYM_DATA`, else `$XDG_DATA_HOME/gesture-gym`, else `~/.local/share/gesture-gym`."""
    if env := os.environ.get("GESTURE_GYM_DATA"):
        return Path(env)
    if sys.platform == "win32":
        base = Path(os.environ.get("APPDATA", Path.home() / "AppData" / "Roaming"))
    elif sys.platform == "darwin":
        base = Path.home() / "Library" / "Application Support"
    else:
        base = Path(os.environ.get("XDG_DATA_HOME") or Path.home() / ".local" / "share")
    return base / "gesture-gym"
