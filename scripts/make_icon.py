"""Draw the window icon, assets/icon.png (64x64): a pendulum with the player's orange bob on the
agent's blue swing path, in the game's colours. `.venv/bin/python scripts/make_icon.py [--out PNG]`
"""

from __future__ import annotations

import argparse
import math
import os
from pathlib import Path

os.environ.setdefault("SDL_VIDEODRIVER", "dummy")
os.environ.setdefault("SDL_AUDIODRIVER", "dummy")
import pygame

from gesture_gym.ui.theme import AGENT, BG, HUMAN, TEXT

SIZE = 64


def draw() -> pygame.Surface:
    surf = pygame.Surface((SIZE, SIZE), pygame.SRCALPHA)
    pygame.draw.rect(surf, BG, surf.get_rect(), border_radius=12)
    pivot, length = (SIZE // 2, 16), 32
    swing = pygame.Rect(0, 0, 2 * length, 2 * length)
    swing.center = pivot
    pygame.draw.arc(surf, AGENT, swing, math.radians(215), math.radians(325), 3)  # the swing's path
    angle = math.radians(30)
    bob = (pivot[0] + length * math.sin(angle), pivot[1] + length * math.cos(angle))
    pygame.draw.line(surf, TEXT, pivot, bob, 4)
    pygame.draw.circle(surf, TEXT, pivot, 4)
    pygame.draw.circle(surf, HUMAN, (round(bob[0]), round(bob[1])), 9)
    return surf


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=Path(__file__).resolve().parents[1] / "assets" / "icon.png")
    out = parser.parse_args().out
    pygame.init()
    pygame.image.save(draw(), str(out))
    print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
