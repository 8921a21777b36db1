"""What a played match leaves: the results JSON carries the match's figures, the same numbers under the
same names as the results screen's table and the scoreboard's entry."""

from __future__ import annotations

import json

import pygame
import pytest

from gesture_gym.play.report import entries, report
from tests.game_kit import key, make_game, screen, ticks


@pytest.fixture(autouse=True)
def display():
    screen()
    yield


@pytest.mark.parametrize(("env", "rounds"), [("pendulum", 3), ("cartpole", 2)])
def test_the_results_json_gives_the_results_screens_and_the_scoreboards_figures(tmp_path, env, rounds):
    game = make_game(tmp_path, camera=False, mode="versus", env=env, rounds=rounds, round_seconds=1.0)
    script = {0.1: [key(pygame.K_RIGHT)], 0.6: [key(pygame.K_RIGHT, down=False)]}
    ticks(game, rounds * 1.2 + 1.0, script=script)
    assert game.phase == "results"
    match = json.loads(json.dumps(report(game.session, playing=False), sort_keys=True))["match"]
    view = game.presenter.results.results_view([], "")
    assert match["columns"] == view.columns[1:-1] and match["headline"] == view.headline
    table = {row.name: row.cells for row in view.rows}
    shown = {"p1": "Player 1", "agent": "Agent"}
    for p in match["players"]:  # the table's cells, word for word, under its column titles
        cells = [p["figures"][c] for c in match["columns"]]  # (a file's keys are sorted)
        assert [*cells, str(p["rounds_won"])] == table[shown[p["owner"]]]
        assert sorted(p["figures"]) == sorted(match["columns"]) and p["rounds"] == rounds
    (entry,) = entries(game.session)  # the scoreboard's entry: the same numbers
    (mine,) = [p for p in match["players"] if p["owner"] == "p1"]
    assert (mine["return"], mine["board_score"], mine["upright_s"]) == pytest.approx(
        (entry.ret, entry.score, entry.upright_s), abs=1e-6)
    assert match["rounds_played"] == rounds and match["per"] == "round"


def _lesson(tmp_path, env: str, seconds: float, script: dict):
    from gesture_gym.play.report import lesson_context
    from gesture_gym.report.games import games

    game = make_game(tmp_path, camera=False, mode="versus", env=env, rounds=2, round_seconds=seconds,
                     names=("Ada",))
    ticks(game, 2 * (seconds + 0.2) + 1.0, script=script)
    data = json.loads(json.dumps(report(game.session, playing=False)))
    data["lesson"] = lesson_context(game.session, playing=False)
    (played,) = games(data)
    return data["match"], played, {row[1]: row[2:] for row in played.per_round()}  # 'per round', name, ...


def test_the_lesson_reports_per_round_row_gives_the_jsons_match_figures(tmp_path):
    script = {0.1: [key(pygame.K_RIGHT)], 0.6: [key(pygame.K_RIGHT, down=False)]}
    match, played, rows = _lesson(tmp_path, "pendulum", 1.0, script)
    assert played.columns == ("Score", "Upright", "Return")
    for p in match["players"]:
        # (a lane's score is kept to 3 decimals, the match's figures to 6)
        assert rows[p["name"]] == pytest.approx([p["board_score"], p["upright_s"], p["return"]], abs=1e-3)


def test_cartpoles_falls_are_per_round_on_the_table_and_in_the_report(tmp_path):
    script = {0.1: [key(pygame.K_RIGHT)], 0.2: [key(pygame.K_RIGHT, down=False)],  # round 1: a fall or two
              2.3: [key(pygame.K_RIGHT)]}  # round 2: held, falls again and again
    match, played, rows = _lesson(tmp_path, "cartpole", 2.0, script)
    assert played.columns == ("Longest balance", "Falls", "Return")
    (ada,) = [p for p in match["players"] if p["name"] == "Ada"]
    falls = rows["Ada"][1]
    assert falls > 1 and ada["figures"]["Falls"] == (f"{falls:.0f}" if falls == int(falls) else f"{falls:.1f}")
