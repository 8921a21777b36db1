"""Landmarks, not faces (#28): a clip's tracked landmarks replay to the same results as the clip itself,
with no MediaPipe run; `record --landmarks-only` keeps no picture; a damaged or foreign file is one line."""

from __future__ import annotations

import json
import zipfile
from pathlib import Path

import cv2
import numpy as np
import pytest

from gesture_gym.cli import main
from gesture_gym.commands.record import write_landmarks
from gesture_gym.errors import UserError
from gesture_gym.replay.run import ReplayOptions, run_replay
from gesture_gym.vision import landmarks
from gesture_gym.vision.frames import VideoSource
from gesture_gym.vision.model import load_model
from gesture_gym.vision.tracker import HandTracker
from tests.mjpeg import MjpegServer

ASSETS = Path(__file__).resolve().parents[2] / "assets"
SHIPPED = [ASSETS / "demo_open_close.mp4", ASSETS / "truth" / "roll_sweep.mp4",
           ASSETS / "truth" / "position_sweep.mp4"]


def _both(tmp_path: Path, clip: Path, **kw) -> tuple[dict, dict, Path]:
    """Replay `clip` keeping its landmarks, then replay the landmarks file: both results and the file."""
    kept = tmp_path / f"{clip.stem}.npz"
    video = run_replay(ReplayOptions(video=str(clip), out=str(tmp_path / "video"), write_video=False,
                                     keep_landmarks=str(kept), progress=False, **kw))
    again = run_replay(ReplayOptions(video=str(kept), out=str(tmp_path / "landmarks"), write_video=False,
                                     progress=False, **kw))
    return video, again, kept


@pytest.mark.parametrize("clip", SHIPPED, ids=lambda p: p.name)
def test_landmarks_replay_equals_video_replay_on_every_shipped_clip(tmp_path, clip: Path) -> None:
    video, again, kept = _both(tmp_path, clip)
    assert video["steps"] and video["frames_with_hand"] > 0
    assert again.pop("video") == str(kept) and video.pop("video") == str(clip)
    assert again == video
    files = [json.loads((tmp_path / d / "results.json").read_text()) for d in ("video", "landmarks")]
    assert {k: v for k, v in files[0].items() if k != "video"} == {k: v for k, v in files[1].items()
                                                                    if k != "video"}


def test_the_same_file_serves_another_env_mapping_and_seed(tmp_path) -> None:
    from gesture_gym.game.options import HandOptions

    opts = {"env": "cartpole", "seed": 3, "hand": HandOptions(mapping="position")}
    video, again, _ = _both(tmp_path, SHIPPED[0], **opts)
    video.pop("video"), again.pop("video")
    assert again == video and video["mapping"] == "position" and video["seed"] == 3


@pytest.mark.parametrize("name", ["one_hand_appear_disappear.mp4", "no_hand_qrcode.mp4"])
def test_landmarks_replay_equals_video_replay_on_shared_clips(tmp_path, media, name) -> None:
    video, again, _ = _both(tmp_path, media / name)
    video.pop("video"), again.pop("video")
    assert again == video
    assert video["frames_with_hand"] < video["frames"]  # frames with no hand are kept as such


def test_the_file_keeps_no_picture_and_the_tracker_s_numbers_exactly(tmp_path, model_bytes) -> None:
    clip = SHIPPED[0]
    log = landmarks.track_file(clip)
    path = log.save(tmp_path / "hands.npz")
    with zipfile.ZipFile(path) as z:
        assert sorted(n.removesuffix(".npy") for n in z.namelist()) == [
            "count", "handedness", "index", "landmarks", "meta", "score", "t"]
    back = landmarks.load(path)
    with VideoSource(clip) as src, HandTracker(model_bytes) as tracker:
        tracked = [tracker.track(f) for f in src]
    assert [hf.t for hf in back.frames] == [hf.t for hf in tracked]
    for mine, theirs in zip(back.frames, tracked, strict=True):
        assert len(mine.hands) == len(theirs.hands)
        for a, b in zip(mine.hands, theirs.hands, strict=True):
            assert np.array_equal(a.landmarks, b.landmarks) and a.score == b.score
            assert a.handedness == b.handedness and np.isnan(a.world).all()
    assert (back.width, back.height, back.mirror, back.source) == (src.width, src.height, True, clip.name)


def _one_line_exit_2(argv: list[str], capsys, *words: str) -> None:
    assert main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1, err
    for w in words:
        assert w in err[0]


