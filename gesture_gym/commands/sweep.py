"""`gesture-gym sweep`: a grid of `train` settings x seeds on Ray, locally or on a cluster;
one CSV, a figure, a table per setting and the best policy in --out."""

from __future__ import annotations

import argparse
import json
import shutil
import sys
import threading
import time
from pathlib import Path
from typing import Any

from gesture_gym.commands.checks import COUNT, integer
from gesture_gym.errors import UserError

SPEC = "sweep.json"


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "sweep", help="a grid of train settings x seeds on Ray (the optional .[sweep] extra)",
        description="Every combination of the --grid values x every seed is one `gesture-gym train` "
                    "run (same code, same manifest), run in parallel on Ray. Writes, in --out: "
                    "one folder per run, curves.csv, table.md, curves.png, best.pt (+ .json).")
    p.add_argument("--env", default="pendulum", help="env short name (default pendulum)")
    p.add_argument("--grid", action="append", default=[], metavar="NAME=V1,V2",
                   help="an axis: any train setting (noise, gamma, actor-lr, hidden=64x64, ...) or "
                        "bug=off,on (the page's truncation bug); repeat for more axes")
    p.add_argument("--seeds", type=integer(1, 10_000), default=5, help="seeds 0..N-1 per setting (default 5)")
    p.add_argument("--episodes", type=COUNT, default=None, help="episodes per run (default train's 200)")
    p.add_argument("--eval-episodes", type=COUNT, default=100,
                   help="final evaluation episodes per run (default 100, seeds 1000 on)")
    p.add_argument("--out", type=Path, required=True, help="output folder")
    p.add_argument("--resume", action="store_true", help="keep --out's finished runs, run the rest")
    p.add_argument("--address", default=None,
                   help="an existing Ray cluster (e.g. 10.0.0.5:6379 or auto); default: start Ray "
                        "on this machine's cores")
    p.add_argument("--cpus", type=integer(1, 4096), default=None,
                   help="without --address: CPUs Ray may use here (default all)")
    p.set_defaults(run=run)


def _spec(args: argparse.Namespace, runs: list) -> dict:
    return {"env": args.env, "grid": args.grid, "seeds": args.seeds, "episodes": args.episodes,
            "eval_episodes": args.eval_episodes, "runs": [r.folder for r in runs]}


def _old_plan(spec_path: Path) -> dict:
    try:
        old = json.loads(spec_path.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, ValueError) as exc:
        raise UserError(f"{spec_path} is damaged ({exc.__class__.__name__}): delete it to start "
                        "the sweep afresh, or choose another --out") from None
    if not isinstance(old, dict):
        raise UserError(f"{spec_path} is not a sweep's record: delete it or choose another --out")
    return old


def _check_out(args: argparse.Namespace, plan: dict) -> None:
    """--out is empty, or holds this very sweep and --resume was given."""
    out: Path = args.out
    spec_path = out / SPEC
    if spec_path.exists():
        old = _old_plan(spec_path)
        if not args.resume:
            raise UserError(f"{out} already holds a sweep: add --resume to finish it, or choose "
                            "another --out")
        if {k: old.get(k) for k in plan} != plan:
            raise UserError(f"--resume: {out} holds another sweep (its grid, seeds or episodes "
                            f"differ); give the same flags, or choose another --out")
    elif out.exists() and (not out.is_dir() or any(out.iterdir())):
        raise UserError(f"{out} is not empty and holds no sweep: choose another --out")


def _plan(args: argparse.Namespace) -> tuple[Any, list, bool]:
    """The env, the runs and whether to record competence: every value checked, nothing run."""
    from gesture_gym.envs import get_spec
    from gesture_gym.sweep.grid import check_settings, count_runs, expand, parse_axes

    spec = get_spec(args.env)
    axes = parse_axes(args.grid)
    count_runs(axes, args.seeds)
    check_settings(axes)
    record = spec.competence is not None
    extra: tuple[str, ...] = ("--eval-episodes", str(args.eval_episodes))
    if record:
        extra += ("--record-competence",)
    return spec, expand(spec.name, axes, list(range(args.seeds)), args.episodes, extra), record


def _write_plan(out: Path, plan: dict) -> None:
    from gesture_gym.atomic import write_json

    try:
        out.mkdir(parents=True, exist_ok=True)
        write_json(out / SPEC, plan)
    except OSError as exc:
        raise UserError(f"cannot write to {out} ({exc.strerror}): choose another --out") from None


