"""Tracked clips for tests, computed once per test session: `from tracks import track_clip`.

Tracking every clip in ../shared/media costs about 15 s; the cache lets every test file share it.
Tests using this should also request the `media` and `model_path` fixtures (they skip cleanly when
../shared is absent; so does `track_clip`).
"""

from __future__ import annotations

import functools
import json
from pathlib import Path

import pytest

from gesture_gym.vision.camera import open_source
from gesture_gym.vision.tracker import HandFrame, HandTracker

REPO = Path(__file__).resolve().parents[1]
SHARED = REPO.parent / "shared"
MEDIA = SHARED / "media"
MODEL = SHARED / "models" / "hand_landmarker.task"
SHIPPED = {"one_hand_open_close.mp4": REPO / "assets" / "demo_open_close.mp4"}  # the same bytes


@functools.cache
def _model() -> bytes:
    """../shared's model, else the one the repository ships (the same bundle)."""
    return (MODEL if MODEL.is_file() else REPO / "assets" / "hand_landmarker.task").read_bytes()


def clip_path(name: str) -> Path:
    """../shared/media/<name>, else the repository's own copy of it (assets/), or skip."""
    path = MEDIA / name
    if not path.is_file() and name in SHIPPED:
        return SHIPPED[name]
    if not path.is_file():
        pytest.skip(f"../shared/media/{name} is absent: the recorded hand clips live there")
    return path


def track_clip(name: str, num_hands: int = 2, mirror: bool = False) -> tuple[HandFrame, ...]:
    """Every HandFrame of ../shared/media/<name> (video or still), tracked in VIDEO mode.

    The manifest's figures were measured with num_hands=2 on unmirrored frames (the defaults here);
    the app itself mirrors (mirror=True). Computed once per session for each (name, hands, mirror).
    """
    return _track(name, int(num_hands), bool(mirror))


@functools.cache
def _track(name: str, num_hands: int, mirror: bool) -> tuple[HandFrame, ...]:
    with open_source(clip_path(name), mirror=mirror) as source, \
            HandTracker(_model(), num_hands=num_hands) as tracker:
        return tuple(tracker.track(frame) for frame in source)


@functools.cache
def trace(name: str) -> list[dict]:
    """../shared/media/traces/<name>.json: per frame k (hand count) and each hand's wrist x, y."""
    path = MEDIA / "traces" / f"{name}.json"
    if not path.is_file():
        pytest.skip(f"../shared/media/traces/{name}.json is absent")
    return json.loads(path.read_text())
