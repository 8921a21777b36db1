"""Tests of gesture_gym/commands/play.py (a test's marker says its campaign: mutant, hardening, property)."""

from __future__ import annotations

import json
import time
from pathlib import Path

import pytest

from gesture_gym.cli import main
from tests.commands.kit import Cap, _one_line, _play

# Hardening: #30 class 11: what reaches the terminal. OpenCV's
# warnings (a stream's "Stream timeout triggered") stay off it, a 100 kB URL is not echoed whole, folder
# entries that are not plain files are listed as skipped, and names with terminal escape codes are printed
# escaped.


@pytest.mark.hardening
def test_an_error_naming_a_file_with_escape_codes_is_escaped(tmp_path: Path, capsys: Cap) -> None:
    bad = tmp_path / "\x1b]0;pwned\x07\x1b[2J.mp4"
    assert main(["play", "--headless", "--video", str(bad)]) == 2
    err = capsys.readouterr().err
    assert "\x1b" not in err and "\x07" not in err and "\\x1b]0;pwned" in err


# Hardening: #30 class 9: numbers refused in one line before any
# work: --press at nan, inf or 1e999 seconds, a held key let go before it is pressed, ladder --pick levels
# that do not rise, a --budget too short to train anything (and no 'best validation nan' when nothing was
# validated).


@pytest.mark.hardening
@pytest.mark.parametrize("item", ["h@nan", "right@3-1"])
def test_play_refuses_it_before_the_window_opens(item: str, tmp_path: Path, capsys: Cap) -> None:
    t0 = time.monotonic()
    assert main(["play", "--headless", "--seconds", "60", "--press", item,
                 "--scoreboard", str(tmp_path / "s.sqlite3")]) == 2
    assert "--press" in _one_line(capsys.readouterr().err)
    assert time.monotonic() - t0 < 30  # not the 60 s the game would run


@pytest.mark.hardening
@pytest.mark.parametrize("size", ["99999x99999", "7681x1080"])
def test_a_window_size_past_8k_is_refused_before_the_window(size: str, tmp_path: Path, capsys: Cap) -> None:
    """#30 item 8: --size 99999x99999 ran past --seconds at 1.6 GB."""
    t0 = time.monotonic()
    assert main(["play", "--headless", "--seconds", "60", "--size", size,
                 "--scoreboard", str(tmp_path / "s.sqlite3")]) == 2
    assert "too big" in _one_line(capsys.readouterr().err) and time.monotonic() - t0 < 30


# Hardening: #30 class 1: one output rule for every command. An
# output that is one of the command's inputs, or a target that exists and is not a regular file (a FIFO, a
# symlink, a device), is refused before any work, and the file there is left as it was.


@pytest.mark.hardening
@pytest.mark.parametrize("flag", ["--results", "--screenshot"])
def test_play_refuses_to_write_over_its_clip(flag: str, clip: Path, capsys: Cap) -> None:
    before = clip.read_bytes()
    assert main(["play", "--headless", "--video", str(clip), flag, str(clip)]) == 2
    line = _one_line(capsys.readouterr().err)
    assert flag in line and "input" in line
    assert clip.read_bytes() == before


@pytest.mark.hardening
def test_play_refuses_a_screenshot_that_is_its_results(tmp_path: Path, capsys: Cap) -> None:
    out = str(tmp_path / "same.json")
    assert main(["play", "--headless", "--seconds", "30", "--results", out, "--screenshot", out]) == 2
    assert "--screenshot" in _one_line(capsys.readouterr().err)


# Hardening: #30 class 2: a match the clip cuts short is said before
# it starts, marked partial in the results JSON and the lesson report, and exits 2 unless --allow-partial;
# with no --rounds a clip plays the rounds it fills. Real MediaPipe on the shipped demo clip (cut short here).


@pytest.mark.hardening
@pytest.mark.usefixtures("_model")
def test_a_clip_cut_round_is_partial_and_exits_2(short_clip: Path, tmp_path: Path,
                                                 capsys: pytest.CaptureFixture[str]) -> None:
    assert _play(short_clip, tmp_path, "--rounds", "2", "--round-seconds", "1") == 2
    cap = capsys.readouterr()
    assert "round 2 will be cut short" in cap.err and "--allow-partial" in cap.err.splitlines()[-1]
    assert "Traceback" not in cap.err and cap.out.startswith("Cut short after 1 of 2 rounds")
    report = json.loads((tmp_path / "r.json").read_text())
    assert report["partial"] == {"rounds": 2, "rounds_finished": 1, "why": "the clip ended"}
    assert report["outcome"]["headline"].startswith("Cut short")


@pytest.mark.hardening
@pytest.mark.usefixtures("_model")
def test_allow_partial_accepts_it(short_clip: Path, tmp_path: Path) -> None:
    assert _play(short_clip, tmp_path, "--rounds", "2", "--round-seconds", "1", "--allow-partial") == 0
    assert json.loads((tmp_path / "r.json").read_text())["partial"]["rounds_finished"] == 1


@pytest.mark.hardening
@pytest.mark.usefixtures("_model")
def test_headless_on_a_camera_stream_ends_after_its_round(demo_clip: Path, tmp_path: Path,
                                                          capsys: pytest.CaptureFixture[str]) -> None:
    """#30 item 8: `play --headless --camera URL --rounds 1` never exited; nobody can press Esc there."""
    import time

    from tests.mjpeg import MjpegServer

    with MjpegServer(demo_clip, limit=60) as server:
        t0 = time.monotonic()
        assert main(["play", "--headless", "--camera", server.url, "--rounds", "1", "--round-seconds", "2",
                     "--countdown", "0", "--results", str(tmp_path / "r.json"),
                     "--scoreboard", str(tmp_path / "s.sqlite3")]) == 0
        took = time.monotonic() - t0
    assert "ends after the match" in capsys.readouterr().err and took < 60
    report = json.loads((tmp_path / "r.json").read_text())
    assert [t["finished"] for t in report["turns"]] == [True] and "partial" not in report
