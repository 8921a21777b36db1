"""Where the game's panels go for a window size: a top bar, the camera and gauges, the lanes."""

from __future__ import annotations

from dataclasses import dataclass

import pygame

from gesture_gym.ui.panels import px, unit

__all__ = ["Layout", "layout", "unit"]


@dataclass(frozen=True)
class Layout:
    """Where each panel goes for a surface size and a number of lanes and gauges."""

    top: pygame.Rect
    info: pygame.Rect
    camera: pygame.Rect
    gauges: tuple[pygame.Rect, ...]
    hint: pygame.Rect
    lanes: tuple[tuple[pygame.Rect, pygame.Rect, pygame.Rect], ...]  # (header, env, score) each
    unit: float
    tips: pygame.Rect | None = None  # under the gauges, when there is room


def layout(size: tuple[int, int], lanes: int, gauges: int, aspect: float = 4 / 3) -> Layout:
    """The panels' rectangles; `aspect` is the camera picture's width / height."""
    w, h = size
    u = unit(size)
    pad = px(u, 10)
    top = pygame.Rect(0, 0, w, px(u, 62))
    info = pygame.Rect(pad, top.bottom, w - 2 * pad, px(u, 34))
    body_y = info.bottom + pad // 2
    hint_h = px(u, 30)
    left_w = round(w * 0.31)
    shape = left_w * min(0.75, 1.0 / aspect)  # a landscape camera needs less height than 4:3
    cam_h = min(round(shape), h - body_y - hint_h - gauges * px(u, 96) - 3 * pad)
    camera = pygame.Rect(pad, body_y, left_w - pad, max(px(u, 80), cam_h))
    gauge_h = px(u, 88)
    g_rects = []
    y = camera.bottom + pad
    for _ in range(gauges):
        g_rects.append(pygame.Rect(pad, y, left_w - pad, gauge_h))
        y += gauge_h + pad
    hint = pygame.Rect(0, h - hint_h, w, hint_h)
    tips = pygame.Rect(pad, y, left_w - pad, hint.top - pad - y)
    tips = tips if tips.h >= px(u, 70) else None
    right = pygame.Rect(left_w + pad, body_y, w - left_w - 2 * pad, hint.top - body_y - pad // 2)
    n = max(1, lanes)
    lane_w = (right.w - (n - 1) * pad) // n
    header_h = px(u, 46)
    score_h = px(u, 116)
    out = []
    for i in range(n):
        x = right.x + i * (lane_w + pad)
        header = pygame.Rect(x, right.y, lane_w, header_h)
        env = pygame.Rect(x, header.bottom, lane_w, right.h - header_h - score_h - pad)
        score = pygame.Rect(x, env.bottom + pad, lane_w, score_h)
        out.append((header, env, score))
    return Layout(top, info, camera, tuple(g_rects), hint, tuple(out), u, tips)
