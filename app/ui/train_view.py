"""The training window (`gesture-gym train --watch`) and the learning-curve picture, in pygame.

Sized to be read from the back of a classroom: big type, a thick moving-average line.
"""

from __future__ import annotations

import os
import time
from collections.abc import Sequence
from pathlib import Path

os.environ.setdefault("PYGAME_HIDE_SUPPORT_PROMPT", "1")

import numpy as np
import pygame

from app.atomic import atomic_path
from app.errors import UserError
from app.ui import theme

BG = (16, 20, 26)
PANEL = (28, 34, 44)
GRID = (58, 66, 80)
TEXT = (235, 238, 242)
MUTED = (150, 160, 175)
RAW = (110, 150, 200)
AVG = (255, 160, 40)
GOOD = (90, 210, 120)

def font(size: int) -> pygame.font.Font:
    """theme's cached font: it starts afresh after pygame.quit() even when another module re-inits
    pygame.font first (a cache of its own here went stale then: "font module quit since font created")."""
    return theme.font(size)


def _nice_step(span: float, ticks: int = 5) -> float:
    raw = max(span, 1e-9) / ticks
    mag = 10 ** np.floor(np.log10(raw))
    for m in (1, 2, 2.5, 5, 10):
        if m * mag >= raw:
            return float(m * mag)
    return float(10 * mag)


def draw_curve(
    surface: pygame.Surface, rect: pygame.Rect, returns: Sequence[float],
    moving: Sequence[float], total: int | None = None, label_size: int = 30,
    target: float | None = None,
) -> None:
    """Episode returns (thin) and their moving average (thick) in `rect`, with labelled axes."""
    pygame.draw.rect(surface, PANEL, rect, border_radius=8)
    f = font(label_size)
    n = len(returns)
    x_max = max(total or 0, n, 2)
    lo = min([*returns, *( [target] if target is not None else [])], default=-1.0)
    hi = max([*returns, *( [target] if target is not None else [])], default=0.0)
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

    step = _nice_step(hi - lo)
    v = np.ceil(lo / step) * step
    while v <= hi:
        y = py(v)
        pygame.draw.line(surface, GRID, (plot.x, y), (plot.right, y), 1)
        t = f.render(f"{round(float(v), 6) + 0.0:g}", True, MUTED)  # never "-0"
        surface.blit(t, (plot.x - t.get_width() - 10, y - t.get_height() / 2))
        v += step
    xstep = max(1, int(_nice_step(x_max - 1)))
    for e in range(0, x_max + 1, xstep):
        if e < 1:
            continue
        x = px(e)
        pygame.draw.line(surface, GRID, (x, plot.y), (x, plot.bottom), 1)
        t = f.render(str(e), True, MUTED)
        surface.blit(t, (x - t.get_width() / 2, plot.bottom + 8))
    cap = f.render("episode", True, MUTED)
    surface.blit(cap, (plot.centerx - cap.get_width() / 2, rect.bottom - cap.get_height() - 8))
    surface.blit(f.render("return", True, MUTED), (rect.x + 12, rect.y + 8))
    if target is not None:
        y = py(target)
        pygame.draw.line(surface, GOOD, (plot.x, y), (plot.right, y), 2)
        t = f.render(f"{target:g}", True, GOOD)
        surface.blit(t, (plot.right - t.get_width() - 6, y - t.get_height() - 2))
    if n >= 2:
        pts = [(px(i + 1), py(r)) for i, r in enumerate(returns)]
        pygame.draw.lines(surface, RAW, False, pts, 2)
        avg = [(px(i + 1), py(r)) for i, r in enumerate(moving)]
        pygame.draw.lines(surface, AVG, False, avg, 6)
    elif n == 1:
        pygame.draw.circle(surface, AVG, (px(1), py(returns[0])), 6)


def curve_surface(
    returns: Sequence[float], moving: Sequence[float], title: str, size: tuple[int, int] = (1200, 700),
) -> pygame.Surface:
    """The learning curve with a title and a legend, as a picture."""
    surf = pygame.Surface(size)
    surf.fill(BG)
    tf = font(44)
    surf.blit(tf.render(title, True, TEXT), (24, 18))
    lf = font(30)
    x = 24
    y = 18 + tf.get_height() + 10
    for colour, name in ((RAW, "return of each episode"), (AVG, "moving average (10 episodes)")):
        pygame.draw.line(surf, colour, (x, y + 12), (x + 40, y + 12), 6 if colour == AVG else 2)
        t = lf.render(name, True, TEXT)
        surf.blit(t, (x + 50, y))
        x += 50 + t.get_width() + 40
    top = y + lf.get_height() + 14
    draw_curve(surf, pygame.Rect(16, top, size[0] - 32, size[1] - top - 16), returns, moving)
    return surf


