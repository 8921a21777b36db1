"""`play --dataset NAME`: the human lanes of the turns played, kept for the class's dataset on quitting."""

from __future__ import annotations

import secrets
import sys
from dataclasses import dataclass, field
from datetime import datetime

from gesture_gym.game.match import is_agent


@dataclass
class PlayKept:
    """Human lanes of each finished turn, appended to the dataset as the turn ends (so a killed game
    loses at most the turn in progress); a turn played again (R) is taken back out of it."""

    name: str
    env: str
    added: dict[int, int] = field(default_factory=dict)  # turn number -> episodes it added
    run: str = field(default_factory=lambda: secrets.token_hex(6))
    when: str = field(default_factory=lambda: datetime.now().astimezone().isoformat(timespec="seconds"))

    def add_turn(self, turn_no: int, turn, names: dict[str, str], mappings: dict[str, str]) -> int:
        """Append the turn's human lanes' episodes to the dataset now; returns how many."""
        from gesture_gym.datasets import Played, save_lane

        added = 0
        for lane in turn.lanes:
            drivers = lane.plan.drivers
            if drivers and not any(is_agent(p) for p in drivers):  # a blend is not a human's play
                player = " + ".join(names.get(p, p) for p in drivers)
                mapping = mappings.get(drivers[0], "keys")
                played = Played(player, mapping, "play", "", self.when, turn_no, self.run)
                added += save_lane(self.name, self.env, lane, played)
        if added:
            self.added[turn_no] = self.added.get(turn_no, 0) + added
        return added

    def undo(self, turn_no: int) -> None:
        """The turn is played again: its episodes leave the dataset."""
        if self.added.pop(turn_no, 0):
            from gesture_gym.datasets import store

            store.remove(self.name, lambda m: m.get("run") == self.run and m.get("turn") == turn_no)

    def write(self, clip: str = "") -> int:
        """On quitting: say how many episodes this game kept (each was written as its turn ended)."""
        added = sum(self.added.values())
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
