"""Shared fixtures: the ../shared folder (media, model), and headless SDL for every test."""

from __future__ import annotations

import json
import os
import tempfile
from pathlib import Path

import pytest

os.environ.setdefault("SDL_VIDEODRIVER", "dummy")
os.environ.setdefault("SDL_AUDIODRIVER", "dummy")
os.environ.setdefault("PYGAME_HIDE_SUPPORT_PROMPT", "1")

REPO = Path(__file__).resolve().parents[1]
SHARED = REPO.parent / "shared"
MEDIA = SHARED / "media"
MODEL = SHARED / "models" / "hand_landmarker.task"

# Tests use the shared model where it exists (never a download), and never touch the user's own
# cache or data folders (scoreboards, models).
if MODEL.is_file():
    os.environ.setdefault("GESTURE_GYM_MODEL", str(MODEL))
_SANDBOX = Path(tempfile.mkdtemp(prefix="gesture-gym-tests-"))
os.environ["GESTURE_GYM_CACHE"] = str(_SANDBOX / "cache")
os.environ["GESTURE_GYM_DATA"] = str(_SANDBOX / "data")


@pytest.fixture(scope="session")
def media() -> Path:
    """../shared/media (real recorded hands), or skip."""
    if not (MEDIA / "manifest.json").is_file():
        pytest.skip("../shared/media is absent: the recorded hand clips live there")
    return MEDIA


@pytest.fixture(scope="session")
def manifest(media: Path) -> dict:
    return json.loads((media / "manifest.json").read_text())["files"]


@pytest.fixture(scope="session")
def model_path() -> Path:
    """../shared/models/hand_landmarker.task, or skip."""
    if not MODEL.is_file():
        pytest.skip("../shared/models/hand_landmarker.task is absent: it is the hand model")
    return MODEL


@pytest.fixture(scope="session")
def model_bytes(model_path: Path) -> bytes:
    return model_path.read_bytes()
