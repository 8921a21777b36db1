"""Sweep speed-up (#14, #24): the same runs one after another in this process (each the training
service, as a sweep's worker runs it) against `gesture-gym sweep` on Ray with --cpus 2, Ray's start
and stop included. Printed: both wall times, the speed-up, Ray's start and stop alone, the per-trial
overhead (worker seconds a run costs beyond the same run alone), and the load average (uptime) at the
start and the end, since the machine may be shared.

    nice -n 10 .venv/bin/python bench/sweep_speed.py --episodes 100     # 4 runs of 100 episodes
    nice -n 10 .venv/bin/python bench/sweep_speed.py --episodes 40
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from gesture_gym.cli import main as cli
from gesture_gym.sweep.grid import expand, parse_axes
from gesture_gym.sweep.runner import Cluster, job_of
from gesture_gym.sweep.trial import train_run

MARKS: dict[str, float] = {}  # the sweep's own moments (time.time()), noted by the wrappers below


def _noting(name: str, method):  # type: ignore[no-untyped-def]
    def noted(*a, **k):  # type: ignore[no-untyped-def]
        MARKS.setdefault(f"{name} begin", time.time())
        try:
            return method(*a, **k)
        finally:
            MARKS.setdefault(f"{name} end", time.time())
    return noted


def _breakdown(out: Path, runs: list, serial: dict[str, float], t0: float, t1: float) -> None:
    """Where the sweep's seconds went, from the marks and each run's done.json times."""
    times = [(r.folder, json.loads((out / r.folder / "done.json").read_text())["times"]) for r in runs]
    workers: dict[float, list] = {}
    for folder, t in times:
        workers.setdefault(t["worker_born"], []).append((t["start"], t["end"], folder, t))
    up0, up1 = MARKS["__enter__ begin"], MARKS["__enter__ end"]
    print(f"  before Ray (checks, plan): {up0 - t0:.2f} s; Ray start (ray.init): {up1 - up0:.2f} s")
    for i, (born, rs) in enumerate(sorted(workers.items())):
        rs.sort()
        t = rs[0][3]
        print(f"  worker {i}: began importing the app {t['worker_loading'] - up1:+.2f} s after "
              f"Ray's start returned, its actor started {born - up1:+.2f} s after it, ready "
              f"{t['worker_ready'] - up1:+.2f} s; first run at {rs[0][0] - t0:.2f} s")
        prev = None
        for start, end, folder, _ in rs:
            gap = "" if prev is None else f", {start - prev:.2f} s after the last"
            print(f"    {folder}: {end - start:.2f} s (alone {serial[folder]:.2f} s){gap}")
            prev = end
    last = max(t["end"] for _, t in times)
    print(f"  end: last run's end -> stop begun {MARKS['stop_soon begin'] - last:.2f} s, "
          f"-> Ray stopped and summary written {t1 - MARKS['stop_soon begin']:.2f} s")


def _load() -> str:
    one, five, _ = os.getloadavg()
    return f"load average {one:.1f} (5 min {five:.1f}) on {os.cpu_count()} cores"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--grid", default="noise=0.1,0.3")
    ap.add_argument("--seeds", type=int, default=2)
    ap.add_argument("--episodes", type=int, default=100)
    ap.add_argument("--cpus", type=int, default=2)
    args = ap.parse_args()
    runs = expand("pendulum", parse_axes([args.grid]), list(range(args.seeds)), args.episodes)
    print(f"{len(runs)} runs of {args.episodes} pendulum episodes; {_load()}", flush=True)
    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.perf_counter()
        serial = {}
        for r in runs:
            job = job_of(r, Path(tmp), "pendulum", args.episodes, 20, True)
            t = time.perf_counter()
            assert train_run(job, Path(tmp) / "serial" / r.folder)["rc"] == 0
            serial[r.folder] = time.perf_counter() - t
        seq = time.perf_counter() - t0
        print(f"one after another: {seq:.1f} s", flush=True)
        t0 = time.perf_counter()
        with Cluster(None, args.cpus):  # Ray started and stopped as the sweep does it
            up_s = time.perf_counter() - t0
        ray_s = time.perf_counter() - t0
        for name in ("__enter__", "stop_soon"):
            setattr(Cluster, name, _noting(name, getattr(Cluster, name)))
        t0, e0 = time.perf_counter(), time.time()
        argv = ["sweep", "--env", "pendulum", "--grid", args.grid, "--seeds", str(args.seeds),
                "--episodes", str(args.episodes), "--eval-episodes", "20", "--cpus", str(args.cpus),
                "--out", str(Path(tmp) / "sweep")]
        assert cli(argv) == 0
        par = time.perf_counter() - t0
        print("where the sweep's seconds went:")
        _breakdown(Path(tmp) / "sweep", runs, serial, e0, time.time())
    per_trial = (par - ray_s) * args.cpus / len(runs) - seq / len(runs)
    print(f"sweep on Ray, {args.cpus} CPUs: {par:.1f} s (Ray start + stop alone: {ray_s:.1f} s, "
          f"of which the start {up_s:.1f} s)")
    print(f"speed-up {seq / par:.2f}x; without Ray's start and stop {seq / max(par - ray_s, 1e-9):.2f}x")
    print(f"per-trial overhead: {per_trial:.1f} s a run (worker seconds beyond the run alone, "
          f"{seq / len(runs):.1f} s); {_load()} at the end")


if __name__ == "__main__":
    main()
