"""`gesture-gym report`: one self-contained page of the day: leagues, scoreboard, matches, agents."""

from __future__ import annotations

import base64
import re
import time
from pathlib import Path

import numpy as np
import pygame
import pytest

from gesture_gym.cli import main
from gesture_gym.game import journal
from gesture_gym.game.classic import pendulum_controller
from gesture_gym.game.league import Entrant, run_league
from gesture_gym.game.scoreboard import Entry, Scoreboard
from gesture_gym.report.lesson import gather


@pytest.fixture(scope="module")
def day(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    d = tmp_path_factory.mktemp("lesson")
    board = d / "board.sqlite3"
    sb = Scoreboard(board)
    now = time.time()
    sb.add_many([Entry("Ada", "pendulum", "versus", 3, 0, 1.0, -612.5, 41.0, 3.2, "lost", now),
                 Entry("Grace", "pendulum", "versus", 3, 0, 1.0, -420.0, 55.0, 5.1, "won", now)])
    sb.add(Entry("Yesterday", "pendulum", "solo", 1, 0, 1.0, -300.0, 70.0, 6.0, "-", now - 86400 * 2))
    sb.close()
    classic = Entrant("energy_pump", None, "classic", pendulum_controller())
    idle = Entrant("idle", None, "zero torque", lambda obs: np.zeros(1, np.float32))
    result = run_league([classic, idle], "pendulum", 2, 1000)
    journal.record("league", result.to_dict())
    results = d / "watch.json"
    assert main(["play", "--headless", "--mode", "watch", "--seconds", "2", "--countdown", "0",
                 "--results", str(results), "--scoreboard", str(d / "other.sqlite3")]) == 0
    picture = d / "watch-round1.png"
    pygame.image.save(pygame.Surface((40, 30)), str(picture))
    runs = d / "runs"
    assert main(["train", "--env", "pendulum", "--episodes", "3", "--hidden", "8", "--out", str(runs),
                 "--name", "class-agent", "--eval-episodes", "1"]) == 0
    return {"board": board, "results": results, "picture": picture, "runs": runs}


def test_gather_takes_the_day_only(day: dict[str, Path]) -> None:
    lesson = gather(None, day["board"], [day["results"]], [day["runs"]])
    assert [e.name for e in lesson.board] == ["Ada", "Grace"]  # not the entry of two days ago
    assert [e.name for e in lesson.top["pendulum"]][:1] == ["Yesterday"]  # the all-time best
    assert [s["name"] for s in lesson.leagues[-1]["standings"]] == ["energy_pump", "idle"]
    assert [a.name for a in lesson.agents] == ["class-agent"] and len(lesson.agents[0].returns) == 3
    (ours,) = [m for m in lesson.matches if m.path == day["results"].resolve()]  # once, not twice
    assert ours.pictures == [day["picture"]]
    assert gather("2001-01-01", day["board"]).empty


def test_an_agent_kept_from_the_game_shows_its_curve(day: dict[str, Path], tmp_path: Path) -> None:
    import json

    manifest = json.loads((day["runs"] / "class-agent.json").read_text())
    folder = tmp_path / "kept"
    folder.mkdir()
    (folder / "pendulum-kept.pt").write_bytes((day["runs"] / "class-agent.pt").read_bytes())
    (folder / "pendulum-kept.json").write_text(json.dumps({**manifest, "curve": [-1500.0, -900.5, -300.25]}))
    (agent,) = [a for a in gather(None, day["board"], [], [folder]).agents if a.name == "pendulum-kept"]
    assert agent.returns == [-1500.0, -900.5, -300.25] and agent.moving_avg == []


def test_report_is_one_self_contained_page(day: dict[str, Path], tmp_path: Path,
                                          capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "lesson.html"
    assert main(["report", "--scoreboard", str(day["board"]), "--results", str(day["results"]),
                 "--runs", str(day["runs"]), "--out", str(out)]) == 0
    said = capsys.readouterr().out.strip()
    assert said == f"lesson report: {out}, its rounds as a table: {out.with_suffix('.csv')}"
    html = out.read_text(encoding="utf-8")
    for text in ("League standings", "energy_pump", "Ada", "Grace", "Agents trained in class", "class-agent",
                 "watch on pendulum"):
        assert text in html
    assert "Yesterday" in html.split("Best on pendulum")[1]  # only in the all-time table
    assert not re.search(r'(src|href)="(?!data:)', html) and "<script" not in html and "<link" not in html
    images = re.findall(r'src="data:image/png;base64,([^"]+)"', html)
    pngs = [base64.b64decode(i) for i in images]
    assert day["picture"].read_bytes() in pngs  # the round picture, embedded byte for byte
    assert (day["runs"] / "class-agent-curve.png").read_bytes() in pngs
    assert html.count("<svg") >= 3  # the league's returns, the match's round, the learning curve


def test_report_defaults_to_the_session_folder_and_refuses_bad_input(day: dict[str, Path], tmp_path: Path,
                                                                    capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["report", "--scoreboard", str(day["board"])]) == 0
    assert (journal.day_dir() / "report.html").is_file()
    capsys.readouterr()
    assert main(["report", "--day", "15/12/2026"]) == 2
    assert main(["report", "--results", str(tmp_path / "none.json")]) == 2
    assert main(["report", "--runs", str(tmp_path / "nowhere")]) == 2
    assert main(["report", "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 4 and all(line.startswith("gesture-gym report: error: ") for line in err)
