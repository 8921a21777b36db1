"""The scenes of a round: Countdown, Playing (the only one under which the sim clock runs), TurnOver."""

from __future__ import annotations

import math

from gesture_gym.play import events
from gesture_gym.play.inputs import Command
from gesture_gym.play.scenes.base import USED, Go, Host, Scene, Toggle, Transition, register
from gesture_gym.play.scenes.results import Results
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

    def update(self, app: Host, now: float) -> Transition:
        if self.shown != (n := self.left(now)):
            self.shown = n
            app.session.emit(events.COUNTDOWN_TICK, now, left=n)
        if now >= self.end and not app.holds("countdown"):
            return Go(Playing(first_step_now=True))
        return None

    def draw(self, app: Host, surf, lay, now: float) -> None:
        plan = app.session.match.plan
        screens.countdown(surf, lay, str(self.left(now)), f"Round {plan.round}: {app.presenter.turn_text()}",
                          f"same start for everyone (seed {plan.seed})")


@register
class Playing(Scene):
    """A turn under way: Space pauses; the turn steps on the sim clock and ends when its time is up.

    `first_step_now`: after a countdown the turn's first step is due at once (at entering)."""

    name = "playing"
    steps_sim = True

    def __init__(self, first_step_now: bool = False) -> None:
        self.first_step_now = first_step_now

    def enter(self, app: Host, now: float) -> Transition:
        s = app.session
        app.sync_clock(now)
        s.turn.clock.t0 = s.sim.sim(now)
        s.emit(events.PLAY_STARTED, now)
        return self.update(app, now) if self.first_step_now else None

    def command(self, app: Host, cmd, now: float) -> Transition | bool:
        if cmd is Command.PAUSE:
            return Toggle("paused")
        return False

    def update(self, app: Host, now: float) -> Transition:
        app.session.advance(now)
        return app.end_turn(now) if app.session.turn.done else None


@register
class TurnOver(Scene):
    """A turn's (or a round's) result on a banner; Space or Enter skip it, R plays the turn again."""

    name = "turn_over"

    def __init__(self, end: float = 0.0) -> None:
        self.end = end

    def command(self, app: Host, cmd, now: float) -> Transition | bool:
        if cmd in (Command.PAUSE, Command.CONFIRM):
            self.end = now
            return USED
        if cmd is Command.RESTART:
            app.session.undo_turn()
            return app.restart_round(now)
        return False

    def update(self, app: Host, now: float) -> Transition:
        if now < self.end:
            return None
        return Go(Results()) if app.session.match.finished else app.begin_turn(now)

    def draw(self, app: Host, surf, lay, now: float) -> None:
        if app.session.match.results:
            title, sub, colour = app.presenter.results.round_banner()
            screens.banner(surf, lay, title, sub, colour)
