"""A queue of students: N starts the next one with the same settings, the name typed before the round
(Enter alone keeps the last one), over the day's leaderboard across envs."""

from __future__ import annotations

import time

import pygame
import pytest

from gesture_gym.game.day_board import day_board, midnight
from gesture_gym.game.scoreboard import Entry
from gesture_gym.play.inputs import Text
from gesture_gym.ui import theme
from gesture_gym.ui.day_view import draw_next_student
from tests.game_kit import key, make_game, screen, ticks


@pytest.fixture(autouse=True)
def display():
    screen()
    yield


def _typed(name: str) -> list:
    return [pygame.event.Event(pygame.TEXTINPUT, text=name), key(pygame.K_RETURN)]


def test_n_plays_the_next_student_with_the_same_settings_and_the_name_first(tmp_path):
    game = make_game(tmp_path, camera=False, mode="versus", rounds=1, round_seconds=1.0, agent_level=2)
    script = {0.1: [key(pygame.K_RIGHT)], 2.0: _typed("Ada"),  # Ada's match, her name at its results
              3.0: [key(pygame.K_n)]}
    ticks(game, 3.2, script=script)
    assert game.phase == "next_student" and game.base.wants_text
    assert [e.name for e in game.session.scoreboard.top("pendulum")] == ["Ada"]
    view = game.presenter.results.next_student_view("p1", "")
    assert view.keeps == "Enter alone keeps: Ada" and "agent level 2" in view.settings
    assert [b.env for b in view.boards] == ["pendulum"] and view.boards[0].rows[0][0] == "Ada"
    game.command(Text("Bo"), 3.3)
    game.command(key_cmd("return"), 3.4)  # the name before the round; then the match starts
    assert game.phase in ("countdown", "playing") and game.session.match.names["p1"] == "Bo"
    assert game.session.level is not None and game.session.level.level == 2  # the same settings
    ticks_more(game, 3.5, 5.0)
    assert game.phase == "results" and game.base.naming == []  # not asked again
    game.command(key_cmd("return"), 5.1)
    assert sorted(e.name for e in game.session.scoreboard.top("pendulum")) == ["Ada", "Bo"]


def test_enter_alone_keeps_the_last_name(tmp_path):
    game = make_game(tmp_path, camera=False, mode="solo", rounds=1, round_seconds=5.0, names=("Cy",))
    ticks(game, 0.5, script={0.2: [key(pygame.K_n)]})  # mid-round: that match is not scored
    assert game.phase == "next_student" and game.session.scoreboard.count() == 0
    game.command(key_cmd("return"), 0.6)
    assert game.session.match.names["p1"] == "Cy" and game.phase in ("countdown", "playing")


def key_cmd(name: str):
    from gesture_gym.play.inputs import KEY_COMMANDS

    return KEY_COMMANDS[pygame.key.key_code(name)]


def ticks_more(game, t0: float, t1: float, fps: float = 30.0) -> None:
    """The loop on from t0 to t1 (after commands given directly)."""
    for k in range(int((t1 - t0) * fps) + 1):
        game.tick(t0 + k / fps)


def _entry(name, env, mode, ret, score, created=None):
    return Entry(name, env, mode, 1, 0, 1.0, ret, score, 0.0, "won", created or time.time())


def test_the_days_board_gives_each_envs_best_players_each_once():
    entries = [_entry("Ada", "pendulum", "versus", -400, 60), _entry("Ada", "pendulum", "solo", -300, 75),
               _entry("Bo", "pendulum", "turns", -500, 40), _entry("Cy", "cartpole", "versus", 300, 6.0),
               _entry("Dee", "pendulum", "disturb", -100, 99),  # not a human alone: not on the board
               _entry("Eve", "hvac", "versus", -2.5, -2.5), _entry("Fay", "hvac", "versus", -1.5, -1.5)]
    boards = day_board(entries)
    assert [b.env for b in boards] == ["pendulum", "hvac", "cartpole"]  # the most played first
    assert boards[0].rows == (("Ada", "75"), ("Bo", "40")) and boards[0].figure == "Score"
    assert boards[1].rows == (("Fay", "1.50"), ("Eve", "2.50"))  # HVAC: the lowest bill first
    assert boards[2].rows == (("Cy", "6.0 s"),) and boards[2].figure == "Longest"
    t = time.mktime((2026, 12, 25, 10, 30, 0, 0, 0, -1))
    assert midnight(t) == time.mktime((2026, 12, 25, 0, 0, 0, 0, 0, -1))


def test_the_next_student_screen_draws_the_field_and_every_board(tmp_path):
    game = make_game(tmp_path, camera=False, mode="versus", rounds=1, round_seconds=5.0)
    for name, env in (("Ada", "pendulum"), ("Bo", "cartpole"), ("Cy", "hvac")):
        game.session.scoreboard.add(_entry(name, env, "versus", -1.0, None if env == "hvac" else 5.0))
    game.session.scoreboard.add(_entry("Old", "acrobot", "versus", -1.0, None, midnight() - 3600))
    view = game.presenter.results.next_student_view("p1", "Di")
    assert [b.env for b in view.boards] == ["cartpole", "hvac", "pendulum"]  # today's only
    for size in ((1280, 720), (1920, 1080)):
        surf = pygame.Surface(size)
        field = draw_next_student(surf, view)
        assert field.w > size[0] // 3
        column = [tuple(surf.get_at((field.centerx, y)))[:3] for y in range(field.y, field.bottom)]
        assert theme.WARN in column  # the field's frame
