"""The window's first seconds: a loading screen that says what it loads, and a source that starts only
when the game can show it; the results' record of what happened to the machine."""

from __future__ import annotations

import pygame
import pytest

from gesture_gym.play.driver import LiveOptions, run_live
from gesture_gym.ui import theme
from gesture_gym.ui.loading import LoadingView, draw_loading
from tests.game_kit import options


def count(surf: pygame.Surface, colour, rect: pygame.Rect | None = None) -> int:
    import numpy as np

    px = pygame.surfarray.pixels3d(surf)
    r = rect or surf.get_rect()
    block = px[r.x:r.right, r.y:r.bottom]
    return int(np.all(block == np.array(colour, np.uint8), axis=-1).sum())


def test_the_loading_screen_ticks_off_each_step_and_fills_its_bar():
    pygame.init()
    surf = pygame.Surface((1280, 720))
    steps = (("the camera", 0.4), ("the hand model", None), ("the envs and the agent", None))
    draw_loading(surf, LoadingView("gesture-gym is starting", steps, 1))
    assert count(surf, theme.GOOD) > 200  # the camera: done, with its seconds
    assert count(surf, theme.WARN) > 200  # the hand model: loading...
    assert count(surf, theme.MUTED) > 200  # the envs: still to come
    third = count(surf, theme.AGENT)
    draw_loading(surf, LoadingView("gesture-gym is starting", steps, 2))
    assert count(surf, theme.AGENT) == pytest.approx(2 * third, rel=0.05)  # a bar of steps done


def test_the_clip_starts_with_the_game_and_the_report_says_when_each_came(demo_clip, model_path, tmp_path):
    games = []
    report = run_live(
        LiveOptions(game=options(mode="versus", rounds=1, round_seconds=30.0, countdown=0.0),
                    video=str(demo_clip), clock="wall", headless=True, seconds=2.5, model=str(model_path),
                    scoreboard=str(tmp_path / "s.sqlite3")),
        hook=lambda g, now: games.append(g) if not games else None,
    )
    machine = report["machine"]
    assert 0 < machine["loading_screen_s"] < machine["loop_started_s"] <= machine["first_frame_s"]
    captured = games[0].session.metrics.all_captured
    assert captured and captured[0] < 0.5  # the clip's first frames are the game's, not the loading's
    assert machine["draw_fps"]["samples"] >= 1 and machine["tracking_fps"] is not None
    # the clip never stops sending: no "no frames" stall (a loaded machine may track slowly: said apart)
    assert {s["reason"] for s in machine["stalls"]} <= {"tracking slow"} and machine["training"] == []
