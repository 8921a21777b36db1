"""Training until competent (#17): validate every few episodes on seeds apart from the evaluation's
and stop when the env's target (its EnvSpec's `competence`) is met or the time budget runs out.

`class_config(env)` gives the in-class settings, what each env needs to learn within a lesson: they
live in the env's registry entry (its EnvSpec's `competence.settings`), beside its target.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from typing import Any

from gesture_gym.agents.ddpg import DDPGConfig
from gesture_gym.agents.targets import target_of, validate
from gesture_gym.agents.train import EpisodeStats, Trainer
from gesture_gym.agents.training.callbacks import Callback
from gesture_gym.agents.training.config import DEFAULT_BUDGET
from gesture_gym.envs import Competence, get_spec
from gesture_gym.errors import UserError

MAX_EPISODES = 100_000  # an in-class run ends on its target or its budget, not on a count

def class_settings(env_name: str) -> dict[str, Any]:
    """The in-class DDPG settings of an env: its competence target's (presets share their family's)."""
    target = get_spec(env_name).competence
    return dict(target.settings) if target is not None else {}


def class_config(env_name: str, **overrides: Any) -> DDPGConfig:
    """The in-class DDPGConfig of an env, with `overrides` (e.g. flags a user gave) on top."""
    return DDPGConfig(**{"episodes": MAX_EPISODES, **class_settings(env_name), **overrides})


@dataclass(frozen=True)
class Check:
    """One validation: after `episode` episodes and `seconds` of the run."""

    episode: int
    steps: int
    seconds: float
    score: float
    met: bool

    def to_dict(self) -> dict[str, Any]:
        return {"episode": self.episode, "steps": self.steps, "seconds": round(self.seconds, 3),
                "score": round(self.score, 4), "met": self.met}


@dataclass
class Outcome:
    """How an in-class run ended: 'competent', 'budget' (ran out first) or 'stopped'."""

    reason: str = "running"
    episodes: int = 0
    steps: int = 0
    seconds: float = 0.0  # wall time of the run so far (training + validation), all sessions
    checks: list[Check] = field(default_factory=list)

    @property
    def competent(self) -> bool:
        return self.reason == "competent"

    def line(self, target: Competence) -> str:
        """What the screen and the terminal say when the run ends."""
        if self.competent:
            return f"competent after {self.episodes} episodes in {self.seconds:.0f} s"
        best = max((c.score for c in self.checks), default=None)
        shown = "none yet" if best is None else f"{best:.0%}" if target.rule == "share" else f"{best:.1f}"
        if self.reason == "budget":
            return (f"not competent within {self.seconds:.0f} s ({self.episodes} episodes; best "
                    f"validation {shown}, target {target.describe()})")
        return f"stopped after {self.episodes} episodes in {self.seconds:.0f} s"

    def to_dict(self, target: Competence, budget: float) -> dict[str, Any]:
        return {"target": target.describe(), "rule": target.rule, "threshold": target.target,
                "share": target.share, "validation_episodes": target.episodes,
                "validation_seed": target.seed, "check_every": target.check_every,
                "budget_seconds": budget, "result": self.reason, "episodes": self.episodes,
                "steps": self.steps, "seconds": round(self.seconds, 3),
                "checks": [c.to_dict() for c in self.checks]}


class UntilCompetent(Callback):
    """A TrainRun callback: halt when the env's target is met (validated every few episodes) or
    `budget` seconds of wall time pass (all sessions: `extend` trains on)."""

    def __init__(self, budget: float, target: Competence | Any,
                 clock: Callable[[], float] = time.perf_counter) -> None:
        self.target = target
        self.budget = float(budget)
        self.clock = clock
        self.outcome = Outcome()
        self._spent = 0.0  # seconds of earlier sessions
        self._t0: float | None = None
        self._reason = "running"

    @property
    def elapsed(self) -> float:
        """Seconds of the run so far, all sessions."""
        now = 0.0 if self._t0 is None else self.clock() - self._t0
        return self._spent + now

    @property
    def time_left(self) -> float:
        return max(0.0, self.budget - self.elapsed)

    def extend(self, seconds: float) -> None:
        """Give a run that ran out `seconds` more from now (the window's T again)."""
        self.budget = self.elapsed + float(seconds)
        self.outcome.reason = "running"

    def check(self, trainer: Trainer) -> Check:
        """Validate now and record it."""
        result = validate(trainer, self.target)
        c = Check(trainer.episode, trainer.steps, self.elapsed, self.target.score(result.returns),
                  self.target.met(result.returns))
        self.outcome.checks.append(c)
        return c

    def on_training_start(self, run: Any) -> None:
        self._t0 = self.clock()  # (a stop asked before the thread got here still stops it)
        self._reason = "running"

    def on_episode_start(self, run: Any) -> None:
        if self.elapsed >= self.budget:
            self._reason = "budget"
            run.halt()

    def on_step(self, run: Any) -> None:
        if self.elapsed >= self.budget:
            run.trainer.request_stop()

    def on_episode_end(self, run: Any, stats: EpisodeStats) -> None:
        self.outcome.episodes = stats.episode
        self.outcome.steps = stats.steps
        if stats.episode % self.target.check_every == 0 and self.check(run.trainer).met:
            self._reason = "competent"
            run.halt()

    def on_loop_end(self, run: Any) -> None:
        if self._reason == "running":  # stopped: by the budget mid-episode, or by the caller
            self._reason = "budget" if self.elapsed >= self.budget else "stopped"
        self._spent = self.elapsed
        self._t0 = None
        self.outcome.reason = self._reason
        self.outcome.seconds = self._spent

    def entries(self, run: Any) -> dict[str, Any]:
        return {"competence": self.outcome.to_dict(self.target, self.budget)}


class CompetenceRun:
    """Drives a Trainer until its env's target is met or `budget` seconds pass; `run()` yields each
    finished episode (the training service with an UntilCompetent callback). Call `run()` again with
    more budget (`extend`) to train on."""

    def __init__(self, trainer: Trainer, budget: float = DEFAULT_BUDGET,
                 target: Competence | None = None,
                 clock: Callable[[], float] = time.perf_counter) -> None:
        if not budget > 0:
            raise UserError(f"the time budget must be positive, not {budget}: try --budget 60")
        self.trainer = trainer
        self.competence = UntilCompetent(budget, target if target is not None
                                     else target_of(trainer.spec.name), clock)

    target = property(lambda self: self.competence.target)
    budget = property(lambda self: self.competence.budget)
    outcome = property(lambda self: self.competence.outcome)
    elapsed = property(lambda self: self.competence.elapsed)
    time_left = property(lambda self: self.competence.time_left)

    def extend(self, seconds: float) -> None:
        """Train on: `seconds` more, and the stop the spent budget asked for is lifted."""
        self.competence.extend(seconds)
        self.trainer.clear_stop()

    def check(self) -> Check:
        return self.competence.check(self.trainer)

    def run(self, on_step: Callable[[Trainer], None] | None = None) -> Iterator[EpisodeStats]:
        """Train, yielding each finished episode, until competent, out of budget or stopped."""
        from gesture_gym.agents.training.callbacks import OnStep
        from gesture_gym.agents.training.config import TrainConfig
        from gesture_gym.agents.training.run import TrainRun

        t = self.trainer
        callbacks = [self.competence, *([OnStep(on_step)] if on_step is not None else [])]
        run = TrainRun(TrainConfig(ddpg=t.config, seed=t.seed), t, callbacks)
        yield from run.episodes()
