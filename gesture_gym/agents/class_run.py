"""Train, then challenge (#17): an in-class run on a background thread that a window polls: the
curve, the validations against the target, the time left, how it ended; T again trains on; the
agent is kept in the data folder. Knows nothing of pygame."""

from __future__ import annotations

import threading
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from gesture_gym import envs
from gesture_gym.agents.competence import DEFAULT_BUDGET, CompetenceRun, Outcome, class_config, target_of
from gesture_gym.agents.policy import Policy
from gesture_gym.agents.train import Trainer
from gesture_gym.envs import Competence

PICTURE_PERIOD = 1 / 30  # seconds between pictures of the training env (rendering costs ~3 ms)


class ClassTraining:
    """`ClassTraining(env)` starts at once; poll `returns`, `checks`, `time_left`, `ended`,
    `outcome`, `picture()`; `train_on()` after a spent budget; `keep()` saves the agent."""

    def __init__(self, env_name: str, budget: float = DEFAULT_BUDGET, seed: int = 0,
                 render: bool = True, target: Competence | None = None,
                 clock: Callable[[], float] = time.perf_counter, picture_period: float = PICTURE_PERIOD,
                 **overrides: Any) -> None:
        self.env_name = env_name
        self.target = target if target is not None else target_of(env_name)
        self.trainer = Trainer(env_name, class_config(env_name, **overrides), seed=seed,
                               render_mode="rgb_array" if render else None)
        self.run = CompetenceRun(self.trainer, budget, self.target, clock)  # wall seconds
        self.returns: list[float] = []
        self.error: BaseException | None = None
        self.kept: Path | None = None
        self.cpu_s = 0.0  # the training thread's CPU seconds, all sessions
        self.process_cpu_s = 0.0  # the whole process's meanwhile (the window's threads besides)
        self._render = render
        self._picture_period = picture_period  # the window's redraw period (it shows no more of them)
        self._picture: np.ndarray | None = None
        self._last_picture = 0.0
        self._thread: threading.Thread | None = None
        self._start()

    def _start(self) -> None:
        self._thread = threading.Thread(target=self._work, name="class-training", daemon=True)
        self._thread.start()

    def _work(self) -> None:
        thread, process = time.thread_time(), time.process_time()
        try:
            for stats in self.run.run(on_step=self._on_step if self._render else None):
                self.returns.append(float(stats.ret))
        except BaseException as exc:  # shown by the window
            self.error = exc
        finally:
            self.cpu_s += time.thread_time() - thread
            self.process_cpu_s += time.process_time() - process

    def _on_step(self, trainer: Trainer) -> None:
        now = time.monotonic()
        if now - self._last_picture >= self._picture_period:
            self._last_picture = now
            self._picture = trainer.env.render()

    # What the window shows -------------------------------------------------------------------
    @property
    def running(self) -> bool:
        return self._thread is not None and self._thread.is_alive()

    @property
    def ended(self) -> bool:
        return not self.running

    @property
    def outcome(self) -> Outcome:
        return self.run.outcome

    @property
    def competent(self) -> bool:
        return self.ended and self.run.outcome.competent

    @property
    def time_left(self) -> float:
        return self.run.time_left

    @property
    def episodes(self) -> int:
        return len(self.returns)

    @property
    def checks(self) -> list:
        return list(self.run.outcome.checks)

    def line(self) -> str:
        """'competent after N episodes in S s', 'not competent within ...', or the time left."""
        if self.error is not None:
            return f"training failed: {self.error}"
        if self.running:
            return f"training: {self.episodes} episodes, {self.time_left:.0f} s left"
        return self.run.outcome.line(self.target)

    def picture(self) -> np.ndarray | None:
        return self._picture

    # What the teacher can do -----------------------------------------------------------------
    def train_on(self, seconds: float = DEFAULT_BUDGET) -> None:
        """After a spent budget: `seconds` more, from where it stopped."""
        if self.running:
            return
        self.run.extend(seconds)
        self._start()

    def policy(self) -> Policy:
        return self.trainer.policy()

    def keep(self, folder: Path | None = None) -> Path:
        """Save the agent (policy + manifest with its competence record) in the data folder under
        a readable name; returns the .pt path."""
        from gesture_gym.agents.evaluate import evaluate
        from gesture_gym.agents.kept import agents_dir, new_name
        from gesture_gym.agents.policy import save_policy
        from gesture_gym.agents.training.manifest import policy_manifest

        folder = folder if folder is not None else agents_dir()
        name = new_name(self.env_name, folder)
        policy = self.policy()
        manifest = policy_manifest(
            self.trainer, selection=None,
            evaluation=evaluate(policy.act, policy.make_env, 20, 1000),
            command="trained in the game (T): in-class settings until competent",
            entries={"competence": self.run.outcome.to_dict(self.target, self.run.budget),
                     "curve": [round(r, 3) for r in self.returns]})
        self.kept = save_policy(folder / f"{name}.pt", self.trainer.agent.actor_state_dict(), manifest)
        return self.kept

    def stop(self) -> None:
        self.trainer.request_stop()
        if self._thread is not None:
            self._thread.join(timeout=5.0)
        envs.close_under_window(self.trainer.env)  # the trainer's env, under the game's window
