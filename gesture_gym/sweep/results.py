"""A sweep's results (#14): one folder per run (the files `train` wrote), one CSV of every run's curve
and evaluation, a table per setting (mean, std, time to competence), all written atomically."""

from __future__ import annotations

import csv
import io
import json
import math
import statistics
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from gesture_gym.atomic import write_bytes
from gesture_gym.errors import UserError
from gesture_gym.sweep.grid import Run

DONE = "done.json"  # written last in a run's folder: the run is finished


@dataclass(frozen=True)
class RunResult:
    """A finished run: its curve (episode returns, training seconds) and evaluation."""

    run: Run
    returns: tuple[float, ...]
    moving: tuple[float, ...]
    wall: tuple[float, ...]
    eval_mean: float
    eval_std: float
    competent_s: float | None  # training seconds until the env's target was first met, or None
    competent_episode: int | None

    @classmethod
    def read(cls, run: Run, folder: Path) -> RunResult:
        """A finished run's folder, or a one-line UserError if any of its files is damaged."""
        try:
            info = json.loads((folder / DONE).read_text(encoding="utf-8"))
            name = info["name"]
            if not isinstance(name, str) or not name or name.startswith(".") or \
                    any(c in name for c in "/\\\0"):
                raise UserError(f"{folder / DONE} names {str(name)[:60]!r}, not a file in its "
                                "folder: delete that run's folder and --resume")
            m = json.loads((folder / f"{name}.json").read_text(encoding="utf-8"))
            rows = list(csv.DictReader(io.StringIO((folder / f"{name}-log.csv").read_text())))
            first = (m.get("competence_record") or {}).get("first_met") or {}
            return cls(run, tuple(float(r["return"]) for r in rows),
                       tuple(float(r["moving_avg"]) for r in rows),
                       tuple(float(r["wall_s"]) for r in rows),
                       float(m["evaluation"]["mean"]), float(m["evaluation"]["std"]),
                       first.get("seconds"), first.get("episode"))
        except (OSError, UnicodeDecodeError, ValueError, KeyError, TypeError, AttributeError,
                RecursionError, OverflowError) as exc:  # JSON nested too deep, a 1e999 float()
            raise UserError(f"the finished run in {folder} is damaged ({exc.__class__.__name__}): "
                            "delete that run's folder and finish with --resume") from None


def is_done(folder: Path) -> bool:
    return (folder / DONE).is_file()


def write_run(folder: Path, files: dict[str, bytes], info: dict[str, Any]) -> None:
    """Write a run's files, then its run.json last (so a half-written run is never 'done')."""
    folder.mkdir(parents=True, exist_ok=True)
    for name, data in files.items():
        write_bytes(folder / name, data)
    write_bytes(folder / DONE, json.dumps(info, indent=1, sort_keys=True).encode())


def curves_csv(results: list[RunResult]) -> bytes:
    """One row per run x episode: setting, seed, episode, return, moving average, training seconds,
    and the run's final evaluation (mean, std) and time to competence on every row."""
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(["setting", "seed", "episode", "return", "moving_avg", "wall_s", "eval_mean",
                "eval_std", "competent_s"])
    for r in results:
        comp = "" if r.competent_s is None else round(r.competent_s, 3)
        for i, (ret, mov, wall) in enumerate(zip(r.returns, r.moving, r.wall, strict=True)):
            w.writerow([r.run.setting, r.run.seed, i + 1, round(ret, 4), round(mov, 4),
                        round(wall, 3), round(r.eval_mean, 4), round(r.eval_std, 4), comp])
    return buf.getvalue().encode()


@dataclass(frozen=True)
class SettingRow:
    setting: str
    seeds: int
    mean: float  # of the runs' evaluation means
    std: float  # over seeds
    competent: int  # runs that met the target
    competent_median_s: float | None

    def markdown(self) -> str:
        comp = (f"{self.competent_median_s:.1f} s" if self.competent_median_s is not None else "never")
        return (f"| {self.setting or 'default'} | {self.seeds} | {self.mean:.1f} | {self.std:.1f} | "
                f"{self.competent} of {self.seeds} | {comp} |")


def table(results: list[RunResult]) -> list[SettingRow]:
    """Per setting, in grid order: the mean and std over seeds of the final evaluation, and the
    median training time to competence (a run that never met it counts as never)."""
    by: dict[str, list[RunResult]] = {}
    for r in results:
        by.setdefault(r.run.setting, []).append(r)
    rows = []
    for setting, rs in by.items():
        means = [r.eval_mean for r in rs]
        times = [r.competent_s if r.competent_s is not None else math.inf for r in rs]
        med = statistics.median(times)
        rows.append(SettingRow(setting, len(rs), statistics.fmean(means),
                               statistics.pstdev(means) if len(means) > 1 else 0.0,
                               sum(t != math.inf for t in times), None if med == math.inf else med))
    return rows


def table_markdown(rows: list[SettingRow], target: str) -> str:
    head = ("| setting | seeds | evaluation mean | std over seeds | competent | median time to "
            f"competence ({target}) |\n|---|---|---|---|---|---|\n")
    return head + "\n".join(r.markdown() for r in rows) + "\n"


def best(results: list[RunResult]) -> RunResult | None:
    """The single run with the best evaluation mean (ties: the first in grid order)."""
    return max(results, key=lambda r: r.eval_mean, default=None)