def save_curve(path: str | Path, returns: Sequence[float], moving: Sequence[float], title: str) -> None:
    """Write the learning curve as a PNG, atomically."""
    surf = curve_surface(returns, moving, title)
    with atomic_path(path, suffix=".png") as tmp:
        pygame.image.save(surf, str(tmp))


class TrainView:
    """The --watch window: the env (every few episodes), the live curve and the speed."""

    def __init__(self, env_name: str, episodes: int, render_every: int = 10, speed: float = 3.0,
                 env_fps: float = 30.0, size: tuple[int, int] = (1280, 720)) -> None:
        try:
            pygame.display.init()
            self.screen = pygame.display.set_mode(size)
        except pygame.error as exc:
            raise UserError(f"cannot open a window ({exc}): drop --watch, or run with "
                            "SDL_VIDEODRIVER=dummy for a headless window") from None
        pygame.display.set_caption(f"gesture-gym: DDPG learning {env_name}")
        self.env_name = env_name
        self.episodes = episodes
        self.render_every = max(1, render_every)
        self.frame_dt = 1.0 / max(env_fps * speed, 1e-3)
        self.speed = speed
        self.frame: pygame.Surface | None = None
        self.closed = False
        self._last_pump = 0.0
        self._next_frame = 0.0
        self.returns: list[float] = []
        self.moving: list[float] = []
        self.line = "starting..."
        self.showing_episode = 1

    def shows(self, episode: int) -> bool:
        """Whether training episode `episode` (from 1) is drawn step by step."""
        return episode == 1 or episode % self.render_every == 0 or episode == self.episodes

    def _pump(self) -> None:
        for event in pygame.event.get():
            if event.type == pygame.QUIT or (
                event.type == pygame.KEYDOWN and event.key in (pygame.K_ESCAPE, pygame.K_q)
            ):
                self.closed = True

    def step(self, rgb: np.ndarray | None, episode: int, step: int) -> None:
        """Called after each env step; draws the env frame when this episode is shown."""
        now = time.perf_counter()
        if rgb is None:
            if now - self._last_pump > 0.1:
                self._last_pump = now
                self._pump()
            return
        if now < self._next_frame:
            time.sleep(self._next_frame - now)
        self._next_frame = max(now, self._next_frame) + self.frame_dt
        self.frame = pygame.surfarray.make_surface(np.ascontiguousarray(rgb.swapaxes(0, 1)))
        self.showing_episode = episode
        self.draw(f"episode {episode}, step {step}  ({self.speed:g}x real time)")
        self._pump()

    def episode_done(self, episode: int, ret: float, moving: float, steps_per_s: float,
                     steps: int) -> None:
        self.returns.append(ret)
        self.moving.append(moving)
        self.line = f"episode {episode}/{self.episodes}   return {ret:.0f}   average {moving:.0f}"
        self.speed_line = f"{steps_per_s:,.0f} steps/s   {steps:,} steps"
        self.draw(None)
        self._pump()

    def draw(self, caption: str | None) -> None:
        s = self.screen
        w, h = s.get_size()
        s.fill(BG)
        title = font(56).render(f"DDPG learning {self.env_name}", True, TEXT)
        s.blit(title, (24, 16))
        stats = font(42).render(self.line, True, AVG)
        s.blit(stats, (24, 16 + title.get_height() + 6))
        sp = font(36).render(getattr(self, "speed_line", ""), True, MUTED)
        s.blit(sp, (w - sp.get_width() - 24, 24 + title.get_height()))
        top = 16 + title.get_height() + stats.get_height() + 22
        env_w = min(int(w * 0.42), h - top - 16)
        env_rect = pygame.Rect(16, top, env_w, env_w)
        pygame.draw.rect(s, PANEL, env_rect, border_radius=8)
        if self.frame is not None:
            fr = self.frame
            scale = min(env_rect.w / fr.get_width(), env_rect.h / fr.get_height())
            img = pygame.transform.smoothscale(
                fr, (int(fr.get_width() * scale), int(fr.get_height() * scale)))
            s.blit(img, img.get_rect(center=env_rect.center))
        label = caption or (f"training at full speed; drawn every {self.render_every} episodes"
                            if self.render_every > 1 else "training")
        lt = font(34).render(label, True, TEXT if caption else MUTED)
        bar = pygame.Rect(env_rect.x, env_rect.bottom - lt.get_height() - 12, env_rect.w,
                          lt.get_height() + 12)
        pygame.draw.rect(s, PANEL, bar)
        s.blit(lt, (env_rect.x + 12, bar.y + 6))
        curve = pygame.Rect(env_rect.right + 16, top, w - env_rect.right - 32, h - top - 16)
        draw_curve(s, curve, self.returns, self.moving, self.episodes, label_size=32)
        pygame.display.flip()

    def close(self) -> None:
        pygame.display.quit()
