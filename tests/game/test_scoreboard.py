"""The scoreboard: SQLite in the data folder, kept across runs, whole entries only after a crash."""

from __future__ import annotations

import os
import shutil
import signal
import sqlite3
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import pytest

from gesture_gym.game.scoreboard import FILE_NAME, Entry, Scoreboard, clean_name

REPO = Path(__file__).resolve().parents[2]


def entry(name: str, ret: float, score: float | None = None, mode: str = "versus",
          env: str = "pendulum") -> Entry:
    return Entry(name, env, mode, 3, 0, 1.0, ret, score, 4.0, "won")


def test_entries_are_kept_across_runs_best_first(tmp_path):
    board = Scoreboard(tmp_path / "board.sqlite3")
    board.add(entry("Ada", -400.0, 75.0))
    board.add_many([entry("Bo", -300.0, 85.0), entry("Cy", -900.0, 30.0, mode="solo"),
                    entry("Di", -100.0, 99.0, env="cartpole")])
    board.close()
    again = Scoreboard(tmp_path / "board.sqlite3")
    assert [e.name for e in again.top("pendulum", modes=("solo", "turns", "versus"))] == ["Bo", "Ada", "Cy"]
    assert [e.name for e in again.top("cartpole")] == ["Di"]
    assert again.count() == 4
    assert again.top("pendulum", limit=1)[0].created > 0


def test_disturb_ranks_the_lowest_agent_score_first(tmp_path):
    board = Scoreboard(tmp_path / "b.sqlite3")
    board.add_many([entry("Keen", -900.0, 20.0, "disturb"), entry("Meek", -200.0, 90.0, "disturb")])
    assert [e.name for e in board.top("pendulum", modes=("disturb",))] == ["Keen", "Meek"]


def test_names_are_cleaned_and_default_to_player_1():
    assert clean_name("") == "Player 1"
    assert clean_name("   ", "Player 2") == "Player 2"
    assert clean_name("Ada\x07 Lovelace\n") == "Ada Lovelace"
    assert len(clean_name("x" * 100)) == 24


def test_the_default_file_is_in_the_per_user_data_folder(tmp_path, monkeypatch):
    monkeypatch.setenv("GESTURE_GYM_DATA", str(tmp_path / "data"))
    board = Scoreboard()
    board.add(entry("Ada", -200.0))
    assert board.path == tmp_path / "data" / FILE_NAME and board.path.is_file()
    board.close()


def test_a_damaged_file_is_moved_aside_and_a_new_board_started(tmp_path):
    path = tmp_path / "board.sqlite3"
    path.write_bytes(b"this is not a database, it is a note from a student" * 100)
    board = Scoreboard(path)
    assert "damaged" in board.note
    board.add(entry("Ada", -200.0))
    assert board.count() == 1
    aside = [p for p in tmp_path.iterdir() if ".damaged-" in p.name]
    assert len(aside) == 1 and aside[0].read_bytes().startswith(b"this is not")


WRITER = textwrap.dedent("""
    import sys
    from gesture_gym.game.scoreboard import Entry, Scoreboard
    board = Scoreboard(sys.argv[1])
    for i in range(1, 41):
        board.add(Entry(f"row{i}", "pendulum", "solo", 1, i, 1.0, float(-i), None, 1.0, "-"))
        print(i, flush=True)
    # a long transaction, killed half way
    db = board._db
    db.execute("BEGIN IMMEDIATE")
    for i in range(10**7):
        db.execute("INSERT INTO scores (created, name, env, mode, rounds, seed, slowmo, ret, score,"
                   " upright_s, result) VALUES (1, 'partial', 'pendulum', 'solo', 1, 0, 1, 0, NULL, 0, '-')")
        if i == 2000:
            print("BIG", flush=True)
""")


def test_the_scoreboard_survives_a_writer_killed_mid_write(tmp_path):
    path = tmp_path / "board.sqlite3"
    env = {**os.environ, "PYTHONPATH": str(REPO)}
    proc = subprocess.Popen([sys.executable, "-c", WRITER, str(path)], stdout=subprocess.PIPE,
                            text=True, env=env, cwd=REPO)
    committed = 0
    deadline = time.monotonic() + 60
    for line in proc.stdout:
        if line.strip() == "BIG":
            break
        committed = int(line)
        assert time.monotonic() < deadline
    time.sleep(0.2)  # well inside the long transaction
    proc.send_signal(signal.SIGKILL)
    proc.wait(timeout=10)
    assert proc.returncode == -signal.SIGKILL
    assert committed == 40
    db = sqlite3.connect(path)
    assert db.execute("PRAGMA integrity_check").fetchone()[0] == "ok"
    db.close()
    board = Scoreboard(path)
    assert board.note == ""
    assert board.count() == 40  # every committed entry, none of the killed transaction
    assert [e.name for e in board.top("pendulum", limit=3)] == ["row1", "row2", "row3"]
    board.add(entry("after", 0.0))
    assert board.count() == 41


