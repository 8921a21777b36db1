"""Helpers for the game tests (no tests here): drive a Game headless from tracked clips or keys."""

from __future__ import annotations

from collections.abc import Callable, Iterable

import pygame

from app.game.scoreboard import Scoreboard
from app.live_game import Game, GameOptions
from app.vision.tracker import HandFrame


def screen(size: tuple[int, int] = (1280, 720)) -> pygame.Surface:
    """A headless display (conftest sets SDL's dummy driver): pygame events need one."""
    pygame.init()
    return pygame.display.set_mode(size)


def key(code: int, down: bool = True) -> pygame.event.Event:
    return pygame.event.Event(pygame.KEYDOWN if down else pygame.KEYUP, key=code, mod=0, unicode="")


def make_game(tmp_path, camera: bool = True, render: bool = False, aspect: float = 16 / 9,
              **opts) -> Game:
    opts.setdefault("countdown", 0.0)
    opts.setdefault("banner_seconds", 0.2)
    board = Scoreboard(tmp_path / "scores.sqlite3")
    return Game(GameOptions(**opts), has_camera=camera, aspect=aspect, scoreboard=board, render=render)


def drive(game: Game, frames: Iterable[HandFrame], script: dict[float, list] | None = None,
          hook: Callable[[Game, float], None] | None = None, draw: pygame.Surface | None = None) -> Game:
    """Play `frames` on their own clock: `script` posts events at times, `hook(game, t)` each tick."""
    pending = sorted((script or {}).items())
    game.start(0.0)
    for hf in frames:
        now = hf.t
        while pending and pending[0][0] <= now:
            for event in pending.pop(0)[1]:
                pygame.event.post(event)
        if hook is not None:
            hook(game, now)
        game.on_frame(now, None, hf)
        game.tick(now)
        if draw is not None:
            game.draw(draw, now)
        if game.quit:
            break
    return game


def ticks(game: Game, seconds: float, fps: float = 30.0, script: dict[float, list] | None = None,
          hook: Callable[[Game, float], None] | None = None) -> Game:
    """Keys only (no camera): tick the game at `fps` for `seconds`, posting `script`'s events."""
    empty = (HandFrame(k / fps, ()) for k in range(int(seconds * fps) + 1))
    pending = sorted((script or {}).items())
    game.start(0.0)
    for hf in empty:
        while pending and pending[0][0] <= hf.t:
            for event in pending.pop(0)[1]:
                pygame.event.post(event)
        if hook is not None:
            hook(game, hf.t)
        game.tick(hf.t)
        if game.quit:
            break
    return game
