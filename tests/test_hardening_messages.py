"""#30 class 11: what reaches the terminal. OpenCV's warnings (a stream's "Stream timeout triggered")
stay off it, a 100 kB URL is not echoed whole, folder entries that are not plain files are listed as
skipped, and names with terminal escape codes are printed escaped."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from gesture_gym.cli import main
from gesture_gym.errors import printable

REPO = Path(__file__).resolve().parents[1]
Cap = pytest.CaptureFixture[str]


def test_opencv_warnings_stay_off_the_terminal() -> None:
    """cv2 logs its warnings (the reconnect's "Stream timeout triggered after 30000 ms" among them)
    from any thread at any time: the level is set once, when the vision package loads."""
    code = "import gesture_gym.vision.frames, cv2; cv2.imread('/no/such/picture.png')"
    env = {k: v for k, v in os.environ.items() if k != "GESTURE_GYM_VERBOSE"}
    run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120, cwd=REPO,
                         env=env)
    assert run.returncode == 0 and "WARN" not in run.stderr, run.stderr


def test_a_100_kb_url_is_not_echoed_whole(capsys: Cap, tmp_path: Path) -> None:
    url = "http://127.0.0.1:9/" + "a" * 100_000  # port 9: refused at once
    assert main(["record", "--camera", url, "--seconds", "1", "--countdown", "0",
                 "--out", str(tmp_path / "x.mp4")]) == 2
    err = capsys.readouterr().err
    assert len(err) < 1000 and "characters" in err and "check the phone app" in err


def test_printable_escapes_control_codes_and_cuts() -> None:
    assert printable("a\x1b]0;title\x07b\x1b[2J\r\n\x9b") == "a\\x1b]0;title\\x07b\\x1b[2J\\x0d\\x0a\\x9b"
    assert printable("é ☃ ok") == "é ☃ ok"
    assert len(printable("x" * 10_000)) < 2100


def test_an_error_naming_a_file_with_escape_codes_is_escaped(tmp_path: Path, capsys: Cap) -> None:
    bad = tmp_path / "\x1b]0;pwned\x07\x1b[2J.mp4"
    assert main(["play", "--headless", "--video", str(bad)]) == 2
    err = capsys.readouterr().err
    assert "\x1b" not in err and "\x07" not in err and "\\x1b]0;pwned" in err


def test_a_league_escapes_names_and_lists_entries_that_are_not_plain_files(cleanrl: Path, tmp_path: Path,
                                                                          capsys: Cap) -> None:
    folder = tmp_path / "agents"
    folder.mkdir()
    shutil.copy(cleanrl, folder / "\x1b]0;pwned\x07.cleanrl_model")
    os.mkfifo(folder / "stuck.zip")  # reading it would wait for ever
    (folder / "dir.pt").mkdir()
    assert main(["league", str(folder), "--episodes", "1", "--scoreboard", str(tmp_path / "s.sqlite3")]) == 0
    cap = capsys.readouterr()
    assert "\x1b" not in cap.out + cap.err and "\\x1b]0;pwned" in cap.out
    skipped = [ln for ln in cap.err.splitlines() if "skipped" in ln]
    assert any("stuck.zip" in ln and "not a plain file" in ln for ln in skipped)
    assert any("dir.pt" in ln and "a folder" in ln for ln in skipped)
