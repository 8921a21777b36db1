"""Train, then challenge: the Training scene shows a fresh agent learning, then starts a match on it."""

from __future__ import annotations

from dataclasses import replace

from app.play.inputs import Command
from app.play.scenes.base import Scene, register
from app.play.training import TrainingRun


@register
class Training(Scene):
    """A fresh DDPG agent learns in the background; when it has, a versus match against it begins."""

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
        return False

    def update(self, app, now: float) -> None:
        run, s = self.run, app.session
        if run.error is not None:
            app.say(f"training failed: {run.error}", now, 6.0)
            run.stop()
            app.begin_turn(now)
        elif run.finished:
            s.trained = run.opponent()
            run.stop()
            if s.opts.match.mode in ("solo", "watch"):  # the point of training: a challenger
                s.opts = replace(s.opts, match=replace(s.opts.match, mode="versus"))
            s.setup(s.spec.name, keep_names=True)  # picks up the trained agent for this env
            app.say(f"your turn: beat the agent trained for {run.episodes_done} episodes", now, 5.0)
            app.start(now)
