"""Drawing for the hand's extra ways to speak: a gesture's hold ring on the camera picture, and a
gauge of two values (a two-axis mapping) in the place of one."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import pygame

from app.ui import panels, theme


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


def draw_gauges(surf: pygame.Surface, rect: pygame.Rect, values: Sequence[float],
                labels: Sequence[str], title: str, colour: tuple[int, int, int], readout: str = "",
                u: float = 1.0) -> None:
    """One gauge per value stacked in `rect` (a two-axis hand: main and side engines); the first
    carries `title` and `readout`, each its own label."""
    if len(values) < 2:
        panels.draw_gauge(surf, rect, values[0] if values else 0.0, title, colour, readout, u)
        return
    h = rect.h // len(values)
    for i, (value, label) in enumerate(zip(values, labels, strict=False)):
        part = pygame.Rect(rect.x, rect.y + i * h, rect.w, h - (2 if i < len(values) - 1 else 0))
        name = f"{title}  {label}" if i == 0 else label
        panels.draw_gauge(surf, part, value, name, colour, f"{value:+.2f}" if i else readout, u)
