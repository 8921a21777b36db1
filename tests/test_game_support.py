"""Helpers for the game tests (no tests here): drive a GameApp headless from tracked clips or keys."""

from __future__ import annotations

from collections.abc import Callable, Iterable
from dataclasses import fields

import pygame

from gesture_gym.game.match import MatchConfig
from gesture_gym.game.options import HandOptions
from gesture_gym.game.scoreboard import Scoreboard
from gesture_gym.play.game import GameApp as Game
from gesture_gym.play.options import GameOptions
from gesture_gym.vision.tracker import HandFrame


def screen(size: tuple[int, int] = (1280, 720)) -> pygame.Surface:
    """A headless display (conftest sets SDL's dummy driver): pygame events need one."""
    pygame.init()
    return pygame.display.set_mode(size)


def key(code: int, down: bool = True) -> pygame.event.Event:
    return pygame.event.Event(pygame.KEYDOWN if down else pygame.KEYUP, key=code, mod=0, unicode="")


def options(**opts) -> GameOptions:
    """GameOptions from flat keywords: the match's (env, mode, rounds, ...), the hand's, the game's."""
    match = {f.name: opts.pop(f.name) for f in fields(MatchConfig) if f.name in opts}
    hand = {f.name: opts.pop(f.name) for f in fields(HandOptions) if f.name in opts}
    return GameOptions(match=MatchConfig(**match), hand=HandOptions(**hand), **opts)


def make_game(tmp_path, camera: bool = True, render: bool = False, aspect: float = 16 / 9,
              **opts) -> Game:
    opts.setdefault("countdown", 0.0)
    opts.setdefault("banner_seconds", 0.2)
    board = Scoreboard(tmp_path / "scores.sqlite3")
    return Game(options(**opts), has_camera=camera, aspect=aspect, scoreboard=board, render=render)


def drive(game: Game, frames: Iterable[HandFrame], script: dict[float, list] | None = None,
          hook: Callable[[Game, float], None] | None = None, draw: pygame.Surface | None = None) -> Game:
    """Play `frames` on their own clock: `script` posts events at times, `hook(game, t)` each tick."""
    pending = sorted((script or {}).items())
    game.start(0.0)
    for hf in frames:
        now = hf.t
        due = []
        while pending and pending[0][0] <= now:
            due += pending.pop(0)[1]
        if hook is not None:
            hook(game, now)
        game.on_frame(now, None, hf)
        game.tick(now, due)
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
        due = []
        while pending and pending[0][0] <= hf.t:
            due += pending.pop(0)[1]
        if hook is not None:
            hook(game, hf.t)
        game.tick(hf.t, due)
        if game.quit:
            break
    return game
