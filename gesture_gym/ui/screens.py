"""Overlays and full screens drawn over the game: countdown, pause, camera stall, calibration, round
banner, results with name entry, scoreboard, help, debug, and a passing message (toast)."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import pygame

from gesture_gym.ui import theme
from gesture_gym.ui.keys import HELP_KEYS
from gesture_gym.ui.layout import Layout, unit
from gesture_gym.ui.panels import chip, px, text


@dataclass
class ResultRow:
    name: str
    colour: tuple[int, int, int]
    cells: list[str]
    points: float = 0.0  # what orders a league's rows


@dataclass
class ResultsView:
    headline: str
    winner_colour: tuple[int, int, int]
    columns: list[str]
    rows: list[ResultRow]
    lines: list[str] = field(default_factory=list)
    prompt: str = ""  # "Name for Player 1:"
    typed: str = ""
    footer: str = "Enter: save and see the scoreboard   R: play again   N: next student   Esc: quit"


@dataclass
class BoardView:
    title: str
    columns: list[str]
    rows: list[list[str]]
    highlight: set[int] = field(default_factory=set)
    footer: str = "Enter or R: play again   N: next student   Tab: switch env   Esc: quit"
    note: str = ""
    ratings: list[str] = field(default_factory=list)  # lines above the note


def dim(surf: pygame.Surface, rect: pygame.Rect | None = None, alpha: int = 170) -> None:
    rect = rect or surf.get_rect()
    shade = pygame.Surface(rect.size, pygame.SRCALPHA)
    shade.fill((0, 0, 0, alpha))
    surf.blit(shade, rect)


def overlay_box(surf: pygame.Surface, u: float, max_w: int, margin: int, border: tuple[int, int, int],
                width: int, alpha: int) -> pygame.Rect:
    """The whole window dimmed and a centred, bordered box on it (`max_w` and the height's `margin` in
    layout units); returns the box."""
    dim(surf, alpha=alpha)
    w, h = surf.get_size()
    box = pygame.Rect(0, 0, min(w - px(u, 40), px(u, max_w)), h - px(u, margin))
    box.center = (w // 2, h // 2)
    pygame.draw.rect(surf, theme.BG, box, border_radius=px(u, 16))
    pygame.draw.rect(surf, border, box, width, border_radius=px(u, 16))
    return box


def lanes_area(lay: Layout) -> pygame.Rect:
    """The rectangle covering every lane."""
    rects = [r for lane in lay.lanes for r in lane]
    return rects[0].unionall(rects[1:])


def countdown(surf: pygame.Surface, lay: Layout, number: str, title: str, sub: str) -> None:
    """A box over the lanes: whose round, a big number, and that everyone starts alike."""
    area = lanes_area(lay)
    dim(surf, area, 150)
    u = lay.unit
    box = pygame.Rect(0, 0, min(area.w - px(u, 40), px(u, 760)), min(area.h - px(u, 40), px(u, 420)))
    box.center = area.center
    pygame.draw.rect(surf, theme.BG, box, border_radius=px(u, 16))
    pygame.draw.rect(surf, theme.WARN, box, 4, border_radius=px(u, 16))
    text(surf, title, px(u, 48), theme.TEXT, (box.centerx, box.y + px(u, 26)), "midtop", bold=True,
         max_w=box.w - 30)
    text(surf, number, px(u, 230), theme.WARN, (box.centerx, box.centery + px(u, 10)), "center",
         bold=True)
    text(surf, sub, px(u, 28), theme.MUTED, (box.centerx, box.bottom - px(u, 24)), "midbottom",
         max_w=box.w - 30)


def banner(surf: pygame.Surface, lay: Layout, title: str, sub: str = "",
           colour: tuple[int, int, int] = theme.WARN) -> None:
    """A message across the lanes (paused, camera stopped, round over)."""
    area = lanes_area(lay)
    u = lay.unit
    box = pygame.Rect(area.x, 0, area.w, px(u, 150) if sub else px(u, 100))
    box.center = area.center
    dim(surf, box, 215)
    pygame.draw.rect(surf, colour, box, 4)
    text(surf, title, px(u, 54), colour, (box.centerx, box.y + px(u, 16)), "midtop", bold=True,
         max_w=box.w - 30)
    if sub:
        text(surf, sub, px(u, 30), theme.TEXT, (box.centerx, box.bottom - px(u, 18)), "midbottom",
             max_w=box.w - 30)


def choices(surf: pygame.Surface, lay: Layout, title: str, why: Sequence[str],
            keys: Sequence[tuple[str, str]], footer: str = "") -> None:
    """A box over the lanes: what happened, why (wrapped), then each key with what it does, in words."""
    from gesture_gym.ui.panels import wrap

    area = lanes_area(lay)
    u = lay.unit
    size, small, gap = px(u, 30), px(u, 28), px(u, 6)
    line = theme.font(size).get_linesize()
    inner_w = area.w - px(u, 40) - px(u, 48)
    key_w = max(theme.font(size, bold=True).size(k)[0] for k, _ in keys) + px(u, 28)
    said = [part for s in why for part in wrap(s, size, inner_w)]
    words = [wrap(w, size, inner_w - key_w - px(u, 16)) for _, w in keys]
    notes = wrap(footer, small, inner_w) if footer else []
    height = (px(u, 60) + len(said) * (line + gap) + px(u, 18) + sum(len(w) * (line + gap) + px(u, 16)
              for w in words) + len(notes) * (theme.font(small).get_linesize() + gap))
    dim(surf, area, 170)
    box = pygame.Rect(0, 0, area.w - px(u, 40), min(area.h - px(u, 20), height + px(u, 36)))
    box.center = area.center
    pygame.draw.rect(surf, theme.BG, box, border_radius=px(u, 16))
    pygame.draw.rect(surf, theme.WARN, box, 4, border_radius=px(u, 16))
    x, y = box.x + px(u, 24), box.y + px(u, 18)
    y = text(surf, title, px(u, 46), theme.WARN, (x, y), bold=True, max_w=inner_w).bottom + gap
    for part in said:
        y = text(surf, part, size, theme.TEXT, (x, y)).bottom + gap
    y += px(u, 18)
    for (key, _), parts in zip(keys, words, strict=True):
        row = chip(surf, key, theme.WARN, (x, y), size)
        ty = y + max(0, (row.h - line) // 2)
        for part in parts:
            ty = text(surf, part, size, theme.TEXT, (x + key_w + px(u, 16), ty)).bottom + gap
        y = max(ty, row.bottom) + px(u, 16)
    for part in notes:
        y = text(surf, part, small, theme.MUTED, (x, y)).bottom + gap


def progress(surf: pygame.Surface, lay: Layout, title: str, sub: str, frac: float) -> None:
    banner(surf, lay, title, sub, theme.AGENT)
    area = lanes_area(lay)
    u = lay.unit
    bar = pygame.Rect(0, 0, area.w * 2 // 3, px(u, 22))
    bar.midtop = (area.centerx, area.centery + px(u, 90))
    pygame.draw.rect(surf, theme.PANEL, bar, border_radius=8)
    fill = bar.copy()
    fill.w = round(bar.w * max(0.0, min(1.0, frac)))
    pygame.draw.rect(surf, theme.AGENT, fill, border_radius=8)


def _panel(surf: pygame.Surface, u: float) -> pygame.Rect:
    dim(surf, alpha=200)
    w, h = surf.get_size()
    box = pygame.Rect(0, 0, min(w - px(u, 40), px(u, 1100)), h - px(u, 70))
    box.center = (w // 2, h // 2)
    pygame.draw.rect(surf, theme.BG, box, border_radius=px(u, 16))
    pygame.draw.rect(surf, theme.PANEL, box, 3, border_radius=px(u, 16))
    return box


def _table(surf: pygame.Surface, box: pygame.Rect, y: int, u: float, columns: Sequence[str],
           rows: Sequence[tuple[tuple[int, int, int], Sequence[str], bool]], size: int) -> int:
    """Rows of cells under column titles; the first column left-aligned, the rest right-aligned."""
    x0, x1 = box.x + px(u, 40), box.right - px(u, 40)
    first_w = (x1 - x0) * 0.34
    rest = (x1 - x0 - first_w) / max(1, len(columns) - 1)
    xs = [x0] + [x0 + first_w + rest * (i + 1) for i in range(len(columns) - 1)]
    for i, c in enumerate(columns):
        text(surf, c, px(u, 28), theme.MUTED, (xs[i], y), "topleft" if i == 0 else "topright",
             max_w=int(first_w if i == 0 else rest) - 8)
    y += px(u, 34)
    for colour, cells, strong in rows:
        line_h = size + px(u, 12)
        if strong:
            pygame.draw.rect(surf, theme.PANEL, (x0 - 10, y - 4, x1 - x0 + 20, line_h), border_radius=8)
        for i, cell in enumerate(cells):
            c = colour if i == 0 else theme.TEXT
            text(surf, cell, size, c, (xs[i], y), "topleft" if i == 0 else "topright", bold=i == 0,
                 max_w=int(first_w if i == 0 else rest) - 8)
        y += line_h
    return y


def results(surf: pygame.Surface, v: ResultsView) -> pygame.Rect:
    """The results panel; returns the room left in it, under the name field and over the footer (for
    the round's pictures, which must not cover what is written)."""
    u = unit(surf.get_size())
    box = _panel(surf, u)
    y = box.y + px(u, 24)
    text(surf, "RESULTS", px(u, 30), theme.MUTED, (box.centerx, y), "midtop", bold=True)
    y += px(u, 40)
    r = text(surf, v.headline, px(u, 58), v.winner_colour, (box.centerx, y), "midtop", bold=True,
             max_w=box.w - px(u, 40))
    y = r.bottom + px(u, 24)
    y = _table(surf, box, y, u, v.columns, [(row.colour, [row.name, *row.cells], False)
                                              for row in v.rows], px(u, 40 if len(v.rows) <= 4 else 30))
    y += px(u, 8)
    for line in v.lines:
        text(surf, line, px(u, 28), theme.MUTED, (box.centerx, y), "midtop", max_w=box.w - px(u, 40))
        y += px(u, 32)
    if v.prompt:
        y += px(u, 10)
        field_rect = pygame.Rect(0, 0, box.w * 2 // 3, px(u, 58))
        field_rect.midtop = (box.centerx, y + px(u, 34))
        text(surf, v.prompt, px(u, 30), theme.TEXT, (box.centerx, y), "midtop", bold=True)
        pygame.draw.rect(surf, theme.PANEL, field_rect, border_radius=8)
        pygame.draw.rect(surf, theme.WARN, field_rect, 3, border_radius=8)
        text(surf, v.typed + "_", px(u, 40), theme.WARN, (field_rect.x + 16, field_rect.centery),
             "midleft", bold=True, max_w=field_rect.w - 30)
        y = field_rect.bottom
    foot = text(surf, v.footer, px(u, 28), theme.MUTED, (box.centerx, box.bottom - px(u, 20)), "midbottom",
                max_w=box.w - 30)
    top = y + px(u, 8)
    return pygame.Rect(box.x + px(u, 20), top, box.w - px(u, 40), max(0, foot.top - px(u, 6) - top))


def scoreboard(surf: pygame.Surface, v: BoardView) -> pygame.Rect:
    u = unit(surf.get_size())
    box = _panel(surf, u)
    y = box.y + px(u, 24)
    r = text(surf, v.title, px(u, 48), theme.WARN, (box.centerx, y), "midtop", bold=True,
             max_w=box.w - 40)
    y = r.bottom + px(u, 16)
    if not v.rows:
        text(surf, "No scores yet: play a round!", px(u, 36), theme.MUTED, (box.centerx, y + px(u, 60)),
             "midtop")
    rows = [(theme.HUMAN if i in v.highlight else theme.TEXT, cells, i in v.highlight)
            for i, cells in enumerate(v.rows)]
    size = px(u, 28 if v.ratings and len(rows) > 7 else 32)  # room for the ratings under ten rows
    y = _table(surf, box, y, u, v.columns, rows, size)
    for i, line in enumerate(reversed(v.ratings)):
        text(surf, line, px(u, 28), theme.TEXT if i else theme.HUMAN,
             (box.centerx, box.bottom - px(u, 92 + 32 * i)), "midbottom", max_w=box.w - 30)
    if v.note:
        text(surf, v.note, px(u, 28), theme.MUTED, (box.centerx, box.bottom - px(u, 56)), "midbottom",
             max_w=box.w - 30)
    text(surf, v.footer, px(u, 28), theme.MUTED, (box.centerx, box.bottom - px(u, 20)), "midbottom",
         max_w=box.w - 30)
    return box


def help_screen(surf: pygame.Surface, lines: str = "") -> pygame.Rect:
    u = unit(surf.get_size())
    box = _panel(surf, u)
    y = box.y + px(u, 24)
    text(surf, "KEYS", px(u, 48), theme.WARN, (box.centerx, y), "midtop", bold=True)
    y += px(u, 64)
    room = (box.bottom - px(u, 56) - y) // len(HELP_KEYS)  # every key over the footer line
    size = max(px(u, 28), min(px(u, 30), room - px(u, 4)))
    for key, what in HELP_KEYS:
        text(surf, key, size, theme.TEXT, (box.x + px(u, 300), y), "topright", bold=True)
        text(surf, what, size, theme.MUTED, (box.x + px(u, 330), y), max_w=box.right - box.x - px(u, 350))
        y += size + px(u, 4)
    if lines:
        text(surf, lines, px(u, 28), theme.MUTED, (box.centerx, box.bottom - px(u, 20)), "midbottom",
             max_w=box.w - 30)
    return box


def debug(surf: pygame.Surface, lines: Sequence[str]) -> pygame.Rect:
    u = unit(surf.get_size())
    size = px(u, 28)
    w = max(theme.font(size).size(s)[0] for s in lines) + px(u, 24)
    box = pygame.Rect(0, 0, w, len(lines) * (size + 4) + px(u, 16))
    box.topright = (surf.get_width() - px(u, 14), px(u, 160))
    dim(surf, box, 220)
    pygame.draw.rect(surf, theme.AGENT, box, 2)
    y = box.y + px(u, 8)
    for s in lines:
        text(surf, s, size, theme.TEXT, (box.x + px(u, 12), y))
        y += size + 4
    return box


def toast(surf: pygame.Surface, message: str) -> pygame.Rect:
    u = unit(surf.get_size())
    w = surf.get_width()
    # over the top of the env pictures: not on the score panels, the lane names or the top bar
    return chip(surf, message, theme.WARN, (w // 2, px(u, 156)), px(u, 28), "midtop")
