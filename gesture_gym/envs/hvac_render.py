"""Drawing the classroom with pygame: the room coloured by its air, sun and heat pump, and day trends.

Draws a plain snapshot (`HVACEnv.snapshot()`), so it knows nothing of the env's insides.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pygame

from gesture_gym.envs.panel_render import STATE, PanelRenderer

WIDTH, HEIGHT = 640, 640
GRID = (58, 66, 84)
TEXT, DIM = (236, 240, 246), (150, 160, 178)
BAND = (60, 120, 80)
INDOOR, OUTDOOR, PRICE = (255, 190, 80), (120, 180, 255), (200, 140, 255)
HEAT, COOL = (255, 110, 70), (90, 190, 255)
SUN = (255, 214, 90)
T_AXIS = (-5.0, 35.0)  # degC on the temperature trend
P_AXIS = (-1.5, 1.5)  # kW electric on the power trend
ROOM = pygame.Rect(40, 124, 220, 172)

_STOPS = np.array([12.0, 16.0, 20.0, 22.0, 24.0, 28.0, 32.0])
_COLOURS = np.array([(40, 80, 200), (70, 150, 235), (110, 200, 170), (120, 210, 120), (230, 200, 80),
                     (240, 130, 40), (210, 50, 30)], dtype=np.float64)


def air_colour(t: float) -> tuple[int, int, int]:
    """Blue when cold, green in the comfort band, orange to red when hot."""
    return tuple(int(np.interp(t, _STOPS, _COLOURS[:, i])) for i in range(3))  # type: ignore[return-value]


def clock_text(hour: float) -> str:
    """'HH:MM' of an hour count (wrapping at midnight)."""
    minutes = round(hour * 60.0) % (24 * 60)
    return f"{minutes // 60:02d}:{minutes % 60:02d}"


class HVACRenderer(PanelRenderer):
    """Draws an HVAC snapshot into a 640x640 surface; shows it (human) or returns its pixels."""

    def __init__(self, render_mode: str, fps: int) -> None:
        super().__init__(render_mode, fps, "Classroom HVAC", (WIDTH, HEIGHT))
        self.static = self._static_layer()

    @staticmethod
    def plot_rects() -> tuple[pygame.Rect, pygame.Rect, pygame.Rect]:
        """Temperature, price and power trend areas."""
        return pygame.Rect(110, 346, 502, 146), pygame.Rect(110, 500, 502, 30), pygame.Rect(110, 538, 502, 42)

    def _static_layer(self) -> pygame.Surface:
        s = self.backdrop("Classroom HVAC")
        temps, prices, power = self.plot_rects()
        for v in (0, 10, 20, 30):
            y = _y(v, T_AXIS, temps)
            pygame.draw.line(s, GRID, (temps.left, y), (temps.right, y), 1)
            img = self.small.render(f"{v}\u00b0", True, DIM)
            s.blit(img, (temps.left - img.get_width() - 8, y - img.get_height() // 2))
        s.blit(self.small.render("price", True, PRICE), (22, prices.centery - 15))
        s.blit(self.small.render("kW", True, DIM), (22, power.centery - 15))
        pygame.draw.line(s, GRID, (power.left, power.centery), (power.right, power.centery), 1)
        for rect in (temps, prices, power):
            pygame.draw.rect(s, GRID, rect, 1)
        return s

    def _hour_ticks(self, hours: float) -> None:
        """Clock labels under the power trend, every 6 hours."""
        temps, _, power = self.plot_rects()
        for h in np.arange(0.0, hours + 0.1, 6.0):
            x = self._x(float(h), temps, hours)
            img = self.small.render(f"{int(h):02d}", True, DIM)
            left = min(max(x - img.get_width() / 2, temps.left - 10), temps.right - img.get_width() + 10)
            self.surf.blit(img, (left, power.bottom + 4))

    def _x(self, hour: float, rect: pygame.Rect, hours: float) -> float:
        return rect.left + min(max(hour / hours, 0.0), 1.0) * rect.width

    def _trends(self, snap: dict[str, Any]) -> None:
        hist = np.asarray(snap["history"], dtype=np.float64)
        if len(hist) < 2:
            return
        temps, prices, power = self.plot_rects()
        hours = snap["hours"]
        x = temps.left + np.clip(hist[:, 0] / hours, 0.0, 1.0) * temps.width
        top = [(xi, _y(h, T_AXIS, temps)) for xi, h in zip(x, hist[:, 4], strict=True)]
        bottom = [(xi, _y(lo, T_AXIS, temps)) for xi, lo in zip(x, hist[:, 3], strict=True)]
        pygame.draw.polygon(self.surf, BAND, top + bottom[::-1])
        for col, colour, width, span, rect in ((2, OUTDOOR, 3, T_AXIS, temps), (1, INDOOR, 4, T_AXIS, temps),
                                              (5, PRICE, 3, (0.0, 0.4), prices)):
            pts = [(xi, _y(v, span, rect)) for xi, v in zip(x, hist[:, col], strict=True)]
            pygame.draw.lines(self.surf, colour, False, pts, width)
        for xi, kw in zip(x, hist[:, 6], strict=True):
            y0, y1 = power.centery, _y(kw, P_AXIS, power)
            pygame.draw.line(self.surf, HEAT if kw > 0 else COOL, (xi, y0), (xi, y1), 2)
        now = self._x(snap["hour"], temps, hours)
        pygame.draw.line(self.surf, TEXT, (now, temps.top), (now, power.bottom), 1)

    def _room(self, snap: dict[str, Any]) -> None:
        s, t_in = self.surf, snap["T_in"]
        roof = [(ROOM.left - 14, ROOM.top), (ROOM.centerx, ROOM.top - 52), (ROOM.right + 14, ROOM.top)]
        pygame.draw.polygon(s, (120, 126, 140), roof)
        pygame.draw.rect(s, air_colour(t_in), ROOM)
        pygame.draw.rect(s, (210, 214, 222), ROOM, 4)
        window = pygame.Rect(ROOM.right - 70, ROOM.top + 12, 52, 40)
        pygame.draw.rect(s, (170, 210, 240), window)
        pygame.draw.rect(s, (210, 214, 222), window, 3)
        if snap["occupied"]:  # three pupils' heads and shoulders
            for k in range(3):
                cx = ROOM.left + 40 + 46 * k
                pygame.draw.circle(s, (40, 44, 56), (cx, ROOM.bottom - 50), 12)
                pygame.draw.rect(s, (40, 44, 56), (cx - 16, ROOM.bottom - 36, 32, 28), border_radius=8)
        plate = self.big.render(f"{t_in:4.1f}\u00b0C", True, TEXT)
        box = plate.get_rect(center=(ROOM.centerx, ROOM.top + 78)).inflate(16, 4)
        pygame.draw.rect(s, (24, 28, 36), box, border_radius=10)
        s.blit(plate, plate.get_rect(center=box.center))
        sun = snap["solar_w"]
        if sun > 0:
            r = 12 + int(8 * sun / 2400.0)
            cx, cy = ROOM.right + 4, ROOM.top - 46
            pygame.draw.circle(s, SUN, (cx, cy), r)
            for k in range(8):
                a = k * math.pi / 4
                pygame.draw.line(s, SUN, (cx + (r + 4) * math.cos(a), cy + (r + 4) * math.sin(a)),
                                 (cx + (r + 11) * math.cos(a), cy + (r + 11) * math.sin(a)), 3)

    def _readouts(self, snap: dict[str, Any]) -> None:
        """The right of the state panel: the clock, outside, the heat pump with its bar, the band."""
        s, x = self.surf, 300
        clock = self.mid.render(clock_text(snap["hour"]), True, TEXT)
        s.blit(clock, (STATE.right - clock.get_width() - 16, STATE.y + 10))
        s.blit(self.small.render(f"outside {snap['T_out']:4.1f}\u00b0C", True, OUTDOOR), (x, 76))
        kw = snap["power_kw"]
        colour = HEAT if kw > 0 else COOL if kw < 0 else DIM
        word = "heating" if kw > 0 else "cooling" if kw < 0 else "pump off"
        s.blit(self.small.render(f"{word} {abs(kw):.2f} kW", True, colour), (x, 120))
        bar = pygame.Rect(x, 160, STATE.right - 16 - x, 20)
        pygame.draw.rect(s, (40, 44, 56), bar, border_radius=8)
        fill = int(bar.width / 2 * min(abs(kw) / 1.5, 1.0))
        part = pygame.Rect(bar.centerx, bar.top, fill, bar.height) if kw > 0 else \
            pygame.Rect(bar.centerx - fill, bar.top, fill, bar.height)
        pygame.draw.rect(s, colour, part, border_radius=8)
        pygame.draw.line(s, TEXT, (bar.centerx, bar.top - 4), (bar.centerx, bar.bottom + 4), 2)
        band = f"comfort {snap['comfort_low']:.0f}-{snap['comfort_high']:.0f}\u00b0C"
        s.blit(self.small.render(band, True, DIM), (x, 196))
        s.blit(self.small.render("class in" if snap["occupied"] else "room empty", True, DIM), (x, 232))
        s.blit(self.small.render(f"{snap['price']:.2f}/kWh", True, PRICE), (x, 268))

    def draw(self, snap: dict[str, Any]) -> np.ndarray | None:
        """Draw the snapshot; the pixels as (H, W, 3) uint8 for rgb_array, else None."""
        self.surf.blit(self.static, (0, 0))
        self._trends(snap)
        self._hour_ticks(snap["hours"])
        self._room(snap)
        self._readouts(snap)
        return self.present()


def _y(v: float, span: tuple[float, float], rect: pygame.Rect) -> int:
    f = (min(max(v, span[0]), span[1]) - span[0]) / (span[1] - span[0])
    return int(rect.bottom - f * rect.height)
