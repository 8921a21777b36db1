"""A local sweep's start and stop (#24), before and after, alternated in one run: Ray started here
until both workers have the app imported (what a sweep waits for before its first run), then Ray's
stop. "before": Ray's full set of head processes, and each worker importing the app as its actor
starts; "lean": no dashboard head, autoscaler monitor or log monitor, and the workers importing the
app as their processes start (runner.lean_start, trial.PRELOAD); "now": lean, and the workers
started with the raylet, not once the driver has connected (runner.local_config). Nothing is
trained. Prints each round's seconds and the load average beside them.

    .venv/bin/python bench/sweep_start.py --rounds 4
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from gesture_gym.sweep import runner
from gesture_gym.sweep.runner import Cluster
from gesture_gym.sweep.trial import Worker

UNUSED, CONFIG = runner.UNUSED, runner.local_config


def _round(cpus: int) -> tuple[float, float, float]:
    t0 = time.perf_counter()
    cluster = Cluster(None, cpus).__enter__()
    up = time.perf_counter() - t0
    remote = cluster.ray.remote(num_cpus=1, max_restarts=0)(Worker)
    workers = [remote.remote() for _ in range(cpus)]
    cluster.ray.get([w.__ray_ready__.remote() for w in workers])
    ready = time.perf_counter() - t0
    for w in workers:
        cluster.ray.kill(w)
    t1 = time.perf_counter()
    cluster.__exit__(None, None, None)
    return up, ready, time.perf_counter() - t1


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--cpus", type=int, default=2)
    args = ap.parse_args()
    for mode in ("before", "lean", "now") * args.rounds:
        runner.UNUSED = () if mode == "before" else UNUSED
        config = {"before": CONFIG((), False), "lean": CONFIG(prestart=False), "now": CONFIG()}[mode]
        runner.local_config = lambda c=config: c  # type: ignore[assignment]
        up, ready, stop = _round(args.cpus)
        print(f"{mode}: Ray up {up:.2f} s, {args.cpus} workers ready to train {ready:.2f} s, "
              f"stop {stop:.2f} s; load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores",
              flush=True)


if __name__ == "__main__":
    main()
