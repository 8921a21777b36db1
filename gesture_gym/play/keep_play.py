"""`play --dataset NAME`: the human lanes of the turns played, kept for the class's dataset on quitting."""

from __future__ import annotations

import sys
from dataclasses import dataclass, field
from typing import Any

from gesture_gym.game.match import is_agent


@dataclass
class PlayKept:
    """Human lanes of finished turns (an undone turn's taken back), written to the dataset at the end."""

    name: str
    env: str
    lanes: list[tuple[int, Any, str, str]] = field(default_factory=list)  # turn number, lane, player, mapping

    def add_turn(self, turn_no: int, turn, names: dict[str, str], mappings: dict[str, str]) -> None:
        for lane in turn.lanes:
            drivers = lane.plan.drivers
            if drivers and not any(is_agent(p) for p in drivers):  # a blend is not a human's play
                player = " + ".join(names.get(p, p) for p in drivers)
                self.lanes.append((turn_no, lane, player, mappings.get(drivers[0], "keys")))

    def undo(self, turn_no: int) -> None:
        self.lanes = [x for x in self.lanes if x[0] != turn_no]

    def write(self, clip: str = "") -> int:
        """Append every kept lane's episodes to the dataset; returns the episodes added."""
        from gesture_gym.datasets import Played, save_lane

        added = 0
        for _, lane, player, mapping in self.lanes:
            added += save_lane(self.name, self.env, lane, Played(player, mapping, "play", clip))
        self.lanes = []
        if added:
            sys.stderr.write(f"gesture-gym play: {added} episode{'s' if added != 1 else ''} added to "
                             f"dataset {self.name!r}\n")
        return added
