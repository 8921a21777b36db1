"""Train, then challenge: the Training scene shows a fresh agent learning until its env's competence
target is met, then starts a match on it; if the budget runs out first it says so and offers T
(train on) or Enter (the shipped agent), never a silent weak agent."""

from __future__ import annotations

from dataclasses import replace

from gesture_gym.play.inputs import Command
from gesture_gym.play.scenes.base import Scene, register
from gesture_gym.play.training import TrainingRun


@register
class Training(Scene):
    """A fresh DDPG agent learns in the background; when competent, a versus match against it begins."""

    name = "training"

    def __init__(self, run: TrainingRun) -> None:
        self.run = run
        self.started = 0.0

    def enter(self, app, now: float) -> None:
        self.started = now

    def command(self, app, cmd, now: float) -> bool:
        if cmd is Command.RESTART:  # R stops the training and plays the round
            app.cancel_training(now)
            app.begin_turn(now)
            return True
        if cmd is Command.TRAIN:  # T again: train on after a spent budget
            if self.run.out_of_budget:
                self.run.train_on()
                app.say(f"training on for {self.run.budget:.0f} s more", now)
            else:
                app.say("already training", now)
            return True
        if cmd is Command.CONFIRM and self.run.out_of_budget:  # Enter: the shipped agent instead
            name = self.run.keep()
            self.run.stop()
            app.base.run = None
            challenge(app, None)
            app.say(f"playing the shipped agent (the one trained here is kept as {name})", now, 5.0)
            app.start(now)
            return True
        return False

    def update(self, app, now: float) -> None:
        run = self.run
        if run.error is not None:
            app.say(f"training failed: {run.error}", now, 6.0)
            run.stop()
            app.begin_turn(now)
        elif run.finished:
            opponent = run.opponent()
            run.stop()
            challenge(app, opponent)
            app.say(f"{run.run.outcome.line(run.target)}: your turn to beat it", now, 5.0)
            app.start(now)


def challenge(app, trained) -> None:
    """Set up a versus match on this env against `trained` (None: the shipped agent)."""
    s = app.session
    s.trained = trained
    challenge_in = s.opts.match.game_mode.after_training  # the point of training: a challenger
    if challenge_in is not None:
        s.opts = replace(s.opts, match=replace(s.opts.match, mode=challenge_in))
    s.setup(s.spec.name, keep_names=True)  # picks up the trained agent for this env, if any
