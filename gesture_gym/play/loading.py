"""The window's first seconds: open it at once, then load the heavy parts one step at a time with
the loading screen (gesture_gym.ui.loading) redrawn between them, so a teacher sees it working."""

from __future__ import annotations

import time
from collections.abc import Iterator
from contextlib import contextmanager

from gesture_gym.ui.loading import LoadingView, draw_loading


class Loading:
    """`with loading.step("the hand model"): ...` for each of `steps`, in order."""

    def __init__(self, steps: list[str], note: str = "", draw: bool = True) -> None:
        self.labels = steps
        self.took: list[float | None] = [None] * len(steps)
        self.current = 0
        self.note = note
        self.draw = draw
        self.shown_at: float | None = None  # time.monotonic() when the screen was first shown

    def view(self) -> LoadingView:
        return LoadingView("gesture-gym is starting", tuple(zip(self.labels, self.took, strict=True)),
                           self.current, self.note)

    def show(self) -> None:
        """Draw the screen now (and let the window manager see the window is alive)."""
        import pygame

        pygame.event.pump()
        surf = pygame.display.get_surface()
        if surf is None or not self.draw:
            return
        draw_loading(surf, self.view())
        pygame.display.flip()
        if self.shown_at is None:
            self.shown_at = time.monotonic()

    @contextmanager
    def step(self, label: str) -> Iterator[None]:
        self.current = self.labels.index(label)
        self.show()
        start = time.monotonic()
        yield
        self.took[self.current] = time.monotonic() - start
        self.current += 1
        self.show()
