"""Tests of gesture_gym/commands/play.py (a test's marker says its campaign: mutant, hardening, property)."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from gesture_gym.cli import main

# Hardening: #10's faults in `play` and `record`: numbers refused at
# parse time, output paths checked before the match, SIGTERM under pygame, a folder given as the scoreboard.


def _one_line(err: str) -> str:
    lines = [ln for ln in err.strip().splitlines() if ln.strip()]
    assert len(lines) == 1 and "Traceback" not in err, err
    return lines[0]


def _play(tmp_path: Path, *argv: str) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, "-m", "gesture_gym", "play", "--headless", *argv], cwd=tmp_path,
                            text=True, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            env={**os.environ, "SDL_VIDEODRIVER": "dummy"})


@pytest.mark.hardening
@pytest.mark.parametrize("argv, flag", [
    (["--slowmo", "0"], "--slowmo"), (["--slowmo", "-1"], "--slowmo"), (["--slowmo", "nan"], "--slowmo"),
    (["--round-seconds", "inf"], "--round-seconds"), (["--max-rate", "nan"], "--max-rate"),
    (["--max-rate", "-1"], "--max-rate"), (["--seed", "-1"], "--seed"), (["--seed", "1e30"], "--seed"),
    (["--rounds", "0"], "--rounds"), (["--assist-share", "2"], "--assist-share"),
    (["--countdown", "-3"], "--countdown"), (["--camera", "-1"], "--camera"),
])
def test_play_numbers_are_refused_at_parse_time(argv: list[str], flag: str,
                                                capsys: pytest.CaptureFixture[str]) -> None:
    """Classes 4 and 6: one line, exit 2, before any window or model."""
    assert main(["play", "--headless", "--seconds", "1", *argv]) == 2
    assert flag in _one_line(capsys.readouterr().err)


@pytest.mark.hardening
@pytest.mark.parametrize("flag", ["--results", "--screenshot"])
@pytest.mark.parametrize("where", ["missing folder", "a folder"])
def test_output_paths_are_checked_before_the_match(flag: str, where: str, tmp_path: Path,
                                                   capsys: pytest.CaptureFixture[str]) -> None:
    """Class 4: a --results or --screenshot that cannot be written is found before the match."""
    path = tmp_path / "nope" / "out.json" if where == "missing folder" else tmp_path
    t0 = time.monotonic()
    assert main(["play", "--headless", "--seconds", "30", flag, str(path)]) == 2
    line = _one_line(capsys.readouterr().err)
    assert flag in line and ("does not exist" in line or "is a folder" in line)
    assert time.monotonic() - t0 < 20  # refused up front, not after a 30 s match


@pytest.mark.hardening
def test_sigterm_stops_the_game_as_ctrl_c_does(tmp_path: Path) -> None:
    """Class 9: SDL would turn SIGTERM into a quit event nobody reads; it stops the game promptly
    with exit 143, like Ctrl-C's 130, and the --results of a stopped game are not written."""
    proc = _play(tmp_path, "--seconds", "120", "--results", "r.json", "--clock", "wall")
    try:
        time.sleep(12.0)  # the window is up and the match running (headless: the dummy driver)
        assert proc.poll() is None, proc.communicate()[1]
        t0 = time.monotonic()
        proc.send_signal(signal.SIGTERM)
        _, err = proc.communicate(timeout=120)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    assert proc.returncode == 143 and time.monotonic() - t0 < 90, err  # not the 120 s it would run
    assert not (tmp_path / "r.json").exists()


@pytest.mark.hardening
def test_a_folder_as_the_scoreboard_is_left_alone(tmp_path: Path) -> None:
    """Class 1 through the game: the folder keeps its name and contents, stderr says where the
    session's scores go."""
    board = tmp_path / "board"
    board.mkdir()
    (board / "homework.txt").write_text("mine")
    r = subprocess.run([sys.executable, "-m", "gesture_gym", "play", "--headless", "--seconds", "2",
                        "--scoreboard", str(board)], cwd=tmp_path, text=True, capture_output=True,
                       timeout=120, env={**os.environ, "SDL_VIDEODRIVER": "dummy",
                                         "GESTURE_GYM_DATA": str(tmp_path / "data")})
    assert r.returncode == 0, r.stderr
    assert (board / "homework.txt").read_text() == "mine" and not list(tmp_path.glob("board.damaged-*"))
    assert "scoreboard-unsaved-" in r.stderr and str(tmp_path / "data") in r.stderr
