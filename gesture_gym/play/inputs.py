"""pygame events -> commands (an enum) and steering values; the held keys and the mouse's state."""

from __future__ import annotations

import enum
from dataclasses import dataclass

import numpy as np
import pygame


class Command(enum.Enum):
    QUIT = "quit"
    DEBUG = "debug"
    FULLSCREEN = "fullscreen"
    HELP = "help"
    NEXT_ENV = "next env"
    SLOWMO = "slow motion"
    TRAIN = "train"
    SHARE_UP = "share up"
    SHARE_DOWN = "share down"
    CALIBRATE = "calibrate"
    RESTART = "restart"
    PAUSE = "pause"  # Space: pause / resume, or skip a round's banner
    CONFIRM = "confirm"  # Enter
    ERASE = "erase"  # Backspace, while a name is typed
    MUTE = "mute"  # M: sound off / on
    LEVEL = "agent level"  # L: the agent ladder's next level
    VALUE = "value map"  # V: what the agent thinks of each lane's state now
    PICTURES = "pictures"  # P on the results: each round's plots, full size
    CANCEL = "cancel"  # a held fist (no key): stop calibrating, close help, resume
    REACTION = "reaction check"  # K: time the hand from a cue
    NEXT_STUDENT = "next student"  # N: a new match, same settings, the next name typed first
    MY_DELAY = "my delay"  # E: the agent sees as late as the player's kept reaction, or at once


@dataclass(frozen=True)
class Text:
    """Typed text (pygame's TEXTINPUT): a name on the results screen."""

    text: str


KEY_COMMANDS = {
    pygame.K_ESCAPE: Command.QUIT, pygame.K_F3: Command.DEBUG, pygame.K_F11: Command.FULLSCREEN,
    pygame.K_h: Command.HELP, pygame.K_TAB: Command.NEXT_ENV, pygame.K_s: Command.SLOWMO,
    pygame.K_t: Command.TRAIN, pygame.K_UP: Command.SHARE_UP, pygame.K_DOWN: Command.SHARE_DOWN,
    pygame.K_c: Command.CALIBRATE, pygame.K_r: Command.RESTART, pygame.K_SPACE: Command.PAUSE,
    pygame.K_RETURN: Command.CONFIRM, pygame.K_KP_ENTER: Command.CONFIRM,
    pygame.K_BACKSPACE: Command.ERASE, pygame.K_m: Command.MUTE,
    pygame.K_l: Command.LEVEL, pygame.K_v: Command.VALUE,
    pygame.K_p: Command.PICTURES, pygame.K_k: Command.REACTION, pygame.K_e: Command.MY_DELAY,
    pygame.K_n: Command.NEXT_STUDENT,
}
KEYS_P1 = {pygame.K_LEFT: -1, pygame.K_RIGHT: 1, pygame.K_a: -1, pygame.K_d: 1}
KEYS_2P = {"p1": {pygame.K_a: -1, pygame.K_d: 1}, "p2": {pygame.K_LEFT: -1, pygame.K_RIGHT: 1}}

Steering = tuple[bool, bool, "float | None"]  # left held, right held, mouse value in [-1, 1] or None


class Inputs:
    """Turns pygame events into commands and keeps what is held: keys, the mouse button, its x."""

    def __init__(self, width: int = 1280) -> None:
        self.held: set[int] = set()
        self.mouse_down = False
        self.mouse_x = 0.5
        self.width = width  # the window's width (the driver keeps it current), for the mouse

    def feed(self, event: pygame.event.Event) -> Command | Text | None:
        """One pygame event: the command it gives, if any."""
        if event.type == pygame.QUIT:
            return Command.QUIT
        if event.type == pygame.KEYDOWN:
            self.held.add(event.key)
            return KEY_COMMANDS.get(event.key)
        if event.type == pygame.KEYUP:
            self.held.discard(event.key)
        elif event.type == pygame.TEXTINPUT:
            return Text(event.text)
        elif event.type == pygame.MOUSEBUTTONDOWN and event.button == 1:
            self.mouse_down = True
            self._mouse(event.pos)
        elif event.type == pygame.MOUSEBUTTONUP and event.button == 1:
            self.mouse_down = False
        elif event.type == pygame.MOUSEMOTION:
            self._mouse(event.pos)
        return None

    def _mouse(self, pos) -> None:
        self.mouse_x = float(np.clip(pos[0] / max(1, self.width), 0.0, 1.0))

    def steering(self, players: list[str]) -> list[Steering]:
        """Each player's steering now: P1 the arrows or A / D (and the mouse); with two, A / D and arrows."""
        out = []
        for i, hid in enumerate(players):
            keys = KEYS_P1 if len(players) == 1 else KEYS_2P[hid]
            left = any(k in self.held for k, s in keys.items() if s < 0)
            right = any(k in self.held for k, s in keys.items() if s > 0)
            mouse = i == 0 and self.mouse_down
            out.append((left, right, self.mouse_x * 2 - 1 if mouse else None))
        return out
