"""`gesture-gym train --polish N`: after DDPG, N generations of evolution strategies on the kept
actor's return (gesture_gym.agents.polish), on Pendulum's batched model; the flags, checks, log, entry."""

from __future__ import annotations

import argparse
import csv
import io
import sys
import time
from pathlib import Path
from typing import Any

from gesture_gym.commands.checks import integer, number
from gesture_gym.commands.interrupts import first_ctrl_c_stops
from gesture_gym.errors import UserError

# (flag, PolishConfig field, type, help); the defaults are PolishConfig's
POLISH_FLAGS = (
    ("--polish-sigma", "sigma", number(0, 10, lo_open=True),
     "with --polish: the perturbation's std in weight units (default 0.01)"),
    ("--polish-lr", "lr", number(0, 1, lo_open=True), "with --polish: Adam's step (default 0.002)"),
    ("--polish-pairs", "pairs", integer(1, 10_000),
     "with --polish: antithetic pairs of perturbed actors per generation (default 32)"),
    ("--polish-starts", "starts", integer(1, 1_000_000),
     "with --polish: random starts each generation scores every actor on (default 256)"),
    ("--polish-val-episodes", "val_episodes", integer(1, 1_000_000),
     "with --polish: validation episodes (seeds from --val-seed) every 25 generations "
     "(default 500)"),
)


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--polish", type=integer(0, 1_000_000), default=0, metavar="GENERATIONS",
                   help="after training, polish the kept policy by evolution strategies on its "
                        "return for this many generations (Pendulum only; default 0: none)")
    for flag, _, typ, help_ in POLISH_FLAGS:
        name = flag.removeprefix("--polish-")
        p.add_argument(flag, type=typ, default=None, dest=f"polish_{name.replace('-', '_')}",
                       metavar=name.removeprefix("val-").upper(), help=help_)


def _given(args: argparse.Namespace) -> dict[str, Any]:
    return {field: getattr(args, f"polish_{field}") for _, field, _, _ in POLISH_FLAGS
            if getattr(args, f"polish_{field}", None) is not None}


def polish_config(args: argparse.Namespace, env_id: str) -> Any:
    """The run's PolishConfig, or None without --polish; one-line refusals before any training."""
    from gesture_gym.agents.pendulum_model import PENDULUM_ID
    from gesture_gym.agents.polish import PolishConfig

    given = _given(args)
    generations = getattr(args, "polish", 0)
    if not generations:
        if given:
            flags = ", ".join(f for f, field, _, _ in POLISH_FLAGS if field in given)
            raise UserError(f"{flags} need --polish GENERATIONS")
        return None
    if env_id != PENDULUM_ID:
        raise UserError(f"--polish needs a batched model of the env and has one of {PENDULUM_ID} "
                        "only: drop --polish or train a pendulum env")
    if getattr(args, "until_competent", False):
        raise UserError("--polish and --until-competent do not go together: drop one")
    return PolishConfig(generations=generations, val_seed=args.val_seed, **given)


def command_parts(args: argparse.Namespace) -> list[str]:
    """The polish flags as the run's command spells them."""
    if not getattr(args, "polish", 0):
        return []
    parts = ["--polish", str(args.polish)]
    for flag, field, _, _ in POLISH_FLAGS:
        value = getattr(args, f"polish_{field}", None)
        if value is not None:
            parts += [flag, f"{value:g}" if isinstance(value, float) else str(value)]
    return parts


def summary(record: dict[str, Any]) -> str:
    """The line `train` prints of a polish."""
    c = record["config"]
    return (f"polished {record['generations_run']} generations: kept generation "
            f"{record['kept_generation']} (validation mean {record['validation_after']:.1f}, "
            f"{record['validation_before']:.1f} before, {c['val_episodes']} episodes; "
            f"{record['wall_s']:.0f} s)")


def write_polish_log(path: Path, rows: list[dict[str, object]]) -> None:
    from gesture_gym.atomic import write_bytes

    buf = io.StringIO()
    if rows:
        w = csv.DictWriter(buf, fieldnames=list(rows[0]), lineterminator="\n")
        w.writeheader()
        w.writerows(rows)
    write_bytes(path, buf.getvalue().encode())


def polish(trainer: Any, actor_state: dict[str, Any], config: Any, seed: int, log: Path
           ) -> tuple[dict[str, Any], dict[str, object], bool]:
    """Polish `actor_state`; returns the kept state, the manifest's entry and whether Ctrl-C
    stopped it (the best so far is kept then)."""
    from gesture_gym.agents.pendulum_model import PendulumModel, seeded_starts
    from gesture_gym.agents.polish import Polisher
    from gesture_gym.progress import Progress

    policy = trainer.policy(actor_state)
    env = policy.make_env()
    try:
        model = PendulumModel.of_env(env.unwrapped)
        val = seeded_starts(env, range(config.val_seed, config.val_seed + config.val_episodes))
    finally:
        env.close()
    polisher = Polisher(policy.actor, model, config, seed, val, trainer.config.delay_steps)
    bar = Progress(config.generations, f"polish {trainer.spec.name}")
    rows = []
    every = max(1, config.generations // 10)
    t0 = time.perf_counter()
    with first_ctrl_c_stops(polisher.request_stop) as stopped:
        try:
            for stats in polisher.run():
                rows.append(stats.to_row())
                bar.update(1, best=round(stats.best_validation, 1))
                if not bar.enabled and (stats.generation % every == 0
                                        or stats.generation == config.generations):
                    sys.stderr.write(f"polish generation {stats.generation}/{config.generations}: "
                                     f"best validation {stats.best_validation:.1f} "
                                     f"(generation {stats.best_generation})\n")
        finally:
            bar.close()
    write_polish_log(log, rows)
    record = {**polisher.record(), "log": log.name, "stopped": bool(stopped),
              "wall_s": round(time.perf_counter() - t0, 1)}
    return polisher.best_state(), record, bool(stopped)
