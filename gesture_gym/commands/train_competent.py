"""`gesture-gym train --until-competent [--budget SECONDS]`: the in-class settings, the stopping
rule (gesture_gym.agents.competence), the data folder as the default place, and the closing lines."""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path
from typing import Any

from gesture_gym.errors import UserError

BUDGET_OUT = 1  # exit status when the budget runs out before the target is met


class CompetenceMode:
    """What `train --until-competent` adds to a plain `train` run."""

    def __init__(self, args: argparse.Namespace, env_name: str) -> None:
        from gesture_gym.agents.competence import DEFAULT_BUDGET, target_of

        self.budget = DEFAULT_BUDGET if args.budget is None else float(args.budget)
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

    def start(self, trainer: Any) -> Any:
        from gesture_gym.agents.competence import CompetenceRun

        self.run = CompetenceRun(trainer, self.budget, self.target)
        sys.stderr.write(f"training {trainer.spec.name} until {self.target.describe()} "
                         f"(checked every {self.target.check_every} episodes), "
                         f"budget {self.budget:g} s\n")
        return self.run

    def episode_done(self, stats: Any, bar: Any) -> None:
        """Advance the bar; off a terminal, a line at each validation."""
        run = self.run
        bar.update(1, ret=round(stats.ret, 1), left=f"{run.time_left:.0f}s")
        checks = run.outcome.checks
        if not bar.enabled and checks and checks[-1].episode == stats.episode:
            c = checks[-1]
            shown = f"{c.score:.0%}" if self.target.rule == "share" else f"{c.score:.1f}"
            sys.stderr.write(f"episode {stats.episode}: validation {shown} "
                             f"({'met' if c.met else 'not yet'}), {run.time_left:.0f} s left\n")

    def record(self) -> dict[str, Any]:
        """The manifest's "competence" entry."""
        return self.run.outcome.to_dict(self.target, self.budget)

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
        print(f"play it: gesture-gym play --env {self.run.trainer.spec.name} --policy "
              f"{name if out == agents_dir() else (out / (name + '.pt')).as_posix()}")
        return 0


class CompetenceLog:
    """`train --record-competence`: validate every few episodes until the env's target is first
    met, without stopping; the manifest's "competence_record" says when (for sweeps)."""

    def __init__(self, env_name: str) -> None:
        from gesture_gym.agents.competence import target_of

        self.target = target_of(env_name)
        self.first: dict[str, Any] | None = None
        self.checks = 0

    def episode_done(self, trainer: Any) -> None:
        from gesture_gym.agents.competence import validate

        if self.first is not None or trainer.episode % self.target.check_every:
            return
        self.checks += 1
        if self.target.met(validate(trainer, self.target).returns):
            self.first = {"episode": trainer.episode, "steps": trainer.steps,
                          "seconds": round(trainer.wall, 3)}

    def record(self) -> dict[str, Any]:
        return {"target": self.target.describe(), "first_met": self.first,
                "seconds": "training seconds (validation not counted)", "checks": self.checks}
