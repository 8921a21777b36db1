"""#10 class 1: a scoreboard that cannot be used (a folder, locked, read-only) is never moved aside;
the game goes on, one line says where this session's scores went, and they are there."""

from __future__ import annotations

import os
import shutil
import sqlite3
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

from gesture_gym.game.scoreboard import Entry, Scoreboard

ENTRY = Entry("Ada", "pendulum", "versus", 3, 0, 1.0, -300.0, 80.0, 12.0, "won")


def _count(path: Path) -> int:
    db = sqlite3.connect(path)
    try:
        return int(db.execute("SELECT COUNT(*) FROM scores").fetchone()[0])
    finally:
        db.close()


def test_a_directory_is_left_alone_and_the_scores_kept_elsewhere(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    folder = tmp_path / "board"
    folder.mkdir()
    (folder / "homework.txt").write_text("mine")
    board = Scoreboard(folder)
    board.add_many([ENTRY, ENTRY])
    assert board.top("pendulum")[0].name == "Ada"
    board.close()
    assert (folder / "homework.txt").read_text() == "mine"
    assert not list(tmp_path.glob("board.damaged-*"))
    assert board.fallback is not None and str(board.fallback) in board.note
    assert _count(board.fallback) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and str(board.fallback) in err[0] and str(folder) in err[0]


def test_a_board_locked_at_match_end_keeps_the_scores_elsewhere(tmp_path: Path) -> None:
    path = tmp_path / "scores.sqlite3"
    Scoreboard(path).close()
    other = sqlite3.connect(path, isolation_level=None)
    other.execute("BEGIN IMMEDIATE")  # another game writing, or a stuck one
    try:
        board = Scoreboard(path, timeout=0.2)
        board.add_many([ENTRY])
        assert board.fallback is not None and "locked" in board.note
        assert _count(board.fallback) == 1
        board.close()
    finally:
        other.execute("ROLLBACK")
        other.close()
    assert path.is_file() and _count(path) == 0 and not list(tmp_path.glob("*.damaged-*"))


@pytest.mark.parametrize("what", ["file", "folder"])
def test_a_read_only_board_or_folder_is_not_moved_and_the_scores_kept(tmp_path: Path,
                                                                      what: str) -> None:
    """Real permissions: setpriv drops root's override of file modes."""
    if os.geteuid() != 0 or shutil.which("setpriv") is None:
        pytest.skip("needs root and setpriv to make permissions bite (CI runs as root)")
    folder = tmp_path / "shared-board"
    folder.mkdir()
    path = folder / "scores.sqlite3"
    seed = Scoreboard(path)
    seed.add(ENTRY)
    seed.close()
    for extra in ("-wal", "-shm"):
        Path(f"{path}{extra}").unlink(missing_ok=True)
    (path if what == "file" else folder).chmod(0o444 if what == "file" else 0o555)
    script = textwrap.dedent(f"""
        from gesture_gym.game.scoreboard import Entry, Scoreboard
        board = Scoreboard({str(path)!r})
        board.add_many([Entry("Bo", "pendulum", "versus", 3, 0, 1.0, -1.0, 1.0, 1.0, "won")])
        print(board.fallback)
    """)
    r = subprocess.run(["setpriv", "--inh-caps=-dac_override,-dac_read_search",
                        "--bounding-set=-dac_override,-dac_read_search", sys.executable, "-c", script],
                       text=True, capture_output=True, timeout=60,
                       env={**os.environ, "GESTURE_GYM_DATA": str(tmp_path / "data")})
    assert r.returncode == 0, r.stderr
    fallback = Path(r.stdout.strip())
    assert len(r.stderr.strip().splitlines()) == 1 and str(fallback) in r.stderr
    assert _count(fallback) == 1 and _count(path) == 1  # the old board whole, the new score kept
    assert sorted(p.name for p in folder.iterdir()) == ["scores.sqlite3"]
