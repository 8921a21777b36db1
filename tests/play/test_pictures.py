"""Each round's pictures name the players as the class knows them: the typed name, the agent's."""

from __future__ import annotations

import json

import numpy as np
import pygame
import pytest

from gesture_gym.ui.round_plots import trajectory_surface
from tests.game_kit import key, make_game, screen, ticks


@pytest.fixture(autouse=True)
def display():
    screen()
    yield


def test_the_round_pictures_name_the_typed_player_and_the_agent(tmp_path):
    results = tmp_path / "out.json"
    game = make_game(tmp_path, camera=False, mode="versus", rounds=1, round_seconds=1.0, names=("Ada",),
                     results=str(results))
    ticks(game, 1.8, script={0.1: [key(pygame.K_RIGHT)]})
    assert game.phase == "results"
    data = json.loads((tmp_path / "out-round1.json").read_text())
    assert {p["player"]: p["name"] for p in data["players"]} == {"p1": "Ada", "agent": "Agent"}
    drawn = pygame.surfarray.array3d(trajectory_surface(data))
    data["players"][0]["name"] = "Bo"  # another name draws another legend: the picture reads the name
    assert not np.array_equal(drawn, pygame.surfarray.array3d(trajectory_surface(data)))
    assert (tmp_path / "out-round1.png").stat().st_size > 10_000
    shown = game.presenter.pictures.of(game.session)[0]  # the results screen's copy likewise
    assert np.array_equal(pygame.surfarray.array3d(shown), drawn)


def test_the_ladder_agent_is_named_with_its_level(tmp_path):
    game = make_game(tmp_path, camera=False, mode="versus", rounds=1, round_seconds=5.0)
    ticks(game, 0.5, script={0.2: [key(pygame.K_l)]})
    assert game.session.level is not None
    assert game.session.player_label("agent") == f"Agent (level {game.session.level.level})"
    assert game.session.player_label("p1") == "Player 1"
