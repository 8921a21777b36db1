"""Charts drawn with pygame: the learning curve (return per episode and its moving average)."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pygame

from gesture_gym.ui import theme

RAW = (110, 150, 200)  # each episode's return
AVG = (255, 160, 40)  # the moving average


def moving_average(values: Sequence[float], n: int = 10) -> list[float]:
    """The mean of each value and the n - 1 before it (fewer at the start)."""
    vals = [float(v) for v in values]
    return [float(np.mean(vals[max(0, i - n + 1): i + 1])) for i in range(len(vals))]


def nice_step(span: float, ticks: int = 5) -> float:
    raw = max(span, 1e-9) / ticks
    mag = 10 ** np.floor(np.log10(raw))
    for m in (1, 2, 2.5, 5, 10):
        if m * mag >= raw:
            return float(m * mag)
    return float(10 * mag)


def draw_curve(
    surface: pygame.Surface, rect: pygame.Rect, returns: Sequence[float],
    moving: Sequence[float], total: int | None = None, label_size: int = 30,
    target: float | None = None, bounds: tuple[float | None, float | None] = (None, None),
) -> None:
    """Episode returns (thin) and their moving average (thick) in `rect`, with labelled axes.

    `target` draws a line at that return; `bounds` (low, high) keep the axis at least that wide."""
    pygame.draw.rect(surface, theme.PANEL, rect, border_radius=8)
    f = theme.font(label_size)
    n = len(returns)
    x_max = max(total or 0, n, 2)
    extra = [v for v in (target, *bounds) if v is not None]
    lo = min([*returns, *extra], default=-1.0)
    hi = max([*returns, *extra], default=0.0)
    if hi - lo < 1e-6:
        lo, hi = lo - 1, hi + 1
    pad = 0.06 * (hi - lo)
    lo, hi = lo - pad, hi + pad
    left = rect.x + f.size("-00000")[0] + 16
    bottom = rect.bottom - 2 * f.get_height() - 20
    top = rect.y + f.get_height() + 14
    plot = pygame.Rect(left, top, rect.right - left - 24, bottom - top)

    def px(i: float) -> float:
        return plot.x + (i - 1) / max(x_max - 1, 1) * plot.w

    def py(v: float) -> float:
        return plot.bottom - (v - lo) / (hi - lo) * plot.h

    step = nice_step(hi - lo)
    v = np.ceil(lo / step) * step
    while v <= hi:
        y = py(v)
        pygame.draw.line(surface, theme.GRID, (plot.x, y), (plot.right, y), 1)
        t = f.render(f"{round(float(v), 6) + 0.0:g}", True, theme.MUTED)  # never "-0"
        surface.blit(t, (plot.x - t.get_width() - 10, y - t.get_height() / 2))
        v += step
    xstep = max(1, int(nice_step(x_max - 1)))
    for e in range(0, x_max + 1, xstep):
        if e < 1:
            continue
        x = px(e)
        pygame.draw.line(surface, theme.GRID, (x, plot.y), (x, plot.bottom), 1)
        t = f.render(str(e), True, theme.MUTED)
        surface.blit(t, (x - t.get_width() / 2, plot.bottom + 8))
    cap = f.render("episode", True, theme.MUTED)
    surface.blit(cap, (plot.centerx - cap.get_width() / 2, rect.bottom - cap.get_height() - 8))
    surface.blit(f.render("return", True, theme.MUTED), (rect.x + 12, rect.y + 8))
    if target is not None:
        y = py(target)
        pygame.draw.line(surface, theme.GOOD, (plot.x, y), (plot.right, y), 2)
        t = f.render(f"{target:g}", True, theme.GOOD)
        surface.blit(t, (plot.right - t.get_width() - 6, y - t.get_height() - 2))
    if n >= 2:
        pts = [(px(i + 1), py(r)) for i, r in enumerate(returns)]
        pygame.draw.lines(surface, RAW, False, pts, 2)
        avg = [(px(i + 1), py(r)) for i, r in enumerate(moving)]
        pygame.draw.lines(surface, AVG, False, avg, 6)
    elif n == 1:
        pygame.draw.circle(surface, AVG, (px(1), py(returns[0])), 6)


def learning_curve(returns: Sequence[float], size: tuple[int, int], episodes: int,
                   low: float | None = None, high: float | None = None,
                   target: float | None = None, label_size: int | None = None) -> pygame.Surface:
    """The learning curve as a picture of `size`: returns, their 10-episode average, `episodes` wide,
    and the competence target as a line if given.

    `low` and `high` widen the return axis to the env's range (a curve starts inside it)."""
    surf = pygame.Surface(size)
    surf.fill(theme.BG)
    vals = [float(r) for r in returns]
    draw_curve(surf, surf.get_rect(), vals, moving_average(vals), episodes,
               label_size=label_size or max(20, size[1] // 14), target=target, bounds=(low, high))
    return surf
