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

from gesture_gym.atomic import atomic_path, check_image
from gesture_gym.errors import UserError
from gesture_gym.ui.plots import AVG, RAW, draw_curve
from gesture_gym.ui.theme import BG, MUTED, PANEL, TEXT, font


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
        check_image(tmp, path)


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
