"""The solo layout: camera with skeleton on the left; env, action gauge and score on the right.

Drawn the same on the live window and on each frame of the replay video; it scales with the surface.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
import pygame

from gesture_gym.ui import hands_free, panels, theme


@dataclass
class SoloFrame:
    """Everything the solo layout shows at one instant."""

    title: str
    camera: np.ndarray | None
    hands: Sequence[np.ndarray]
    state: str
    env_rgb: np.ndarray | pygame.Surface
    value: float
    readout: str
    score: list[tuple[str, str]] = field(default_factory=list)
    input_label: str = "HAND"
    camera_note: str = "no camera picture"
    values: Sequence[float] = ()  # an action of several values (LunarLander: main, side), a bar each
    labels: Sequence[str] = ()
    second_rgb: np.ndarray | None = None  # replay --takeover: the agent's env from S on, beside the hand's
    second_label: str = ""


def draw_solo(surf: pygame.Surface, f: SoloFrame) -> None:
    """Draw `f` over the whole of `surf`."""
    w, h = surf.get_size()
    pad = max(6, w // 120)
    surf.fill(theme.BG)
    cam = pygame.Rect(pad, pad, w // 2 - 2 * pad, h - 2 * pad)
    panels.draw_camera(surf, cam, f.camera, f.hands, f.state, note=f.camera_note)
    right = pygame.Rect(w // 2, pad, w - w // 2 - pad, h - 2 * pad)
    title_px = max(24, h // 18)
    title = theme.font(title_px, bold=True).render(f.title, True, theme.TEXT)
    surf.blit(title, (right.x, right.y))
    gauge_h = max(70, h // 7) if not f.values else max(90, h // 5)
    lines_h = len(f.score) * (max(22, h // 22) + 6) + 20
    env_rect = pygame.Rect(right.x, right.y + title_px + pad,
                           right.w, right.h - title_px - gauge_h - lines_h - 3 * pad)
    pygame.draw.rect(surf, theme.PANEL, env_rect)
    if f.second_rgb is None:
        panels.draw_image(surf, env_rect, f.env_rgb)
    else:
        _two_lanes(surf, env_rect, f, max(18, h // 30))
    gauge = pygame.Rect(right.x, env_rect.bottom + pad, right.w, gauge_h)
    if f.values:
        hands_free.draw_gauges(surf, gauge, f.values, f.labels, f.input_label, theme.HUMAN, f.readout)
    else:
        panels.draw_gauge(surf, gauge, f.value, f.input_label, theme.HUMAN, f.readout)
    lines = pygame.Rect(right.x, gauge.bottom + pad, right.w, lines_h)
    panels.draw_lines(surf, lines, f.score, size=max(22, h // 22))


def _two_lanes(surf: pygame.Surface, rect: pygame.Rect, f: SoloFrame, size: int) -> None:
    """The hand's env and the agent's (from the takeover on) side by side, each under its caption."""
    half = rect.w // 2
    for i, (image, label, colour) in enumerate(((f.env_rgb, "the hand", theme.HUMAN),
                                                (f.second_rgb, f.second_label, theme.AGENT))):
        lane = pygame.Rect(rect.x + i * half, rect.y, half - (4 if i == 0 else 0), rect.h)
        cap = panels.text(surf, label, size, colour, (lane.centerx, lane.y + 2), anchor="midtop",
                          bold=True, max_w=lane.w - 8)
        below = pygame.Rect(lane.x, cap.bottom + 2, lane.w, lane.bottom - cap.bottom - 2)
        panels.draw_image(surf, below, image)
