"""The V key's overlay: the agent's value map with a dot for each lane's pendulum now, and what
the agent would do there ("what the agent would do" for the human's lane too)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pygame

from gesture_gym.ui import theme
from gesture_gym.ui.panels import text
from gesture_gym.ui.round_plots import VALUE_STOPS, colour_of, heat, ramp


@dataclass(frozen=True)
class ValueDot:
    """One lane's state now and the agent's reading of it."""

    player: str
    label: str  # "YOU", "AGENT"
    theta: float  # from upright, radians
    speed: float  # rad/s
    value: float  # the critic's V(s)
    torque: float  # the policy's mu(s), N·m


@dataclass(frozen=True)
class ValueOverlayView:
    theta: np.ndarray
    speed: np.ndarray
    value: np.ndarray  # (len(speed), len(theta))
    dots: tuple[ValueDot, ...]


def draw_value_overlay(surf: pygame.Surface, rect: pygame.Rect, view: ValueOverlayView,
                       size: int = 24) -> None:
    """The value map in `rect` with each lane's dot and a line of what the agent would do."""
    pygame.draw.rect(surf, theme.PANEL, rect, border_radius=10)
    text(surf, "V: the agent's value map", size, theme.TEXT, (rect.x + 12, rect.y + 8), bold=True,
         max_w=rect.w - 24)  # angle across, speed up: the dots say where each lane is
    rows = len(view.dots)
    line_h = size + 6
    plot = pygame.Rect(rect.x + 12, rect.y + size + 18, rect.w - 24,
                       rect.h - size - 30 - rows * line_h)
    lo, hi = float(np.min(view.value)), float(np.max(view.value))
    heat(surf, plot, ramp((view.value - lo) / max(hi - lo, 1e-9), VALUE_STOPS))
    x_up = plot.x + plot.w / 2
    pygame.draw.line(surf, theme.MUTED, (x_up, plot.y), (x_up, plot.bottom), 1)
    th, sp = view.theta, view.speed
    y = plot.bottom + 6
    for dot in view.dots:
        px = plot.x + (dot.theta - th[0]) / (th[-1] - th[0]) * plot.w
        py = plot.bottom - (np.clip(dot.speed, sp[0], sp[-1]) - sp[0]) / (sp[-1] - sp[0]) * plot.h
        pygame.draw.circle(surf, (10, 10, 10), (px, py), 11)
        pygame.draw.circle(surf, colour_of(dot.player), (px, py), 8)
        text(surf, f"{dot.label}: push {dot.torque:+.1f} N·m, value {dot.value:.0f}",
             size, colour_of(dot.player), (rect.x + 12, y), max_w=rect.w - 24)
        y += line_h
