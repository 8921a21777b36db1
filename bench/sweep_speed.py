"""Sweep speed-up (#14): the same runs one after another (each the `gesture-gym train` command, in
this process) against `gesture-gym sweep` on Ray Tune with 2 CPUs. Printed: both wall times, the
speed-up, Ray's own start-up and tear-down, and the load average (the machine may be shared).

    nice -n 10 .venv/bin/python bench/sweep_speed.py                   # 4 runs of 60 episodes
    nice -n 10 .venv/bin/python bench/sweep_speed.py --episodes 100 --seeds 3
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from gesture_gym.cli import main as cli
from gesture_gym.sweep.grid import expand, parse_axes
from gesture_gym.sweep.trial import run_train


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--grid", default="noise=0.1,0.3")
    ap.add_argument("--seeds", type=int, default=2)
    ap.add_argument("--episodes", type=int, default=60)
    ap.add_argument("--cpus", type=int, default=2)
    args = ap.parse_args()
    extra = ("--eval-episodes", "20", "--record-competence")
    runs = expand("pendulum", parse_axes([args.grid]), list(range(args.seeds)), args.episodes, extra)
    print(f"{len(runs)} runs of {args.episodes} pendulum episodes; load average "
          f"{os.getloadavg()[0]:.1f} on {os.cpu_count()} cores", flush=True)
    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.perf_counter()
        for r in runs:
            rc, _, _ = run_train(list(r.argv), Path(tmp) / r.folder)
            assert rc == 0
        seq = time.perf_counter() - t0
        print(f"one after another: {seq:.1f} s", flush=True)
        import ray

        t0 = time.perf_counter()
        ray.init(num_cpus=args.cpus, include_dashboard=False, log_to_driver=False)
        ray.shutdown()
        overhead = time.perf_counter() - t0
        t0 = time.perf_counter()
        argv = ["sweep", "--env", "pendulum", "--grid", args.grid, "--seeds", str(args.seeds),
                "--episodes", str(args.episodes), "--eval-episodes", "20", "--cpus", str(args.cpus),
                "--out", str(Path(tmp) / "sweep")]
        assert cli(argv) == 0
        par = time.perf_counter() - t0
    print(f"sweep on Ray, {args.cpus} CPUs: {par:.1f} s (Ray start + stop alone: {overhead:.1f} s)")
    print(f"speed-up {seq / par:.2f}x; without Ray's start-up {seq / max(par - overhead, 1e-9):.2f}x; "
          f"load average at end {os.getloadavg()[0]:.1f}")


if __name__ == "__main__":
    main()
