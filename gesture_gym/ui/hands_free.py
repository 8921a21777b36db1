"""Drawing for the hand's extra ways to speak: a gesture's hold ring on the camera picture, and a
gauge of two values (a two-axis mapping) in the place of one."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import pygame

from gesture_gym.ui import panels, theme


@dataclass(frozen=True)
class RingView:
    """A gesture being held: where (normalised picture x, y of the palm), how far (0..1), what it does."""

    x: float
    y: float
    progress: float
    label: str  # e.g. "thumbs up: next"
    fired: bool = False


def draw_ring(surf: pygame.Surface, picture: pygame.Rect, ring: RingView, u: float = 1.0) -> None:
    """The hold ring over the palm in the camera picture drawn at `picture`: a circle that fills
    clockwise from the top as the gesture is held, and its label under it."""
    centre = (picture.x + round(ring.x * picture.w), picture.y + round(ring.y * picture.h))
    radius = max(12, panels.px(u, 46))
    width = max(4, panels.px(u, 9))
    box = pygame.Rect(0, 0, 2 * radius, 2 * radius)
    box.center = centre
    pygame.draw.circle(surf, (60, 64, 78), centre, radius, width)
    colour = theme.GOOD if ring.fired else theme.WARN
    p = max(0.0, min(1.0, ring.progress))
    if p >= 0.999:
        pygame.draw.circle(surf, colour, centre, radius, width)
    elif p > 0:
        # pygame's arcs run counter-clockwise from 3 o'clock: from 12 o'clock clockwise is pi/2 down
        pygame.draw.arc(surf, colour, box, math.pi / 2 - 2 * math.pi * p, math.pi / 2, width)
    panels.text(surf, ring.label, panels.px(u, 28), colour, (centre[0], centre[1] + radius + 4),
                "midtop", bold=True)


def gauge_rows(rect: pygame.Rect, n: int, u: float = 1.0) -> list[pygame.Rect]:
    """The bars of an n-value gauge in `rect`: under a title line, one row each, a label left."""
    inner = rect.inflate(-panels.px(u, 20), -panels.px(u, 12))
    top = inner.y + panels.px(u, 30)
    row_h = (inner.bottom - top) // max(1, n)
    label_w = panels.px(u, 70)
    return [pygame.Rect(inner.x + label_w, top + i * row_h + 2, inner.w - label_w, max(4, row_h - 4))
            for i in range(n)]


def draw_gauges(surf: pygame.Surface, rect: pygame.Rect, values: Sequence[float],
                labels: Sequence[str], title: str, colour: tuple[int, int, int], readout: str = "",
                u: float = 1.0) -> None:
    """A gauge of several values in [-1, 1] (a two-axis hand: main and side engines): the title
    and readout on top, then a bar per value, zero in the middle, its label at its left."""
    if len(values) < 2:
        panels.draw_gauge(surf, rect, values[0] if values else 0.0, title, colour, readout, u)
        return
    pygame.draw.rect(surf, theme.PANEL, rect, border_radius=panels.px(u, 10))
    inner = rect.inflate(-panels.px(u, 20), -panels.px(u, 12))
    said = panels.text(surf, readout, panels.px(u, 28), theme.TEXT, inner.topright, "topright", bold=True)
    panels.text(surf, title, panels.px(u, 28), colour, inner.topleft, bold=True,
                max_w=max(panels.px(u, 40), said.left - inner.x - panels.px(u, 10)))  # never under the readout
    for bar, value, label in zip(gauge_rows(rect, len(values), u), values, labels, strict=False):
        panels.text(surf, label, panels.px(u, 28), theme.MUTED, (inner.x, bar.centery), "midleft")
        pygame.draw.rect(surf, (60, 64, 78), bar, border_radius=panels.px(u, 4))
        v = max(-1.0, min(1.0, float(value)))
        fill = pygame.Rect(0, bar.y, round(abs(v) * bar.w / 2), bar.h)
        fill.x = round(bar.centerx - (fill.w if v < 0 else 0))
        if fill.w:
            pygame.draw.rect(surf, colour, fill, border_radius=panels.px(u, 4))
        pygame.draw.line(surf, theme.TEXT, (bar.centerx, bar.y - 2), (bar.centerx, bar.bottom + 2), 2)
