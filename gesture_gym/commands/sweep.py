"""`gesture-gym sweep`: a grid of `train` settings x seeds on Ray Tune, locally or on a cluster;
one CSV, a figure, a table per setting and the best policy in --out."""

from __future__ import annotations

import argparse
import json
import shutil
import sys
import time
from pathlib import Path

from gesture_gym.commands.checks import COUNT, integer
from gesture_gym.errors import UserError

SPEC = "sweep.json"


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "sweep", help="a grid of train settings x seeds on Ray Tune (the optional .[sweep] extra)",
        description="Every combination of the --grid values x every seed is one `gesture-gym train` "
                    "run (same code, same manifest), run in parallel on Ray Tune. Writes, in --out: "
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


def run(args: argparse.Namespace) -> int:
    from gesture_gym.agents.competence import target_of
    from gesture_gym.envs import get_spec
    from gesture_gym.sweep.grid import expand, parse_axes
    from gesture_gym.sweep.results import is_done
    from gesture_gym.sweep.runner import require_ray

    spec = get_spec(args.env)
    if args.seeds < 1:
        raise UserError("--seeds must be at least 1")
    for flag, value in (("--episodes", args.episodes), ("--eval-episodes", args.eval_episodes),
                        ("--cpus", args.cpus)):
        if value is not None and value < 1:
            raise UserError(f"{flag} must be at least 1")
    axes = parse_axes(args.grid)
    extra: tuple[str, ...] = ("--eval-episodes", str(args.eval_episodes))
    if spec.competence is not None:
        target_of(spec.name)
        extra += ("--record-competence",)
    runs = expand(spec.name, axes, list(range(args.seeds)), args.episodes, extra)
    require_ray()
    out: Path = args.out
    spec_path = out / SPEC
    plan = _spec(args, runs)
    if spec_path.exists():
        old = json.loads(spec_path.read_text(encoding="utf-8"))
        if not args.resume:
            raise UserError(f"{out} already holds a sweep: add --resume to finish it, or choose "
                            "another --out")
        if {k: old.get(k) for k in plan} != plan:
            raise UserError(f"--resume: {out} holds another sweep (its grid, seeds or episodes "
                            f"differ); give the same flags, or choose another --out")
    elif out.exists() and any(out.iterdir()):
        raise UserError(f"{out} is not empty and holds no sweep: choose another --out")
    try:
        out.mkdir(parents=True, exist_ok=True)
        from gesture_gym.atomic import write_json

        write_json(spec_path, plan)
    except OSError as exc:
        raise UserError(f"cannot write to {out} ({exc.strerror}): choose another --out") from None
    todo = [r for r in runs if not is_done(out / r.folder)]
    kept = len(runs) - len(todo)
    complete = True
    t0 = time.perf_counter()
    if todo:
        complete = _run(todo, out, args, kept, len(runs))
    seconds = time.perf_counter() - t0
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


def _run(todo: list, out: Path, args: argparse.Namespace, kept: int, total: int) -> bool:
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

    try:
        complete = run_all(todo, out, args.address, args.cpus, on_done)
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
