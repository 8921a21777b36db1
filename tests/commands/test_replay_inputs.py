"""What a user hands the replay command: clips in mkv, webm and mov as well as mp4, and the flags
--no-video, --no-mirror, --min-cutoff and --beta, each changing what they promise (real MediaPipe
on a real recorded hand, through `gesture-gym replay`)."""

from __future__ import annotations

import json
from pathlib import Path

import cv2
import numpy as np
import pytest

from gesture_gym.cli import main

FRAMES = 30
FPS = 30.0


@pytest.fixture(scope="module")
def clips(media: Path, tmp_path_factory) -> dict[str, Path]:
    """The first 30 frames of one_hand_roll.mp4 written as mp4, mkv, webm and mov by OpenCV."""
    cap = cv2.VideoCapture(str(media / "one_hand_roll.mp4"))
    bgr = [cap.read()[1] for _ in range(FRAMES)]
    cap.release()
    folder = tmp_path_factory.mktemp("containers")
    out = {}
    for ext, codec in (("mp4", "mp4v"), ("mkv", "MJPG"), ("webm", "VP80"), ("mov", "mp4v")):
        path = folder / f"roll.{ext}"
        w = cv2.VideoWriter(str(path), cv2.VideoWriter_fourcc(*codec), FPS, bgr[0].shape[1::-1])
        assert w.isOpened(), ext
        for frame in bgr:
            w.write(frame)
        w.release()
        out[ext] = path
    return out


@pytest.fixture(scope="module")
def replay(model_path: Path, tmp_path_factory):
    """replay(clip, *flags) -> (results, out folder) through the command line."""
    runs: dict[tuple, tuple[dict, Path]] = {}

    def run(clip: Path, *flags: str) -> tuple[dict, Path]:
        key = (str(clip), *flags)
        if key not in runs:
            out = tmp_path_factory.mktemp("replay")
            assert main(["replay", str(clip), "--env", "pendulum", "--out", str(out), "--model",
                         str(model_path), *flags]) == 0
            runs[key] = json.loads((out / "results.json").read_text()), out
        return runs[key]

    return run


def actions(r: dict) -> np.ndarray:
    return np.array([s["action"][0] for s in r["steps"]])


@pytest.mark.parametrize("ext", ["mkv", "webm", "mov"])
def test_mkv_webm_and_mov_clips_replay_like_the_mp4(clips, replay, ext):
    base, _ = replay(clips["mp4"], "--no-video")
    r, _ = replay(clips[ext], "--no-video")
    assert r["video"].endswith(f"roll.{ext}") and r["fps"] == pytest.approx(FPS)
    assert r["frames"] == FRAMES and r["frames_with_hand"] >= FRAMES - 2
    assert len(r["steps"]) == len(base["steps"]) == 20  # 0 .. 0.95 s at Pendulum's 0.05 s
    # the same hand, through another codec: the same torques to within a few percent of the range
    assert np.abs(actions(r) - actions(base)).mean() < 0.1
    assert np.abs(actions(base)).max() > 0.5  # and the clip does turn the pendulum


def test_no_video_writes_results_only_and_the_same_results(clips, replay):
    with_video, out_v = replay(clips["mp4"])
    without, out_n = replay(clips["mp4"], "--no-video")
    assert sorted(p.name for p in out_v.iterdir()) == ["replay.mp4", "results.json"]
    assert sorted(p.name for p in out_n.iterdir()) == ["results.json"]
    assert without == with_video


def test_no_mirror_uses_frames_as_recorded_and_turns_the_other_way(clips, replay):
    mirrored, _ = replay(clips["mp4"], "--no-video")
    raw, _ = replay(clips["mp4"], "--no-video", "--no-mirror")
    assert mirrored["mirror"] is True and raw["mirror"] is False
    a, b = actions(mirrored), actions(raw)
    assert np.abs(a).max() > 0.5
    np.testing.assert_allclose(b, -a, atol=0.15)  # the roll seen in a mirror is the roll negated


def test_min_cutoff_and_beta_reach_the_filter(clips, replay):
    default, _ = replay(clips["mp4"], "--no-video")
    slow, _ = replay(clips["mp4"], "--no-video", "--min-cutoff", "0.05", "--beta", "0")
    quick, _ = replay(clips["mp4"], "--no-video", "--beta", "50")
    a, s, q = actions(default), actions(slow), actions(quick)
    # a 0.05 Hz filter with no speed term barely moves in a second; beta 50 follows the hand harder
    assert np.abs(s[5:]).max() < 0.5 * np.abs(a[5:]).max()
    assert not np.allclose(q, a)
    assert np.abs(q - a).max() < 0.5
