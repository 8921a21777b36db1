"""A real two-node Ray cluster on this machine (#14): `ray start --head` (1 CPU) and `ray start
--address` (a second node, 1 CPU of its own), a sweep submitted to it with `--address`, every run's
results checked in the output, the nodes that ran them counted, then both nodes torn down (by the
process ids this script started).

    nice -n 10 .venv/bin/python bench/sweep_cluster.py
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from gesture_gym.cli import main as cli

RAY = str(Path(sys.executable).with_name("ray"))
PORT = 6391


def start(args: list[str]) -> subprocess.Popen:
    """`ray start ... --block` in its own process group, so stopping it stops its whole node."""
    return subprocess.Popen([RAY, "start", "--block", "--num-cpus", "1", "--disable-usage-stats",
                             *args], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                            start_new_session=True)


def stop(p: subprocess.Popen) -> None:
    if p.poll() is None:
        os.killpg(p.pid, signal.SIGTERM)
        try:
            p.wait(timeout=30)
        except subprocess.TimeoutExpired:
            os.killpg(p.pid, signal.SIGKILL)
            p.wait(timeout=30)


def main() -> None:
    address = f"127.0.0.1:{PORT}"
    head = start(["--head", "--port", str(PORT), "--include-dashboard=false"])
    worker = None
    t0 = time.perf_counter()
    try:
        time.sleep(8)
        worker = start(["--address", address])
        import ray

        for _ in range(60):
            ray.init(address=address, log_to_driver=False)
            nodes = [n for n in ray.nodes() if n["Alive"]]
            ray.shutdown()
            if len(nodes) >= 2:
                break
            time.sleep(2)
        print(f"cluster up: {len(nodes)} nodes, {sum(n['Resources'].get('CPU', 0) for n in nodes):g} "
              f"CPUs, in {time.perf_counter() - t0:.1f} s", flush=True)
        assert len(nodes) == 2, "the worker node did not join"
        with tempfile.TemporaryDirectory() as tmp:
            out = Path(tmp) / "sweep"
            t1 = time.perf_counter()
            rc = cli(["sweep", "--env", "pendulum", "--grid", "noise=0.1,0.3", "--seeds", "2",
                      "--episodes", "20", "--eval-episodes", "10", "--address", address, "--out", str(out)])
            done = sorted(out.glob("*/seed*/done.json"))
            ran_on = {json.loads(p.read_text())["node"] for p in done}
            print(f"sweep over the cluster: exit {rc}, {len(done)} of 4 runs back in --out, run on "
                  f"{len(ran_on)} distinct nodes, {time.perf_counter() - t1:.1f} s")
            assert rc == 0 and len(done) == 4
    finally:
        for p in (worker, head):
            if p is not None:
                stop(p)
    print(f"torn down: head exit {head.returncode}, worker exit "
          f"{worker.returncode if worker else None}")


if __name__ == "__main__":
    main()
