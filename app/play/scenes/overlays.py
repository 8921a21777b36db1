"""Overlays stacked over the base scene, each saying whether it holds the sim clock (and a countdown)."""

from __future__ import annotations

from app.play.scenes.base import Overlay, register
from app.ui import screens, theme


@register
class Paused(Overlay):
    """Space while playing: the round waits."""

    name = "paused"
    layer = 1
    holds_clock = True

    def draw(self, app, surf, lay, now: float) -> None:
        if app.phase == "playing" and not app.has("stalled"):
            screens.banner(surf, lay, "PAUSED", "Space to go on")


@register
class Stalled(Overlay):
    """The camera sends no pictures: the round (or its countdown) waits until they come back."""

    name = "stalled"
    layer = 1
    holds_clock = True
    holds_countdown = True

    def draw(self, app, surf, lay, now: float) -> None:
        if app.phase == "playing":
            screens.banner(surf, lay, "CAMERA STOPPED", "round paused: it goes on when pictures come back",
                           theme.BAD)


@register
class Calibrating(Overlay):
    """C: each player's neutral and range measured from the next seconds of hand frames."""

    name = "calibrating"
    layer = 2

    def __init__(self, session) -> None:
        self.session = session

    @property
    def holds_clock(self) -> bool:  # a new match forgets its calibrators: then this holds nothing
        return self.session.calibrating

    def update(self, app, now: float) -> None:
        s = self.session
        if s.calibrating and s.calibration_due(now):
            app.say("calibrated " + "; ".join(s.finish_calibration(now)), now, 4.0)
        if not s.calibrating:
            app.pop(self)

    def draw(self, app, surf, lay, now: float) -> None:
        s = app.session
        if not s.calibrating:
            return
        mapping = s.humans[0].hand.mapping if s.humans[0].hand else "roll"
        how = "roll your hand fully left and right" if mapping == "roll" else \
            "move your hand fully left and right"
        screens.progress(surf, lay, "CALIBRATING", how, s.calibration_progress())


@register
class Help(Overlay):
    """H: the keys; the round (and a countdown) wait while it shows."""

    name = "help"
    layer = 4
    holds_clock = True
    holds_countdown = True

    def draw(self, app, surf, lay, now: float) -> None:
        screens.help_screen(surf, "the round is paused while this shows")


@register
class Debug(Overlay):
    """F3: draw and tracking rates, capture-to-action latency, the env's step rate."""

    name = "debug"
    layer = 5

    def draw(self, app, surf, lay, now: float) -> None:
        screens.debug(surf, app.presenter.debug_lines())


@register
class Toast(Overlay):
    """A passing message at the bottom of the screen, until `end`."""

    name = "toast"
    layer = 6

    def __init__(self, message: str = "", end: float = 0.0) -> None:
        self.message, self.end = message, end

    def update(self, app, now: float) -> None:
        if now >= self.end:
            app.pop(self)

    def draw(self, app, surf, lay, now: float) -> None:
        screens.toast(surf, self.message)
