"""Colours (Okabe-Ito, colour-blind safe) and fonts, sized to be read from the back of a room."""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from functools import cache

import pygame

from gesture_gym.ui import palette

BG = (18, 20, 26)
PANEL = (32, 35, 44)
TEXT = (235, 235, 240)
MUTED = (150, 155, 170)
HUMAN, AGENT, GOOD = palette.HUMAN, palette.AGENT, palette.GOOD  # orange, sky blue, bluish green
WARN = (240, 228, 66)  # yellow
BAD = (213, 94, 0)  # vermillion
SKELETON = (0, 158, 115)
JOINT = (240, 228, 66)
GRID = (58, 66, 80)  # chart grid lines


TYPE_SCALE = 1.0  # every font's size multiplies by this: --classroom sets CLASSROOM_SCALE
CLASSROOM_SCALE = 1.15


def set_type_scale(scale: float) -> None:
    """Scale every font from now on (the cache holds each scaled size apart)."""
    global TYPE_SCALE
    TYPE_SCALE = float(scale)


# The type floor: a line a class must read is at least FLOOR_PX tall at 1280x720 (scaled with the window).
# A line's height is its font's (pygame's default font at size N is about 0.67 N tall: size 27 is 18 px).
FLOOR_PX = 18
# Text a class need not read, by role, with the reason; everything else ("text") keeps the floor.
DECORATIVE = {
    "info": "the developer's settings line (env id, seed, mapping): hidden under --classroom",
    "preview": "the round's pictures in miniature beside the results: P shows each full size, readable",
}


@dataclass(frozen=True)
class Drawn:
    """One line of text as rendered: what it said, its height in pixels and its role."""

    text: str
    px: int
    role: str


_RECORDERS: list[list[Drawn]] = []
_ROLE = ["text"]  # the role of fonts asked for without one (as_role)


@contextmanager
def as_role(role: str) -> Iterator[None]:
    """Fonts asked for meanwhile without a role get `role` (a picture drawn in miniature)."""
    _ROLE.append(role)
    try:
        yield
    finally:
        _ROLE.pop()


@contextmanager
def recording() -> Iterator[list[Drawn]]:
    """Every line any font of this module renders meanwhile, in order (for the type-floor test)."""
    drawn: list[Drawn] = []
    _RECORDERS.append(drawn)
    try:
        yield drawn
    finally:
        _RECORDERS.remove(drawn)


def floor_size(u: float) -> int:
    """The smallest font size whose lines are FLOOR_PX tall at layout unit `u` (1.0 at 1280x720)."""
    need = FLOOR_PX * u
    size = max(1, int(need * 1.4))
    while font(size).get_height() < need:
        size += 1
    return size


class _Font(pygame.font.Font):
    role = "text"

    def render(self, text, antialias, color, bgcolor=None, wraplength=0):
        img = super().render(text, antialias, color, bgcolor, wraplength)
        for drawn in _RECORDERS:
            if text:
                drawn.append(Drawn(str(text), self.get_height(), self.role))
        return img


def font(size: int, bold: bool = False, role: str | None = None) -> pygame.font.Font:
    """pygame's bundled font at `size` (cached: building a font is slow); `role` is "text" or one of
    DECORATIVE's.

    Fonts die with pygame.quit(), which Gymnasium's env.close() calls: then the cache starts afresh.
    """
    global _fonts_valid
    if not pygame.font.get_init():
        pygame.font.init()
    if not _fonts_valid:
        _font.cache_clear()
        pygame.register_quit(_forget_fonts)  # pygame forgets its quit hooks once they have run
        _fonts_valid = True
    return _font(max(1, round(size * TYPE_SCALE)), bold, role or _ROLE[-1])


_fonts_valid = False


def _forget_fonts() -> None:
    global _fonts_valid
    _fonts_valid = False


@cache
def _font(size: int, bold: bool, role: str = "text") -> pygame.font.Font:
    if role != "text" and role not in DECORATIVE:
        raise ValueError(f"no text role {role!r}: 'text' or one of {sorted(DECORATIVE)}")
    f = _Font(None, size)
    f.set_bold(bold)
    f.role = role
    return f
