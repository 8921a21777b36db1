"""The polish after DDPG as a callback: N generations of evolution strategies on the kept actor's
return (gesture_gym.agents.polish), on Pendulum's batched model; its log and manifest entry."""

from __future__ import annotations

import contextlib
import csv
import io
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

from gesture_gym.agents.training.callbacks import Callback
from gesture_gym.atomic import write_bytes


def write_polish_log(path: Path, rows: list[dict[str, object]]) -> None:
    buf = io.StringIO()
    if rows:
        w = csv.DictWriter(buf, fieldnames=list(rows[0]), lineterminator="\n")
        w.writeheader()
        w.writerows(rows)
    write_bytes(path, buf.getvalue().encode())


def _no_guard(stop: Callable[[], None]) -> contextlib.AbstractContextManager[list[bool]]:
    return contextlib.nullcontext([])


class Polish(Callback):
    """On training's end, polish `run.actor_state` by `config` (a PolishConfig); `guard(stop)` is
    the context that turns a Ctrl-C into `stop()` (the command's), yielding a list that is
    non-empty once pressed."""

    def __init__(self, config: Any, guard: Callable[..., Any] = _no_guard) -> None:
        self.config, self.guard = config, guard
        self.record: dict[str, object] | None = None
        self.stopped = False

    def on_training_end(self, run: Any) -> None:
        t = run.trainer
        if t.stopped or not (t.history or run.config.init is not None):
            return
        run.actor_state, self.record, self.stopped = self.polish(run, run.actor_state)

    def polish(self, run: Any, actor_state: dict[str, Any]) -> tuple[dict[str, Any], dict, bool]:
        from gesture_gym.agents.pendulum_model import PendulumModel, seeded_starts
        from gesture_gym.agents.polish import Polisher
        from gesture_gym.progress import Progress

        trainer, config, log = run.trainer, self.config, run.paths.polish_log
        policy = trainer.policy(actor_state)
        env = policy.make_env()
        try:
            model = PendulumModel.of_env(env.unwrapped)
            val = seeded_starts(env, range(config.val_seed, config.val_seed + config.val_episodes))
        finally:
            env.close()
        polisher = Polisher(policy.actor, model, config, trainer.seed, val,
                            trainer.config.delay_steps)
        bar = Progress(config.generations, f"polish {trainer.spec.name}")
        rows = []
        every = max(1, config.generations // 10)
        t0 = time.perf_counter()
        with self.guard(polisher.request_stop) as stopped:
            try:
                for stats in polisher.run():
                    rows.append(stats.to_row())
                    bar.update(1, best=round(stats.best_validation, 1))
                    if not bar.enabled and (stats.generation % every == 0
                                            or stats.generation == config.generations):
                        sys.stderr.write(f"polish generation {stats.generation}/"
                                         f"{config.generations}: best validation "
                                         f"{stats.best_validation:.1f} (generation "
                                         f"{stats.best_generation})\n")
            finally:
                bar.close()
        write_polish_log(log, rows)
        record = {**polisher.record(), "log": log.name, "stopped": bool(stopped),
                  "wall_s": round(time.perf_counter() - t0, 1)}
        return polisher.best_state(), record, bool(stopped)

    def entries(self, run: Any) -> dict[str, Any]:
        return {} if self.record is None else {"polish": self.record}

    def summary(self) -> str:
        """The line `train` prints of a polish."""
        r = self.record
        assert r is not None
        return (f"polished {r['generations_run']} generations: kept generation "
                f"{r['kept_generation']} (validation mean {r['validation_after']:.1f}, "
                f"{r['validation_before']:.1f} before, {r['config']['val_episodes']} episodes; "
                f"{r['wall_s']:.0f} s)")
