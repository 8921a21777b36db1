"""Promises of the game window the README makes, each checked: the HAND LOST / NO HAND badges and
the CAMERA STOPPED banner are drawn, the input chip says HAND in green when a hand drives, Up/Down
change the assist share the blend uses, F11 toggles desktop fullscreen and back, the screen lays
out at any window size, and --max-rate limits human and agent alike."""

from __future__ import annotations

import json

import numpy as np
import pygame
import pytest

from gesture_gym.cli import main
from gesture_gym.game.plans import AGENT
from gesture_gym.play.driver import _toggle_fullscreen
from gesture_gym.play.ticks import Tracked
from gesture_gym.ui import theme
from gesture_gym.ui.game_view import layout
from gesture_gym.vision.frames import VideoSource
from gesture_gym.vision.tracker import HandFrame
from tests.game_kit import key, make_game, screen, ticks
from tests.tracks import clip_path, track_clip


def count(surf: pygame.Surface, rgb: tuple[int, int, int], rect: pygame.Rect) -> int:
    """Pixels of exactly this colour inside rect."""
    px = pygame.surfarray.array3d(surf.subsurface(rect.clip(surf.get_rect())))
    return int(np.all(px == np.array(rgb), axis=2).sum())


@pytest.fixture(scope="module")
def roll(media, model_path):
    with VideoSource(clip_path("one_hand_roll.mp4")) as src:
        pictures = [f.rgb for f in src][:40]
    return list(zip(pictures, track_clip("one_hand_roll.mp4", num_hands=1, mirror=True), strict=False))


def draw(game, size=(1280, 720)) -> pygame.Surface:
    surf = pygame.Surface(size)
    game.draw(surf, game.session.now)
    return surf


