"""Runs a sweep's runs on Ray (this machine's cores, or a cluster at `address`): one long-lived
worker actor per CPU, each taking the next run as it finishes one; each run's folder is written
the moment its result arrives, so Ctrl-C and --resume keep every finished run."""

from __future__ import annotations

import contextlib
import os
import socket
import subprocess
import sys
import threading
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

from gesture_gym.errors import UserError, install_hint
from gesture_gym.sweep.grid import Run
from gesture_gym.sweep.results import write_run
from gesture_gym.sweep.trial import NAME, PRELOAD

CONNECT_WAIT = 3.0  # seconds an --address has to answer as a gRPC server before we give up
REACH_WAIT = 15.0  # seconds Ray itself has to connect to an --address that speaks gRPC (4.6 s at load 27)
_REACH = ("import sys, ray; ray.init(address=sys.argv[1], log_to_driver=False, "
          "include_dashboard=False, logging_level='ERROR'); ray.shutdown()")
# a local Ray's head processes a sweep has no use for: the dashboard's head (with
# include_dashboard=False it serves only usage statistics, and Ray waits for it before it starts the
# raylet), the autoscaler monitor (a fixed-size Ray scales nothing) and the log monitor
# (log_to_driver=False: nothing reads it)
UNUSED = ("start_api_server", "start_monitor", "start_log_monitor")
GCS_WAIT, GCS_RETRIES = "RAY_gcs_server_port_wait_time_s", 4  # Ray's tries (~1 s each) at a head
_H2_PREFACE = b"PRI * HTTP/2.0\r\n\r\nSM\r\n\r\n" + b"\x00\x00\x00\x04\x00\x00\x00\x00\x00"


def require_ray() -> Any:
    """The ray module, or a one-line UserError saying how to get it."""
    try:
        import ray
    except ImportError:
        raise UserError(f"gesture-gym sweep runs on Ray, an optional extra: {install_hint('sweep')}") \
            from None
    return ray


def probe(address: str, wait: float = CONNECT_WAIT) -> None:
    """A host:port --address must answer within `wait` seconds as Ray's head does (gRPC, i.e. an
    HTTP/2 SETTINGS frame), or a one-line UserError; Ray's own wait is minutes."""
    if address == "auto":
        return
    hostport = address.removeprefix("ray://")
    host, sep, port = hostport.rpartition(":")
    if not sep or not port.isdigit() or not host or not 0 < int(port) < 65536:
        raise UserError(f"--address {address[:80]!r} is not HOST:PORT (e.g. 10.0.0.5:6379) or auto")
    try:
        with socket.create_connection((host.strip("[]"), int(port)), timeout=wait) as s:
            s.settimeout(wait)
            s.sendall(_H2_PREFACE)
            head = s.recv(9)
    except OSError as exc:
        raise UserError(f"no Ray cluster answers at {address} ({exc.__class__.__name__}"
                        f"{': ' + exc.strerror if getattr(exc, 'strerror', None) else ''}, "
                        f"waited {wait:g} s): check --address (ray status on the head shows it)") \
            from None
    if len(head) < 9 or head[3] != 0x4:
        raise UserError(f"{address} answers, but not as a Ray head (no gRPC): check --address "
                        "(ray status on the head shows it)")


def reach(address: str, wait: float = REACH_WAIT) -> None:
    """Ray must connect to `address` within `wait` seconds, tried in a child process: on a gRPC
    server that is not Ray's head, Ray in this process waits minutes and its C++ client writes
    warnings straight to the terminal. A one-line UserError otherwise."""
    try:
        done = subprocess.run([sys.executable, "-c", _REACH, address], capture_output=True,
                              timeout=wait, stdin=subprocess.DEVNULL)
    except subprocess.TimeoutExpired:
        raise UserError(f"{address} answers, but Ray could not connect to it as a cluster within "
                        f"{wait:g} s: check --address (ray status on the head shows it)") from None
    if done.returncode != 0:
        lines = [ln for ln in done.stderr.decode(errors="replace").splitlines() if ln.strip()]
        said = lines[-1].strip()[:200] if lines else f"exit {done.returncode}"
        raise UserError(f"cannot reach the Ray cluster at {address} ({said}): check --address "
                        "(ray status on the head shows it)")


def local_config(preload: tuple[str, ...] = PRELOAD, prestart: bool = True) -> dict[str, Any]:
    """A local Ray's system config: its workers start with the raylet (not once the driver has
    connected) and import `preload` as they start, so both overlap the rest of Ray's start."""
    return {"preload_python_modules": list(preload), "enable_worker_prestart": prestart}


@contextlib.contextmanager
def lean_start(ray: Any) -> Iterator[bool]:
    """While a local Ray starts here, its Node starts none of UNUSED (True); where Ray's layout
    differs, Ray starts as it would (False)."""
    node = getattr(getattr(getattr(ray, "_private", None), "node", None), "Node", None)
    saved = {name: vars(node)[name] for name in UNUSED if name in vars(node or object)}
    if len(saved) != len(UNUSED):
        yield False
        return
    for name in UNUSED:
        setattr(node, name, _not_started)
    try:
        yield True
    finally:
        for name, method in saved.items():
            setattr(node, name, method)


def _not_started(*_: object, **__: object) -> None:
    return None


