"""What the app ships: policies/ and assets/, found with importlib.resources.

The repository's top-level `policies/` and `assets/` are mapped into the package as `gesture_gym.policies`
and `gesture_gym.assets` (setup.py's package_dir), so an editable install, a wheel and an sdist all find
them by the same lookup. They are files on disk in every supported install (wheels are unpacked).
"""

from __future__ import annotations

from importlib.resources import files
from pathlib import Path

from gesture_gym.errors import UserError

DEMO_CLIP = "demo_open_close.mp4"
HAND_MODEL = "hand_landmarker.task"
ICON = "icon.png"
SOUNDS = "sounds"
TRUTH = "truth"  # the ground-truth clips and their schedules (scripts/make_truth_clips.py)


def _folder(package: str) -> Path:
    try:
        return Path(str(files(package)))
    except ModuleNotFoundError:  # run from a checkout that was never installed
        raise UserError(f"{package} is not installed: install gesture-gym (`pip install -e .` in the "
                        "repository, or `pip install` its wheel)") from None


def policies_dir() -> Path:
    """The shipped policies (`policies/` in the repository)."""
    return _folder("gesture_gym.policies")


def assets_dir() -> Path:
    """The shipped assets (`assets/` in the repository)."""
    return _folder("gesture_gym.assets")


def asset(*parts: str) -> Path:
    """A shipped asset's path; UserError when the install lacks it."""
    path = assets_dir().joinpath(*parts)
    if not path.exists():
        raise UserError(f"{'/'.join(parts)} is missing from {assets_dir()}: reinstall gesture-gym")
    return path


def demo_clip() -> Path:
    """The Apache-2.0 demo clip (`gesture-gym demo`, `play --video demo`)."""
    return asset(DEMO_CLIP)
