"""`train --watch`: the live window (gesture_gym.ui.train_view) as a training callback."""

from __future__ import annotations

from typing import Any

from gesture_gym.agents.training.callbacks import Callback


class Watch(Callback):
    """Draw every Nth episode step by step and the curve after each; closing the window stops."""

    def __init__(self, trainer: Any, total: int, render_every: int, speed: float) -> None:
        from gesture_gym.ui.train_view import TrainView

        self.view = TrainView(trainer.spec.name, total, render_every, speed,
                              float(trainer.env.metadata.get("render_fps", 30)))
        for s in trainer.history:
            self.view.episode_done(s.episode, s.ret, s.moving_avg, s.steps_per_s, s.steps)

    def on_step(self, run: Any) -> None:
        t = run.trainer
        ep = t.episode + 1
        self.view.step(t.env.render() if self.view.shows(ep) else None, ep, t.episode_step)
        if self.view.closed:
            t.request_stop()

    def on_episode_end(self, run: Any, stats: Any) -> None:
        self.view.episode_done(stats.episode, stats.ret, stats.moving_avg, stats.steps_per_s,
                               stats.steps)

    def on_loop_end(self, run: Any) -> None:
        self.view.close()
