"""Fixtures the command tests share: the demo clip copied or cut short, the model and data folders set."""

from __future__ import annotations

import shutil
from pathlib import Path

import cv2
import pytest


@pytest.fixture()
def clip(demo_clip: Path, tmp_path: Path) -> Path:
    path = tmp_path / "clip.mp4"
    shutil.copy(demo_clip, path)
    return path


@pytest.fixture(scope="module")
def short_clip(demo_clip: Path, tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The first 48 frames (1.6 s) of the demo clip as an MJPG AVI (its header counts the frames)."""
    path = tmp_path_factory.mktemp("clip") / "short.avi"
    cap = cv2.VideoCapture(str(demo_clip))
    fps = cap.get(cv2.CAP_PROP_FPS)
    writer = None
    for _ in range(48):
        ok, bgr = cap.read()
        assert ok
        if writer is None:
            h, w = bgr.shape[:2]
            writer = cv2.VideoWriter(str(path), cv2.VideoWriter_fourcc(*"MJPG"), fps, (w, h))
        writer.write(bgr)
    writer.release()
    cap.release()
    return path


@pytest.fixture
def _model(model_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("GESTURE_GYM_MODEL", str(model_path))


@pytest.fixture
def _data(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    monkeypatch.setenv("GESTURE_GYM_DATA", str(tmp_path / "data"))
    return tmp_path / "data"
