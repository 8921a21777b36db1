"""A training run's settings beyond the algorithm's (DDPGConfig): evaluation, keep-best,
checkpoints, snapshots, the watch window, the policy it starts from, training until competent
within a budget. Each field carries its help and range (agents.settings),
and `train`'s flags are generated from them."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from gesture_gym.agents.ddpg_config import DDPGConfig
from gesture_gym.agents.settings import setting

SEED_MAX = 2**31 - 1  # seed + episode index stays a valid seed for numpy, torch and Gymnasium
MANY = 10_000_000
DEFAULT_BUDGET = 60.0  # seconds: a lesson-sized wait (train --until-competent, T in the window)


@dataclass
class TrainConfig:
    """Everything a run needs besides its env: the algorithm's config and the run's settings."""

    ddpg: DDPGConfig = field(default_factory=DDPGConfig)
    seed: int = setting(0, "random seed", lo=0, hi=SEED_MAX)
    checkpoint_every: int = setting(10, "episodes between checkpoints", lo=1, hi=MANY)
    keep_best: int = setting(0, "every N episodes validate the policy (seeds apart from the "
                             "evaluation's) and ship the best one instead of the last",
                             lo=0, hi=MANY, metavar="N", shown="0: the last")
    val_episodes: int = setting(20, "with --keep-best: validation episodes", lo=1, hi=MANY)
    val_seed: int = setting(100_000, "with --keep-best or --polish: first validation seed",
                            lo=0, hi=SEED_MAX)
    eval_episodes: int = setting(100, "evaluation episodes at the end", lo=1, hi=MANY)
    eval_seed: int = setting(1000, "first evaluation seed", lo=0, hi=SEED_MAX)
    snapshot_at: tuple[int, ...] = setting(
        (), "also write the policy after these episodes (NAME-epEP.pt + .json, evaluated like the "
        "final one): the rungs of an agent ladder", kind=int, lo=1, hi=MANY, many=True,
        metavar="EP", shown="none")
    with_critic: bool = setting(False, "write the critic beside each policy (NAME-critic.pt): "
                                "for the value map")
    record_competence: bool = setting(
        False, "validate every few episodes and record in the manifest when the env's competence "
        "target was first met (without stopping; sweeps use it)")
    render_every: int = setting(10, "with --watch: draw every Nth episode step by step", lo=1,
                                hi=MANY)
    watch_speed: float = setting(3.0, "with --watch: drawn episodes run at this multiple of real "
                                 "time", lo=0, hi=1000, lo_open=True)
    # the last three in this order: the recorded command spells them just before --polish
    init: Path | None = setting(  # noqa: RUF009 (setting() is a dataclasses.field)
        None, "start from this policy's actor (and its critic, if written beside it with "
        "--with-critic) instead of fresh networks: to polish a policy", kind=Path,
        metavar="POLICY")  # agents.warm_start
    until_competent: bool = setting(
        False, "train with the env's in-class settings until it meets its competence target "
        "(validated every few episodes) or --budget runs out; without --out, keep it in the data "
        "folder (see `gesture-gym eval --list`)")
    budget: float = setting(DEFAULT_BUDGET, "with --until-competent: the time budget in seconds, "
                            "1 s to a day", lo=1, hi=86_400, metavar="SECONDS", whole=True)
    polish: Any = None  # a PolishConfig (agents.polish) to polish the kept actor after DDPG

    def __post_init__(self) -> None:
        self.snapshot_at = tuple(int(e) for e in self.snapshot_at)
