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


class MarksKept:
    """`play --keep-landmarks FILE.npz`: every tracked frame's hands (never the picture), on the
    loop clock from the first frame, written on quitting; `replay FILE.npz` replays the hand."""

    def __init__(self, path: str, mirror: bool) -> None:
        self.path, self.mirror = path, mirror
        self.log = None
        self.t0 = 0.0

    def add(self, rgb, hf, captured: float) -> None:
        from gesture_gym.vision.landmarks import LandmarksLog
        from gesture_gym.vision.tracker import HandFrame

        if self.log is None:
            h, w = (rgb.shape[:2] if rgb is not None else (360, 640))
            self.log, self.t0 = LandmarksLog(30.0, int(w), int(h), self.mirror, "play"), captured
        t = captured - self.t0  # unrounded: the filters see the same intervals in a replay
        if self.log.frames and t <= self.log.frames[-1].t:
            return  # the same frame again (the loop draws faster than the camera sends)
        self.log.add(HandFrame(t, hf.hands, len(self.log.frames)))

    def write(self) -> int:
        """Write the file (its frame rate: the frames' own mean rate); returns the frames kept."""
        log = self.log
        if log is None or not log.frames:
            return 0
        span = log.frames[-1].t - log.frames[0].t
        if len(log.frames) > 1 and span > 0:
            log.fps = round((len(log.frames) - 1) / span, 3)
        log.frame_count = len(log.frames)
        log.save(self.path)
        sys.stderr.write(f"gesture-gym play: kept the hands' landmarks of {len(log.frames)} frames in "
                         f"{self.path} (no picture)\n")
        return len(log.frames)
