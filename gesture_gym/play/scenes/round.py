"""The scenes of a round: Countdown, Playing (the only one under which the sim clock runs), TurnOver."""

from __future__ import annotations

import math

from gesture_gym.play import events
from gesture_gym.play.inputs import Command
from gesture_gym.play.scenes.base import Scene, register
from gesture_gym.ui import screens


@register
class Countdown(Scene):
    """3, 2, 1 before a turn; ends at `end` unless an overlay holds it (help, a stalled camera)."""

    name = "countdown"

    def __init__(self, end: float = 0.0) -> None:
        self.end = end
        self.shown: int | None = None

    def left(self, now: float) -> int:
        return max(1, math.ceil(max(0.0, self.end - now)))

    def update(self, app, now: float) -> None:
        if self.shown != (n := self.left(now)):
            self.shown = n
            app.session.emit(events.COUNTDOWN_TICK, now, left=n)
        if now >= self.end and not app.holds("countdown"):
            app.start_playing(now)
            app.base.update(app, now)  # the turn's first step is due at once

    def draw(self, app, surf, lay, now: float) -> None:
        plan = app.session.match.plan
        screens.countdown(surf, lay, str(self.left(now)), f"Round {plan.round}: {app.presenter.turn_text()}",
                          f"same start for everyone (seed {plan.seed})")


@register
class Playing(Scene):
    """A turn under way: Space pauses; the turn steps on the sim clock and ends when its time is up."""

    name = "playing"
    steps_sim = True

    def command(self, app, cmd, now: float) -> bool:
        if cmd is Command.PAUSE:
            app.toggle("paused", now)
            return True
        return False

    def update(self, app, now: float) -> None:
        app.session.advance(now)
        if app.session.turn.done:
            app.end_turn(now)


@register
class TurnOver(Scene):
    """A turn's (or a round's) result on a banner; Space or Enter skip it, R plays the turn again."""

    name = "turn_over"

    def __init__(self, end: float = 0.0) -> None:
        self.end = end

    def command(self, app, cmd, now: float) -> bool:
        if cmd in (Command.PAUSE, Command.CONFIRM):
            self.end = now
            return True
        if cmd is Command.RESTART:
            app.session.undo_turn()
            app.restart_round(now)
            return True
        return False

    def update(self, app, now: float) -> None:
        if now >= self.end:
            if app.session.match.finished:
                app.go("results", now)
            else:
                app.begin_turn(now)

    def draw(self, app, surf, lay, now: float) -> None:
        if app.session.match.results:
            title, sub, colour = app.presenter.round_banner()
            screens.banner(surf, lay, title, sub, colour)
