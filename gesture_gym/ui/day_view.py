"""The next-student screen a teacher leaves up between turns: the next name typed before the round
(Enter alone keeps the last one) over the day's leaderboard across envs."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import pygame

from gesture_gym.ui import theme
from gesture_gym.ui.layout import unit
from gesture_gym.ui.panels import px, text
from gesture_gym.ui.screens import overlay_box

MOST_BOARDS = 4  # envs side by side; more are counted under them


@dataclass(frozen=True)
class DayColumn:
    """One env on the day's board: its name, its figure's title, its best players (name, figure)."""

    env: str
    figure: str
    rows: Sequence[tuple[str, str]]


@dataclass
class NextStudentView:
    settings: str  # 'pendulum, versus, agent level 2: the same for everyone'
    prompt: str  # 'Next student: type your name, then Enter'
    keeps: str  # 'Enter alone keeps: Ada'
    typed: str
    boards: Sequence[DayColumn] = field(default_factory=tuple)
    mark: str = ""  # the name to pick out on the board (the last player)
    footer: str = "Enter: play   Backspace: correct   Esc: quit"


def _cut(s: str, size: int, bold: bool, max_w: int) -> str:
    """`s` cut with an ellipsis to fit `max_w` at its size (a long name is not shrunk)."""
    f = theme.font(size, bold)
    if f.size(s)[0] <= max_w:
        return s
    while len(s) > 4 and f.size(s + "…")[0] > max_w:
        s = s[:-1]
    return s.rstrip() + "…"


def _column(surf: pygame.Surface, rect: pygame.Rect, col: DayColumn, mark: str, u: float) -> None:
    pygame.draw.rect(surf, theme.PANEL, rect, border_radius=px(u, 10))
    x0, x1 = rect.x + px(u, 14), rect.right - px(u, 14)
    y = rect.y + px(u, 10)
    y = text(surf, col.env, px(u, 30), theme.WARN, (rect.centerx, y), "midtop", bold=True,
             max_w=rect.w - px(u, 20)).bottom + px(u, 2)
    y = text(surf, col.figure, px(u, 28), theme.MUTED, (x1, y), "topright").bottom + px(u, 6)
    size = px(u, 28)
    for i, (name, figure) in enumerate(col.rows):
        colour = theme.HUMAN if name == mark else theme.TEXT
        fig = text(surf, figure, size, colour, (x1, y), "topright", bold=True)
        label = _cut(f"{i + 1}. {name}", size, name == mark, fig.x - x0 - px(u, 10))
        text(surf, label, size, colour, (x0, y), bold=name == mark)
        y += size + px(u, 8)
        if y + size > rect.bottom:
            break


def draw_next_student(surf: pygame.Surface, v: NextStudentView) -> pygame.Rect:
    """The whole screen over the game; returns the name field."""
    u = unit(surf.get_size())
    box = overlay_box(surf, u, 1200, 40, theme.PANEL, 3, alpha=215)
    y = box.y + px(u, 18)
    y = text(surf, "NEXT STUDENT", px(u, 48), theme.WARN, (box.centerx, y), "midtop", bold=True).bottom
    y = text(surf, v.settings, px(u, 28), theme.MUTED, (box.centerx, y + px(u, 6)), "midtop",
             max_w=box.w - px(u, 40)).bottom + px(u, 14)
    y = text(surf, v.prompt, px(u, 32), theme.TEXT, (box.centerx, y), "midtop", bold=True,
             max_w=box.w - px(u, 40)).bottom + px(u, 8)
    field_rect = pygame.Rect(0, 0, box.w // 2, px(u, 60))
    field_rect.midtop = (box.centerx, y)
    pygame.draw.rect(surf, theme.PANEL, field_rect, border_radius=8)
    pygame.draw.rect(surf, theme.WARN, field_rect, 3, border_radius=8)
    text(surf, v.typed + "_", px(u, 40), theme.WARN, (field_rect.x + px(u, 16), field_rect.centery),
         "midleft", bold=True, max_w=field_rect.w - px(u, 30))
    y = text(surf, v.keeps, px(u, 28), theme.MUTED, (box.centerx, field_rect.bottom + px(u, 8)), "midtop",
             max_w=box.w - px(u, 40)).bottom + px(u, 16)
    foot = text(surf, v.footer, px(u, 28), theme.MUTED, (box.centerx, box.bottom - px(u, 14)), "midbottom",
                max_w=box.w - px(u, 30))
    _boards(surf, pygame.Rect(box.x + px(u, 24), y, box.w - px(u, 48), foot.top - px(u, 10) - y), v, u)
    return field_rect


def _boards(surf: pygame.Surface, area: pygame.Rect, v: NextStudentView, u: float) -> None:
    """TODAY's title and the envs side by side (the most played first)."""
    y = text(surf, "TODAY: each env's best, each player once", px(u, 28), theme.TEXT, (area.centerx, area.y),
             "midtop", bold=True).bottom + px(u, 8)
    if not v.boards:
        text(surf, "no scores yet today: the first student starts the board", px(u, 28), theme.MUTED,
             (area.centerx, y + px(u, 30)), "midtop", max_w=area.w)
        return
    shown = list(v.boards)[:MOST_BOARDS]
    more = len(v.boards) - len(shown)
    bottom = area.bottom - (px(u, 32) if more else 0)
    gap = px(u, 14)
    col_w = min(px(u, 420), (area.w - gap * (len(shown) - 1)) // len(shown))  # a name near its figure
    x = area.centerx - (col_w * len(shown) + gap * (len(shown) - 1)) // 2
    for i, col in enumerate(shown):
        _column(surf, pygame.Rect(x + i * (col_w + gap), y, col_w, bottom - y), col, v.mark, u)
    if more:
        text(surf, f"and {more} more env{'s' if more != 1 else ''} today (the report has them all)",
             px(u, 28), theme.MUTED, (area.centerx, area.bottom), "midbottom")
