"""Time to competence with the in-class settings (#17): median and worst of 5 seeds per game env.

Each run is `gesture-gym train --until-competent --budget B --env ENV --seed S`'s loop
(gesture_gym.agents.competence.CompetenceRun): validate every few episodes on the env's validation starts,
stop at the env's target or when the budget runs out. A run that runs out counts as "> B s".
Printed: one row per env (a Markdown table for the README), and each run's seconds and episodes.
The time includes validation. `--clock cpu` (the default) counts this process's CPU seconds, which a
shared machine's load does not stretch (training is one thread, so on an idle machine they are the
wall seconds); `--clock wall` counts wall time as the game does.

    nice -n 10 .venv/bin/python bench/competence.py                     # every game env, ~30 min
    nice -n 10 .venv/bin/python bench/competence.py --env cartpole --seeds 0 1 2 \\
        --set hidden=64,64 --set updates_per_step=2                    # try settings
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from gesture_gym.agents.competence import CompetenceRun, class_config, class_settings, target_of
from gesture_gym.agents.train import Trainer

ENVS = ("pendulum", "cartpole", "cartpole-gentle", "pendulum-gentle", "cstr", "acrobot", "mountaincar")


def parse_set(items: list[str]) -> dict[str, object]:
    """`key=value` pairs: ints, floats, or comma lists of ints (hidden)."""
    out: dict[str, object] = {}
    for item in items:
        key, _, value = item.partition("=")
        if "," in value:
            out[key] = tuple(int(v) for v in value.split(","))
        else:
            try:
                out[key] = int(value)
            except ValueError:
                out[key] = float(value)
    return out


def one(env: str, seed: int, budget: float, overrides: dict[str, object],
        clock: str) -> tuple[float | None, int, float]:
    """(seconds to competence or None, episodes, best score) of one run."""
    trainer = Trainer(env, class_config(env, **overrides), seed)
    run = CompetenceRun(trainer, budget, clock=time.process_time if clock == "cpu" else time.perf_counter)
    for _ in run.run():
        pass
    trainer.close()
    o = run.outcome
    best = max((c.score for c in o.checks), default=float("nan"))
    return (o.seconds if o.competent else None), o.episodes, best


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--env", nargs="+", default=list(ENVS))
    ap.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2, 3, 4])
    ap.add_argument("--budget", type=float, default=60.0)
    ap.add_argument("--clock", choices=("cpu", "wall"), default="cpu")
    ap.add_argument("--set", action="append", default=[], help="override a setting: key=value")
    args = ap.parse_args()
    overrides = parse_set(args.set)
    print(f"load average at start: {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores; "
          f"niceness {os.nice(0)}; clock {args.clock}", flush=True)
    rows = []
    for env in args.env:
        settings = {**class_settings(env), **overrides}
        print(f"{env}: target {target_of(env).describe()}; settings {settings}", flush=True)
        times, eps = [], []
        for seed in args.seeds:
            t0 = time.perf_counter()
            secs, n, best = one(env, seed, args.budget, overrides, args.clock)
            shown = f"{secs:.1f} s" if secs is not None else f"> {args.budget:.0f} s (best {best:.3g})"
            print(f"  seed {seed}: {shown}, {n} episodes (wall {time.perf_counter() - t0:.1f} s)",
                  flush=True)
            times.append(secs if secs is not None else float("inf"))
            eps.append(n)
        met = sum(t != float("inf") for t in times)
        med, worst = statistics.median(times), max(times)

        def fmt(t: float) -> str:
            return f"{t:.0f} s" if t != float("inf") else f"> {args.budget:.0f} s"

        rows.append(f"| {env} | {target_of(env).describe()} | {fmt(med)} | {fmt(worst)} | "
                    f"{met} of {len(times)} | {int(statistics.median(eps))} |")
    print(f"\nload average at end: {os.getloadavg()[0]:.1f}")
    print("| env | target | median | worst | competent within budget | median episodes |")
    print("|---|---|---|---|---|---|")
    print("\n".join(rows))


if __name__ == "__main__":
    main()
