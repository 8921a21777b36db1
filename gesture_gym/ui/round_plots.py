"""After-round pictures in pygame: each player's trajectory over time, and Pendulum's phase
portrait over the agent's value map and torque map. Drawn as a pure function of plot data (see
gesture_gym.game.trajectory and gesture_gym.agents.value_map), shown on the results screen, saved as PNG."""

from __future__ import annotations

import os
from collections.abc import Sequence
from pathlib import Path
from typing import Any

os.environ.setdefault("PYGAME_HIDE_SUPPORT_PROMPT", "1")

import numpy as np
import pygame

from gesture_gym.atomic import atomic_path, check_image
from gesture_gym.ui import theme
from gesture_gym.ui.panels import px, unit
from gesture_gym.ui.plots import nice_step as _nice_step

GRID = (58, 66, 80)
PLAYER_COLOURS = {"agent": theme.AGENT, "p1": theme.HUMAN, "p2": theme.GOOD}
NAMES = {"agent": "Agent", "p1": "Player 1", "p2": "Player 2"}  # where the data names no one


def name_of(p: dict[str, Any]) -> str:
    """A plotted player's name: the one the data gives (typed, the agent's), else a default."""
    return str(p.get("name") or NAMES.get(p["player"], p["player"]))


def colour_of(player: str) -> tuple[int, int, int]:
    return PLAYER_COLOURS.get(player, theme.WARN)


def _label(s: str, size: int, colour=theme.MUTED) -> pygame.Surface:
    return theme.font(size).render(s, True, colour)


def _segments(xs: Sequence[float], ys: Sequence[float], breaks: Sequence[int] | None = None,
              jump: float | None = None) -> list[list[tuple[float, float]]]:
    """Runs of points to draw as lines: split where the episode changes or y jumps (a wrap)."""
    runs: list[list[tuple[float, float]]] = []
    for k, (x, y) in enumerate(zip(xs, ys, strict=True)):
        new = not runs or (breaks is not None and k and breaks[k] != breaks[k - 1]) or (
            jump is not None and k and abs(y - ys[k - 1]) > jump)
        if new:
            runs.append([])
        runs[-1].append((x, y))
    return runs


def _polylines(surf: pygame.Surface, colour, runs, width: int) -> None:
    for run in runs:
        if len(run) >= 2:
            pygame.draw.lines(surf, colour, False, run, width)
        elif run:
            pygame.draw.circle(surf, colour, run[0], width)


def _axes(surf: pygame.Surface, rect: pygame.Rect, lo: float, hi: float, x_max: float, label: str,
          size: int, x_label: str | None) -> pygame.Rect:
    """A panel with y ticks from lo to hi and x ticks 0..x_max; returns the plotting rect."""
    pygame.draw.rect(surf, theme.PANEL, rect, border_radius=8)
    f = theme.font(size)
    left = rect.x + f.size("-000.0")[0] + 14
    bottom = rect.bottom - (f.get_height() + 12 if x_label else 10)
    plot = pygame.Rect(left, rect.y + f.get_height() + 10, rect.right - left - 18, 0)
    plot.h = max(10, bottom - plot.y)
    surf.blit(_label(label, size, theme.TEXT), (rect.x + 12, rect.y + 6))
    step = _nice_step(hi - lo, 4)
    v = np.ceil(lo / step) * step
    while v <= hi + 1e-9:
        y = plot.bottom - (v - lo) / (hi - lo) * plot.h
        pygame.draw.line(surf, GRID, (plot.x, y), (plot.right, y), 1)
        t = _label(f"{round(float(v), 6) + 0.0:g}", size)
        surf.blit(t, (plot.x - t.get_width() - 8, y - t.get_height() / 2))
        v += step
    xstep = _nice_step(x_max, 6)
    x = 0.0
    while x <= x_max + 1e-9:
        px = plot.x + x / x_max * plot.w
        pygame.draw.line(surf, GRID, (px, plot.y), (px, plot.bottom), 1)
        if x_label:
            t = _label(f"{x:g}", size)
            surf.blit(t, (px - t.get_width() / 2, plot.bottom + 4))
        x += xstep
    return plot


