"""The overlays over the game (gesture_gym.play.scenes.overlays): V's value map leaves the camera
picture (and the hand on it) in sight (issue 26)."""

from __future__ import annotations

import numpy as np
import pygame

from gesture_gym.play.driver import LiveOptions, run
from gesture_gym.play.scenes.overlays import value_rect
from gesture_gym.vision.frames import Frame, VideoSource
from gesture_gym.vision.tracker import HandFrame
from tests.game_kit import ScriptedClock, key, make_game, screen


class Clip(ScriptedClock):
    """The demo clip's real pictures on their own clock (no tracking: the picture is what is looked at)."""

    def __init__(self, path, seconds: float) -> None:
        super().__init__([], draw=True)
        self.pictures = [f.rgb for _, f in zip(range(int(seconds * 30)), VideoSource(path), strict=False)]

    def __iter__(self):
        for k, rgb in enumerate(self.pictures):
            yield k / 30, (Frame(rgb, k / 30, k), HandFrame(k / 30, ()))


class Posting:
    def __init__(self, at: float, events) -> None:
        self.at, self.events = at, events

    def post_due(self, now: float) -> None:
        if self.events and now >= self.at:
            for e in self.events:
                pygame.event.post(e)
            self.events = []


def _shot(tmp_path, demo_clip, press: bool) -> tuple[np.ndarray, object]:
    surf = screen()
    game = make_game(tmp_path, camera=True, mode="versus", rounds=1, round_seconds=5.0)
    pygame.event.clear()
    events = [key(pygame.K_v), key(pygame.K_v, False)] if press else []
    run(game, Clip(demo_clip, 1.0), Posting(0.3, events), LiveOptions())
    assert game.stack.has("value") is press
    return pygame.surfarray.array3d(surf).copy(), game


def test_v_keeps_the_camera_picture_in_sight(tmp_path, demo_clip) -> None:
    plain, _ = _shot(tmp_path / "a", demo_clip, press=False)
    shown, game = _shot(tmp_path / "b", demo_clip, press=True)
    from gesture_gym.ui.layout import layout

    h, w = game.session.camera.shape[:2]
    lay = layout((1280, 720), 2, 2, w / h)
    cam = lay.camera
    same = plain[cam.left:cam.right, cam.top:cam.bottom] == shown[cam.left:cam.right, cam.top:cam.bottom]
    assert same.all(axis=-1).mean() > 0.99  # the picture as it was: V draws nowhere on it
    where = value_rect(lay)
    assert not where.colliderect(cam) and where.h >= 200
    region = (slice(where.left, where.right), slice(where.top, where.bottom))
    assert (plain[region] != shown[region]).any(axis=-1).mean() > 0.3  # the map is drawn there
