"""Class rounds on the desktop game's own scoreboard: its entries, its ratings and the lesson report
read them as they read a versus round played in the window."""

from __future__ import annotations

import json

import pytest

pytest.importorskip("starlette", reason="the class server's extra is not installed: pip install -e '.[class]'")

from gesture_gym.classroom.protocol import HandMsg, Join
from gesture_gym.classroom.room import Room
from gesture_gym.game.scoreboard import Scoreboard
from gesture_gym.report.lesson import gather


def test_a_class_round_is_on_the_scoreboard_rated_and_in_the_lesson_report(tmp_path):
    path = tmp_path / "scoreboard.sqlite3"
    room = Room("pendulum", round_seconds=1.0, out=tmp_path, code="ACDEF", board=Scoreboard(path))
    room.setup("pendulum", 2)
    ana, bob = (room.join(Join("ACDEF", name, None, 0.75)) for name in ("Ana", "Bob"))
    room.start_round()
    for k in range(45):
        for student in (ana, bob):
            room.hand(student, HandMsg(k / 30, None))
        room.tick(1 / 30)
    kept = json.loads((tmp_path / "class-rounds.json").read_text())["rounds"]
    assert [r["name"] for r in kept] == ["Ana", "Bob"]
    board = Scoreboard(path)
    try:
        entries = sorted(board.since(0.0), key=lambda e: e.name)
        ratings = {r.label: r for r in board.ratings("pendulum")}
    finally:
        board.close()
    assert [(e.name, e.env, e.mode, e.rounds, e.level) for e in entries] == [
        ("Ana", "pendulum", "versus", 1, 2), ("Bob", "pendulum", "versus", 1, 2)]
    for e, r in zip(entries, kept, strict=True):
        assert e.result == {"Ana": "won", "Bob": "won", "agent": "lost", None: "draw"}[r["winner"]]
        assert e.ret == pytest.approx(r["score"]["return"])
        assert r["rating"] == pytest.approx(ratings[r["name"]].ordinal, abs=1e-3)
        assert ratings[r["name"]].matches == 1
    assert "DDPG pendulum-2.pt" in ratings and ratings["DDPG pendulum-2.pt"].matches == 2
    lesson = gather(scoreboard=path)
    assert sorted(e.name for e in lesson.board) == ["Ana", "Bob"]
    assert {"Ana", "Bob"} <= {r.label for r in lesson.ratings}
    assert room.leaderboard()[0]["rating"] is not None
