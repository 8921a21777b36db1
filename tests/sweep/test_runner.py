"""A local sweep's Ray (#24): started without the head processes a sweep has no use for, its workers
importing the app as they start, and stopped with none of its processes left running."""

from __future__ import annotations

import os
import sys
import time
import types
from pathlib import Path

import pytest

from gesture_gym.sweep.runner import UNUSED, Cluster, lean_start
from gesture_gym.sweep.trial import PRELOAD


def test_lean_start_leaves_a_ray_of_another_layout_as_it_is():
    with lean_start(types.SimpleNamespace()) as lean:
        assert lean is False
    node = type("Node", (), {"start_api_server": lambda self: "dashboard"})
    fake = types.SimpleNamespace(_private=types.SimpleNamespace(node=types.SimpleNamespace(Node=node)))
    with lean_start(fake) as lean:  # a Ray without the monitors' methods: nothing is changed
        assert lean is False and node().start_api_server() == "dashboard"


def test_lean_start_puts_ray_back_even_when_its_start_fails():
    methods = {name: (lambda self, _n=name: _n) for name in UNUSED}
    node = type("Node", (), dict(methods))
    fake = types.SimpleNamespace(_private=types.SimpleNamespace(node=types.SimpleNamespace(Node=node)))
    with pytest.raises(RuntimeError), lean_start(fake) as lean:
        assert lean is True and all(getattr(node(), n)() is None for n in UNUSED)
        raise RuntimeError("ray.init failed")
    assert all(getattr(node(), n)() == n for n in UNUSED)


def _children(pid: int) -> set[int]:
    """Processes whose parent is `pid` (Linux /proc)."""
    out = set()
    for stat in Path("/proc").glob("[0-9]*/stat"):
        try:
            fields = stat.read_text().rsplit(")", 1)[1].split()
        except OSError:
            continue
        if int(fields[1]) == pid:
            out.add(int(stat.parent.name))
    return out


def _alive(pid: int) -> bool:
    try:
        return Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0] != "Z"
    except OSError:
        return False


@pytest.mark.skipif(not Path("/proc/self/stat").is_file(), reason="reads processes from Linux /proc")
def test_a_local_ray_runs_lean_its_workers_import_the_app_first_and_all_of_it_stops():
    ray = pytest.importorskip("ray", reason="the sweep extra is not installed")

    class Probe:
        def __init__(self) -> None:  # what the worker process imported before its actor started
            self.had = [name for name in PRELOAD if name in sys.modules]

        def report(self) -> tuple[list[str], int]:
            return self.had, os.getpid()

    with Cluster(None, 2) as cluster:
        node = ray._private.worker._global_node
        started = sorted(node.all_processes)
        assert not {"dashboard", "monitor", "log_monitor"} & set(started), started
        assert all(getattr(ray._private.node.Node, n) is not None for n in UNUSED)
        probes = [ray.remote(num_cpus=1)(Probe).remote() for _ in range(2)]
        reports = ray.get([p.report.remote() for p in probes])
        assert all(had == list(PRELOAD) for had, _ in reports), reports
        raylet = node.all_processes["raylet"][0].process.pid
        ours = {info.process.pid for infos in node.all_processes.values() for info in infos}
        ours |= _children(raylet) | {pid for _, pid in reports}
        cluster.stop_soon()
    deadline = time.monotonic() + 10
    while any(_alive(p) for p in ours) and time.monotonic() < deadline:
        time.sleep(0.1)
    assert not [p for p in ours if _alive(p)], "Ray processes left running after the sweep"


def test_on_idle_is_called_once_when_a_worker_is_first_left_without_a_run(tmp_path):
    pytest.importorskip("ray", reason="the sweep extra is not installed")
    from gesture_gym.sweep.grid import expand, parse_axes
    from gesture_gym.sweep.runner import job_of, run_all

    runs = expand("pendulum", parse_axes(["noise=0.1,0.2,0.3"]), [0], 1)
    jobs = [job_of(r, tmp_path, "pendulum", 1, 1, False) for r in runs]
    events: list[str] = []
    with Cluster(None, 2) as cluster:
        ok = run_all(cluster, runs, jobs, tmp_path, lambda r, info: events.append("done"),
                     lambda: events.append("idle"))
    # 3 runs on 2 workers: the first to finish takes the third; the second finds nothing left
    assert ok and events == ["done", "idle", "done", "done"]
    assert all((tmp_path / r.folder / "done.json").is_file() for r in runs)
