"""One sweep run on a Ray worker: the `gesture-gym train` command itself, in a scratch folder; its
files go back to the driver in the result (so a worker on another machine needs no shared disk)."""

from __future__ import annotations

import base64
import contextlib
import io
import tempfile
from pathlib import Path
from typing import Any

KEEP = (".pt", ".json", "-log.csv", "-curve.png")  # the checkpoint (.ckpt) stays behind
NAME = "run"  # file stem in each run's folder


def run_train(argv: list[str], scratch: Path) -> tuple[int, dict[str, bytes], str]:
    """`gesture-gym train ARGV --out scratch --name run`: exit status, the files it kept, its output."""
    from gesture_gym.cli import main

    out = io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(out):
        rc = main([*argv, "--out", str(scratch), "--name", NAME])
    files = {p.name: p.read_bytes() for p in sorted(scratch.iterdir())
             if p.is_file() and p.name.endswith(KEEP)}
    return rc, files, out.getvalue()


def train_trial(config: dict[str, Any]) -> None:
    """Ray Tune's function trainable: one run, reported once with its files (base64)."""
    import ray
    from ray import tune

    with tempfile.TemporaryDirectory(prefix="gesture-gym-sweep-") as tmp:
        rc, files, text = run_train(list(config["run"]["argv"]), Path(tmp) / "out")
        scratch = str(Path(tmp) / "out")
    tune.report({"rc": rc, "scratch": scratch, "output": text[-2000:],
                 "node": ray.get_runtime_context().get_node_id(),
                 "files": {k: base64.b64encode(v).decode() for k, v in files.items()}})
