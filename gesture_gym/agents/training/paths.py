"""Where a run writes: `out/NAME.pt` (+ .json), NAME.ckpt, NAME-log.csv, NAME-curve.png, ..."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path


@dataclass(frozen=True)
class RunPaths:
    out: Path
    name: str

    def file(self, suffix: str) -> Path:
        return self.out / f"{self.name}{suffix}"

    @property
    def policy(self) -> Path:
        return self.file(".pt")

    @property
    def ckpt(self) -> Path:
        return self.file(".ckpt")

    @property
    def log(self) -> Path:
        return self.file("-log.csv")

    @property
    def curve(self) -> Path:
        return self.file("-curve.png")

    @property
    def polish_log(self) -> Path:
        return self.file("-polish-log.csv")

    def snapshot(self, episode: int) -> Path:
        return self.file(f"-ep{episode}.pt")

    def all(self) -> list[Path]:
        """Every file of a run here (for --force to move aside)."""
        return [self.policy, self.ckpt, self.log, self.curve, self.policy.with_suffix(".json"),
                self.polish_log]