def test_the_camera_panel_badges_a_lost_hand_and_the_chip_says_hand(tmp_path, roll):
    screen()
    game = make_game(tmp_path, render=True, mode="solo", rounds=1, round_seconds=20.0, aspect=352 / 640)
    game.start(0.0)
    for rgb, hf in roll[:30]:
        game.tick(hf.t, frame=Tracked(rgb, hf, hf.t))
    lay = layout((1280, 720), len(game.presenter.frame().lanes), len(game.presenter.frame().gauges))
    corner = pygame.Rect(lay.camera.x, lay.camera.y, lay.camera.w, lay.camera.h // 3)
    surf = draw(game)
    assert game.presenter.frame().inputs == [("P1", "HAND", theme.GOOD)]
    assert count(surf, theme.GOOD, lay.top) > 300  # the green HAND chip in the top bar
    assert count(surf, theme.SKELETON, lay.camera) > 100  # the skeleton over the picture
    tracked = (count(surf, theme.WARN, corner), count(surf, theme.BAD, corner))
    last_rgb, t = roll[29][0], roll[29][1].t
    badges = {}
    for dt in (0.15, 0.6):  # inside the 0.3 s grace: holding; after it: lost
        game.tick(t + dt, frame=Tracked(last_rgb, HandFrame(t + dt, ()), t + dt))
        badges[game.session.hand_state] = draw(game)
    assert set(badges) == {"holding", "lost"}
    assert count(badges["holding"], theme.WARN, corner) > tracked[0] + 1500  # "HAND LOST - holding"
    assert count(badges["lost"], theme.BAD, corner) > tracked[1] + 1500  # "NO HAND"
    assert count(badges["lost"], theme.SKELETON, lay.camera) < 20  # no hand, no skeleton


def test_a_stopped_camera_is_drawn_as_camera_stopped(tmp_path):
    screen()
    game = make_game(tmp_path, render=True, mode="solo", rounds=1, round_seconds=10.0)
    game.start(0.0)
    picture = np.full((360, 640, 3), 90, np.uint8)
    for k in range(10):
        game.tick(k / 10, frame=Tracked(picture, HandFrame(k / 10, ()), k / 10))
    before = draw(game)
    whole = before.get_rect()
    for t in np.arange(1.0, 2.5, 0.1):
        game.tick(float(t))  # no pictures for 1.5 s
    assert game.has("stalled") and not game.session.sim.running
    stalled = draw(game)
    # the banner: a wide band of the alarm colour across the middle of the screen
    assert count(stalled, theme.BAD, whole) > count(before, theme.BAD, whole) + 10_000
    game.tick(2.5, frame=Tracked(picture, HandFrame(2.5, ()), 2.5))
    assert not game.has("stalled")
    assert count(draw(game), theme.BAD, whole) < count(before, theme.BAD, whole) + 2_000


def test_up_and_down_change_the_assist_share_the_blend_uses(tmp_path):
    screen()
    game = make_game(tmp_path, camera=False, mode="assist", rounds=1, round_seconds=3.0, assist_share=0.5)
    up, down = key(pygame.K_UP), key(pygame.K_DOWN)
    ticks(game, 2.9, script={0.0: [key(pygame.K_RIGHT)], 1.0: [up, up], 2.0: [down, down, down, down]})
    assert game.session.assist_share == pytest.approx(0.3)
    lane = game.session.turn.lanes[0]
    for rec, drivers in zip(lane.records, lane.driver_actions, strict=True):
        share = 0.5 if rec.t < 1.0 else 0.7 if rec.t < 2.0 else 0.3
        expected = np.clip(share * drivers["p1"][0] + (1 - share) * drivers[AGENT][0], -2, 2)
        assert rec.action[0] == pytest.approx(expected, abs=1e-5), rec.t
    assert "your share 30% (Up / Down)" in game.presenter.frame().info
    for _ in range(12):
        game.handle(up, game.session.now)
    assert game.session.assist_share == 1.0  # held at the ends
    for _ in range(15):
        game.handle(down, game.session.now)
    assert game.session.assist_share == 0.0


def test_f11_toggles_desktop_fullscreen_and_back_to_the_window(tmp_path):
    pygame.init()
    pygame.display.set_mode((1000, 600), pygame.RESIZABLE)
    game = make_game(tmp_path, camera=False, mode="solo")
    game.start(0.0)
    game.handle(key(pygame.K_F11), 0.1)
    assert game.tick(0.1).fullscreen and not game.tick(0.2).fullscreen  # asked for once
    windowed: list = []
    _toggle_fullscreen(pygame, windowed)
    assert pygame.display.get_surface().get_flags() & pygame.FULLSCREEN
    _toggle_fullscreen(pygame, windowed)
    surf = pygame.display.get_surface()
    assert not surf.get_flags() & pygame.FULLSCREEN and surf.get_size() == (1000, 600)
    pygame.display.set_mode((1280, 720))


@pytest.mark.parametrize("size", [(800, 600), (1024, 768), (1600, 900), (2560, 1440), (1280, 1024)])
def test_the_screen_lays_out_at_any_window_size(tmp_path, size):
    screen()
    game = make_game(tmp_path, camera=False, render=True, mode="versus", rounds=1)
    ticks(game, 0.5)
    surf = draw(game, size)
    frame = game.presenter.frame()
    lay = layout(size, len(frame.lanes), len(frame.gauges))
    rects = [lay.top, lay.info, lay.camera, lay.hint, *lay.gauges, *(r for lane in lay.lanes for r in lane)]
    for r in rects:
        assert surf.get_rect().contains(r), (size, r)
    for i, a in enumerate(rects):  # panels do not overlap
        for b in rects[i + 1:]:
            if a not in lay.lanes and b not in lay.lanes:
                assert not a.colliderect(b) or a.contains(b) or b.contains(a), (size, a, b)
    assert count(surf, theme.WARN, lay.top) > 100  # the KEYS chip is drawn at this size too


def test_max_rate_limits_the_human_and_the_agent_alike(media, model_path, tmp_path):
    out = tmp_path / "play.json"
    assert main(["play", "--headless", "--video", str(media / "one_hand_roll.mp4"), "--env", "pendulum",
                 "--mode", "versus", "--rounds", "1", "--round-seconds", "4", "--max-rate", "1.5",
                 "--results", str(out), "--scoreboard", str(tmp_path / "s.sqlite3"),
                 "--model", str(model_path)]) == 0
    lanes = json.loads(out.read_text())["turns"][0]["lanes"]
    limit = 1.5 * 0.05 * 2.0  # 1.5 of the half-range a second, 0.05 s a step, half-range 2 N·m
    for lane in lanes:
        a = np.array([s["action"][0] for s in lane["steps"]])
        assert np.abs(np.diff(a)).max() <= limit + 1e-5, lane["owner"]
        assert np.abs(np.diff(a)).max() > 0.8 * limit, lane["owner"]  # and the limit is what binds
    assert {lane["owner"] for lane in lanes} == {"p1", AGENT}
