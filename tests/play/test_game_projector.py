"""play --classroom, for a projector: larger type, no settings line, the raw return tucked away."""

from __future__ import annotations

import pytest

from gesture_gym.cli import build_parser
from gesture_gym.ui import theme
from tests.game_kit import make_game, screen, ticks


@pytest.fixture(autouse=True)
def display():
    screen()
    yield
    theme.set_type_scale(1.0)


def test_classroom_hides_the_settings_line_and_the_raw_return(tmp_path) -> None:
    plain = make_game(tmp_path, camera=False, mode="versus", rounds=1, round_seconds=5.0)
    ticks(plain, 0.5)
    frame = plain.presenter.frame()
    assert frame.info and any(label == "Return" for lane in frame.lanes for label, _ in lane.lines)
    big_plain = theme.font(30).get_height()
    game = make_game(tmp_path, camera=False, mode="versus", rounds=1, round_seconds=5.0, classroom=True)
    ticks(game, 0.5)
    frame = game.presenter.frame()
    assert frame.info == ""
    assert not any(label == "Return" for lane in frame.lanes for label, _ in lane.lines)
    assert any(label == "Upright" for lane in frame.lanes for label, _ in lane.lines)
    assert theme.font(30).get_height() > big_plain  # the type is larger


def test_the_flag_reaches_the_game() -> None:
    assert build_parser().parse_args(["play", "--classroom"]).classroom is True
    assert build_parser().parse_args(["play", "--no-classroom"]).classroom is False
    assert build_parser().parse_args(["play"]).classroom is None  # the kept setting (test_kept_settings)
