"""What `gesture-gym train` records of a run: its hyperparameter flags, the command that makes
it, and its CSV log."""

from __future__ import annotations

import argparse
import csv
import io
import shlex
from pathlib import Path
from typing import Any

from gesture_gym.commands.checks import integer, number

LR = number(0, 1, lo_open=True)
# Hyperparameter flags: (flag, DDPGConfig field, type, help). Their defaults are DDPGConfig's.
HYPER = (
    ("--hidden", "hidden", integer(1, 4096), "hidden layer sizes (default 128 128)"),
    ("--buffer-size", "buffer_size", integer(1, 100_000_000), "replay buffer capacity (default 100000)"),
    ("--actor-lr", "actor_lr", LR, "actor Adam learning rate (default 1e-3)"),
    ("--critic-lr", "critic_lr", LR, "critic Adam learning rate (default 1e-3)"),
    ("--batch-size", "batch_size", integer(1, 1_000_000), "minibatch size (default 64)"),
    ("--gamma", "gamma", number(0, 1), "discount (default 0.99)"),
    ("--tau", "tau", number(0, 1, lo_open=True), "soft target update rate (default 0.005)"),
    ("--noise", "noise", number(0, 100), "exploration noise std as a fraction of max action (default 0.1)"),
    ("--warmup-steps", "warmup_steps", integer(0, 1_000_000_000),
     "first steps with uniform random actions and no updates (default 0)"),
    ("--noise-final", "noise_final", number(0, 100),
     "noise decays linearly from --noise to this by the last episode (default: no decay)"),
    ("--lr-decay", "lr_decay", number(0, 1, lo_open=True),
     "both learning rates fall linearly to this fraction of their start (default 1: constant)"),
    ("--delay-steps", "delay_steps", integer(0, 100),
     "train under a delay: actions reach the env this many steps late, the ones in flight "
     "are in the observation (default 0)"),
    ("--updates-per-step", "updates_per_step", integer(1, 1000), "gradient updates per env step (default 1)"),
    ("--critic-warmup", "critic_warmup", integer(0, 1_000_000_000),
     "the first N updates train only the critic while the actor holds still: lets a run started "
     "by --init fit its critic to the new data first (default 0)"),
    ("--n-step", "n_step", integer(1, 1000),
     "n-step returns: each stored transition sums N discounted rewards and bootstraps from the "
     "state N steps on with gamma^N (fewer at an episode's end; default 1)"),
)


def command_line(args: argparse.Namespace, env: str, seed: int, episodes: int, out: Path) -> str:
    """The command, as a user would type it, that makes this run (settings spelled out)."""
    parts = ["gesture-gym", "train", "--env", env, "--episodes", str(episodes), "--seed",
             str(seed), "--out", out.as_posix()]
    if args.name:
        parts += ["--name", args.name]
    for flag, field, _, _ in HYPER:
        value = getattr(args, field)
        if value is not None:
            parts += [flag, *(str(v) for v in value)] if field == "hidden" else [flag, str(value)]
    if args.truncation_as_terminal:
        parts.append("--truncation-as-terminal")
    if getattr(args, "td3", None):
        parts.append("--td3")
    if args.keep_best:
        parts += ["--keep-best", str(args.keep_best)]
        if args.val_episodes != 20:
            parts += ["--val-episodes", str(args.val_episodes)]
        if args.val_seed != 100_000:
            parts += ["--val-seed", str(args.val_seed)]
    if args.snapshot_at:
        parts += ["--snapshot-at", *(str(e) for e in args.snapshot_at)]
    if getattr(args, "init", None) is not None:
        parts += ["--init", args.init.as_posix()]
    if args.with_critic:
        parts.append("--with-critic")
    from gesture_gym.commands.train_polish import command_parts

    parts += command_parts(args)
    if args.eval_episodes != 100:
        parts += ["--eval-episodes", str(args.eval_episodes)]
    if args.eval_seed != 1000:
        parts += ["--eval-seed", str(args.eval_seed)]
    if getattr(args, "record_competence", False):
        parts.append("--record-competence")
    if getattr(args, "until_competent", False):
        parts.append("--until-competent")
        if args.budget is not None:
            parts += ["--budget", f"{args.budget:g}"]
    if args.resume:
        parts.append("--resume")
    return shlex.join(parts)


def write_log(path: Path, rows: list[dict[str, Any]]) -> None:
    from gesture_gym.atomic import write_bytes

    buf = io.StringIO()
    fields = ["episode", "steps", "updates", "ret", "length", "moving_avg", "wall", "steps_per_s"]
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(["episode", "steps", "updates", "return", "length", "moving_avg", "wall_s",
                "steps_per_s"])
    for r in rows:
        w.writerow([round(r[k], 4) if isinstance(r[k], float) else r[k] for k in fields])
    write_bytes(path, buf.getvalue().encode())