def test_a_damaged_or_foreign_file_is_one_line(tmp_path, capsys) -> None:
    log = landmarks.track_file(SHIPPED[0])
    good = log.save(tmp_path / "good.npz").read_bytes()
    (tmp_path / "cut.npz").write_bytes(good[: len(good) // 2])
    np.savez(tmp_path / "foreign.npz", x=np.arange(3))
    arrays = log.arrays()
    arrays["count"] = arrays["count"][:-5]
    np.savez(tmp_path / "odd.npz", **arrays)
    (tmp_path / "text.npz").write_text("hello")
    for name in ("cut", "foreign", "odd", "text"):
        _one_line_exit_2(["replay", str(tmp_path / f"{name}.npz"), "--out", str(tmp_path / "o")], capsys,
                         "not a gesture-gym landmarks file", "record --landmarks-only")
    _one_line_exit_2(["replay", str(tmp_path / "none.npz"), "--out", str(tmp_path / "o")], capsys, "not found")
    assert not (tmp_path / "o" / "results.json").exists()


def test_mirror_and_model_flags_that_cannot_apply_are_refused(tmp_path, capsys) -> None:
    path = landmarks.track_file(SHIPPED[0]).save(tmp_path / "h.npz")
    _one_line_exit_2(["replay", str(path), "--no-mirror", "--out", str(tmp_path / "o")], capsys,
                     "tracked mirrored", "without --no-mirror")
    _one_line_exit_2(["replay", str(path), "--model", "x.task", "--out", str(tmp_path / "o")], capsys,
                     "drop --model")
    _one_line_exit_2(["replay", str(SHIPPED[0]), "--keep-landmarks", str(tmp_path / "h.txt"),
                      "--out", str(tmp_path / "o")], capsys, ".npz")


def test_a_landmarks_replay_draws_the_skeleton_on_black(tmp_path) -> None:
    path = landmarks.track_file(SHIPPED[0]).save(tmp_path / "h.npz")
    run_replay(ReplayOptions(video=str(path), out=str(tmp_path / "o"), progress=False))
    cap = cv2.VideoCapture(str(tmp_path / "o" / "replay.mp4"))
    cap.set(cv2.CAP_PROP_POS_FRAMES, 200)
    ok, bgr = cap.read()
    cap.release()
    assert ok
    camera = bgr[60:480, 120:360]  # inside the camera panel of the solo layout
    assert (camera.max(axis=2) < 30).mean() > 0.8  # mostly black: no picture was kept
    assert (camera[..., 1] > 120).sum() > 200  # the green skeleton is drawn on it


def test_record_landmarks_only_from_a_real_stream_replays(tmp_path, capsys) -> None:
    out = tmp_path / "class.npz"
    with MjpegServer(SHIPPED[0]) as server:
        assert main(["record", "--camera", server.url, "--landmarks-only", "--out", str(out),
                     "--seconds", "2", "--countdown", "0"]) == 0
    assert [p.name for p in tmp_path.iterdir()] == ["class.npz"]
    log = landmarks.load(out)
    assert len(log.frames) == round(2 * log.fps) and log.mirror
    assert [hf.t for hf in log.frames] == [k / log.fps for k in range(len(log.frames))]
    assert sum(bool(hf.hands) for hf in log.frames) > len(log.frames) // 2
    assert main(["replay", str(out), "--no-video", "--out", str(tmp_path / "r")]) == 0
    assert "with a hand" in capsys.readouterr().out


def test_record_landmarks_only_refuses_a_video_name(tmp_path, capsys) -> None:
    _one_line_exit_2(["record", "--landmarks-only", "--out", str(tmp_path / "c.mp4"), "--countdown", "0"],
                     capsys, ".npz")
    _one_line_exit_2(["record", "--out", str(tmp_path / "c.npz"), "--countdown", "0"], capsys,
                     "--landmarks-only")


def test_ctrl_c_keeps_the_landmarks_and_an_error_leaves_nothing(tmp_path) -> None:
    with VideoSource(SHIPPED[0], mirror=False) as src:
        frames = [cv2.cvtColor(f.rgb, cv2.COLOR_RGB2BGR) for f in src][:12]

    def stops(exc):
        yield from frames[:8]
        raise exc

    with HandTracker(load_model(None)) as tracker:
        kept = tmp_path / "kept.npz"
        got = write_landmarks(stops(KeyboardInterrupt()), kept, 30.0, True, tracker, "cam")
        assert got == (8, "KeyboardInterrupt")
    assert len(landmarks.load(kept).frames) == 8
    with HandTracker(load_model(None)) as tracker, pytest.raises(OSError):
        write_landmarks(stops(OSError("camera gone")), tmp_path / "lost.npz", 30.0, True, tracker, "cam")
    with HandTracker(load_model(None)) as tracker, pytest.raises(UserError, match="no picture"):
        write_landmarks(iter(()), tmp_path / "none.npz", 30.0, True, tracker, "cam")
    assert [p.name for p in tmp_path.iterdir()] == ["kept.npz"]


def test_play_keep_landmarks_keeps_the_game_s_hand_and_replays_it(tmp_path, capsys) -> None:
    """The teacher's setting: a headless game on the demo clip keeps its hands (no picture), and
    replaying that file steps the env as replaying the clip does."""
    out = tmp_path / "class.npz"
    assert main(["play", "--headless", "--video", "demo", "--mode", "solo", "--keep-landmarks", str(out),
                 "--results", str(tmp_path / "play.json")]) == 0
    assert "no picture" in capsys.readouterr().err
    log = landmarks.load(out)
    assert log.source == "play" and log.mirror and len(log.frames) == 443 and log.frames[0].t == 0.0
    a = run_replay(ReplayOptions(video=str(out), out=str(tmp_path / "a"), write_video=False, progress=False))
    b = run_replay(ReplayOptions(video=str(SHIPPED[0]), out=str(tmp_path / "b"), write_video=False,
                                 progress=False))
    assert a["steps"] == b["steps"] and a["episodes"] == b["episodes"]
