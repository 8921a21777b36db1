"""What the envs' own pygame renderers share: a surface, fonts, and showing or returning a frame.

The pictures are square (640x640: the state on top, the trends under it), the shape of a game lane
with two players, and their smallest text (size 44, 30 px) is still 19 px tall scaled into that lane
at 1280x720 (the type floor, gesture_gym.ui.theme.FLOOR_PX)."""

from __future__ import annotations

import numpy as np
import pygame

BG, PANEL, DIM = (18, 22, 30), (28, 34, 46), (150, 160, 178)
STATE = pygame.Rect(12, 12, 616, 300)  # the state now (top)
TRENDS = pygame.Rect(12, 324, 616, 304)  # the trends (bottom)


class PanelRenderer:
    """A `width` x `height` surface an env draws into; `present()` shows it (human) or returns pixels."""

    def __init__(self, render_mode: str, fps: int, caption: str, size: tuple[int, int] = (640, 640)) -> None:
        self.render_mode, self.fps = render_mode, fps
        self.width, self.height = size
        pygame.font.init()
        if render_mode == "human":
            pygame.display.init()
            self.screen = pygame.display.set_mode(size)
            pygame.display.set_caption(caption)
            self.clock = pygame.time.Clock()
        self.surf = pygame.Surface(size)
        self.big, self.mid, self.small = (pygame.font.Font(None, n) for n in (72, 52, 44))

    def backdrop(self, title: str) -> pygame.Surface:
        """The static layer's start: a state panel on top with the title, a trends panel under it."""
        s = pygame.Surface((self.width, self.height))
        s.fill(BG)
        pygame.draw.rect(s, PANEL, STATE, border_radius=14)
        pygame.draw.rect(s, PANEL, TRENDS, border_radius=14)
        s.blit(self.mid.render(title, True, DIM), (STATE.x + 16, STATE.y + 10))
        return s

    def present(self) -> np.ndarray | None:
        """Show the surface at `fps` (human; None), or its pixels as (H, W, 3) uint8 (rgb_array)."""
        if self.render_mode == "human":
            self.screen.blit(self.surf, (0, 0))
            pygame.event.pump()
            self.clock.tick(self.fps)
            pygame.display.flip()
            return None
        pixels = bytearray(pygame.image.tobytes(self.surf, "RGB"))  # faster than surfarray
        return np.frombuffer(pixels, dtype=np.uint8).reshape(self.height, self.width, 3)

    def close(self) -> None:
        if self.render_mode == "human":
            pygame.display.quit()
