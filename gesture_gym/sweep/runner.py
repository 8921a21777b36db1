"""Runs a sweep's runs on Ray Tune (this machine's cores, or a cluster at `address`) and writes each
run's folder the moment it finishes, so Ctrl-C and --resume keep every finished run."""

from __future__ import annotations

import os
import tempfile
from collections.abc import Callable
from pathlib import Path
from typing import Any

from gesture_gym.errors import UserError, install_hint
from gesture_gym.sweep.grid import Run
from gesture_gym.sweep.handoff import SINKS


# The driver's callbacks, looked up by key: Tune pickles its callbacks, and these hold streams.
def require_ray() -> Any:
    """The ray module, or a one-line UserError saying how to get it."""
    try:
        import ray
        from ray import tune  # noqa: F401
    except ImportError:
        raise UserError(f"gesture-gym sweep runs on Ray Tune, an optional extra: {install_hint('sweep')}") \
            from None
    return ray


def run_all(runs: list[Run], out: Path, address: str | None, cpus: int | None,
            on_done: Callable[[Run, dict[str, Any]], None]) -> bool:
    """Run `runs` on Ray Tune, one CPU each; write each run's folder under `out` as it finishes and
    call `on_done(run, info)`. False if interrupted (Ctrl-C) before every run finished."""
    ray = require_ray()
    from ray import tune

    os.environ.setdefault("TUNE_DISABLE_AUTO_CALLBACK_LOGGERS", "1")
    os.environ.setdefault("RAY_AIR_NEW_OUTPUT", "0")
    by_folder = {r.folder: r for r in runs}
    try:
        # "local": a fresh Ray here, never a cluster some `ray start` left behind on this machine
        ray.init(address=address or "local", num_cpus=None if address else cpus, log_to_driver=False,
                 include_dashboard=False, configure_logging=True, logging_level="ERROR")
    except (ConnectionError, RuntimeError, ValueError) as exc:
        where = f"the Ray cluster at {address}" if address else "a local Ray"
        raise UserError(f"cannot start or reach {where} ({str(exc).splitlines()[0]}): check "
                        "--address (ray status shows it)") from None

    key = id(on_done)
    SINKS[key] = on_done
    from gesture_gym.sweep.collect import Collect

    space = {"run": tune.grid_search([{"folder": r.folder, "argv": list(r.argv)} for r in runs])}
    with tempfile.TemporaryDirectory(prefix="gesture-gym-tune-") as storage:
        tuner = tune.Tuner(
            tune.with_resources(_trainable(), {"cpu": 1}), param_space=space,
            run_config=tune.RunConfig(name="sweep", storage_path=storage, verbose=0,
                                      callbacks=[Collect(key, by_folder, out)]),
        )
        try:
            grid = tuner.fit()
            complete = not grid.errors and all(r.metrics.get("rc") == 0 for r in grid)
        except KeyboardInterrupt:
            complete = False
        finally:
            ray.shutdown()
            SINKS.pop(key, None)
    return complete


def _trainable() -> Callable[[dict[str, Any]], None]:
    from gesture_gym.sweep.trial import train_trial

    return train_trial
