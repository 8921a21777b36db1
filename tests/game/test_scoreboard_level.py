"""The scoreboard keeps the ladder level a player beat, and opens boards from before the ladder."""

from __future__ import annotations

import sqlite3
from pathlib import Path

from gesture_gym.game.scoreboard import Entry, Scoreboard


def entry(name: str, score: float, result: str, level: int | None) -> Entry:
    return Entry(name, "pendulum", "versus", 3, 0, 1.0, -500.0, score, 4.0, result, level=level)


def test_level_beaten_is_kept(tmp_path: Path) -> None:
    board = Scoreboard(tmp_path / "b.sqlite3")
    board.add_many([entry("Ana", 70, "won", 3), entry("Ben", 60, "lost", 4), entry("Cy", 50, "won", None)])
    board.close()
    top = Scoreboard(tmp_path / "b.sqlite3").top("pendulum")
    assert [(e.name, e.level, e.beaten) for e in top] == [("Ana", 3, 3), ("Ben", 4, None), ("Cy", None, None)]

    day = Scoreboard(tmp_path / "b.sqlite3").since(0.0)  # the day's entries keep it too
    assert [(e.name, e.level, e.beaten) for e in day] == [("Ana", 3, 3), ("Ben", 4, None), ("Cy", None, None)]


def test_a_board_from_before_the_ladder_gains_the_column(tmp_path: Path) -> None:
    path = tmp_path / "old.sqlite3"
    db = sqlite3.connect(path)
    db.executescript("""CREATE TABLE scores (id INTEGER PRIMARY KEY AUTOINCREMENT, created REAL NOT NULL,
        name TEXT NOT NULL, env TEXT NOT NULL, mode TEXT NOT NULL, rounds INTEGER NOT NULL,
        seed INTEGER NOT NULL, slowmo REAL NOT NULL, ret REAL NOT NULL, score REAL,
        upright_s REAL NOT NULL, result TEXT NOT NULL);
        INSERT INTO scores VALUES (1, 1.0, 'Old', 'pendulum', 'versus', 3, 0, 1.0, -400, 75, 5, 'won');""")
    db.commit()
    db.close()
    board = Scoreboard(path)
    assert board.note == ""  # opened, not moved aside
    board.add(entry("New", 80, "won", 2))
    assert [(e.name, e.beaten) for e in board.top("pendulum")] == [("New", 2), ("Old", None)]
