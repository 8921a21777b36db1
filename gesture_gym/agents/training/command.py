"""The command, as a user would type it, that makes a run: spelled from the configs' settings, so
it names every flag the run was given (and nothing of the window)."""

from __future__ import annotations

import shlex
from pathlib import Path
from typing import Any

from gesture_gym.agents.ddpg_config import DDPGConfig
from gesture_gym.agents.polish_config import PolishConfig
from gesture_gym.agents.settings import spell
from gesture_gym.agents.training.config import TrainConfig

NOT_IN_COMMAND = ("seed", "render_every", "watch_speed")  # the seed leads; the window's own


def train_command(env: str, seed: int, episodes: int, out: Path, *, name: str | None = None,
                  ddpg: dict[str, Any] | None = None, run: dict[str, Any] | None = None,
                  polish: tuple[int, dict[str, Any]] | None = None, tail: tuple[str, ...] = ()
                  ) -> str:
    """`gesture-gym train --env E --episodes N --seed S --out O ...`: `ddpg` and `run` are the
    DDPGConfig and TrainConfig settings given (--init, --until-competent and --budget among
    them); `polish` the generations and polish settings."""
    parts = ["gesture-gym", "train", "--env", env, "--episodes", str(episodes), "--seed",
             str(seed), "--out", out.as_posix()]
    if name:
        parts += ["--name", name]
    parts += spell(DDPGConfig, {k: v for k, v in (ddpg or {}).items() if k != "episodes"})
    parts += spell(TrainConfig, {k: v for k, v in (run or {}).items() if k not in NOT_IN_COMMAND})
    if polish is not None:
        parts += ["--polish", str(polish[0]), *spell(PolishConfig, polish[1])]
    return shlex.join([*parts, *tail])
