"""`gesture-gym record`: a missing camera is one line and no file; clips are written whole or not at
all, and what is written plays back (replay reads it)."""

from __future__ import annotations

import cv2
import pytest

from gesture_gym.cli import main
from gesture_gym.commands.record import check_out, write_clip
from gesture_gym.errors import UserError
from gesture_gym.vision.frames import VideoSource
from tests.tracks import clip_path


def test_a_missing_camera_is_one_line_and_leaves_no_file(tmp_path, capsys):
    out = tmp_path / "class.mp4"
    assert main(["record", "--camera", "7", "--out", str(out), "--countdown", "0"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "camera 7" in err[0] and "gesture-gym cameras" in err[0]
    assert list(tmp_path.iterdir()) == []


def test_bad_out_paths_are_refused(tmp_path):
    with pytest.raises(UserError, match=r"\.mp4 or \.avi"):
        check_out(tmp_path / "clip.txt")
    with pytest.raises(UserError, match="does not exist"):
        check_out(tmp_path / "nowhere" / "clip.mp4")
    (tmp_path / "d.mp4").mkdir()
    with pytest.raises(UserError, match="is a folder"):
        check_out(tmp_path / "d.mp4")


def test_a_recorded_clip_plays_back_with_its_frame_rate(tmp_path, media):
    out = check_out(tmp_path / "mine.mp4")
    with VideoSource(clip_path("one_hand_roll.mp4"), mirror=False) as src:
        frames = [cv2.cvtColor(f.rgb, cv2.COLOR_RGB2BGR) for f in src][:60]
    count, why = write_clip(iter(frames), out, 30.0)
    assert (count, why) == (60, "")
    with VideoSource(out, mirror=False) as back:
        assert back.fps == pytest.approx(30.0) and back.frame_count == 60
        assert (back.width, back.height) == (352, 640)
    assert [p.name for p in tmp_path.iterdir()] == ["mine.mp4"]


def test_ctrl_c_keeps_the_clip_and_an_error_leaves_nothing(tmp_path, media):
    with VideoSource(clip_path("one_hand_roll.mp4"), mirror=False) as src:
        frames = [cv2.cvtColor(f.rgb, cv2.COLOR_RGB2BGR) for f in src][:20]

    def stops(exc):
        yield from frames[:10]
        raise exc

    kept = tmp_path / "kept.mp4"
    assert write_clip(stops(KeyboardInterrupt()), kept, 30.0) == (10, "KeyboardInterrupt")
    assert VideoSource(kept).frame_count == 10
    lost = tmp_path / "lost.mp4"
    with pytest.raises(OSError):
        write_clip(stops(OSError("disk full")), lost, 30.0)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["kept.mp4"]
