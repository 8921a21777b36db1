"""The end of a sweep (#24), before and after: Ray's stop then the summary (as before), against the
summary written while Ray stops, its autoscaler and log monitors never started (now: the lean
start, runner.lean_start, which since the third pass also leaves out the dashboard's head).
Nothing is trained: Ray is started locally, then each way of ending is timed, alternated; the
summary is of a finished sweep's --out (matplotlib imported beforehand in both, so the figure is the
smaller of the two savings). Prints each end's seconds and the load average beside it.

    .venv/bin/python -m gesture_gym sweep --grid noise=0.1,0.3 --seeds 1 --episodes 2 --out /tmp/s
    .venv/bin/python bench/sweep_end.py /tmp/s
"""

from __future__ import annotations

import argparse
import contextlib
import io
import json
import os
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from gesture_gym.commands.sweep import _summarise
from gesture_gym.sweep import runner
from gesture_gym.sweep.grid import expand, parse_axes
from gesture_gym.sweep.runner import Cluster


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("sweep", type=Path, help="a finished sweep's --out")
    ap.add_argument("--rounds", type=int, default=2)
    args = ap.parse_args()
    spec = json.loads((args.sweep / "sweep.json").read_text())
    runs = expand(spec["env"], parse_axes(spec["grid"]), list(range(spec["seeds"])), spec["episodes"])

    def summary() -> None:
        with contextlib.redirect_stdout(io.StringIO()):
            _summarise(args.sweep, runs, spec["env"], spec["episodes"])

    summary()
    unused = runner.UNUSED
    for mode in ("before", "now") * args.rounds:
        runner.UNUSED = () if mode == "before" else unused  # before: Ray's monitors were started
        cluster = Cluster(None, 2)
        if mode == "before":
            cluster._drop_autoscaler = lambda: None  # type: ignore[method-assign]
        cluster.__enter__()
        time.sleep(2)
        t0 = time.perf_counter()
        if mode == "before":
            cluster.__exit__(None, None, None)
            summary()
        else:
            cluster.stop_soon()
            summary()
            cluster.__exit__(None, None, None)
        print(f"{mode}: Ray's stop and the summary {time.perf_counter() - t0:.2f} s; load average "
              f"{os.getloadavg()[0]:.1f} on {os.cpu_count()} cores", flush=True)


if __name__ == "__main__":
    main()
