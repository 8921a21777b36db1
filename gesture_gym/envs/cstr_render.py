"""Drawing the CSTR with pygame: the tank coloured by T in its jacket coloured by Tc, and trends."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pygame

from gesture_gym.envs.panel_render import PanelRenderer

WIDTH, HEIGHT = 640, 640
GRID = (58, 66, 84)
TEXT = (236, 240, 246)
DIM = (150, 160, 178)
SETPOINT = (245, 245, 245)
COOLANT = (80, 200, 255)
CA_LINE = (120, 220, 120)
T_LINE = (255, 150, 50)
SETPOINT_BAND = (178, 184, 200)
DANGER = (255, 70, 60)

# Temperature colour stops (K -> RGB), shared by the reactor and its jacket so colours compare.
_STOPS = np.array([250.0, 300.0, 330.0, 355.0, 380.0, 400.0])
_COLOURS = np.array(
    [(40, 80, 200), (70, 160, 235), (235, 205, 90), (245, 140, 40), (225, 60, 30), (170, 10, 20)],
    dtype=np.float64,
)

T_AXIS = (250.0, 400.0)  # K, the temperature trend's range
TANK = pygame.Rect(92, 96, 170, 200)  # the jacket's outer edge
JACKET = 18  # px


@dataclass(frozen=True)
class Snapshot:
    """What the picture shows, in plain numbers (K, mol/m³, minutes): the reactor now and its trends."""

    t: float
    ca: float
    tc: float
    setpoint: float
    steps: int
    step_minutes: float
    history: np.ndarray  # (n, 4): T, Ca, Tc, setpoint per step, oldest first
    capacity: int  # steps the trends span


def temperature_colour(t: float) -> tuple[int, int, int]:
    """The colour of temperature t (K): blue when cold, through yellow, to red at runaway."""
    return tuple(int(np.interp(t, _STOPS, _COLOURS[:, i])) for i in range(3))  # type: ignore[return-value]


class CSTRRenderer(PanelRenderer):
    """Draws a CSTR snapshot into a 640x640 surface; shows it (human) or returns its pixels (rgb_array)."""

    def __init__(self, render_mode: str, fps: int) -> None:
        super().__init__(render_mode, fps, "CSTR", (WIDTH, HEIGHT))
        self.static = self._static_layer()

    def _static_layer(self) -> pygame.Surface:
        """Everything that never changes: panels, axes, grid labels, titles."""
        s = self.backdrop("CSTR   A -> B")
        plot_t, plot_ca = self.plot_rects()
        for k in (250, 300, 350):
            y = self._y(k, T_AXIS, plot_t)
            pygame.draw.line(s, GRID, (plot_t.left, y), (plot_t.right, y), 1)
            self._tick(s, f"{k}", DIM, plot_t.left, y)
        y400 = self._y(400.0, T_AXIS, plot_t)
        pygame.draw.line(s, DANGER, (plot_t.left, y400), (plot_t.right, y400), 2)
        self._tick(s, "400", DANGER, plot_t.left, y400 + 8)
        label = self.small.render("runaway", True, DANGER)
        s.blit(label, (plot_t.right - label.get_width() - 6, y400 + 4))
        for v in (0.0, 1.0):
            y = self._y(v, (0.0, 1.0), plot_ca)
            pygame.draw.line(s, GRID, (plot_ca.left, y), (plot_ca.right, y), 1)
        s.blit(self.small.render("Ca", True, CA_LINE), (24, plot_ca.centery - 15))
        s.blit(self.small.render("-3 min", True, DIM), (plot_ca.left, plot_ca.bottom + 4))
        # Feed in at the top left, product out at the bottom right, coolant through the jacket.
        jx, jy = TANK.left, TANK.top
        pygame.draw.rect(s, (110, 118, 134), (jx - 50, jy + 40, 60, 14))
        s.blit(self.small.render("feed", True, DIM), (16, jy + 2))
        pygame.draw.rect(s, (110, 118, 134), (TANK.right - 10, TANK.bottom - 44, 44, 14))
        return s

    def _tick(self, s: pygame.Surface, label: str, colour, left: int, y: float) -> None:
        img = self.small.render(label, True, colour)
        s.blit(img, (left - img.get_width() - 8, y - img.get_height() // 2))

    @staticmethod
    def plot_rects() -> tuple[pygame.Rect, pygame.Rect]:
        return pygame.Rect(110, 346, 502, 164), pygame.Rect(110, 522, 502, 64)

    @staticmethod
    def _y(v: float, span: tuple[float, float], rect: pygame.Rect) -> int:
        f = (min(max(v, span[0]), span[1]) - span[0]) / (span[1] - span[0])
        return int(rect.bottom - f * rect.height)

    def _trend(self, values: np.ndarray, span: tuple[float, float], rect: pygame.Rect,
               colour: tuple[int, int, int], width: int, capacity: int) -> None:
        if len(values) < 2:
            return
        x = rect.right - (len(values) - 1 - np.arange(len(values))) * (rect.width / (capacity - 1))
        f = (np.clip(values, *span) - span[0]) / (span[1] - span[0])
        pts = np.column_stack([x, rect.bottom - f * rect.height])
        pygame.draw.lines(self.surf, colour, False, pts.tolist(), width)

    def _tank(self, env: Snapshot) -> None:
        s = self.surf
        pygame.draw.rect(s, temperature_colour(env.tc), TANK, border_radius=24)
        vessel = TANK.inflate(-2 * JACKET, -2 * JACKET)
        pygame.draw.rect(s, (40, 44, 56), vessel, border_radius=16)
        liquid = pygame.Rect(vessel.left, vessel.top + 24, vessel.width, vessel.height - 24)
        pygame.draw.rect(s, temperature_colour(env.t), liquid, border_radius=16)
        pygame.draw.rect(s, (210, 214, 222), TANK, 3, border_radius=24)
        # Stirrer: a motor, a shaft, and two blades whose width turns with the step count.
        cx = TANK.centerx
        pygame.draw.rect(s, (150, 156, 170), (cx - 20, TANK.top - 26, 40, 22), border_radius=6)
        pygame.draw.line(s, (225, 228, 234), (cx, TANK.top - 4), (cx, TANK.bottom - 44), 5)
        phase = env.steps * 0.35
        for k in range(2):
            half = int(50 * math.cos(phase + k * math.pi / 2))
            y = TANK.bottom - 44 + (k * 2 - 1) * 5
            pygame.draw.line(s, (225, 228, 234), (cx, y), (cx + half, y), 9)
            pygame.draw.line(s, (225, 228, 234), (cx, y), (cx - half, y), 9)
        self._pill(self.mid.render(f"{env.t:5.1f} K", True, TEXT), cx, vessel.top + 70)

    def _pill(self, img: pygame.Surface, cx: int, cy: int) -> None:
        """Blit img centred at (cx, cy) on a dark rounded plate, readable on any liquid colour."""
        plate = img.get_rect(center=(cx, cy)).inflate(16, 6)
        pygame.draw.rect(self.surf, (24, 28, 36), plate, border_radius=10)
        self.surf.blit(img, img.get_rect(center=(cx, cy)))

    def _header(self, env: Snapshot) -> None:
        """The right of the state panel: T, its setpoint, the coolant and Ca, each in its trend's colour."""
        s, x, y = self.surf, 300, 64
        for text, colour in (
            (f"T {env.t:5.1f} K", T_LINE),
            (f"set {env.setpoint:5.1f} K", SETPOINT_BAND),
            (f"Tc {env.tc:5.1f} K", COOLANT),
            (f"Ca {env.ca:.2f} mol/m\u00b3", CA_LINE),
        ):
            img = self.mid.render(text, True, colour)
            s.blit(img, (x, y))
            y += img.get_height() + 12
        _, plot_ca = self.plot_rects()
        clock = self.small.render(f"now {env.steps * env.step_minutes:.1f} min", True, DIM)
        s.blit(clock, (plot_ca.right - clock.get_width(), plot_ca.bottom + 4))
        if env.t > 385.0:
            word = "RUNAWAY" if env.t >= 400.0 else "DANGER"
            img = self.big.render(word, True, (255, 255, 255))
            plot_t, _ = self.plot_rects()
            box = img.get_rect(center=(plot_t.centerx, plot_t.top + 62))
            pygame.draw.rect(s, DANGER, box.inflate(28, 12), border_radius=12)
            s.blit(img, box)

    def draw(self, env: Snapshot) -> np.ndarray | None:
        """Draw the snapshot's state and trends; the pixels as (H, W, 3) uint8 for rgb_array, else None."""
        self.surf.blit(self.static, (0, 0))
        plot_t, plot_ca = self.plot_rects()
        if len(env.history):
            hist, cap = env.history, env.capacity
            self._trend(hist[:, 3], T_AXIS, plot_t, SETPOINT_BAND, 10, cap)
            self._trend(hist[:, 2], T_AXIS, plot_t, COOLANT, 3, cap)
            self._trend(hist[:, 0], T_AXIS, plot_t, T_LINE, 4, cap)
            self._trend(hist[:, 1], (0.0, 1.0), plot_ca, CA_LINE, 3, cap)
        self._tank(env)
        self._header(env)
        return self.present()
