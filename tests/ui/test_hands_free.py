"""The hold ring and the two-value gauge (gesture_gym/ui/hands_free.py), drawn by pygame on a surface."""

from __future__ import annotations

import pygame
import pytest

from gesture_gym.ui import theme
from gesture_gym.ui.hands_free import RingView, draw_gauges, draw_ring, gauge_rows


@pytest.fixture
def surf():
    pygame.init()
    s = pygame.Surface((400, 300))
    s.fill(theme.BG)
    return s


def _colour_at(s: pygame.Surface, x: int, y: int) -> tuple[int, int, int]:
    return tuple(s.get_at((x, y)))[:3]


def test_ring_fills_clockwise_from_the_top(surf) -> None:
    picture = pygame.Rect(0, 0, 400, 300)
    draw_ring(surf, picture, RingView(0.5, 0.5, 0.5, "thumbs up: next"))
    r = 46 - 4  # inside the ring's width
    assert _colour_at(surf, 200 + r, 150) == theme.WARN  # 3 o'clock: a quarter in, filled
    d = round(r * 0.7071)
    assert _colour_at(surf, 200 + d, 150 + d) == theme.WARN  # half past four: filled
    assert _colour_at(surf, 200 - d, 150 - d) != theme.WARN  # half past ten: not yet
    assert _colour_at(surf, 200 - r, 150) != theme.WARN  # 9 o'clock: not reached at half
    draw_ring(surf, picture, RingView(0.5, 0.5, 1.0, "", fired=True))
    assert _colour_at(surf, 200 - r, 150) == theme.GOOD


def test_two_gauges_show_each_value(surf) -> None:
    rect = pygame.Rect(0, 0, 400, 88)  # the game's gauge size at 1280x720
    draw_gauges(surf, rect, [1.0, -0.5], ["main", "side"], "P1 HAND", theme.HUMAN, "main +1.00")
    first, second = gauge_rows(rect, 2)
    assert first.bottom <= second.top and second.bottom <= rect.bottom and first.h >= 10
    y1, y2 = first.centery, second.centery
    assert _colour_at(surf, first.right - 3, y1) == theme.HUMAN  # +1: full to the right
    assert _colour_at(surf, first.x + 3, y1) != theme.HUMAN
    assert _colour_at(surf, second.x + second.w // 4 + 3, y2) == theme.HUMAN  # -0.5: half left
    assert _colour_at(surf, second.x + 3, y2) != theme.HUMAN
