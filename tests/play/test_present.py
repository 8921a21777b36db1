"""What the presenter puts on screen (gesture_gym.play.present): the learning curve's caption under its
big number says what that number is, and the target it is compared with stands apart (issue 26)."""

from __future__ import annotations

import dataclasses

import pygame

from gesture_gym import envs
from gesture_gym.envs import Competence
from tests.game_kit import key, make_game, screen


def test_the_curve_caption_is_the_number_it_is_under(tmp_path, monkeypatch) -> None:
    monkeypatch.setenv("GESTURE_GYM_DATA", str(tmp_path / "data"))
    spec = dataclasses.replace(envs.ENVS["pendulum"], competence=Competence(-150.0, episodes=20))
    monkeypatch.setitem(envs.ENVS, "pendulum", spec)
    surf = screen()
    game = make_game(tmp_path, camera=False, render=True, mode="solo", rounds=1)
    game.start(0.0)
    game.handle(key(pygame.K_t), 0.1)
    try:
        game.draw(surf, 0.1)
        curve = game.presenter.frame().lanes[1]
        assert curve.title == "LEARNING CURVE"
        assert "target" not in curve.big_label and curve.big_label.startswith("average of the last")
        assert curve.lines == [("Target", ">= -150"), ("Over", "20 starts")]
        drawn = game.presenter.lane_size  # the curve is made at its lane's size: no shrinking
        assert curve.env_rgb.get_size() == drawn and drawn[0] < 640
    finally:
        game.presenter.trainer.stop()


def test_a_share_target_reads_as_its_rule() -> None:
    assert Competence(500.0, rule="share", share=0.8, episodes=10).short() == (
        ("Target", "return 500"), ("Over", "8 of 10 starts"))