APP_WRITER = textwrap.dedent("""
    import sys, time
    from gesture_gym.game.scoreboard import Entry, Scoreboard
    board = Scoreboard(sys.argv[1])
    for i in range(1, 41):
        board.add(Entry(f"row{i}", "pendulum", "solo", 1, i, 1.0, float(-i), None, 1.0, "-"))
    # A class's worth of history, so the killed transaction rewrites pages that hold committed rows.
    board.add_many([Entry(f"old{i}", "cartpole", "versus", 3, i, 1.0, float(i % 997), 40.0, 2.0, "lost")
                    for i in range(5000)])
    # A small page cache, so the open transaction spills pages to disk long before it commits.
    board._db.execute("PRAGMA cache_size=5")
    calls, stop_at = 0, int(sys.argv[3])

    def stall():  # called by SQLite every 100 instructions inside the app's own statements
        global calls
        calls += 1
        if calls == stop_at:
            print("MID", flush=True)
            time.sleep(60)
        return 0

    board._db.set_progress_handler(stall, 100)
    batch = [Entry(f"partial{i}", "cartpole", "turns", 3, i, 1.0, float(i % 991) + 0.5, 50.0, 2.0, "won")
             for i in range(20000)]
    if sys.argv[2] == "add_many":
        board.add_many(batch)
    else:
        for e in batch:
            board.add(e)
    print("FINISHED", flush=True)
""")


@pytest.mark.parametrize(("method", "stop_at"), [("add_many", 5000), ("add", 30)])
def test_the_apps_own_write_killed_mid_transaction_leaves_whole_entries(tmp_path, method, stop_at):
    # add_many is killed about 9000 rows into its 20000-row transaction; add about 45 entries in
    path = tmp_path / "board.sqlite3"
    proc = subprocess.Popen([sys.executable, "-c", APP_WRITER, str(path), method, str(stop_at)],
                            stdout=subprocess.PIPE,
                            text=True, env={**os.environ, "PYTHONPATH": str(REPO)}, cwd=REPO)
    try:
        assert proc.stdout.readline() == "MID\n"
        proc.send_signal(signal.SIGKILL)
        proc.wait(timeout=10)
    finally:
        proc.kill()
    assert proc.returncode == -signal.SIGKILL
    db = sqlite3.connect(path)
    assert db.execute("PRAGMA integrity_check").fetchone()[0] == "ok"
    db.close()
    board = Scoreboard(path)
    assert board.note == ""
    names = [e.name for e in board.top("cartpole", limit=10**6)]
    partial = [int(n[7:]) for n in names if n.startswith("partial")]
    if method == "add_many":  # all of the batch or none of it: here none, it never committed
        assert partial == []
    else:  # each add its own transaction: the entries before the kill, none half-stored
        assert sorted(partial) == list(range(len(partial))) and len(partial) > 10
    assert board.count() == 40 + 5000 + len(partial)
    assert sum(n.startswith("old") for n in names) == 5000
    assert [e.name for e in board.top("pendulum", limit=3)] == ["row1", "row2", "row3"]


def test_a_failing_entry_rolls_the_whole_batch_back(tmp_path):
    board = Scoreboard(tmp_path / "b.sqlite3")
    board.add(entry("Ada", -200.0))
    bad = Entry("Bo", "pendulum", "versus", None, 0, 1.0, -100.0, 80.0, 1.0, "won")  # rounds NOT NULL
    with pytest.raises(sqlite3.IntegrityError):
        board.add_many([entry("Cy", -300.0), bad])
    assert board.count() == 1
    board.add(entry("Di", -250.0))  # the connection is usable after the rollback
    assert [e.name for e in board.top("pendulum")] == ["Ada", "Di"]


def test_the_board_is_journaled_and_synced(tmp_path):
    board = Scoreboard(tmp_path / "b.sqlite3")
    assert board._db.execute("PRAGMA synchronous").fetchone()[0] == 2  # FULL
    other = sqlite3.connect(board.path)
    assert other.execute("PRAGMA journal_mode").fetchone()[0] == "wal"  # kept in the file
    other.close()


def test_top_gives_ten_by_default(tmp_path):
    board = Scoreboard(tmp_path / "b.sqlite3")
    board.add_many([entry(f"p{i}", -100.0 - i) for i in range(12)])
    assert [e.name for e in board.top("pendulum")] == [f"p{i}" for i in range(10)]


def test_a_damaged_boards_stale_journal_files_do_not_spoil_the_new_one(tmp_path):
    path = tmp_path / "board.sqlite3"
    junk = b"not a journal, a leftover from the damaged file" * 50
    path.write_bytes(b"this is not a database" * 100)
    for extra in ("-wal", "-shm"):
        Path(f"{path}{extra}").write_bytes(junk)
    board = Scoreboard(path)
    assert "damaged" in board.note
    board.add(entry("Ada", -200.0))
    for extra in ("-wal", "-shm"):
        left = Path(f"{path}{extra}")
        assert not left.exists() or not left.read_bytes().startswith(junk[:40])
    board.close()
    assert Scoreboard(path).count() == 1


# Hardening: #10 class 1: a scoreboard that cannot be used (a
# folder, locked, read-only) is never moved aside; the game goes on, one line says where this session's scores
# went, and they are there.


ENTRY = Entry("Ada", "pendulum", "versus", 3, 0, 1.0, -300.0, 80.0, 12.0, "won")


def _count(path: Path) -> int:
    db = sqlite3.connect(path)
    try:
        return int(db.execute("SELECT COUNT(*) FROM scores").fetchone()[0])
    finally:
        db.close()


@pytest.mark.hardening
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


@pytest.mark.hardening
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


@pytest.mark.hardening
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