def run(args: argparse.Namespace) -> int:
    from gesture_gym.sweep.results import is_done
    from gesture_gym.sweep.runner import Cluster, job_of

    spec, runs, record = _plan(args)
    out: Path = args.out
    plan = _spec(args, runs)
    _check_out(args, plan)
    todo = [r for r in runs if not is_done(out / r.folder)]
    kept = len(runs) - len(todo)
    print(f"{len(runs)} runs ({len(todo)} to run, {kept} finished before)", flush=True)
    complete = True
    t0 = time.perf_counter()
    if todo:
        with Cluster(args.address, args.cpus) as cluster:
            _write_plan(out, plan)  # only once Ray is up: a failed start leaves nothing
            jobs = [job_of(r, out, spec.name, args.episodes, args.eval_episodes, record)
                    for r in todo]
            complete = _run(cluster, todo, jobs, out, kept, len(runs))
            seconds = time.perf_counter() - t0
            cluster.stop_soon()  # Ray stops while the summary is written
            finished = _summarise(out, runs, spec.name, args.episodes)
    else:
        seconds = 0.0
        finished = _summarise(out, runs, spec.name, args.episodes)
    print(f"{finished} of {len(runs)} runs finished ({len(todo)} to run now, {seconds:.1f} s; "
          f"{kept} kept from before)")
    if finished:
        print(f"wrote {out / 'curves.csv'}, {out / 'table.md'}, {out / 'curves.png'}, "
              f"{out / 'best.pt'} (+ .json)")
    if not complete:
        print("not every run finished: finish with the same command and --resume")
        return 130
    return 0


def _run(cluster: Any, todo: list, jobs: list, out: Path, kept: int, total: int) -> bool:
    from gesture_gym.progress import Progress
    from gesture_gym.sweep.runner import run_all

    bar = Progress(total, "sweep")
    bar.n = kept
    failures: list[str] = []

    def on_done(r, info: dict) -> None:
        if info.get("failed"):
            failures.append(f"{r.folder}: exit {info.get('rc')}: {str(info.get('output'))[-300:]}")
            return
        bar.update(1, last=f"{r.setting} seed {r.seed}")
        if not bar.enabled:
            sys.stderr.write(f"run {bar.n}/{total} done: {r.setting or 'default'} seed {r.seed}\n")

    def warm() -> None:  # the summary's matplotlib, imported on the core a finished worker left
        from gesture_gym.sweep.plot import warm

        threading.Thread(target=warm, name="warm-matplotlib", daemon=True).start()

    try:
        complete = run_all(cluster, todo, jobs, out, on_done, warm)
    finally:
        bar.close()
    for f in failures:
        sys.stderr.write(f"gesture-gym sweep: run failed: {f}\n")
    return complete and not failures


def _summarise(out: Path, runs: list, env: str, episodes: int | None) -> int:
    """Write curves.csv, table.md, curves.png and best.pt from the finished runs; their count."""
    from gesture_gym.atomic import write_bytes
    from gesture_gym.envs import get_spec
    from gesture_gym.sweep.plot import save_plot
    from gesture_gym.sweep.results import RunResult, best, curves_csv, is_done, table, table_markdown

    results = [RunResult.read(r, out / r.folder) for r in runs if is_done(out / r.folder)]
    if not results:
        return 0
    target = get_spec(env).competence
    write_bytes(out / "curves.csv", curves_csv(results))
    rows = table(results)
    text = table_markdown(rows, target.describe() if target else "no target")
    write_bytes(out / "table.md", text.encode())
    print(text, end="")
    line = target.target if target is not None and target.rule == "mean" else None
    save_plot(out / "curves.png", results, f"DDPG on {env}: mean over seeds, band +/- 1 std", line)
    top = best(results)
    assert top is not None
    for suffix in (".pt", ".json"):
        tmp = out / f".best{suffix}.tmp"
        shutil.copyfile(out / top.run.folder / f"run{suffix}", tmp)
        tmp.replace(out / f"best{suffix}")
    print(f"best run: {top.run.setting or 'default'} seed {top.run.seed} (evaluation "
          f"{top.eval_mean:.1f}): {out / 'best.pt'}")
    return len(results)
