"""Shared fixtures: the ../shared folder (media, model), and headless SDL for every test."""

from __future__ import annotations

import json
import os
from pathlib import Path

import pytest

os.environ.setdefault("SDL_VIDEODRIVER", "dummy")
os.environ.setdefault("SDL_AUDIODRIVER", "dummy")
os.environ.setdefault("PYGAME_HIDE_SUPPORT_PROMPT", "1")

REPO = Path(__file__).resolve().parents[1]
SHARED = REPO.parent / "shared"
MEDIA = SHARED / "media"
MODEL = SHARED / "models" / "hand_landmarker.task"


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
