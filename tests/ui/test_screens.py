"""What the header and the lanes say agrees with the game's state: a finished round's banner sits under
its own round, marked over, its lanes DONE; a message (toast) never covers the score panels."""

from __future__ import annotations

import re

import pygame
import pytest

from gesture_gym.ui import screens, theme
from gesture_gym.ui.layout import layout
from tests.game_kit import key, make_game, screen, ticks


@pytest.fixture(autouse=True)
def display():
    screen()
    yield


def test_the_round_over_banner_sits_under_its_own_round(tmp_path) -> None:
    game = make_game(tmp_path, camera=False, mode="versus", rounds=3, round_seconds=1.0, banner_seconds=3.0)
    ticks(game, 1.6)  # round 1 is over, its banner up for 3 s
    assert game.phase == "turn_over" and game.session.match.plan.round == 2
    frame = game.presenter.frame()
    assert frame.round_text == "Round 1/3" and frame.time_text == "round over"
    assert {lane.badge for lane in frame.lanes} == {"DONE"}


def test_a_toast_covers_no_score_panel() -> None:
    for size in ((1280, 720), (1920, 1080), (1024, 768)):
        surf = pygame.Surface(size)
        box = screens.toast(surf, "The agent is competent: it plays you now")
        lay = layout(size, 2, 2)
        for header, _, score in lay.lanes:
            assert not box.colliderect(score) and not box.colliderect(header), size
        assert not box.colliderect(lay.top) and not box.colliderect(lay.info)


def _results(tmp_path, rounds: int):
    """A versus match of `rounds` 1 s rounds played on the keys (Right held early), at its results."""
    game = make_game(tmp_path, camera=False, render=True, mode="versus", rounds=rounds, round_seconds=1.0)
    script = {0.1: [key(pygame.K_RIGHT)], 0.6: [key(pygame.K_RIGHT, down=False)]}
    ticks(game, rounds * 1.0 + rounds * 0.2 + 1.0, script=script)
    assert game.phase == "results"
    return game


def _number(cell: str) -> float:
    return float(cell.split()[0])


def test_the_results_line_the_table_and_the_scoreboard_give_the_same_figures(tmp_path) -> None:
    from gesture_gym.play.report import entries

    game = _results(tmp_path, 3)
    assert game.presenter.frame().time_text == "match over"  # not the last round's "0.0 s left"
    view = game.presenter.results.results_view([], "")
    rows = {row.name: dict(zip(view.columns[1:], row.cells, strict=True)) for row in view.rows}
    (over,) = [line for line in view.lines if line.startswith("Over all rounds")]
    gap, a, b = re.match(r"Over all rounds, per round: by (\d+) points? \((-?\d+) vs (-?\d+)\)", over).groups()
    win, lose = ("Agent", "Player 1") if rows["Agent"]["Rounds won"] != "0" else ("Player 1", "Agent")
    assert (float(a), float(b)) == (_number(rows[win]["Return"]), _number(rows[lose]["Return"]))
    assert abs(float(gap) - abs(_number(rows[win]["Score"]) - _number(rows[lose]["Score"]))) <= 1
    (entry,) = entries(game.session)  # what the scoreboard keeps for the player
    mine = rows["Player 1"]
    assert f"{entry.ret:.0f}" == mine["Return"] and f"{entry.score:.0f}" == mine["Score"]


def test_the_round_pictures_leave_the_name_field_free(tmp_path) -> None:
    from gesture_gym.ui import screens as sc

    game = _results(tmp_path, 1)
    view = game.presenter.results.results_view(["p1"], "Ada")
    surf = pygame.Surface((1280, 720))
    room = sc.results(surf, view)
    field_bottom = max(y for y in range(720) if tuple(surf.get_at((640, y)))[:3] == theme.WARN)
    assert room.top > field_bottom and room.h > 80  # the pictures go under the field, not over it


def test_how_to_play_wraps_a_long_line_instead_of_shrinking_it() -> None:
    from gesture_gym.ui import panels

    line = ("not competent within 60 s (16 episodes; best validation -1427.0, target validation mean >= "
            "-200 on 20 starts)")
    parts = panels.wrap(line, 26, 360)
    assert len(parts) >= 3 and " ".join(parts) == line
    assert all(theme.font(26).size(p)[0] <= 360 for p in parts)
    assert panels.readable_on(theme.WARN) == (15, 15, 15) and panels.readable_on(theme.BG) == theme.TEXT


def test_tab_keeps_each_envs_ladder_level(tmp_path) -> None:
    game = make_game(tmp_path, camera=False, mode="versus", rounds=3, round_seconds=5.0)
    script = {0.2: [key(pygame.K_l)], 0.5: [key(pygame.K_TAB)], 0.8: [key(pygame.K_TAB)]}
    seen = {}
    ticks(game, 1.0, script=script, hook=lambda g, t: seen.setdefault(g.session.spec.name, g.session.level))
    assert game.session.spec.name == "pendulum-gentle"  # Tab: pendulum -> cartpole -> pendulum-gentle
    assert seen["cartpole"] is None  # level 1 on Pendulum is not carried to CartPole: its shipped agent
    assert game.session.level is None
