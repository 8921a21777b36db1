"""The driver's Ray Tune callback: writes each run's folder the moment its result arrives.

A module-level class (imported only once Ray is there), so Tune pickles it by reference."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from ray import tune

from gesture_gym.sweep.grid import Run
from gesture_gym.sweep.handoff import SINKS, run_files
from gesture_gym.sweep.results import write_run
from gesture_gym.sweep.trial import NAME


class Collect(tune.Callback):
    """On each trial's (single) result: write the run's files under `out`, then tell the sink."""

    def __init__(self, key: int, by_folder: dict[str, Run], out: Path) -> None:
        self.key, self.by_folder, self.out = key, by_folder, out

    def on_trial_result(self, iteration: int, trials: list, trial: Any, result: dict,
                        **info: Any) -> None:
        run = self.by_folder[trial.config["run"]["folder"]]
        folder = self.out / run.folder
        sink = SINKS[self.key]
        if result.get("rc") != 0:
            sink(run, {"failed": True, "rc": result.get("rc"), "output": result.get("output")})
            return
        meta = {"setting": run.setting, "seed": run.seed, "name": NAME,
                "command": run.command(folder.as_posix()), "node": result.get("node")}
        write_run(folder, run_files(result, folder), meta)
        sink(run, meta)
