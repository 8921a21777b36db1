"""Panels drawn on any pygame Surface: camera with hand skeleton, env view, action gauge, score.

The live window and the replay video draw with these same functions, so a replay shows what a class saw.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pygame

from gesture_gym.ui import theme

# MediaPipe's 21-landmark hand topology (wrist 0; thumb 1-4; index 5-8; middle 9-12; ring 13-16; pinky 17-20).
HAND_CONNECTIONS = (
    (0, 1), (1, 2), (2, 3), (3, 4), (0, 5), (5, 6), (6, 7), (7, 8), (5, 9), (9, 10), (10, 11),
    (11, 12), (9, 13), (13, 14), (14, 15), (15, 16), (13, 17), (0, 17), (17, 18), (18, 19), (19, 20),
)

STATE_BADGE = {"holding": ("HAND LOST - holding", theme.WARN), "lost": ("NO HAND", theme.BAD)}


def array_surface(rgb: np.ndarray) -> pygame.Surface:
    """An HxWx3 uint8 RGB array as a Surface (one copy)."""
    h, w = rgb.shape[:2]
    return pygame.image.frombuffer(np.ascontiguousarray(rgb).tobytes(), (w, h), "RGB")


def fit(src: tuple[int, int], rect: pygame.Rect) -> pygame.Rect:
    """The largest rect with src's aspect ratio centred in `rect`."""
    scale = min(rect.w / src[0], rect.h / src[1])
    r = pygame.Rect(0, 0, max(1, round(src[0] * scale)), max(1, round(src[1] * scale)))
    r.center = rect.center
    return r


def draw_image(surf: pygame.Surface, rect: pygame.Rect, image: pygame.Surface | np.ndarray) -> pygame.Rect:
    """Blit an image (Surface or RGB array) scaled to fit `rect`; returns where it went."""
    img = array_surface(image) if isinstance(image, np.ndarray) else image
    target = fit(img.get_size(), rect)
    surf.blit(pygame.transform.scale(img, target.size), target)
    return target


def px(u: float, n: float) -> int:
    """n pixels at layout scale u (1.0 at 1280x720), at least 1."""
    return max(1, round(n * u))


def unit(size: tuple[int, int]) -> float:
    """One layout unit: 1.0 at 1280x720, scaled by the smaller of the two ratios."""
    return max(0.45, min(size[0] / 1280, size[1] / 720))


def text(surf: pygame.Surface, s: str, size: int, colour, pos, anchor: str = "topleft",
         bold: bool = False, max_w: int | None = None, role: str | None = None) -> pygame.Rect:
    """Draw `s` with its `anchor` at `pos`; shrinks the font to fit `max_w`, but not below the type
    floor (theme.floor_size at the surface's size): then the end is cut with an ellipsis."""
    f = theme.font(size, bold, role)
    if max_w is not None and f.size(s)[0] > max_w:
        floor = 12 if f.role != "text" else min(size, theme.floor_size(unit(surf.get_size())))
        while size > floor and f.size(s)[0] > max_w:
            size = max(floor, int(size * 0.9))
            f = theme.font(size, bold, role)
        s = cut(f, s, max_w)
    img = f.render(s, True, colour)
    rect = img.get_rect(**{anchor: pos})
    surf.blit(img, rect)
    return rect


def cut(f: pygame.font.Font, s: str, max_w: int) -> str:
    """`s`, or as much of it as fits `max_w` in font `f` with an ellipsis after it."""
    if f.size(s)[0] <= max_w:
        return s
    while s and f.size(s + "\u2026")[0] > max_w:
        s = s[:-1]
    return s.rstrip() + "\u2026"


def wrap(s: str, size: int, width: int, bold: bool = False) -> list[str]:
    """`s` cut into lines at word breaks so each fits `width` at `size` (a word longer than the
    width stands alone on its line)."""
    f = theme.font(size, bold)
    lines: list[str] = []
    for word in s.split():
        if lines and f.size(f"{lines[-1]} {word}")[0] <= width:
            lines[-1] = f"{lines[-1]} {word}"
        else:
            lines.append(word)
    return lines


def readable_on(colour) -> tuple[int, int, int]:
    """Dark text on a light fill (yellow, sky blue), light text on a dark one."""
    r, g, b = colour[:3]
    return (15, 15, 15) if 0.299 * r + 0.587 * g + 0.114 * b > 140 else theme.TEXT


