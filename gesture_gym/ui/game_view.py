"""The game layout: a top bar (mode, env, round, time, inputs), the camera with gauges on the left,
and the players' envs side by side on the right, each with its score panel. Scales with the surface.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
import pygame

from gesture_gym.ui import hands_free, palette, panels, theme
from gesture_gym.ui.layout import Layout, layout
from gesture_gym.ui.panels import chip, px, text

PLAYER2, TEAM = palette.PLAYER2, palette.TEAM  # reddish purple, bluish green
DIM = (0, 0, 0, 170)


@dataclass
class LaneView:
    """One env on screen: whose it is, its picture, the headline number and score rows."""

    title: str
    colour: tuple[int, int, int]
    env_rgb: np.ndarray | pygame.Surface | None
    big: str = ""
    big_label: str = ""
    lines: list[tuple[str, str]] = field(default_factory=list)
    badge: str = ""  # "PLAYING", "FELL", "NEXT", "DONE"
    badge_colour: tuple[int, int, int] = theme.GOOD
    note: str = ""  # shown instead of a picture (e.g. "plays next")


@dataclass
class GaugeView:
    label: str
    colour: tuple[int, int, int]
    value: float
    readout: str
    values: tuple[float, ...] = ()  # an action of several values (LunarLander: main, side), one bar each
    labels: tuple[str, ...] = ()


@dataclass
class GameFrame:
    """Everything the game screen shows at one instant (overlays are drawn by gesture_gym.ui.screens)."""

    mode: str
    env_title: str
    info: str
    round_text: str
    time_text: str
    turn_text: str
    inputs: list[tuple[str, str, tuple[int, int, int]]]  # (player, HAND | KEYS | MOUSE, colour)
    camera: np.ndarray | None
    hands: Sequence[np.ndarray]
    hand_colours: Sequence[tuple[int, int, int]]
    hand_state: str
    camera_note: str
    split: bool  # two players: the picture's left half is P1's, the right half P2's
    gauges: list[GaugeView]
    lanes: list[LaneView]
    hint: str = "H all keys   Space pause   R restart   Tab env   T train   Esc quit"
    tips: list[str] = field(default_factory=list)  # how to play, a line each
    standings: list[tuple[str, str, tuple[int, int, int], str]] = field(default_factory=list)  # league
    league: bool = False  # agents from files race side by side: the league's layout


def draw_game(surf: pygame.Surface, f: GameFrame) -> Layout:
    """Draw `f` over the whole of `surf`; returns the layout used."""
    if f.league:
        from gesture_gym.ui.league_view import draw_league

        return draw_league(surf, f, top_bar)
    size = surf.get_size()
    aspect = f.camera.shape[1] / f.camera.shape[0] if f.camera is not None else 4 / 3
    lay = layout(size, len(f.lanes), len(f.gauges), aspect)
    u = lay.unit
    surf.fill(theme.BG)
    top_bar(surf, lay, f)
    text(surf, f.info, px(u, 24), theme.MUTED, lay.info.midleft, "midleft", max_w=lay.info.w, role="info")
    colours = list(f.hand_colours) or [theme.SKELETON]
    panels.draw_camera(surf, lay.camera, f.camera, f.hands, f.hand_state, colours=colours,
                       note=f.camera_note)
    if f.split and f.camera is not None:
        where = panels.fit((f.camera.shape[1], f.camera.shape[0]), lay.camera)
        pygame.draw.line(surf, theme.TEXT, where.midtop, where.midbottom, 2)
        chip(surf, "P1", theme.HUMAN, (where.x + 8, where.bottom - 8), px(u, 28), "bottomleft")
        chip(surf, "P2", PLAYER2, (where.right - 8, where.bottom - 8), px(u, 28), "bottomright")
    for rect, g in zip(lay.gauges, f.gauges, strict=False):
        if g.values:
            hands_free.draw_gauges(surf, rect, g.values, g.labels, g.label, g.colour, g.readout, u)
        else:
            panels.draw_gauge(surf, rect, g.value, g.label, g.colour, g.readout, u)
    for (header, env, score), lane in zip(lay.lanes, f.lanes, strict=False):
        _lane(surf, header, env, score, lane, u)
    if lay.tips is not None and f.tips:
        _tips(surf, lay.tips, f.tips, u)
    pygame.draw.rect(surf, theme.PANEL, lay.hint)
    text(surf, f.hint, px(u, 28), theme.MUTED, lay.hint.center, "center", max_w=lay.hint.w - 20)
    return lay


def top_bar(surf: pygame.Surface, lay: Layout, f: GameFrame) -> None:
    u, top = lay.unit, lay.top
    pygame.draw.rect(surf, theme.PANEL, top)
    pad = px(u, 12)
    mode = chip(surf, f.mode.upper(), theme.WARN, (pad, top.centery), px(u, 34), "midleft")
    centre_w = round(top.w * 0.34)
    env_w = top.w // 2 - centre_w // 2 - mode.right - 2 * pad
    text(surf, f.env_title, px(u, 34), theme.TEXT, (mode.right + pad, top.centery), "midleft",
         bold=True, max_w=env_w)
    centre = f"{f.round_text}    {f.time_text}"
    text(surf, centre, px(u, 40), theme.TEXT, (top.centerx, top.centery - px(u, 8)), "center",
         bold=True, max_w=centre_w)
    text(surf, f.turn_text, px(u, 28), theme.WARN, (top.centerx, top.bottom + px(u, 2)), "midbottom",
         max_w=centre_w)
    x = top.right - pad
    for player, source, colour in reversed(f.inputs):
        box = chip(surf, source, colour, (x, top.centery), px(u, 30), "midright")
        x = box.left - px(u, 6)
        label = text(surf, player, px(u, 28), theme.MUTED, (x, top.centery), "midright")
        x = label.left - pad


def _tips(surf: pygame.Surface, rect: pygame.Rect, lines: list[str], u: float) -> None:
    pygame.draw.rect(surf, theme.PANEL, rect, border_radius=px(u, 10))
    inner = rect.inflate(-px(u, 24), -px(u, 16))
    y = inner.y
    if inner.h >= px(u, 34) + len(lines) * (px(u, 30) + px(u, 6)):  # room for a title too
        text(surf, "HOW TO PLAY", px(u, 28), theme.MUTED, inner.topleft, bold=True)
        y += px(u, 32)
    # wrapped at the panel's width, not shrunk onto one line; a size down (to the type floor) if it
    # would not all fit, so the last instruction is not cut off
    for size in (px(u, 30), px(u, 28)):
        wrapped = [panels.wrap(line, size, inner.w) for line in lines]
        if y + sum(len(w) * (size + px(u, 2)) + px(u, 4) for w in wrapped) <= inner.bottom + px(u, 4):
            break
    for parts in wrapped:
        for part in parts:
            if y + size > inner.bottom:
                return
            text(surf, part, size, theme.TEXT, (inner.x, y), max_w=inner.w)
            y += size + px(u, 2)
        y += px(u, 4)


def _lane(surf: pygame.Surface, header: pygame.Rect, env: pygame.Rect, score: pygame.Rect,
          lane: LaneView, u: float) -> None:
    pygame.draw.rect(surf, lane.colour, header, border_top_left_radius=px(u, 10),
                     border_top_right_radius=px(u, 10))
    text(surf, lane.title, px(u, 34), (15, 15, 15), (header.x + px(u, 12), header.centery), "midleft",
         bold=True, max_w=header.w * 3 // 5)
    if lane.badge:
        chip(surf, lane.badge, lane.badge_colour, (header.right - px(u, 8), header.centery), px(u, 28),
             "midright", dark_text=panels.readable_on(lane.badge_colour) != theme.TEXT)
    pygame.draw.rect(surf, theme.PANEL, env)
    if lane.env_rgb is not None:
        panels.draw_image(surf, env, lane.env_rgb)
    elif lane.note:
        text(surf, lane.note, px(u, 30), theme.MUTED, env.center, "center", max_w=env.w - 20)
    pygame.draw.rect(surf, lane.colour, env, 3)
    pygame.draw.rect(surf, theme.PANEL, score, border_radius=px(u, 10))
    inner = score.inflate(-px(u, 24), -px(u, 14))
    big = text(surf, lane.big, px(u, 64), lane.colour, inner.topleft, bold=True, max_w=inner.w // 2)
    y = big.bottom
    for part in panels.wrap(lane.big_label, px(u, 28), inner.w // 2)[:2]:  # under the number, two lines
        y = text(surf, part, px(u, 28), theme.MUTED, (inner.x, y), max_w=inner.w // 2).bottom
    y = inner.y
    row = px(u, 30)
    for label, value in lane.lines:
        x = inner.centerx + px(u, 6)  # the figure whole; its label cut before it if both do not fit
        said = text(surf, value, row, theme.TEXT, (inner.right, y), "topright", bold=True, max_w=inner.w // 2)
        text(surf, label, row - px(u, 2), theme.MUTED, (x, y + px(u, 1)),
             max_w=max(px(u, 24), said.left - x - px(u, 10)))
        y += row + px(u, 8)
