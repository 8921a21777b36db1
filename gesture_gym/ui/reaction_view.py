"""The reaction check's screen: what to do now, the hand's value against the threshold, the times."""

from __future__ import annotations

from dataclasses import dataclass, field

import pygame

from gesture_gym.ui import theme
from gesture_gym.ui.layout import unit
from gesture_gym.ui.panels import px, text
from gesture_gym.ui.screens import overlay_box


@dataclass
class ReactionView:
    """The check as drawn: the big word, the line under it, its colour, the hand's value and the
    threshold (both in [-1, 1] from where the cue found the hand), the lines below."""

    title: str
    sub: str
    colour: tuple[int, int, int]
    value: float
    rest: float
    threshold: float
    lines: list[str] = field(default_factory=list)
    footer: str = ""


def draw_reaction(surf: pygame.Surface, v: ReactionView) -> pygame.Rect:
    """The whole window: a dimmed game, the cue panel, the gauge, the times so far."""
    u = unit(surf.get_size())
    box = overlay_box(surf, u, 1100, 70, v.colour, 4, alpha=210)
    text(surf, "REACTION CHECK", px(u, 32), theme.MUTED, (box.centerx, box.y + px(u, 24)), "midtop", bold=True)
    text(surf, v.title, px(u, 120), v.colour, (box.centerx, box.y + px(u, 80)), "midtop", bold=True,
         max_w=box.w - 40)
    text(surf, v.sub, px(u, 32), theme.TEXT, (box.centerx, box.y + px(u, 230)), "midtop", max_w=box.w - 40)
    bar = pygame.Rect(0, 0, box.w * 2 // 3, px(u, 28))
    bar.midtop = (box.centerx, box.y + px(u, 300))
    pygame.draw.rect(surf, theme.PANEL, bar, border_radius=8)

    def x_of(value: float) -> int:
        return round(bar.centerx + max(-1.0, min(1.0, value)) * bar.w / 2)

    for edge in (v.rest - v.threshold, v.rest + v.threshold):  # where the response counts
        if -1 <= edge <= 1:
            x = x_of(edge)
            pygame.draw.line(surf, theme.WARN, (x, bar.y - px(u, 8)), (x, bar.bottom + px(u, 8)), 3)
    pygame.draw.circle(surf, theme.HUMAN, (x_of(v.value), bar.centery), px(u, 16))
    y = bar.bottom + px(u, 40)
    for line in v.lines:
        text(surf, line, px(u, 30), theme.TEXT, (box.centerx, y), "midtop", max_w=box.w - 40)
        y += px(u, 40)
    if v.footer:
        text(surf, v.footer, px(u, 28), theme.MUTED, (box.centerx, box.bottom - px(u, 20)), "midbottom",
             max_w=box.w - 30)
    return box
