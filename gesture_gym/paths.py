"""Per-user folders: a cache for downloaded models, a data folder for what users keep."""

from __future__ import annotations

import os
import sys
from pathlib import Path


def _user_dir(override: str, xdg: str, xdg_default: str, windows: str, macos: str) -> Path:
    """`$override`, else the platform's per-user folder for this kind of file, + /gesture-gym."""
    if env := os.environ.get(override):
        return Path(env)
    home = Path.home()
    if sys.platform == "win32":
        base = Path(os.environ.get(windows) or home / "AppData" / windows.title())
    elif sys.platform == "darwin":
        base = home / "Library" / macos
    else:
        base = Path(os.environ.get(xdg) or home / xdg_default)
    return base / "gesture-gym"


def cache_dir() -> Path:
    """`$GESTURE_GYM_CACHE`, else `$XDG_CACHE_HOME/gesture-gym`, else `~/.cache/gesture-gym`."""
    return _user_dir("GESTURE_GYM_CACHE", "XDG_CACHE_HOME", ".cache", "LOCALAPPDATA", "Caches")


def data_dir() -> Path:
    """`$GESTURE_GYM_DATA`, else `$XDG_DATA_HOME/gesture-gym`, else `~/.local/share/gesture-gym`."""
    return _user_dir("GESTURE_GYM_DATA", "XDG_DATA_HOME", ".local/share", "APPDATA", "Application Support")
