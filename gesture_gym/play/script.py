"""Scripted key presses for demos, screenshots and tests (`gesture-gym play --press KEY@SECONDS`)."""

from __future__ import annotations

import math

from gesture_gym.errors import UserError

PRESS_MOST = 86_400.0  # a scripted key within a day of the start


def parse_press(item: str) -> tuple[str, float, float | None]:
    """'h@2' -> ('h', 2.0, None), 'right@1-3' -> ('right', 1.0, 3.0); UserError for a time that is not
    a finite number of seconds from 0 to a day, or a hold that ends before it starts."""
    what, _, when = item.rpartition("@")
    if not what:
        raise UserError(f"--press {item!r}: write KEY@SECONDS, KEY@FROM-TO or type:TEXT@SECONDS")
    start, _, end = when.partition("-")
    try:
        t0 = float(start)
        t1 = float(end) if end else None
    except ValueError:
        raise UserError(f"--press {item!r}: the time must be seconds, e.g. h@2.5") from None
    for t in (t0, t1):
        if t is not None and not (math.isfinite(t) and 0.0 <= t <= PRESS_MOST):
            raise UserError(f"--press {item!r}: {t:g} is not a time from 0 to {PRESS_MOST:.0f} s: e.g. h@2.5")
    if t1 is not None and t1 < t0:
        raise UserError(f"--press {item!r}: the key is let go ({t1:g} s) before it is pressed ({t0:g} s): "
                        f"write {what}@{t1:g}-{t0:g}")
    return what, t0, t1


class Script:
    """Scripted key presses (`--press`): 'h@2' taps H at 2 s, 'right@1-3' holds Right, 'type:Ada@9'."""

    def __init__(self, items: tuple[str, ...]) -> None:
        import pygame

        self.events: list[tuple[float, pygame.event.Event]] = []
        for item in items:
            what, t0, t1 = parse_press(item)
            if what.startswith("type:"):
                self.events.append((t0, pygame.event.Event(pygame.TEXTINPUT, text=what[5:])))
                continue
            key = {"enter": "return", "esc": "escape"}.get(what.lower(), what.lower())
            try:
                code = pygame.key.key_code(key)
            except ValueError:
                raise UserError(f"--press {item!r}: unknown key {what!r} (e.g. h, space, right, f3)") from None
            down = pygame.event.Event(pygame.KEYDOWN, key=code, mod=0, unicode="")
            self.events.append((t0, down))
            self.events.append((t0 if t1 is None else t1, pygame.event.Event(pygame.KEYUP, key=code, mod=0)))
        self.events.sort(key=lambda e: e[0])

    def post_due(self, now: float) -> None:
        import pygame

        while self.events and self.events[0][0] <= now:
            pygame.event.post(self.events.pop(0)[1])
