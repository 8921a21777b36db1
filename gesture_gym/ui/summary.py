"""The one-page summary picture of a replay (`gesture-gym demo`): frames, the hand's torque, the score.

Drawing is a pure function of `SummaryView`; `save_summary` writes it as a PNG, atomically.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pygame

from gesture_gym.atomic import atomic_path, check_image
from gesture_gym.ui import theme
from gesture_gym.ui.panels import draw_image, draw_lines, text

SIZE = (1600, 1000)
GRID = (58, 66, 80)


@dataclass(frozen=True)
class Series:
    """One line of a plot: times, values, its name and colour."""

    t: Sequence[float]
    v: Sequence[float]
    name: str
    colour: tuple[int, int, int]


@dataclass(frozen=True)
class SummaryView:
    title: str
    subtitle: str
    frames: Sequence[np.ndarray]  # RGB pictures from the replay video, in time order
    frame_times: Sequence[float]
    plots: Sequence[tuple[str, tuple[float, float], Sequence[Series]]]  # (label, (lo, hi), lines)
    figures: Sequence[tuple[str, str]]  # (name, value) lines
    footer: Sequence[str] = field(default_factory=tuple)


def draw_plot(surf: pygame.Surface, rect: pygame.Rect, label: str, limits: tuple[float, float],
              lines: Sequence[Series], t_max: float) -> None:
    """Lines over time in `rect`, with a zero line, its limits and a legend."""
    pygame.draw.rect(surf, theme.PANEL, rect, border_radius=8)
    text(surf, label, 26, theme.MUTED, (rect.x + 12, rect.y + 8))
    plot = pygame.Rect(rect.x + 70, rect.y + 44, rect.w - 90, rect.h - 84)
    lo, hi = limits

    def xy(t: float, v: float) -> tuple[float, float]:
        v = min(max(v, lo), hi)
        return plot.x + t / max(t_max, 1e-9) * plot.w, plot.bottom - (v - lo) / (hi - lo) * plot.h

    for v in (lo, 0.0, hi):
        y = xy(0.0, v)[1]
        pygame.draw.line(surf, GRID, (plot.x, y), (plot.right, y), 1)
        text(surf, f"{v:g}", 22, theme.MUTED, (plot.x - 8, y), anchor="midright")
    for s in range(int(t_max) + 1):
        if s % 5 == 0:
            x = xy(float(s), lo)[0]
            text(surf, f"{s} s", 22, theme.MUTED, (x, plot.bottom + 6), anchor="midtop")
    legend_x = rect.right - 16
    for line in reversed(lines):
        if len(line.t) >= 2:
            pygame.draw.lines(surf, line.colour, False, [xy(t, v) for t, v in zip(line.t, line.v,
                                                                                   strict=True)], 3)
        r = text(surf, line.name, 24, line.colour, (legend_x, rect.y + 10), anchor="topright")
        legend_x = r.x - 24


def draw_summary(surf: pygame.Surface, view: SummaryView) -> None:
    surf.fill(theme.BG)
    w, h = surf.get_size()
    text(surf, view.title, 44, theme.TEXT, (32, 22), bold=True, max_w=w - 64)
    text(surf, view.subtitle, 26, theme.MUTED, (32, 78), max_w=w - 64)
    n = max(len(view.frames), 1)
    gap, top, strip_h = 16, 118, 300
    cell_w = (w - 64 - gap * (n - 1)) // n
    for i, (rgb, t) in enumerate(zip(view.frames, view.frame_times, strict=True)):
        cell = pygame.Rect(32 + i * (cell_w + gap), top, cell_w, strip_h)
        pygame.draw.rect(surf, theme.PANEL, cell, border_radius=8)
        shown = draw_image(surf, cell.inflate(-8, -36).move(0, -12), rgb)
        text(surf, f"t = {t:.1f} s", 24, theme.TEXT, (cell.centerx, shown.bottom + 6), anchor="midtop")
    t_max = max((max(s.t, default=0.0) for _, _, lines in view.plots for s in lines), default=1.0)
    plots_top = top + strip_h + 20
    plots_w = int(w * 0.62)
    each_h = (h - plots_top - 80 - gap * (len(view.plots) - 1)) // max(len(view.plots), 1)
    for i, (label, limits, lines) in enumerate(view.plots):
        rect = pygame.Rect(32, plots_top + i * (each_h + gap), plots_w, each_h)
        draw_plot(surf, rect, label, limits, lines, t_max)
    side = pygame.Rect(32 + plots_w + gap, plots_top, w - 64 - plots_w - gap, h - plots_top - 80)
    draw_lines(surf, side, view.figures, 28)
    for i, line in enumerate(view.footer):
        text(surf, line, 22, theme.MUTED, (32, h - 66 + 26 * i), max_w=w - 64)


def save_summary(path: str | Path, view: SummaryView, size: tuple[int, int] = SIZE) -> None:
    """Draw `view` and write it as a PNG at `path`, atomically."""
    pygame.font.init()
    surf = pygame.Surface(size)
    draw_summary(surf, view)
    with atomic_path(path, suffix=".png") as tmp:
        pygame.image.save(surf, str(tmp))
        check_image(tmp, path)
