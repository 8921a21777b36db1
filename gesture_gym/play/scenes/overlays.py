"""Overlays stacked over the base scene, each saying whether it holds the sim clock (and a countdown)."""

from __future__ import annotations

from typing import ClassVar

import pygame

from gesture_gym.control import mappings
from gesture_gym.play.options import CALIBRATE_SECONDS
from gesture_gym.play.scenes.base import Host, Overlay, Pop, Transition, register
from gesture_gym.ui import screens, theme
from gesture_gym.ui.panels import chip, px
from gesture_gym.ui.round_plots import draw_pictures
from gesture_gym.ui.value_overlay import draw_value_overlay


class Banner(Overlay):
    """A banner over the lanes while a turn is being played (none over the other screens)."""

    title: ClassVar[str] = ""
    sub: ClassVar[str] = ""
    colour: ClassVar[tuple[int, int, int]] = theme.WARN

    def shows(self, app: Host) -> bool:
        return app.phase == "playing"

    def draw(self, app: Host, surf, lay, now: float) -> None:
        if self.shows(app):
            screens.banner(surf, lay, self.title, self.sub, self.colour)


@register
class Paused(Banner):
    """Space while playing: the round waits."""

    name = "paused"
    layer = 1
    holds_clock = True
    title, sub = "PAUSED", "Space to go on"

    def shows(self, app: Host) -> bool:  # a stalled camera's banner says more
        return super().shows(app) and not app.has("stalled")


@register
class Stalled(Banner):
    """The camera sends no pictures: the round (or its countdown) waits until they come back."""

    name = "stalled"
    layer = 1
    holds_clock = holds_countdown = True
    title, sub, colour = "CAMERA STOPPED", "round paused: it goes on when pictures come back", theme.BAD


@register
class TrackingSlow(Overlay):
    """Frames arrive but the tracker keeps up with few of them: the round goes on (the hand lags), and
    the top of the camera picture says so."""

    name = "tracking_slow"
    layer = 1

    def draw(self, app: Host, surf, lay, now: float) -> None:
        fps = app.source.tracking_fps
        said = "tracking slow" if fps is None else f"tracking slow: {fps:.{0 if fps >= 3 else 1}f} fps"
        chip(surf, said, theme.WARN, (lay.camera.centerx, lay.camera.y + px(lay.unit, 10)),
             px(lay.unit, 28), "midtop")


@register
class Calibrating(Overlay):
    """C: each player's neutral and range measured from the next `seconds` of hand frames (from
    entering: pushing it starts the calibration)."""

    name = "calibrating"
    layer = 2

    def __init__(self, session, seconds: float = CALIBRATE_SECONDS) -> None:
        self.session, self.seconds = session, seconds

    def enter(self, app: Host, now: float) -> Transition:
        self.session.calibration.begin(now, self.seconds)
        return None

    @property
    def holds_clock(self) -> bool:  # a new match forgets its calibrators: then this holds nothing
        return self.session.calibration.active

    def update(self, app: Host, now: float) -> Transition:
        cal = self.session.calibration
        if cal.active and cal.due(now):
            app.say("calibrated " + "; ".join(cal.finish(now)), now, 4.0)
        return None if cal.active else Pop(self)

    def draw(self, app: Host, surf, lay, now: float) -> None:
        s = app.session
        if not s.calibration.active:
            return
        mapping = s.humans[0].hand.mapping if s.humans[0].hand else "roll"
        how = mappings.MAPPINGS.get(mapping, mappings.get("position")).how
        screens.progress(surf, lay, "CALIBRATING", how, s.calibration.progress())


@register
class Help(Overlay):
    """H: the keys; the round (and a countdown) wait while it shows."""

    name = "help"
    layer = 4
    holds_clock = holds_countdown = True

    def draw(self, app: Host, surf, lay, now: float) -> None:
        hands_free = "   Hands-free, held 1 s: open palm = Space, thumbs up = Enter, fist = cancel, " \
            "pointing up = C" if app.hands_free is not None else ""
        screens.help_screen(surf, "the round is paused while this shows" + hands_free)


@register
class Debug(Overlay):
    """F3: draw and tracking rates, capture-to-action latency, the env's step rate."""

    name = "debug"
    layer = 5

    def draw(self, app: Host, surf, lay, now: float) -> None:
        screens.debug(surf, app.presenter.debug_lines())


@register
class Toast(Overlay):
    """A passing message at the bottom of the screen, until `end`."""

    name = "toast"
    layer = 6

    def __init__(self, message: str = "", end: float = 0.0) -> None:
        self.message, self.end = message, end

    def update(self, app: Host, now: float) -> Transition:
        return Pop(self) if now >= self.end else None

    def draw(self, app: Host, surf, lay, now: float) -> None:
        screens.toast(surf, self.message)


@register
class Value(Overlay):
    """V: the agent's value map with each lane's pendulum now, and what the agent would do there."""

    name = "value"
    layer = 2

    def draw(self, app: Host, surf, lay, now: float) -> None:
        view = app.presenter.value_view()
        if view is not None:
            draw_value_overlay(surf, value_rect(lay), view, max(14, round(28 * lay.unit)))


def value_rect(lay) -> pygame.Rect:
    """Where V's map goes: under the camera, over the gauges and tips, so the hand stays in sight."""
    pad = px(lay.unit, 10)
    top = lay.camera.bottom + pad
    return pygame.Rect(lay.camera.x, top, lay.camera.w, max(px(lay.unit, 120), lay.hint.top - pad - top))


@register
class Pictures(Overlay):
    """P on the results: the last round's plots, full size (P or Enter closes)."""

    name = "pictures"
    layer = 4

    def draw(self, app: Host, surf, lay, now: float) -> None:
        pics = app.presenter.pictures
        count = pics.count(app.session)
        surf.fill(theme.BG)
        if not count:
            return
        u = lay.unit
        area = surf.get_rect().inflate(-px(u, 40), -px(u, 40))
        area.h -= px(u, 36)
        page = min(pics.page, count - 1)
        shown = pics.drawn(app.session, page, area.size, px(u, 30))
        draw_pictures(surf, area.inflate(0, px(u, 36)).move(0, px(u, 18)), [shown],
                      f"picture {page + 1} of {count}   P: " + ("next" if page + 1 < count else "back"))
