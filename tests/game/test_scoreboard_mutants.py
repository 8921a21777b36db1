"""Tests of gesture_gym/game/scoreboard.py (a test's marker says its campaign: mutant, hardening, property)."""

from __future__ import annotations

import os
import sqlite3
import tempfile
import time
from pathlib import Path

import pytest

from gesture_gym.game.scoreboard import LEAGUE_COLUMNS, Entry, Scoreboard

# Mutants: What the core group's mutation run left (bench/mutation.py
# --group core): a picture or a video checked whole before it gets its name, the scoreboard's fallback board,
# leagues and day, an env closed under a live window, the rate limit's edges, the mapper's refusals and
# openness on a wide image, an episode cut by its time limit, CartPole drawn in human mode.


ENTRY = Entry("Ada", "pendulum", "versus", 3, 0, 1.0, -300.0, 80.0, 12.0, "won", created=100.0)


STAMP = "20261215-090000"


@pytest.fixture
def folders(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> dict[str, Path]:
    """A data folder not yet made (two levels down), a temp folder, and a fixed clock for names."""
    data, temp = tmp_path / "home" / "share" / "data", tmp_path / "tmp"
    temp.mkdir()
    monkeypatch.setenv("GESTURE_GYM_DATA", str(data))
    monkeypatch.setattr(tempfile, "tempdir", str(temp))
    monkeypatch.setattr(time, "strftime", lambda fmt, *a: STAMP if fmt == "%Y%m%d-%H%M%S" else fmt)
    monkeypatch.chdir(tmp_path)
    return {"data": data, "temp": temp, "board": tmp_path / "board"}


def _unsaved(folder: Path, n: int | None = None) -> Path:
    tail = "" if n is None else f"-{n}"
    return folder / f"scoreboard-unsaved-{STAMP}-{os.getpid()}{tail}.sqlite3"


def _names(board: Scoreboard) -> list[str]:
    return [e.name for e in board.top("pendulum")]


def _standing(league: float, rank: int, name: str, env: str = "pendulum") -> dict:
    return {"league": league, "env": env, "episodes": 3, "seed": 7, "rank": rank, "name": name,
            "agent": f"{name}.pt", "points": 6.0 - rank, "wins": 3 - rank, "mean": -150.0 * rank,
            "std": 10.0 + rank}


@pytest.mark.mutant
def test_a_folder_as_the_board_sends_the_scores_to_a_new_board_in_the_data_folder(
        folders: dict[str, Path], capsys: pytest.CaptureFixture[str]) -> None:
    folders["board"].mkdir()
    board = Scoreboard(folders["board"])
    fallback = _unsaved(folders["data"])  # the data folder made, parents and all
    assert board.fallback == fallback
    note = (f"scoreboard {folders['board']} cannot be used (it is not a file): this session's scores "
            f"go to {fallback}")
    assert board.note == note and capsys.readouterr().err == f"gesture-gym: {note}\n"
    board.add(ENTRY)
    board.close()
    assert _names(Scoreboard(fallback)) == ["Ada"]


@pytest.mark.mutant
@pytest.mark.parametrize("taken", [1, 2])
def test_a_fallback_name_taken_gets_the_next_number(folders: dict[str, Path], taken: int) -> None:
    folders["data"].mkdir(parents=True)  # the data folder already there
    names = [_unsaved(folders["data"])] + [_unsaved(folders["data"], n) for n in range(2, taken + 1)]
    for name in names:
        name.write_text("another session's")
    folders["board"].mkdir()
    board = Scoreboard(folders["board"])
    assert board.fallback == _unsaved(folders["data"], taken + 1)
    board.add(ENTRY)
    assert _names(board) == ["Ada"]
    assert all(name.read_text() == "another session's" for name in names)


@pytest.mark.mutant
def test_without_a_data_folder_the_fallback_is_in_the_temp_folder(folders: dict[str, Path],
                                                                  monkeypatch: pytest.MonkeyPatch) -> None:
    blocked = folders["temp"].parent / "not-a-folder"
    blocked.write_text("a file where the data folder would be")
    monkeypatch.setenv("GESTURE_GYM_DATA", str(blocked))
    folders["board"].mkdir()
    board = Scoreboard(folders["board"])
    assert board.fallback == _unsaved(folders["temp"])
    board.add(ENTRY)
    assert _names(board) == ["Ada"] and blocked.read_text().startswith("a file")


@pytest.mark.mutant
def test_with_no_folder_at_all_the_scores_are_kept_in_memory(folders: dict[str, Path],
                                                              monkeypatch: pytest.MonkeyPatch) -> None:
    blocked = folders["temp"].parent / "not-a-folder"
    blocked.write_text("x")
    monkeypatch.setenv("GESTURE_GYM_DATA", str(blocked / "data"))
    monkeypatch.setattr(tempfile, "tempdir", str(blocked / "tmp"))
    folders["board"].mkdir()
    before = sorted(folders["temp"].parent.iterdir())
    board = Scoreboard(folders["board"])
    assert board.fallback is None
    assert board.note == (f"scoreboard {folders['board']} cannot be used (it is not a file) and no "
                          "folder takes a new one: scores are kept until the game closes")
    board.add_many([ENTRY, ENTRY])
    assert board.count() == 2
    assert sorted(folders["temp"].parent.iterdir()) == before  # no file made anywhere


@pytest.mark.mutant
def test_a_board_in_new_folders_is_made_there(tmp_path: Path) -> None:
    path = tmp_path / "class" / "2026" / "board.sqlite3"
    board = Scoreboard(path)
    assert board.fallback is None and board.note == "" and path.is_file()


@pytest.mark.mutant
def test_a_board_under_a_file_names_why_it_cannot_be_used(folders: dict[str, Path]) -> None:
    (folders["temp"].parent / "notes.txt").write_text("mine")
    path = folders["temp"].parent / "notes.txt" / "board.sqlite3"
    board = Scoreboard(path)
    assert board.note == (f"scoreboard {path} cannot be used (File exists): this session's scores go "
                          f"to {_unsaved(folders['data'])}")


@pytest.mark.mutant
def test_a_board_locked_while_opening_names_the_lock(folders: dict[str, Path]) -> None:
    path = folders["temp"].parent / "locked.sqlite3"
    other = sqlite3.connect(path, isolation_level=None)
    other.execute("CREATE TABLE t (x)")
    other.execute("BEGIN EXCLUSIVE")  # another program holds the file (no WAL: it cannot be read)
    try:
        board = Scoreboard(path, timeout=0.1)
        assert board.note == (f"scoreboard {path} cannot be used (database is locked): this session's "
                              f"scores go to {_unsaved(folders['data'])}")
        board.add(ENTRY)
        assert board.count() == 1
    finally:
        other.execute("ROLLBACK")
        other.close()


@pytest.mark.mutant
def test_a_board_locked_at_the_match_end_falls_back_once(folders: dict[str, Path]) -> None:
    path = folders["temp"].parent / "scores.sqlite3"
    board = Scoreboard(path, timeout=0.1)
    assert board.fallback is None
    other = sqlite3.connect(path, isolation_level=None)
    other.execute("BEGIN IMMEDIATE")
    try:
        board.add(ENTRY)
        assert board.fallback == _unsaved(folders["data"])
        assert board.note == (f"scoreboard {path} cannot be used (database is locked): this session's "
                              f"scores go to {board.fallback}")
        board.add(ENTRY)  # the rest of the session goes to the fallback as well
        assert board.count() == 2
    finally:
        other.execute("ROLLBACK")
        other.close()


@pytest.mark.mutant
def test_a_damaged_board_that_cannot_be_moved_aside_is_left_as_it_is(
        folders: dict[str, Path], monkeypatch: pytest.MonkeyPatch) -> None:
    path = folders["temp"].parent / "board.sqlite3"
    path.write_bytes(b"not a database, a student's notes " * 50)
    monkeypatch.setattr(time, "time", lambda: 1_800_000_000.0)
    aside = path.with_name(f"{path.name}.damaged-1800000000")
    aside.mkdir()
    (aside / "keep").write_text("in the way")  # the damaged file's new name is taken
    board = Scoreboard(path)
    assert board.note.startswith(f"scoreboard {path} cannot be used (it is damaged and could not be "
                                 "moved aside: ")
    assert board.fallback == _unsaved(folders["data"])
    assert path.read_bytes().startswith(b"not a database")


@pytest.mark.mutant
def test_a_damaged_board_with_stale_journal_files_gives_a_whole_new_board(tmp_path: Path) -> None:
    path = tmp_path / "board.sqlite3"
    path.write_bytes(b"not a database " * 100)
    for extra in ("-wal", "-shm"):
        Path(f"{path}{extra}").write_bytes(b"STALE" * 2000)
    board = Scoreboard(path)
    assert "damaged" in board.note
    board.add(ENTRY)
    board.close()
    for extra in ("-wal", "-shm"):
        stale = Path(f"{path}{extra}")
        assert not stale.exists() or b"STALE" not in stale.read_bytes()
    assert _names(Scoreboard(path)) == ["Ada"]


@pytest.mark.mutant
def test_leagues_come_back_oldest_first_each_by_rank(tmp_path: Path) -> None:
    board = Scoreboard(tmp_path / "b.sqlite3")
    later = [_standing(2000.0, 2, "bo"), _standing(2000.0, 1, "ada"), _standing(2000.0, 2, "cy")]
    board.add_league(later)
    board.add_league([_standing(1000.0, 1, "di"), _standing(1000.0, 2, "ed")])
    board.add_league([_standing(1500.0, 1, "fay", env="cartpole")])
    board.close()
    board = Scoreboard(tmp_path / "b.sqlite3")
    kept = board.leagues()
    assert [[r["name"] for r in lg] for lg in kept] == [["di", "ed"], ["fay"], ["ada", "bo", "cy"]]
    assert kept[2][0] == later[1] and kept[1][0]["env"] == "cartpole"
    assert [r["name"] for lg in board.leagues(since=1500.0) for r in lg] == ["fay", "ada", "bo", "cy"]
    assert board.leagues(since=2000.5) == []
    created = board._db.execute("SELECT created FROM league").fetchall()
    assert all(abs(c - time.time()) < 600 for (c,) in created)  # when it was kept
    assert set(kept[0][0]) == set(LEAGUE_COLUMNS)


@pytest.mark.mutant
def test_a_league_of_one_env_is_one_league_per_start(tmp_path: Path) -> None:
    board = Scoreboard(tmp_path / "b.sqlite3")
    board.add_league([_standing(10.0, 1, "a"), _standing(10.0, 2, "b")])
    board.add_league([_standing(20.0, 1, "c")])
    assert [len(lg) for lg in board.leagues()] == [2, 1]


@pytest.mark.mutant
def test_the_days_entries_oldest_first(tmp_path: Path) -> None:
    board = Scoreboard(tmp_path / "b.sqlite3")
    e = [Entry(n, "pendulum", "solo", 1, 0, 1.0, -100.0, 50.0, 3.0, "-", created=c)
         for n, c in [("late", 300.0), ("early", 100.0), ("tie1", 200.0), ("tie2", 200.0), ("old", 50.0)]]
    board.add_many(e)
    assert [x.name for x in board.since(100.0)] == ["early", "tie1", "tie2", "late"]
    assert board.since(100.0)[0] == e[1]
    assert board.since(301.0) == []
