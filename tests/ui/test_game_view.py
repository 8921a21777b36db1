"""Drawing: game frames rendered to Surfaces at 1280x720 and 1920x1080; every panel's region is drawn
(not blank, not black), and each overlay changes what is under it."""

from __future__ import annotations

import numpy as np
import pygame
import pytest

from gesture_gym.play.ticks import Tracked
from gesture_gym.ui import screens
from gesture_gym.ui.game_view import layout
from gesture_gym.vision.frames import VideoSource
from tests.game_kit import key, make_game, screen
from tests.tracks import clip_path, track_clip

SIZES = [(1280, 720), (1920, 1080)]


@pytest.fixture(scope="module")
def clip(media, model_path):
    """The roll clip's mirrored pictures with their tracked hands."""
    with VideoSource(clip_path("one_hand_roll.mp4")) as src:
        pictures = [f.rgb for f in src]
    return list(zip(pictures, track_clip("one_hand_roll.mp4", num_hands=1, mirror=True), strict=True))


def drawn(surf: pygame.Surface, rect: pygame.Rect) -> bool:
    """The region holds a picture or text: more than a flat fill, and not black."""
    px = pygame.surfarray.array3d(surf.subsurface(rect)).reshape(-1, 3).astype(float)
    return px.std(axis=0).max() > 4.0 and px.mean() > 12.0 and len(np.unique(px[::7], axis=0)) > 3


def played(tmp_path, clip, **opts):
    screen()
    game = make_game(tmp_path, render=True, aspect=352 / 640, **opts)
    game.start(0.0)
    for rgb, hf in clip[:45]:
        game.tick(hf.t, frame=Tracked(rgb, hf, hf.t))
    return game


@pytest.mark.parametrize("size", SIZES)
@pytest.mark.parametrize("mode", ["versus", "disturb", "turns"])
def test_every_panel_is_drawn(tmp_path, clip, size, mode):
    game = played(tmp_path, clip, mode=mode, rounds=2, round_seconds=10.0)
    surf = pygame.Surface(size)
    game.draw(surf, game.session.now)
    frame = game.presenter.frame()
    lay = layout(size, len(frame.lanes), len(frame.gauges))
    assert lay.top.w == size[0]
    regions = {"top": lay.top, "info": lay.info, "camera": lay.camera, "hint": lay.hint}
    regions |= {f"gauge{i}": r for i, r in enumerate(lay.gauges)}
    for i, (header, env, score) in enumerate(lay.lanes):
        if frame.lanes[i].env_rgb is not None or frame.lanes[i].note:
            regions |= {f"lane{i}-header": header, f"lane{i}-env": env, f"lane{i}-score": score}
    for name, rect in regions.items():
        assert surf.get_rect().contains(rect), name
        assert drawn(surf, rect), f"{name} at {size} in {mode} is blank"
    assert len(frame.gauges) == {"versus": 2, "disturb": 3, "turns": 2}[mode]
    if mode == "turns":
        assert [lane.badge for lane in frame.lanes] == ["PLAYING", "NEXT"]


@pytest.mark.parametrize("size", SIZES)
def test_three_lanes_for_two_players_and_the_camera_split(tmp_path, size, media, model_path):
    screen()
    (still,) = track_clip("still_two_hands.jpg", num_hands=2, mirror=True)
    game = make_game(tmp_path, render=True, mode="versus", players=2, env="cartpole")
    from gesture_gym.vision.frames import ImageSource

    with ImageSource(clip_path("still_two_hands.jpg")) as src:
        (picture,) = [f.rgb for f in src]
    game.start(0.0)
    for k in range(20):
        game.tick(k / 30, frame=Tracked(picture, type(still)(k / 30, still.hands, k), k / 30))
    surf = pygame.Surface(size)
    game.draw(surf, game.session.now)
    frame = game.presenter.frame()
    assert [lane.title for lane in frame.lanes] == ["PLAYER 1", "PLAYER 2", "AGENT"]
    lay = layout(size, 3, len(frame.gauges))
    for header, env, score in lay.lanes:
        assert drawn(surf, header) and drawn(surf, env) and drawn(surf, score)
    assert drawn(surf, lay.camera)
    assert frame.split and len(frame.hands) == 2


def test_without_a_camera_the_panel_says_how_to_steer(tmp_path):
    screen()
    game = make_game(tmp_path, camera=False, render=True, mode="versus")
    game.start(0.0)
    game.tick(0.5)
    surf = pygame.Surface((1280, 720))
    game.draw(surf, 0.5)
    lay = layout((1280, 720), 2, 2)
    assert drawn(surf, lay.camera)
    assert "arrow keys" in game.presenter.frame().camera_note
    assert game.presenter.frame().inputs[0][1] == "KEYS"


@pytest.mark.parametrize("size", SIZES)
def test_overlays_draw_over_the_game(tmp_path, size):
    screen()
    game = make_game(tmp_path, camera=False, render=True, mode="versus", rounds=1, round_seconds=1.0,
                     countdown=3.0)
    game.start(0.0)
    game.tick(0.1)
    looks = {}

    def look(name: str) -> None:
        surf = pygame.Surface(size)
        game.draw(surf, game.session.now)
        looks[name] = pygame.surfarray.array3d(surf)
        assert drawn(surf, surf.get_rect().inflate(-size[0] // 2, -size[1] // 2)), name

    look("countdown")
    game.handle(key(pygame.K_h), game.session.now)
    look("help")
    game.handle(key(pygame.K_h), game.session.now)
    game.tick(3.5)
    assert game.phase == "playing"
    look("playing")
    game.handle(key(pygame.K_SPACE), game.session.now)
    look("paused")
    game.handle(key(pygame.K_SPACE), game.session.now)
    game.tick(4.6)
    assert game.phase == "turn_over"
    look("round over")
    game.tick(5.0)
    assert game.phase == "results"
    look("results")
    game.handle(key(pygame.K_F3), game.session.now)
    look("debug")
    names = list(looks)
    for i, a in enumerate(names):
        for b in names[i + 1:]:
            assert not np.array_equal(looks[a], looks[b]), (a, b)  # each screen looks different
    view = screens.BoardView("SCOREBOARD", ["", "Return"], [["1. Ada", "-150"]], {0})
    surf = pygame.Surface(size)
    box = screens.scoreboard(surf, view)
    assert drawn(surf, box)
