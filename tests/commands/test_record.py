"""`gesture-gym record`: a missing camera is one line and no file; clips are written whole or not at
all, and what is written plays back (replay reads it)."""

from __future__ import annotations

from pathlib import Path

import cv2
import pytest

from gesture_gym.cli import main
from gesture_gym.commands.record import check_out, write_clip
from gesture_gym.errors import UserError
from gesture_gym.vision.frames import VideoSource
from tests.commands.kit import Cap, _one_line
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


# Hardening: #30 class 11: what reaches the terminal. OpenCV's
# warnings (a stream's "Stream timeout triggered") stay off it, a 100 kB URL is not echoed whole, folder
# entries that are not plain files are listed as skipped, and names with terminal escape codes are printed
# escaped.


@pytest.mark.hardening
def test_a_100_kb_url_is_not_echoed_whole(capsys: Cap, tmp_path: Path) -> None:
    url = "http://127.0.0.1:9/" + "a" * 100_000  # port 9: refused at once
    assert main(["record", "--camera", url, "--seconds", "1", "--countdown", "0",
                 "--out", str(tmp_path / "x.mp4")]) == 2
    err = capsys.readouterr().err
    assert len(err) < 1000 and "characters" in err and "check the phone app" in err


# Hardening: #30 class 1: one output rule for every command. An
# output that is one of the command's inputs, or a target that exists and is not a regular file (a FIFO, a
# symlink, a device), is refused before any work, and the file there is left as it was.


@pytest.mark.hardening
def test_record_refuses_a_symlink(tmp_path: Path, capsys: Cap) -> None:
    (tmp_path / "kept.mp4").write_bytes(b"a clip")
    (tmp_path / "new.mp4").symlink_to(tmp_path / "kept.mp4")
    assert main(["record", "--out", str(tmp_path / "new.mp4"), "--camera", "99"]) == 2
    assert "symbolic link" in _one_line(capsys.readouterr().err)
    assert (tmp_path / "kept.mp4").read_bytes() == b"a clip"


# Hardening: #10's faults in `play` and `record`: numbers refused at
# parse time, output paths checked before the match, SIGTERM under pygame, a folder given as the scoreboard.


@pytest.mark.hardening
@pytest.mark.parametrize("argv", [["record", "--out", "x.mp4", "--fps", "0"],
                                  ["record", "--out", "x.mp4", "--seconds", "nan"],
                                  ["replay", "clip.mp4", "--seed", "-2"]])
def test_record_and_replay_numbers_are_refused_at_parse_time(argv: list[str],
                                                             capsys: pytest.CaptureFixture[str]) -> None:
    assert main(argv) == 2
    _one_line(capsys.readouterr().err)
