"""Charts drawn with pygame: the learning curve (return per episode and its moving average)."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pygame

from app.ui import theme
from app.ui.panels import text


def learning_curve(returns: Sequence[float], size: tuple[int, int], episodes: int,
                   low: float | None = None, high: float | None = None) -> pygame.Surface:
    """A chart of the return per episode (dots) and its 10-episode moving average (line)."""
    w, h = size
    surf = pygame.Surface(size)
    surf.fill(theme.PANEL)
    label = max(14, h // 16)
    left, bottom, top, right = label * 4, h - label * 2, label, w - label
    pygame.draw.line(surf, theme.MUTED, (left, top), (left, bottom), 2)
    pygame.draw.line(surf, theme.MUTED, (left, bottom), (right, bottom), 2)
    vals = [float(r) for r in returns]
    lo = min([*vals, *([low] if low is not None else [])], default=-1.0)
    hi = max([*vals, *([high] if high is not None else [])], default=1.0)
    if hi - lo < 1e-6:
        hi, lo = hi + 1, lo - 1

    def at(i: float, v: float) -> tuple[int, int]:
        x = left + (right - left) * i / max(1, episodes - 1)
        return round(x), round(bottom - (bottom - top) * (v - lo) / (hi - lo))

    for v in (lo, (lo + hi) / 2, hi):
        y = at(0, v)[1]
        text(surf, f"{v:.0f}", label, theme.MUTED, (left - 8, y), "midright")
        pygame.draw.line(surf, (60, 64, 78), (left + 2, y), (right, y), 1)
    text(surf, f"episode (of {episodes})", label, theme.MUTED, ((left + right) // 2, h - 4), "midbottom")
    for i, v in enumerate(vals):
        pygame.draw.circle(surf, theme.AGENT, at(i, v), max(3, h // 120))
    if len(vals) >= 2:
        avg = [float(np.mean(vals[max(0, i - 9): i + 1])) for i in range(len(vals))]
        pygame.draw.lines(surf, theme.WARN, False, [at(i, v) for i, v in enumerate(avg)], max(3, h // 120))
    return surf
