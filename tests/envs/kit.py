"""What the env tests share: an env drawn in human mode (no tests here)."""

from __future__ import annotations

import numpy as np


def _draws_in_human_mode(env, size: tuple[int, int] | None = None) -> None:
    """`env` in human mode opens a window on reset, redraws it on every step, closes it on close."""
    import pygame

    env.reset(seed=2)
    screen = pygame.display.get_surface()
    assert screen is not None and (size is None or screen.get_size() == size)
    before = pygame.surfarray.array3d(screen).copy()
    for _ in range(3):  # each one shown at the env's own fps
        env.step(np.array([1.0], np.float32))
    assert not np.array_equal(pygame.surfarray.array3d(pygame.display.get_surface()), before)
    env.close()
    assert not pygame.display.get_init()