def chip(surf: pygame.Surface, label: str, colour, pos, size: int, anchor: str = "topleft",
         dark_text: bool = True) -> pygame.Rect:
    """A filled rounded box with text in it."""
    f = theme.font(size, bold=True)
    img = f.render(label, True, (15, 15, 15) if dark_text else theme.TEXT)
    box = img.get_rect().inflate(size * 0.7, size * 0.35)
    setattr(box, anchor, pos)
    pygame.draw.rect(surf, colour, box, border_radius=max(4, size // 4))
    surf.blit(img, img.get_rect(center=box.center))
    return box


def no_picture(rgb: np.ndarray | None) -> np.ndarray | None:
    """The camera picture's place with nothing of the picture (black, the same size, as a landmarks
    file's replay draws it), for what is kept under landmarks-only: the hand's skeleton, no face."""
    return None if rgb is None else np.zeros_like(rgb)


def draw_camera(surf: pygame.Surface, rect: pygame.Rect, rgb: np.ndarray | None,
                hands: Sequence[np.ndarray] = (), state: str = "tracking",
                colours: Sequence[tuple[int, int, int]] = (theme.SKELETON,),
                note: str = "no camera picture") -> None:
    """The camera picture fitted into `rect`, each hand's skeleton on it, and a badge when the hand is lost.

    Without a picture, `note` (lines split on newlines) says why and what drives instead.
    """
    pygame.draw.rect(surf, theme.PANEL, rect)
    if rgb is None:
        size = max(theme.floor_size(unit(surf.get_size())) + 1, rect.h // 14)
        lines = note.split("\n")
        y = rect.centery - len(lines) * (size + 8) // 2
        for i, line in enumerate(lines):
            msg = theme.font(size, bold=i == 0).render(line, True, theme.TEXT if i == 0 else theme.MUTED)
            surf.blit(msg, msg.get_rect(midtop=(rect.centerx, y)))
            y += size + 8
        return
    where = draw_image(surf, rect, rgb)
    clip = surf.get_clip()
    surf.set_clip(where)
    for i, lm in enumerate(hands):
        xy = np.asarray(lm, dtype=np.float64)[:, :2] * (where.w, where.h) + where.topleft
        pts = [tuple(p) for p in xy.tolist()]
        colour = colours[i % len(colours)]
        for a, b in HAND_CONNECTIONS:
            pygame.draw.line(surf, colour, pts[a], pts[b], 3)
        for p in pts:
            pygame.draw.circle(surf, theme.JOINT, p, 4)
    surf.set_clip(clip)
    if state in STATE_BADGE:
        label, colour = STATE_BADGE[state]
        size = max(30, theme.floor_size(unit(surf.get_size())) + 3)
        chip(surf, label, colour, (where.x + 10, where.y + 10), size)


def draw_gauge(surf: pygame.Surface, rect: pygame.Rect, value: float, label: str,
               colour: tuple[int, int, int], readout: str = "", u: float = 1.0) -> None:
    """A horizontal gauge of a value in [-1, 1], zero in the middle, with a label and a readout."""
    pygame.draw.rect(surf, theme.PANEL, rect, border_radius=px(u, 10))
    inner = rect.inflate(-px(u, 20), -px(u, 12))
    text(surf, label, px(u, 28), colour, inner.topleft, bold=True, max_w=inner.w // 2)
    text(surf, readout, px(u, 28), theme.TEXT, inner.topright, "topright", bold=True)
    bar = pygame.Rect(inner.x, inner.y + px(u, 34), inner.w, inner.h - px(u, 34))
    pygame.draw.rect(surf, (60, 64, 78), bar, border_radius=px(u, 6))
    v = float(np.clip(value, -1.0, 1.0))
    fill = pygame.Rect(0, bar.y, round(abs(v) * bar.w / 2), bar.h)
    fill.x = round(bar.centerx - (fill.w if v < 0 else 0))
    if fill.w:
        pygame.draw.rect(surf, colour, fill, border_radius=px(u, 6))
    pygame.draw.line(surf, theme.TEXT, (bar.centerx, bar.y - 3), (bar.centerx, bar.bottom + 3), 3)


def draw_lines(surf: pygame.Surface, rect: pygame.Rect, lines: Sequence[tuple[str, str]],
               size: int = 30) -> None:
    """A panel of `label  value` rows."""
    pygame.draw.rect(surf, theme.PANEL, rect, border_radius=10)
    y = rect.y + 10
    for label, value in lines:
        a = theme.font(size).render(label, True, theme.MUTED)
        b = theme.font(size, bold=True).render(value, True, theme.TEXT)
        surf.blit(a, (rect.x + 12, y))
        surf.blit(b, b.get_rect(topright=(rect.right - 12, y)))
        y += size + 6
