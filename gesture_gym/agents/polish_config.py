"""The polish's settings (`gesture-gym train --polish N` and its `--polish-*` flags), each with its
help and range beside it. Torch-free."""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

from gesture_gym.agents.settings import setting


@dataclass(frozen=True)
class PolishConfig:
    """Every polish setting (`gesture-gym train --polish N` and its `--polish-*` flags)."""

    generations: int
    pairs: int = setting(32, "with --polish: antithetic pairs of perturbed actors per generation",
                         lo=1, hi=10_000, flag="--polish-pairs", metavar="PAIRS")
    sigma: float = setting(0.01, "with --polish: the perturbation's std in weight units", lo=0,
                           hi=10, lo_open=True, flag="--polish-sigma", metavar="SIGMA")
    lr: float = setting(0.002, "with --polish: Adam's step", lo=0, hi=1, lo_open=True,
                        flag="--polish-lr", metavar="LR")
    starts: int = setting(256, "with --polish: random starts each generation scores every actor "
                          "on", lo=1, hi=1_000_000, flag="--polish-starts", metavar="STARTS")
    every: int = 25  # generations between validations
    val_episodes: int = setting(500, "with --polish: validation episodes (seeds from --val-seed) "
                                "every 25 generations", lo=1, hi=1_000_000,
                                flag="--polish-val-episodes", metavar="EPISODES")
    val_seed: int = 100_000

    def __post_init__(self) -> None:
        checks = {"generations": self.generations >= 1, "pairs": self.pairs >= 1,
                  "sigma": 0 < self.sigma < math.inf, "lr": 0 < self.lr < math.inf,
                  "starts": self.starts >= 1, "every": self.every >= 1,
                  "val_episodes": self.val_episodes >= 1, "val_seed": self.val_seed >= 0}
        bad = [k for k, ok in checks.items() if not ok]
        if bad:
            raise ValueError(f"invalid polish setting: {', '.join(bad)}")

    def to_dict(self) -> dict[str, float | int]:
        return asdict(self)
