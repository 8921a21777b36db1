"""Callbacks around a TrainRun, in the style of Stable-Baselines3's BaseCallback: each hook sees
the run; `run.halt()` ends the loop at the episode's end. Pure of pygame: a drawing or a curve
writer comes in as a function."""

from __future__ import annotations

import csv
import io
import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any

from gesture_gym.agents.targets import target_of, validate
from gesture_gym.atomic import write_bytes


class Callback:
    """The hooks, all optional: override the ones a callback needs."""

    def on_training_start(self, run: Any) -> None:
        """Before the first episode of this call of `run.episodes()`."""

    def on_episode_start(self, run: Any) -> None:
        """Before each episode (e.g. a spent budget halts here)."""

    def on_step(self, run: Any) -> None:
        """After every env step; its time is not counted as training."""

    def on_episode_end(self, run: Any, stats: Any) -> None:
        """After each finished episode."""

    def on_diverged(self, run: Any) -> None:
        """Training went non-finite; the trainer is back at its last finite episode."""

    def on_loop_end(self, run: Any) -> None:
        """The loop is over: finished, halted, stopped or failed."""

    def on_training_end(self, run: Any) -> None:
        """After the loop, before the evaluation: choose or change `run.actor_state`."""

    def entries(self, run: Any) -> dict[str, Any]:
        """What this callback adds to the final policy's manifest."""
        return {}


class OnStep(Callback):
    """A plain function after every env step, `fn(trainer)`."""

    def __init__(self, fn: Callable[[Any], None]) -> None:
        self.fn = fn

    def on_step(self, run: Any) -> None:
        self.fn(run.trainer)


class ProgressReport(Callback):
    """The progress bar on a terminal; off one, a line every tenth of the run."""

    def __init__(self, bar: Any, total: int, stream: Any = None) -> None:
        self.bar, self.total = bar, total
        self.every = max(1, total // 10)
        self.stream = stream

    def on_training_start(self, run: Any) -> None:
        self.bar.n = run.trainer.episode

    def on_episode_end(self, run: Any, stats: Any) -> None:
        self.bar.update(1, ret=round(stats.ret, 1), avg=round(stats.moving_avg, 1),
                        sps=int(stats.steps_per_s))
        if not self.bar.enabled and (stats.episode % self.every == 0 or stats.episode == self.total):
            (self.stream or sys.stderr).write(
                f"episode {stats.episode}/{self.total}: return {stats.ret:.1f}, average "
                f"{stats.moving_avg:.1f}, {stats.steps_per_s:.0f} steps/s\n")

    def on_loop_end(self, run: Any) -> None:
        self.bar.close()


class KeepBest(Callback):
    """Validate every `every` episodes and at the end; ship the best validated actor."""

    def __init__(self, every: int, episodes: int, seed: int) -> None:
        self.every, self.episodes, self.seed = every, episodes, seed

    def on_episode_end(self, run: Any, stats: Any) -> None:
        if stats.episode % self.every == 0:
            run.trainer.validate(self.episodes, self.seed)

    def on_training_end(self, run: Any) -> None:
        t = run.trainer
        if not t.history:
            return
        t.validate(self.episodes, self.seed)  # the last weights may be the best
        best = t.best
        run.actor_state = best["actor"]
        run.selection = {"rule": f"best validation mean, checked every {self.every} episodes and "
                                 "at the end", "episode": best["episode"], "steps": best["steps"],
                         "validation": {k: best[k] for k in ("episodes", "seed", "mean", "min")}}


class Snapshots(Callback):
    """After the given episodes, the policy as NAME-epEP.pt + manifest: the rungs of a ladder."""

    def __init__(self, episodes: tuple[int, ...]) -> None:
        self.at = set(episodes)
        self.written: list[Path] = []

    def on_episode_end(self, run: Any, stats: Any) -> None:
        if stats.episode in self.at:
            self.written.append(run.write_snapshot())


def write_log(path: Path, rows: list[dict[str, Any]]) -> None:
    """The run's CSV log, one row per episode, atomically."""
    buf = io.StringIO()
    fields = ["episode", "steps", "updates", "ret", "length", "moving_avg", "wall", "steps_per_s"]
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(["episode", "steps", "updates", "return", "length", "moving_avg", "wall_s",
                "steps_per_s"])
    for r in rows:
        w.writerow([round(r[k], 4) if isinstance(r[k], float) else r[k] for k in fields])
    write_bytes(path, buf.getvalue().encode())


class Checkpoint(Callback):
    """Every `every` episodes the checkpoint (unless `checkpoint` is False: a sweep's run keeps
    none) and the log; at the end, those and the curve (drawn by `curve(path, returns, moving,
    title)` if given)."""

    def __init__(self, every: int, curve: Callable[..., None] | None = None,
                 checkpoint: bool = True) -> None:
        self.every, self.curve, self.checkpoint = every, curve, checkpoint

    def save(self, run: Any, final: bool) -> None:
        t, paths = run.trainer, run.paths
        paths.out.mkdir(parents=True, exist_ok=True)
        if self.checkpoint:
            t.save_checkpoint(paths.ckpt)
        write_log(paths.log, [s.to_row() for s in t.history])
        if final and t.history and self.curve is not None:
            self.curve(paths.curve, [s.ret for s in t.history], [s.moving_avg for s in t.history],
                       f"{'TD3' if t.config.td3 else 'DDPG'} on {t.spec.name} (seed {t.seed}): "
                       "learning curve")

    def on_episode_end(self, run: Any, stats: Any) -> None:
        if stats.episode % self.every == 0:
            self.save(run, final=False)

    def on_diverged(self, run: Any) -> None:
        self.save(run, final=False)  # the trainer is back at its last finite episode

    def on_training_end(self, run: Any) -> None:
        self.save(run, final=True)


class CompetenceRecord(Callback):
    """Validate every few episodes until the env's target is first met, without stopping; the
    manifest's "competence_record" says when (sweeps use it)."""

    def __init__(self, env_name: str) -> None:
        self.target = target_of(env_name)
        self.first: dict[str, Any] | None = None
        self.checks = 0

    def on_episode_end(self, run: Any, stats: Any) -> None:
        trainer = run.trainer
        if self.first is not None or trainer.episode % self.target.check_every:
            return
        self.checks += 1
        if self.target.met(validate(trainer, self.target).returns):
            self.first = {"episode": trainer.episode, "steps": trainer.steps,
                          "seconds": round(trainer.wall, 3)}

    def entries(self, run: Any) -> dict[str, Any]:
        return {"competence_record": {
            "target": self.target.describe(), "first_met": self.first,
            "seconds": "training seconds (validation not counted)", "checks": self.checks}}
