"""`gesture-gym train --polish N`: the flags (generated from PolishConfig's settings) and the
refusals before any training; the polish itself is a callback (gesture_gym.agents.training.polish)."""

from __future__ import annotations

import argparse
from typing import Any

from gesture_gym.agents.polish_config import PolishConfig
from gesture_gym.agents.settings import flag_of, settings_of
from gesture_gym.commands.checks import integer
from gesture_gym.commands.config_flags import add_flags, given
from gesture_gym.errors import UserError


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--polish", type=integer(0, 1_000_000), default=0, metavar="GENERATIONS",
                   help="after training, polish the kept policy by evolution strategies on its "
                        "return for this many generations (Pendulum only; default 0: none)")
    add_flags(p, PolishConfig)


def polish_given(args: argparse.Namespace) -> dict[str, Any]:
    return given(args, PolishConfig)


def polish_config(args: argparse.Namespace, env_id: str, val_seed: int) -> PolishConfig | None:
    """The run's PolishConfig, or None without --polish; one-line refusals before any training."""
    from gesture_gym.agents.pendulum_model import PENDULUM_ID

    chosen = polish_given(args)
    generations = getattr(args, "polish", 0)
    if not generations:
        if chosen:
            flags = ", ".join(flag_of(f, s) for f, s in settings_of(PolishConfig) if f.name in chosen)
            raise UserError(f"{flags} need --polish GENERATIONS")
        return None
    if env_id != PENDULUM_ID:
        raise UserError(f"--polish needs a batched model of the env and has one of {PENDULUM_ID} "
                        "only: drop --polish or train a pendulum env")
    if getattr(args, "until_competent", False):
        raise UserError("--polish and --until-competent do not go together: drop one")
    return PolishConfig(generations=generations, val_seed=val_seed, **chosen)
