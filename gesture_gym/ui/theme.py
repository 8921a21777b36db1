"""Colours (Okabe-Ito, colour-blind safe) and fonts, sized to be read from the back of a room."""

from __future__ import annotations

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


def font(size: int, bold: bool = False) -> pygame.font.Font:
    """pygame's bundled font at `size` px (cached: building a font is slow).

    Fonts die with pygame.quit(), which Gymnasium's env.close() calls: then the cache starts afresh.
    """
    global _fonts_valid
    if not pygame.font.get_init():
        pygame.font.init()
    if not _fonts_valid:
        _font.cache_clear()
        pygame.register_quit(_forget_fonts)  # pygame forgets its quit hooks once they have run
        _fonts_valid = True
    return _font(max(1, round(size * TYPE_SCALE)), bold)


_fonts_valid = False


def _forget_fonts() -> None:
    global _fonts_valid
    _fonts_valid = False


@cache
def _font(size: int, bold: bool) -> pygame.font.Font:
    f = pygame.font.Font(None, size)
    f.set_bold(bold)
    return f
