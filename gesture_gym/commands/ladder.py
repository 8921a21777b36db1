"""`gesture-gym ladder`: the agent ladder's levels and figures; `--build` makes one from a run."""

from __future__ import annotations

import argparse
import io
import json
import shlex
import shutil
from pathlib import Path

from gesture_gym.errors import UserError


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "ladder", help="the agent ladder (levels 1-5 per env): list it, or build one from a run",
        description="List each level's training episode, 100-episode evaluation and 0-100 game "
                    "score; with --build, copy snapshots of one `gesture-gym train --snapshot-at` "
                    "run into the ladder, lowest level first.")
    p.add_argument("--env", default=None, help="one env's ladder (default: every ladder)")
    p.add_argument("--build", type=Path, metavar="RUN", default=None,
                   help="a run folder written by `gesture-gym train --snapshot-at ...`")
    p.add_argument("--pick", nargs="+", default=None, metavar="EP",
                   help="with --build: the snapshot episodes for levels 1.., 'final' for the "
                        "run's policy")
    p.add_argument("--top", type=Path, metavar="POLICY", default=None,
                   help="make this policy (a .pt written by `gesture-gym train`, with its critic "
                        "if it has one) the env's top level, in place of the one there")
    p.add_argument("--out", type=Path, default=None, help="ladder folder (default policies/ladder)")
    p.set_defaults(run=run)


def _snapshot(run: Path, name: str, pick: str) -> Path:
    path = run / (f"{name}.pt" if pick == "final" else f"{name}-ep{pick}.pt")
    if not path.is_file():
        raise UserError(f"{path} not found: pick episodes given to --snapshot-at, or 'final'")
    return path


def _install(src: Path, out: Path, env: str, level: int, source: str) -> dict:
    """Copy policy `src` (with its critic) to `out/ENV-LEVEL.pt`; returns its manifest."""
    import torch

    from gesture_gym.agents.policy import load_policy, save_policy

    policy = load_policy(src)
    manifest = {k: v for k, v in policy.manifest.items()
                if k not in ("format", "format_version", "weights", "weights_sha256")}
    dst = out / f"{env}-{level}.pt"
    if "critic" in manifest:
        critic_dst = dst.with_name(f"{dst.stem}-critic.pt")
        shutil.copyfile(src.with_name(manifest["critic"]["weights"]), critic_dst)
        manifest["critic"] = {**manifest["critic"], "weights": critic_dst.name}
    manifest["ladder"] = {"level": level, "source": source}
    state = torch.load(io.BytesIO(src.read_bytes()), map_location="cpu", weights_only=True)
    save_policy(dst, state, manifest)
    return manifest


def replace_top(args: argparse.Namespace, out: Path) -> None:
    """Make `args.top` the top level of the env's ladder in `out` (its row keeps its own command)."""
    from gesture_gym.agents.policy import load_policy
    from gesture_gym.atomic import write_json
    from gesture_gym.envs import get_spec
    from gesture_gym.game.ladder import ladder_row, load_ladder

    if args.env is None:
        raise UserError("--top needs --env")
    env = get_spec(args.env).name
    levels = load_ladder(env, out)
    if not args.top.is_file() or args.top.suffix != ".pt":
        raise UserError(f"--top {args.top}: give a policy .pt written by `gesture-gym train`")
    trained = load_policy(args.top).manifest["env"]["name"]
    if trained != env:
        raise UserError(f"--top {args.top} was trained on {trained}, not {env}: give a {env} policy")
    top = levels[-1].level
    manifest = _install(args.top, out, env, top, args.top.as_posix())
    meta = json.loads((out / f"{env}.json").read_text(encoding="utf-8"))
    row = {**ladder_row(top, f"{env}-{top}.pt", manifest, env),
           "command": manifest.get("command", "")}
    meta["levels"] = [row if r["level"] == top else r for r in meta["levels"]]
    meta["top_command"] = shlex.join(["gesture-gym", "ladder", "--env", env, "--top",
                                      args.top.as_posix()])
    write_json(out / f"{env}.json", meta)


def _rising(picks: list[str]) -> None:
    """--pick: episodes (whole numbers) that rise, 'final' only last; else a one-line UserError."""
    last = 0
    for i, p in enumerate(picks):
        if p == "final" and i == len(picks) - 1:
            return
        if not p.isdigit() or int(p) < 1:
            raise UserError(f"--pick {p!r}: give episode numbers (1 or more) and 'final' last")
        if int(p) <= last:
            raise UserError(f"--pick {' '.join(picks)}: the levels must rise, lowest first "
                            f"({p} after {last}): e.g. --pick 10 40 final")
        last = int(p)


def build(args: argparse.Namespace, out: Path) -> None:
    from gesture_gym.envs import get_spec
    from gesture_gym.game.ladder import ladder_row

    if not args.pick or args.env is None:
        raise UserError("--build needs --env and --pick EP ... (lowest level first)")
    env = get_spec(args.env).name
    _rising(args.pick)
    picks = [_snapshot(args.build, env, p) for p in args.pick]  # all checked before writing
    out.mkdir(parents=True, exist_ok=True)
    rows = []
    for level, src in enumerate(picks, start=1):
        manifest = _install(src, out, env, level, f"{args.build.as_posix()}/{src.name}")
        rows.append(ladder_row(level, f"{env}-{level}.pt", manifest, env))
    command = manifest.get("command", "")
    from gesture_gym.atomic import write_json

    write_json(out / f"{env}.json", {
        "env": env, "run_command": command,
        "build_command": shlex.join(["gesture-gym", "ladder", "--env", env, "--build",
                                     args.build.as_posix(), "--pick", *args.pick]),
        "score": "pendulum: 0 = doing nothing, 100 = near the best possible; cartpole: % of the "
                 "10 s episode balanced", "levels": rows})


def run(args: argparse.Namespace) -> int:
    from gesture_gym.game.ladder import ladder_dir, load_ladder

    out = args.out or ladder_dir()
    if args.build is not None:
        build(args, out)
    if args.top is not None:
        replace_top(args, out)
    names = [args.env] if args.env else sorted(
        p.stem for p in out.glob("*.json") if "-" not in p.stem)
    for name in names:
        levels = load_ladder(name, out)
        meta = json.loads((out / f"{levels[0].env}.json").read_text())
        print(f"{levels[0].env}: {meta['run_command']}")
        own = {r["level"]: r["command"] for r in meta["levels"] if r.get("command")}
        for lv in levels:
            print(f"  level {lv.level}: episode {lv.episode:4d}, mean {lv.mean:8.1f} +/- "
                  f"{lv.std:6.1f}, score {lv.score:5.1f}  ({lv.policy.name})")
            if lv.level in own:
                print(f"    its own run: {own[lv.level]}")
    return 0
