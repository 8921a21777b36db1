"""The game kit for the tests (no tests here): a GameApp made from flat options, driven headless by
the real driver loop (gesture_gym.play.driver.run) on a scripted clock, with pygame events posted at
their times."""

from __future__ import annotations

from collections.abc import Callable, Iterable, Iterator
from dataclasses import fields

import pygame

from gesture_gym.game.match import MatchConfig
from gesture_gym.game.options import HandOptions
from gesture_gym.game.scoreboard import Scoreboard
from gesture_gym.play.driver import LiveOptions, run
from gesture_gym.play.game import GameApp as Game
from gesture_gym.play.options import GameOptions
from gesture_gym.play.ticks import SourceState
from gesture_gym.vision.frames import Frame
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


class ScriptedClock:
    """The driver's clock from a list of hand frames: each frame's time is the loop time, and it comes
    tracked at that moment (`frames=False`: only the times tick, no camera)."""

    stalled = False

    def __init__(self, hand_frames: Iterable[HandFrame], frames: bool = True, draw: bool = False) -> None:
        self.hand_frames, self.frames, self.draw = hand_frames, frames, draw

    def __iter__(self) -> Iterator[tuple[float, tuple[Frame, HandFrame] | None]]:
        for k, hf in enumerate(self.hand_frames):
            yield hf.t, ((Frame(None, hf.t, k), hf) if self.frames else None)

    def state(self) -> SourceState:
        return SourceState()  # no word from the source: a quiet spell of frames counts as stopped

    def latency_ms(self, captured: float) -> None:
        return None

    def draw_due(self, now: float, fps: float) -> bool:
        return self.draw

    def wait(self, fps: float, idle: bool = False) -> None:
        pass

    def track(self, on: bool) -> None:
        pass


class Posting:
    """Scripted events: at loop time t, `script[t]`'s events go onto pygame's queue (as --press does)."""

    def __init__(self, script: dict[float, list] | None) -> None:
        self.pending = sorted((script or {}).items(), key=lambda item: item[0])

    def post_due(self, now: float) -> None:
        while self.pending and self.pending[0][0] <= now:
            for event in self.pending.pop(0)[1]:
                pygame.event.post(event)


def _run(game: Game, clock: ScriptedClock, script, hook) -> Game:
    if not pygame.display.get_init():
        pygame.display.init()
    pygame.event.clear()
    run(game, clock, Posting(script), LiveOptions(draw=clock.draw), hook)
    return game


def drive(game: Game, frames: Iterable[HandFrame], script: dict[float, list] | None = None,
          hook: Callable[[Game, float], None] | None = None, draw: pygame.Surface | None = None) -> Game:
    """Play `frames` on their own clock through the driver: `script` posts events at times,
    `hook(game, t)` runs each loop, `draw` (the display surface) is drawn every loop."""
    return _run(game, ScriptedClock(frames, draw=draw is not None), script, hook)


def ticks(game: Game, seconds: float, fps: float = 30.0, script: dict[float, list] | None = None,
          hook: Callable[[Game, float], None] | None = None) -> Game:
    """Keys only (no camera): the driver's loop at `fps` for `seconds`, posting `script`'s events."""
    empty = (HandFrame(k / fps, ()) for k in range(int(seconds * fps) + 1))
    return _run(game, ScriptedClock(empty, frames=False), script, hook)
