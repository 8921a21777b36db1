"""Train, then challenge: the Training scene shows a fresh agent learning until its env's competence
target is met, then starts a match on it; if the budget runs out first it says so and offers T
(train on) or Enter (the shipped agent), never a silent weak agent."""

from __future__ import annotations

from dataclasses import replace

from gesture_gym.errors import UserError
from gesture_gym.play.inputs import Command
from gesture_gym.play.scenes.base import USED, Go, Host, Scene, Transition, register
from gesture_gym.play.training import TrainingRun


@register
class Training(Scene):
    """A fresh DDPG agent learns in the background; when competent, a versus match against it begins."""

    name = "training"
    draw_fps = 2.0  # the learning view, twice a second: training comes first
    tracks = False  # nobody steers while the agent learns: the tracker gives way too

    def __init__(self, run: TrainingRun) -> None:
        self.run: TrainingRun | None = run
        self.started = 0.0

    def enter(self, app: Host, now: float) -> Transition:
        self.started = now
        app.sync_clock(now)
        return None

    def command(self, app: Host, cmd, now: float) -> Transition | bool:
        run = self.run
        if run is None:
            return False
        if cmd is Command.RESTART:  # R stops the training and plays the round
            app.cancel_training(now)
            return app.begin_turn(now)
        if cmd is Command.TRAIN:  # T again: train on after a spent budget
            if run.out_of_budget:
                run.train_on()
                app.say(f"training on for {run.budget:.0f} s more", now)
            else:
                app.say("already training", now)
            return USED
        if cmd is Command.CONFIRM and run.out_of_budget:  # Enter: the shipped agent instead
            name = run.keep()
            self.stop()
            challenge(app, None)
            app.say(f"playing the shipped agent (the one trained here is kept as {name})", now, 5.0)
            return app.opening(now)
        return False

    def draw(self, app: Host, surf, lay, now: float) -> None:
        if self.run is not None and self.run.out_of_budget:  # why, and the choices, readable
            from gesture_gym.ui import screens

            screens.choices(surf, lay, *self.run.out_of_time())

    def stop(self) -> None:
        """Stop the training and forget it (R, Tab, Enter after a spent budget)."""
        if self.run is not None:
            self.run.stop()
            self.run = None

    def update(self, app: Host, now: float) -> Transition:
        run = self.run
        if run is None:
            return None
        if run.error is not None:
            app.say(f"training failed: {run.error}", now, 6.0)
            run.stop()
            return app.begin_turn(now)
        if run.finished:
            opponent = run.opponent()
            run.stop()
            challenge(app, opponent)
            app.say(f"{run.run.outcome.line(run.target)}: your turn to beat it", now, 5.0)
            return app.opening(now)
        return None


def train_fresh(app: Host, now: float) -> Transition:
    """T: a fresh agent for this env learns in the background (the Training scene), then is played."""
    if app.trainer is not None:
        app.say("already training", now)
        return None
    if app.session.config.game_mode.from_files:
        app.say("a league plays the agents from their files: train with `gesture-gym train`", now)
        return None
    s = app.session
    try:
        run = TrainingRun(s.spec.name, s.opts.train_budget, seed=s.config.seed)
    except UserError as exc:
        app.say(str(exc), now, 5.0)
        return None
    s.close_turn()
    return Go(Training(run))


def challenge(app: Host, trained) -> None:
    """Set up a versus match on this env against `trained` (None: the shipped agent)."""
    s = app.session
    s.trained = trained
    challenge_in = s.opts.match.game_mode.after_training  # the point of training: a challenger
    if challenge_in is not None:
        s.opts = replace(s.opts, match=replace(s.opts.match, mode=challenge_in))
    s.setup(s.spec.name, keep_names=True)  # picks up the trained agent for this env, if any
