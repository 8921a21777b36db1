"""The league screen: up to six agents (and the hands) racing from one start, in a grid of lanes with
live standings beside them. Readable at 1280x720 with seven lanes. Drawn from a GameFrame."""

from __future__ import annotations

from dataclasses import replace

import pygame

from gesture_gym.ui import palette, panels, theme
from gesture_gym.ui.layout import Layout, layout
from gesture_gym.ui.panels import chip, px, text

LEAGUE_COLOURS = palette.LEAGUE_COLOURS
HINT = "H all keys   Space pause   R restart the round   Esc quit"


def grid(n: int) -> tuple[int, int]:
    """(columns, rows) for n lanes: one row up to three, then two rows."""
    if n <= 3:
        return max(1, n), 1
    return (n + 1) // 2, 2


def lane_rects(right: pygame.Rect, n: int, pad: int) -> list[pygame.Rect]:
    """Where each of n lanes goes in the `right` area, row by row."""
    cols, rows = grid(n)
    lane_w = (right.w - (cols - 1) * pad) // cols
    lane_h = (right.h - (rows - 1) * pad) // rows
    return [pygame.Rect(right.x + c * (lane_w + pad), right.y + r * (lane_h + pad), lane_w, lane_h)
            for r, c in (divmod(i, cols) for i in range(n))]


def draw_league(surf: pygame.Surface, f, top_bar) -> Layout:
    """The league layout of GameFrame `f` over the whole of `surf` (`top_bar` draws the top bar);
    returns the layout drawn: its camera and its grid of lanes, where the banners go."""
    w, h = surf.get_size()
    lay = layout((w, h), 1, len(f.gauges), 4 / 3)
    u = lay.unit
    pad = px(u, 10)
    surf.fill(theme.BG)
    top_bar(surf, lay, f)
    text(surf, f.info, px(u, 24), theme.MUTED, lay.info.midleft, "midleft", max_w=lay.info.w, role="info")
    body = pygame.Rect(pad, lay.info.bottom + pad // 2, w - 2 * pad, lay.hint.top - lay.info.bottom - pad)
    left_w = round(w * 0.22)
    y = body.y
    cam = lay.camera
    if f.gauges:  # hands race too: their camera and gauges first
        cam = pygame.Rect(body.x, y, left_w, round(left_w * 0.75))
        panels.draw_camera(surf, cam, f.camera, f.hands, f.hand_state, colours=list(f.hand_colours),
                           note=f.camera_note)
        y = cam.bottom + pad
        for g in f.gauges:
            rect = pygame.Rect(body.x, y, left_w, px(u, 80))
            panels.draw_gauge(surf, rect, g.value, g.label, g.colour, g.readout, u)
            y = rect.bottom + pad
    _standings(surf, pygame.Rect(body.x, y, left_w, body.bottom - y), f.standings, u)
    right = pygame.Rect(body.x + left_w + pad, body.y, body.w - left_w - pad, body.h)
    rects = lane_rects(right, len(f.lanes), pad)
    for rect, lane in zip(rects, f.lanes, strict=True):
        _lane(surf, rect, lane, u)
    pygame.draw.rect(surf, theme.PANEL, lay.hint)
    text(surf, HINT, px(u, 28), theme.MUTED, lay.hint.center, "center", max_w=lay.hint.w - 20)
    return replace(lay, camera=cam, lanes=tuple(_parts(r, u) for r in rects))


def _standings(surf: pygame.Surface, rect: pygame.Rect, rows, u: float) -> None:
    if rect.h < px(u, 60):
        return
    pygame.draw.rect(surf, theme.PANEL, rect, border_radius=px(u, 10))
    inner = rect.inflate(-px(u, 20), -px(u, 16))
    text(surf, "STANDINGS NOW", px(u, 28), theme.MUTED, inner.topleft, bold=True)
    y = inner.y + px(u, 30)
    size = px(u, 28)
    for rank, name, colour, value in rows:
        if y + size > inner.bottom:
            break
        text(surf, f"{rank}.", size, theme.MUTED, (inner.x, y))
        room = inner.w - px(u, 40) - theme.font(size, True).size(value)[0]
        text(surf, name, size, colour, (inner.x + px(u, 30), y), bold=True, max_w=room)
        text(surf, value, size, theme.TEXT, (inner.right, y), "topright", bold=True)
        y += size + px(u, 6)


def _parts(rect: pygame.Rect, u: float) -> tuple[pygame.Rect, pygame.Rect, pygame.Rect]:
    """A lane's header, env picture and footer."""
    header = pygame.Rect(rect.x, rect.y, rect.w, px(u, 40))
    footer = pygame.Rect(rect.x, rect.bottom - px(u, 56), rect.w, px(u, 56))
    env = pygame.Rect(rect.x, header.bottom, rect.w, footer.top - header.bottom - px(u, 4))
    return header, env, footer


def _lane(surf: pygame.Surface, rect: pygame.Rect, lane, u: float) -> None:
    header, env, footer = _parts(rect, u)
    pygame.draw.rect(surf, lane.colour, header, border_top_left_radius=px(u, 10),
                     border_top_right_radius=px(u, 10))
    badge = chip(surf, lane.badge, lane.badge_colour, (header.right - px(u, 6), header.centery), px(u, 28),
                 "midright", dark_text=False) if lane.badge else None
    room = (badge.left if badge else header.right) - header.x - px(u, 16)
    text(surf, lane.title, px(u, 30), (15, 15, 15), (header.x + px(u, 10), header.centery), "midleft",
         bold=True, max_w=room)
    pygame.draw.rect(surf, theme.PANEL, env)
    if lane.env_rgb is not None:
        panels.draw_image(surf, env, lane.env_rgb)
    pygame.draw.rect(surf, lane.colour, env, 3)
    pygame.draw.rect(surf, theme.PANEL, footer, border_bottom_left_radius=px(u, 10),
                     border_bottom_right_radius=px(u, 10))
    inner = footer.inflate(-px(u, 16), -px(u, 8))
    big = text(surf, lane.big, px(u, 44), lane.colour, inner.midleft, "midleft", bold=True,
               max_w=inner.w // 2)
    text(surf, lane.note or lane.big_label, px(u, 28), theme.MUTED, (big.right + px(u, 10), inner.centery),
         "midleft", max_w=inner.right - big.right - px(u, 10))
