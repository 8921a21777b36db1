"""Train, then challenge: a fresh DDPG agent learns on a background thread while the window shows
its env (about 30 pictures a second) and its learning curve; then it becomes the opponent."""

from __future__ import annotations

import threading
import time

import numpy as np

from app.errors import UserError
from app.game.arena import close_env
from app.game.opponents import Opponent

PICTURE_PERIOD = 1 / 30  # seconds between pictures of the training env (rendering costs ~3 ms)


class TrainingRun:
    """`TrainingRun(env, episodes)` starts training at once; poll `finished`, `returns`, `picture()`."""

    def __init__(self, env_name: str, episodes: int = 60, seed: int = 0, warmup_steps: int = 2000) -> None:
        try:
            from app.agents.ddpg import DDPGConfig
            from app.agents.train import Trainer
        except ImportError as exc:  # pragma: no cover - the agents package ships with the app
            raise UserError(f"training is not available here ({exc})") from None
        if episodes < 1:
            raise UserError(f"train for at least one episode, not {episodes}: use --train-episodes 60")
        self.env_name, self.episodes = env_name, int(episodes)
        self.trainer = Trainer(env_name, DDPGConfig(episodes=self.episodes, warmup_steps=warmup_steps),
                               seed=seed, render_mode="rgb_array")
        self.returns: list[float] = []
        self.error: BaseException | None = None
        self.finished = False
        self.started = time.monotonic()
        self.seconds = 0.0
        self._picture: np.ndarray | None = None
        self._last_picture = 0.0
        self._thread = threading.Thread(target=self._run, name="training", daemon=True)
        self._thread.start()

    def _run(self) -> None:
        try:
            for stats in self.trainer.run(self.episodes, on_step=self._on_step):
                self.returns.append(float(stats.ret))
            self.finished = not self.trainer.stopped
        except BaseException as exc:  # shown by the window
            self.error = exc
        finally:
            self.seconds = time.monotonic() - self.started

    def _on_step(self, trainer) -> None:
        now = time.monotonic()
        if now - self._last_picture >= PICTURE_PERIOD:
            self._last_picture = now
            self._picture = trainer.env.render()

    @property
    def episodes_done(self) -> int:
        return len(self.returns)

    @property
    def last_return(self) -> float:
        return self.returns[-1] if self.returns else float("nan")

    def picture(self) -> np.ndarray | None:
        return self._picture

    def opponent(self) -> Opponent:
        """The trained policy as the agent to beat."""
        policy = self.trainer.policy()
        note = f"trained here: {self.episodes_done} episodes in {self.seconds:.0f} s"
        return Opponent("fresh DDPG agent", policy.act, note, self.env_name)

    def stop(self) -> None:
        self.trainer.request_stop()
        self._thread.join(timeout=5.0)
        close_env(self.trainer.env)  # before the trainer closes it: the window stays
        self.trainer.close()
