"""One sweep run on a Ray worker: the training service itself (no CLI), in a scratch folder; its
files go back to the driver in the result (so a worker on another machine needs no shared disk).
`Worker` stays up across runs: torch, Gymnasium and the app are imported once per worker."""

from __future__ import annotations

import contextlib
import importlib
import io
import tempfile
import time
import traceback
from pathlib import Path
from typing import Any

KEEP = (".pt", ".json", "-log.csv", "-curve.png")  # the checkpoint (.ckpt) stays behind
NAME = "run"  # file stem in each run's folder
# what a run imports (torch, Gymnasium, pygame for the curve, the app): a local Ray's workers import
# it as they start, while Ray is still starting; a cluster's worker as its actor starts
PRELOAD = ("gesture_gym.sweep.trial", "gesture_gym.agents.threads", "gesture_gym.agents.training.run",
           "gesture_gym.agents.training.callbacks", "gesture_gym.agents.training.command",
           "gesture_gym.ui.train_view")
LOADED = time.time()  # when this process began importing the app (this module comes first)


def _train(job: dict[str, Any], scratch: Path) -> None:
    from gesture_gym.agents.ddpg_config import DDPGConfig
    from gesture_gym.agents.training.callbacks import Checkpoint, CompetenceRecord
    from gesture_gym.agents.training.command import train_command
    from gesture_gym.agents.training.config import TrainConfig
    from gesture_gym.agents.training.paths import RunPaths
    from gesture_gym.agents.training.run import TrainRun
    from gesture_gym.ui.train_view import save_curve

    params = dict(job["params"])
    ddpg = DDPGConfig(**params, **({"episodes": job["episodes"]} if job["episodes"] else {}))
    run_given = {"eval_episodes": job["eval_episodes"]}
    callbacks: list[Any] = []
    if job["record_competence"]:
        run_given["record_competence"] = True
        callbacks.append(CompetenceRecord(job["env"]))
    callbacks.append(Checkpoint(10**9, curve=save_curve, checkpoint=False))
    config = TrainConfig(ddpg=ddpg, seed=job["seed"], **run_given)
    command = train_command(job["env"], job["seed"], ddpg.episodes, Path(job["folder"]),
                            name=NAME, ddpg=params, run=run_given)
    scratch.mkdir(parents=True, exist_ok=True)
    run = TrainRun(config, job["env"], callbacks, paths=RunPaths(scratch, NAME), command=command)
    try:
        run.train()
        run.finish()
    finally:
        run.trainer.close()


def train_run(job: dict[str, Any], scratch: Path) -> dict[str, Any]:
    """Run `job` (env, seed, episodes, params, eval_episodes, record_competence, folder): its exit
    status (0, 2 for a refusal, 1 for a bug), the files it kept and its output."""
    from gesture_gym.errors import UserError

    out = io.StringIO()
    rc = 0
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(out):
        try:
            _train(job, scratch)
        except UserError as exc:
            rc = 2
            print(f"gesture-gym train: {exc}")
        except Exception:
            rc = 1
            traceback.print_exc()
    files = {p.name: p.read_bytes() for p in sorted(scratch.iterdir())
             if p.is_file() and p.name.endswith(KEEP)} if scratch.is_dir() else {}
    return {"rc": rc, "files": files, "output": out.getvalue()[-2000:]}


class Worker:
    """A long-lived Ray actor: one compute thread, the app imported once, one run at a time."""

    def __init__(self) -> None:
        born = time.time()
        for name in PRELOAD:
            importlib.import_module(name)
        from gesture_gym.agents.threads import single_thread

        single_thread()
        self.up = {"worker_loading": LOADED, "worker_born": born, "worker_ready": time.time()}

    def run(self, job: dict[str, Any]) -> dict[str, Any]:
        import ray

        start = time.time()
        with tempfile.TemporaryDirectory(prefix="gesture-gym-sweep-") as tmp:
            result = train_run(job, Path(tmp) / "out")
        result["node"] = ray.get_runtime_context().get_node_id()
        result["times"] = {**self.up, "start": start, "end": time.time()}
        return result
