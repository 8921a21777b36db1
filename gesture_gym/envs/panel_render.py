"""What the envs' own pygame renderers share: a surface, fonts, and showing or returning a frame."""

from __future__ import annotations

import numpy as np
import pygame

BG, PANEL, DIM = (18, 22, 30), (28, 34, 46), (150, 160, 178)


class PanelRenderer:
    """A `width` x `height` surface an env draws into; `present()` shows it (human) or returns pixels."""

    def __init__(self, render_mode: str, fps: int, caption: str, size: tuple[int, int] = (960, 540)) -> None:
        self.render_mode, self.fps = render_mode, fps
        self.width, self.height = size
        pygame.font.init()
        if render_mode == "human":
            pygame.display.init()
            self.screen = pygame.display.set_mode(size)
            pygame.display.set_caption(caption)
            self.clock = pygame.time.Clock()
        self.surf = pygame.Surface(size)
        self.big, self.mid, self.small = (pygame.font.Font(None, n) for n in (54, 34, 26))

    def backdrop(self, title: str) -> pygame.Surface:
        """The static layer's start: a state panel on the left, a trends panel on the right, a title."""
        s = pygame.Surface((self.width, self.height))
        s.fill(BG)
        pygame.draw.rect(s, PANEL, (12, 12, 336, self.height - 24), border_radius=14)
        pygame.draw.rect(s, PANEL, (360, 12, self.width - 372, self.height - 24), border_radius=14)
        s.blit(self.mid.render(title, True, DIM), (30, 26))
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