class Cluster:
    """`with Cluster(address, cpus):` Ray started here (or reached at `address`), shut down after;
    `stop_soon()` starts the shutdown in the background (it is mostly waiting on processes)."""

    def __init__(self, address: str | None, cpus: int | None) -> None:
        self.address, self.cpus = address, cpus
        self.ray = require_ray()
        self._stopping: threading.Thread | None = None

    def __enter__(self) -> Cluster:
        if self.address:
            probe(self.address)
            reach(self.address)
        # Ray retries a head that answers but is not (yet) its GCS once a second, ~20 s by default
        wait = os.environ.get(GCS_WAIT)
        if self.address:
            os.environ[GCS_WAIT] = str(int(GCS_RETRIES))
        local = {} if self.address else {"num_cpus": self.cpus, "_system_config": local_config()}
        try:
            # "local": a fresh Ray here, never a cluster some `ray start` left behind on this machine
            with lean_start(self.ray) if not self.address else contextlib.nullcontext():
                self.ray.init(address=self.address or "local", log_to_driver=False,
                              include_dashboard=False, configure_logging=True,
                              logging_level="ERROR", **local)
        except (ConnectionError, RuntimeError, ValueError) as exc:
            where = f"the Ray cluster at {self.address}" if self.address else "a local Ray"
            raise UserError(f"cannot start or reach {where} ({str(exc).splitlines()[0]}): check "
                            "--address (ray status shows it)") from None
        finally:
            if wait is None:
                os.environ.pop(GCS_WAIT, None)
            else:
                os.environ[GCS_WAIT] = wait
        if not self.address:
            self._drop_autoscaler()
        return self

    def _drop_autoscaler(self) -> None:
        """A local Ray of fixed size needs no autoscaler monitor, and with log_to_driver=False no
        log monitor; left running, they cost CPU and, at shutdown, the autoscaler a full second's
        wait for a graceful exit that never comes. SIGKILL (the autoscaler's SIGTERM handler
        reports a failure to the driver); skipped where Ray's layout differs."""
        try:
            processes = self.ray._private.worker._global_node.all_processes
        except AttributeError:
            return
        for kind in ("monitor", "log_monitor"):
            for info in processes.pop(kind, []):
                info.process.kill()
                info.process.wait()

    def stop_soon(self) -> None:
        """Shut Ray down in the background; `__exit__` waits for it."""
        if self._stopping is None:
            self._stopping = threading.Thread(target=self.ray.shutdown, name="ray-shutdown",
                                              daemon=True)
            self._stopping.start()

    def __exit__(self, *exc: object) -> None:
        if self._stopping is None:
            self.ray.shutdown()
        else:
            self._stopping.join()

    def cpus_free(self) -> int:
        return max(1, int(self.ray.cluster_resources().get("CPU", 1)))


def job_of(run: Run, out: Path, env: str, episodes: int | None, eval_episodes: int,
           record_competence: bool) -> dict[str, Any]:
    return {"folder": (out / run.folder).as_posix(), "env": env, "seed": run.seed,
            "episodes": episodes, "params": list(run.params), "eval_episodes": eval_episodes,
            "record_competence": record_competence}


def run_all(cluster: Cluster, runs: list[Run], jobs: list[dict[str, Any]], out: Path,
            on_done: Callable[[Run, dict[str, Any]], None],
            on_idle: Callable[[], None] = lambda: None) -> bool:
    """Run `jobs` (one per run) on `cluster`'s workers; write each run's folder under `out` as it
    finishes and call `on_done(run, info)`, and `on_idle()` once, when a worker is first left with
    nothing to run (a core is free). False if interrupted (Ctrl-C) or a run failed."""
    ray = cluster.ray
    from gesture_gym.sweep.trial import Worker

    remote = ray.remote(num_cpus=1, max_restarts=0)(Worker)
    workers = [remote.remote() for _ in range(min(len(jobs), cluster.cpus_free()))]
    queue = list(zip(runs, jobs, strict=True))
    pending: dict[Any, tuple[Any, Run]] = {}

    idle: list[Any] = []

    def submit(worker: Any) -> None:
        if queue:
            run, job = queue.pop(0)
            pending[worker.run.remote(job)] = (worker, run)
        elif not idle:
            idle.append(worker)
            on_idle()

    for w in workers:
        submit(w)
    ok = True
    try:
        while pending:
            done, _ = ray.wait(list(pending), num_returns=1, timeout=0.5)
            for ref in done:
                worker, run = pending.pop(ref)
                submit(worker)  # its next run starts while this one's files are written
                ok = _deliver(ray, ref, run, out, on_done) and ok
    except KeyboardInterrupt:
        return False
    finally:
        for w in workers:
            ray.kill(w)
    return ok


def _deliver(ray: Any, ref: Any, run: Run, out: Path,
             on_done: Callable[[Run, dict[str, Any]], None]) -> bool:
    try:
        result = ray.get(ref)
    except Exception as exc:  # the worker died (a crash, a lost node): that run failed
        result = {"rc": 1, "output": str(exc).strip().splitlines()[-1][:300]}
    if result.get("rc") != 0:
        on_done(run, {"failed": True, "rc": result.get("rc"), "output": result.get("output")})
        return False
    folder = out / run.folder
    meta = {"setting": run.setting, "seed": run.seed, "name": NAME,
            "command": run.command(folder.as_posix()), "node": result.get("node"),
            "times": result.get("times")}
    write_run(folder, result["files"], meta)
    on_done(run, meta)
    return True
