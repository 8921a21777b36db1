"""`gesture-gym train --until-competent [--budget SECONDS]`: the in-class settings, the stopping
rule (gesture_gym.agents.competence), the data folder as the default place, and the closing lines."""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path
from typing import Any

from gesture_gym.agents.training.callbacks import Callback
from gesture_gym.errors import UserError

BUDGET_OUT = 1  # exit status when the budget runs out before the target is met


class CompetenceMode:
    """What `train --until-competent` adds to a plain `train` run."""

    def __init__(self, args: argparse.Namespace, env_name: str) -> None:
        from gesture_gym.agents.competence import target_of
        from gesture_gym.agents.training.config import TrainConfig

        self.budget = TrainConfig.budget if args.budget is None else float(args.budget)
        if not (math.isfinite(self.budget) and self.budget > 0):
            raise UserError(f"--budget must be a positive number of seconds, not {args.budget:g}")
        if args.keep_best:
            raise UserError("--until-competent keeps the agent that met the target: drop --keep-best")
        self.target = target_of(env_name)
        self.run: Any = None

    def place(self, args: argparse.Namespace, out: Path, name: str) -> tuple[Path, str]:
        """Without --out: the data folder, under a readable name (env, date, time)."""
        if args.out is not None:
            return out, name
        from gesture_gym.agents.kept import agents_dir, new_name

        folder = agents_dir()
        if args.resume and not args.name:
            raise UserError("--resume --until-competent without --out needs --name: the kept "
                            "agent's name from `gesture-gym eval --list`")
        return folder, args.name or new_name(name, folder)

    def config(self, env_name: str, given: dict[str, Any]):
        """The env's in-class settings, with the flags a user gave on top."""
        from gesture_gym.agents.competence import class_config

        try:
            return class_config(env_name, **given)
        except ValueError as exc:
            raise UserError(f"{exc}: fix the flag") from None

    def start(self, trainer: Any, bar: Any) -> list[Any]:
        """The callbacks: the stopping rule first (it validates before the others see the
        episode), then the bar and the lines."""
        from gesture_gym.agents.competence import UntilCompetent

        self.run = UntilCompetent(self.budget, self.target)
        self.trainer = trainer
        sys.stderr.write(f"training {trainer.spec.name} until {self.target.describe()} "
                         f"(checked every {self.target.check_every} episodes), "
                         f"budget {self.budget:g} s\n")
        return [self.run, CompetenceBar(self.run, bar)]

    def report(self, out: Path, name: str, interrupted: bool) -> int:
        """The closing lines; 0 if competent, BUDGET_OUT if the budget ran out, 130 if stopped."""
        outcome = self.run.outcome
        print(outcome.line(self.target))
        if interrupted or outcome.reason == "stopped":
            return 130
        from gesture_gym.agents.kept import agents_dir

        if not outcome.competent:
            where = ["--name", name] if out == agents_dir() else ["--out", out.as_posix(), "--name", name]
            print("train on with: gesture-gym train --until-competent --resume " + " ".join(where))
            return BUDGET_OUT
        print(f"play it: gesture-gym play --env {self.trainer.spec.name} --policy "
              f"{name if out == agents_dir() else (out / (name + '.pt')).as_posix()}")
        return 0


class CompetenceBar(Callback):
    """Advance the bar with the time left; off a terminal, a line at each validation."""

    def __init__(self, rule: Any, bar: Any) -> None:
        self.rule, self.bar = rule, bar

    def on_episode_end(self, run: Any, stats: Any) -> None:
        rule, bar = self.rule, self.bar
        bar.update(1, ret=round(stats.ret, 1), left=f"{rule.time_left:.0f}s")
        checks = rule.outcome.checks
        if not bar.enabled and checks and checks[-1].episode == stats.episode:
            c = checks[-1]
            shown = f"{c.score:.0%}" if rule.target.rule == "share" else f"{c.score:.1f}"
            sys.stderr.write(f"episode {stats.episode}: validation {shown} "
                             f"({'met' if c.met else 'not yet'}), {rule.time_left:.0f} s left\n")

    def on_loop_end(self, run: Any) -> None:
        bar_close = getattr(self.bar, "close", None)
        if bar_close is not None:
            bar_close()
