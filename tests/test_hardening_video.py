"""#10 class 5: a video damaged or cut in the middle is noticed (frames read against the container's
count), in one line, and FFmpeg's complaints stay off the terminal."""

from __future__ import annotations

import os
from pathlib import Path

import cv2
import numpy as np
import pytest

from gesture_gym.vision.frames import VideoSource


def _clip(path: Path, fourcc: str, frames: int = 60) -> bytes:
    writer = cv2.VideoWriter(str(path), cv2.VideoWriter_fourcc(*fourcc), 30, (160, 120))
    rng = np.random.default_rng(0)
    for i in range(frames):
        img = rng.integers(0, 255, (120, 160, 3), dtype=np.uint8)
        cv2.putText(img, str(i), (20, 80), cv2.FONT_HERSHEY_SIMPLEX, 2, (255, 255, 255), 3)
        writer.write(img)
    writer.release()
    return path.read_bytes()


@pytest.fixture(params=["cut", "corrupt"])
def damaged(request: pytest.FixtureRequest, tmp_path: Path) -> Path:
    """An AVI cut in half (its header still lists 60 frames), or an MP4 with garbage mid-stream."""
    if request.param == "cut":
        data = _clip(tmp_path / "whole.avi", "MJPG")
        path = tmp_path / "cut.avi"
        path.write_bytes(data[: len(data) // 2])
    else:
        data = bytearray(_clip(tmp_path / "whole.mp4", "mp4v"))
        mid, n = len(data) // 2, len(data) // 8
        data[mid: mid + n] = np.random.default_rng(1).integers(0, 255, n, dtype=np.uint8).tobytes()
        path = tmp_path / "corrupt.mp4"
        path.write_bytes(bytes(data))
    return path


def test_a_damaged_video_is_reported_as_partial(damaged: Path, capfd: pytest.CaptureFixture[str]) -> None:
    source = VideoSource(damaged)
    read = sum(1 for _ in source)
    assert source.frame_count == 60 and 0 < read < 60
    assert source.partial and source.frames_read == read
    line = source.damage_line()
    assert "\n" not in line and f"{read} of the 60 frames" in line and str(damaged) in line
    if os.environ.get("GESTURE_GYM_VERBOSE", "") in ("", "0"):
        assert capfd.readouterr().err == ""  # no decoder chatter on the terminal


def test_a_whole_video_is_not_partial(tmp_path: Path) -> None:
    _clip(tmp_path / "whole.mp4", "mp4v")
    source = VideoSource(tmp_path / "whole.mp4")
    assert sum(1 for _ in source) == 60 and source.frames_read == 60 and not source.partial


def test_a_pass_stopped_early_by_the_reader_is_not_partial(tmp_path: Path) -> None:
    """Only a pass that reached the end of the stream counts (replay --seconds stops early)."""
    _clip(tmp_path / "whole.mp4", "mp4v")
    source = VideoSource(tmp_path / "whole.mp4")
    for frame in source:
        if frame.index == 10:
            break
    source.close()
    assert source.frames_read is None and not source.partial