def _legend(surf: pygame.Surface, players: Sequence[dict[str, Any]], pos: tuple[int, int], size: int,
            right: bool = False) -> None:
    """A line in each player's colour and their name, from `pos` (its right end there if `right`)."""
    labels = [(colour_of(p["player"]), _label(name_of(p), size, theme.TEXT)) for p in players]
    x, y = pos
    if right:
        x -= sum(44 + t.get_width() + 30 for _, t in labels) - 30
    for colour, t in labels:
        pygame.draw.line(surf, colour, (x, y + size // 3), (x + 36, y + size // 3), 6)
        surf.blit(t, (x + 44, y - 2))
        x += 44 + t.get_width() + 30


def draw_trajectories(surf: pygame.Surface, rect: pygame.Rect, data: dict[str, Any],
                      size: int = 26) -> None:
    """The round's series, one panel per axis, every player on each (time in seconds on x)."""
    players = data["players"]
    axes = data["axes"]
    x_max = max([p["t"][-1] + (p["t"][1] - p["t"][0] if len(p["t"]) > 1 else 0.0)
                 for p in players if p["t"]] + [1.0])
    top = rect.y
    _legend(surf, players, (rect.x + 12, top), size)
    top += size + 10
    h = (rect.bottom - top) // max(1, len(axes))
    for i, ax in enumerate(axes):
        values = [v for p in players for s in ax["series"] for v in p["series"].get(s, [])]
        lo, hi = (min(values), max(values)) if values else (-1.0, 1.0)
        if ax.get("range"):
            lo, hi = min(lo, ax["range"][0]), max(hi, ax["range"][1])
        if hi - lo < 1e-6:
            lo, hi = lo - 1.0, hi + 1.0
        pad = 0.05 * (hi - lo)
        lo, hi = lo - pad, hi + pad
        last = i == len(axes) - 1
        panel = pygame.Rect(rect.x, top + i * h, rect.w, h - 8)
        plot = _axes(surf, panel, lo, hi, x_max, f"{ax['label']} ({ax['unit']})", size,
                     "time (s)" if last else None)
        if last:
            t = _label("time (s)", size)
            surf.blit(t, (plot.right - t.get_width(), panel.y + 6))
        for p in players:
            xs = [plot.x + t / x_max * plot.w for t in p["t"]]
            for j, s in enumerate(ax["series"]):
                ys = [plot.bottom - (v - lo) / (hi - lo) * plot.h for v in p["series"].get(s, [])]
                if len(ys) != len(xs):
                    continue
                width = 2 if j else 4  # a second series on a panel (the setpoint) is thin
                jump = plot.h * 0.5 if ax.get("wraps") else None  # an angle that wraps round
                _polylines(surf, colour_of(p["player"]) if not j else theme.TEXT,
                           _segments(xs, ys, p["episode"], jump), width)


def text_size_for(size: tuple[int, int]) -> int:
    """A picture's label size when it is seen at its own size (a saved PNG): over the type floor."""
    return px(unit(size), 30)


def trajectory_surface(data: dict[str, Any], size: tuple[int, int] = (1200, 800),
                       text_size: int | None = None) -> pygame.Surface:
    """The trajectory plot as a picture with its title; labels at `text_size` (default: its size's)."""
    ts = text_size or text_size_for(size)
    surf = pygame.Surface(size)
    surf.fill(theme.BG)
    title = data.get("title") or f"what each player did: {data['env']}"
    head = theme.font(round(ts * 1.35), True)
    surf.blit(head.render(title, True, theme.TEXT), (20, 12))
    top = 12 + head.get_height() + 8
    draw_trajectories(surf, pygame.Rect(16, top, size[0] - 32, size[1] - top - 12), data, ts)
    return surf


def ramp(x: np.ndarray, stops: Sequence[tuple[float, tuple[int, int, int]]]) -> np.ndarray:
    """Colours for values in [0, 1] by linear interpolation between (position, colour) stops."""
    pos = np.array([s[0] for s in stops])
    cols = np.array([s[1] for s in stops], np.float64)
    return np.stack([np.interp(x, pos, cols[:, c]) for c in range(3)], axis=-1).astype(np.uint8)


VALUE_STOPS = ((0.0, (40, 20, 70)), (0.35, (50, 90, 140)), (0.7, (40, 170, 130)), (1.0, (250, 230, 80)))
TORQUE_STOPS = ((0.0, (60, 120, 230)), (0.5, (30, 32, 40)), (1.0, (240, 140, 30)))


def heat(surf: pygame.Surface, plot: pygame.Rect, rgb: np.ndarray) -> None:
    """An (ny, nx, 3) image, row 0 at the bottom, stretched over `plot`."""
    img = pygame.surfarray.make_surface(np.ascontiguousarray(np.flipud(rgb).transpose(1, 0, 2)))
    surf.blit(pygame.transform.smoothscale(img, plot.size), plot)


def _phase_panel(surf: pygame.Surface, rect: pygame.Rect, grid: np.ndarray, stops, title: str,
                 lo_text: str, hi_text: str, vmap, tracks: Sequence[dict[str, Any]], size: int) -> None:
    pygame.draw.rect(surf, theme.PANEL, rect, border_radius=8)
    surf.blit(_label(title, size, theme.TEXT), (rect.x + 12, rect.y + 6))
    f = theme.font(size)
    plot = pygame.Rect(rect.x + f.size("-8")[0] + 20, rect.y + f.get_height() + 14, 0, 0)
    plot.w = max(4, rect.right - plot.x - 14)
    plot.h = max(4, rect.bottom - plot.y - 2 * f.get_height() - 30)
    lo, hi = float(np.min(grid)), float(np.max(grid))
    heat(surf, plot, ramp((grid - lo) / max(hi - lo, 1e-9), stops))
    bar = pygame.Rect(plot.x + plot.w // 4, rect.bottom - f.get_height() // 2 - 14, plot.w // 2, 12)
    heat(surf, bar, ramp(np.linspace(0, 1, 64)[None, :], stops))
    t = _label(lo_text, size)
    surf.blit(t, (bar.x - t.get_width() - 10, bar.centery - t.get_height() / 2))
    surf.blit(_label(hi_text, size), (bar.right + 10, bar.centery - f.get_height() / 2))
    th, sp = vmap.theta, vmap.speed

    def to_px(a: float, w: float) -> tuple[float, float]:
        return (plot.x + (a - th[0]) / (th[-1] - th[0]) * plot.w,
                plot.bottom - (w - sp[0]) / (sp[-1] - sp[0]) * plot.h)

    for deg, name in ((-180, "-180"), (-90, "-90"), (0, "0 up"), (90, "90"), (180, "180")):
        x, _ = to_px(np.radians(deg), 0.0)
        pygame.draw.line(surf, GRID, (x, plot.y), (x, plot.bottom), 1)
        lab = _label(name, size)
        surf.blit(lab, (min(max(x - lab.get_width() / 2, plot.x), plot.right - lab.get_width()),
                        plot.bottom + 2))
    for w in (-8, -4, 0, 4, 8):
        _, y = to_px(0.0, w)
        lab = _label(f"{w}", size)
        surf.blit(lab, (plot.x - lab.get_width() - 6, y - lab.get_height() / 2))
    for tr in tracks:
        ang = np.arctan2([o[1] for o in tr["obs"]], [o[0] for o in tr["obs"]])
        pts = [to_px(a, o[2]) for a, o in zip(ang, tr["obs"], strict=True)]
        runs = _segments([p[0] for p in pts], [p[1] for p in pts], tr["episode"])
        runs = [r2 for r in runs for r2 in _segments([p[1] for p in r], [p[0] for p in r], None,
                                                    plot.w * 0.5)]
        runs = [[(x, y) for y, x in r] for r in runs]
        _polylines(surf, (10, 10, 10), runs, 7)
        _polylines(surf, colour_of(tr["player"]), runs, 4)
        if pts:
            pygame.draw.circle(surf, theme.TEXT, pts[0], 8, 2)


def phase_surface(vmap, data: dict[str, Any] | None = None, size: tuple[int, int] = (1200, 640),
                  title: str = "Pendulum phase portrait: angle (deg) vs speed (rad/s)",
                  text_size: int | None = None) -> pygame.Surface:
    """Both trajectories over the critic's value map (left) and the policy's torque map (right)."""
    text_size = text_size or text_size_for(size)
    surf = pygame.Surface(size)
    surf.fill(theme.BG)
    head = theme.font(round(text_size * 1.35), True)
    surf.blit(head.render(title, True, theme.TEXT), (20, 12))
    top = 12 + head.get_height() + 8
    tracks = [p for p in (data or {}).get("players", []) if p.get("obs")]
    if tracks:
        _legend(surf, tracks, (16, top), text_size)
        top += text_size + 8
    w = (size[0] - 48) // 2
    for k, (grid, stops, name, lo, hi) in enumerate((
            (vmap.value, VALUE_STOPS, "value the critic expects V(s)",
             f"{float(np.min(vmap.value)):.0f}", f"{float(np.max(vmap.value)):.0f}"),
            (vmap.torque, TORQUE_STOPS, "torque the policy chooses (N·m)", "-2", "+2"))):
        rect = pygame.Rect(16 + k * (w + 16), top, w, size[1] - top - 12)
        _phase_panel(surf, rect, grid, stops, name, lo, hi, vmap, tracks, text_size)
    return surf


def save_png(path: str | Path, surf: pygame.Surface) -> Path:
    """Write `surf` as a PNG, atomically."""
    with atomic_path(path, suffix=".png") as tmp:
        pygame.image.save(surf, str(tmp))
        check_image(tmp, path)
    return Path(path)


def save_round_pictures(stem: str | Path, data: dict[str, Any], vmap=None,
                        size: tuple[int, int] = (1200, 800)) -> dict[str, Path]:
    """Write STEM.png (the trajectories) and, with a value map, STEM-phase.png; returns the paths
    by kind (the data beside them is gesture_gym.game.trajectory.write_plot_data's)."""
    stem = Path(stem)
    paths = {"plot": save_png(stem.with_name(f"{stem.name}.png"), trajectory_surface(data, size))}
    if vmap is not None:
        paths["phase"] = save_png(stem.with_name(f"{stem.name}-phase.png"),
                                  phase_surface(vmap, data, (size[0], size[1] * 4 // 5)))
    return paths


def draw_pictures(surf: pygame.Surface, rect: pygame.Rect, pictures: Sequence[pygame.Surface],
                  caption: str = "") -> None:
    """Pictures side by side, each scaled to fit its share of `rect`, a caption under them."""
    if not pictures:
        return
    h = rect.h - (30 if caption else 0)
    gap = 12
    widths = [p.get_width() * h / p.get_height() for p in pictures]  # all at the full height
    scale = min(1.0, (rect.w - gap * (len(pictures) - 1)) / sum(widths))
    sizes = [(max(1, int(w * scale)), max(1, int(h * scale))) for w in widths]
    x = rect.centerx - (sum(s[0] for s in sizes) + gap * (len(sizes) - 1)) // 2
    for pic, size in zip(pictures, sizes, strict=True):
        surf.blit(pygame.transform.smoothscale(pic, size), (x, rect.y + (h - size[1]) // 2))
        x += size[0] + gap
    if caption:
        t = theme.font(px(unit(surf.get_size()), 28)).render(caption, True, theme.MUTED)
        surf.blit(t, (rect.centerx - t.get_width() / 2, rect.bottom - t.get_height()))
