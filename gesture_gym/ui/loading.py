"""The loading screen, drawn from the first second: what the game is loading, each step ticked off,
and a bar of how far it has got (a pure function of its view)."""

from __future__ import annotations

from dataclasses import dataclass

import pygame

from gesture_gym.ui import theme
from gesture_gym.ui.layout import unit
from gesture_gym.ui.panels import px, text


@dataclass(frozen=True)
class LoadingView:
    """The steps (label, seconds it took or None while it runs or waits) and which one runs now."""

    title: str
    steps: tuple[tuple[str, float | None], ...]
    current: int  # the index of the step under way (len(steps): all done)
    note: str = ""


def draw_loading(surf: pygame.Surface, view: LoadingView) -> None:
    surf.fill(theme.BG)
    w, h = surf.get_size()
    u = unit((w, h))
    text(surf, view.title, px(u, 54), theme.TEXT, (w // 2, h // 6), "midtop", bold=True, max_w=w - 40)
    y = h // 6 + px(u, 100)
    for i, (label, seconds) in enumerate(view.steps):
        if i < view.current:
            mark, colour = f"done  {seconds:.1f} s" if seconds is not None else "done", theme.GOOD
        elif i == view.current:
            mark, colour = "loading...", theme.WARN
        else:
            mark, colour = "", theme.MUTED
        text(surf, label, px(u, 30), colour, (w // 2 - px(u, 20), y), "topright", max_w=w // 2 - 40)
        text(surf, mark, px(u, 30), colour, (w // 2 + px(u, 20), y), "topleft")
        y += px(u, 44)
    bar = pygame.Rect(0, 0, w * 2 // 3, px(u, 22))
    bar.midtop = (w // 2, y + px(u, 20))
    pygame.draw.rect(surf, theme.PANEL, bar)
    done = view.current / max(1, len(view.steps))
    pygame.draw.rect(surf, theme.AGENT, (bar.x, bar.y, round(bar.w * done), bar.h))
    pygame.draw.rect(surf, theme.MUTED, bar, 2)
    if view.note:
        text(surf, view.note, px(u, 28), theme.MUTED, (w // 2, bar.bottom + px(u, 30)), "midtop",
             max_w=w - 40)
