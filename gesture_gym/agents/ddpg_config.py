"""DDPG's settings, each a field with its help and range beside it (agents.settings): the `train`
command's flags, the sweep's grid checks and the manifest's "hyperparameters" all come from here.
The defaults are the source page's. Torch-free, so the CLI builds its flags without importing torch.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, fields
from typing import Any

from gesture_gym.agents.settings import setting


@dataclass
class DDPGConfig:
    """Every DDPG setting; the defaults are the source page's (warm-up is our addition, off)."""

    hidden: tuple[int, ...] = setting((128, 128), "hidden layer sizes", lo=1, hi=4096, many=True)
    buffer_size: int = setting(100_000, "replay buffer capacity", lo=1, hi=100_000_000)
    actor_lr: float = setting(1e-3, "actor Adam learning rate", lo=0, hi=1, lo_open=True)
    critic_lr: float = setting(1e-3, "critic Adam learning rate", lo=0, hi=1, lo_open=True)
    batch_size: int = setting(64, "minibatch size", lo=1, hi=1_000_000)
    gamma: float = setting(0.99, "discount", lo=0, hi=1)
    tau: float = setting(0.005, "soft target update rate", lo=0, hi=1, lo_open=True)
    noise: float = setting(0.1, "exploration noise std as a fraction of max action (half the "
                           "action range)", lo=0, hi=100)
    episodes: int = setting(200, "episodes in all", lo=0, hi=10_000_000,
                            shown="200; 0 with --init and --polish: polish only")
    warmup_steps: int = setting(0, "first steps with uniform random actions and no updates",
                                lo=0, hi=1_000_000_000)
    truncation_as_terminal: bool = setting(
        False, "reproduce the source page's bug: treat a time limit as a terminal state (drops "
        "the bootstrap at every truncation; `done = terminated or truncated`)")
    noise_final: float | None = setting(
        None, "noise decays linearly from --noise to this by the last episode (gesture_gym.agents."
        "schedule)", kind=float, lo=0, hi=100, shown="no decay")
    lr_decay: float = setting(1.0, "both learning rates fall linearly to this fraction of their "
                              "start", lo=0, hi=1, lo_open=True, shown="1: constant")
    delay_steps: int = setting(0, "train under a delay: actions reach the env this many steps "
                               "late, the ones in flight are in the observation", lo=0, hi=100)
    updates_per_step: int = setting(1, "gradient updates per env step", lo=1, hi=1000)
    td3: bool = setting(False, "TD3 instead of DDPG: twin critics, target policy smoothing, "
                        "delayed actor updates (CleanRL's settings)")
    critic_warmup: int = setting(
        0, "the first N updates train only the critic while the actor holds still: lets a run "
        "started by --init fit its critic to the new data first", lo=0, hi=1_000_000_000)
    n_step: int = setting(
        1, "n-step returns: each stored transition sums N discounted rewards and bootstraps from "
        "the state N steps on with gamma^N (fewer at an episode's end)", lo=1, hi=1000)

    def __post_init__(self) -> None:
        self.hidden = tuple(int(h) for h in self.hidden)
        checks = {  # a NaN fails every comparison; `< math.inf` refuses infinity where no bound does
            "hidden": bool(self.hidden) and min(self.hidden) >= 1,
            "buffer_size": self.buffer_size >= max(1, self.batch_size),
            "actor_lr": 0 < self.actor_lr < math.inf,
            "critic_lr": 0 < self.critic_lr < math.inf,
            "batch_size": self.batch_size >= 1,
            "gamma": 0 <= self.gamma <= 1,
            "tau": 0 < self.tau <= 1,
            "noise": 0 <= self.noise < math.inf,
            "episodes": self.episodes >= 0,
            "warmup_steps": self.warmup_steps >= 0,
            "noise_final": self.noise_final is None or 0 <= self.noise_final < math.inf,
            "lr_decay": 0 < self.lr_decay <= 1,
            "delay_steps": 0 <= self.delay_steps <= 100,
            "updates_per_step": self.updates_per_step >= 1,
            "critic_warmup": self.critic_warmup >= 0,
            "n_step": 1 <= self.n_step <= 1000,
        }
        bad = [k for k, ok in checks.items() if not ok]
        if bad:
            raise ValueError(f"invalid DDPG setting(s): {', '.join(bad)}")

    @property
    def learning_starts(self) -> int:
        """Updates begin once the buffer holds a batch and the warm-up is over."""
        return max(self.batch_size, self.warmup_steps)

    def to_dict(self) -> dict[str, Any]:
        d = asdict(self)
        d["hidden"] = list(self.hidden)
        return d

    @classmethod
    def from_dict(cls, d: dict[str, Any]) -> DDPGConfig:
        known = {f.name for f in fields(cls)}
        return cls(**{k: (tuple(v) if k == "hidden" else v) for k, v in d.items() if k in known})
