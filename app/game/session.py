"""A player's session: hand frames drive an arena through a step clock, sample and hold.

Step k at time k * dt takes the decision made on the newest hand frame at or before that time. Live,
the clock is the wall clock; in replay it is the video's. Same code, so a replay reproduces a class.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from app.game.arena import Arena
from app.game.clock import StepClock
from app.game.controllers import Decision, HandController, action_as_list


@dataclass(frozen=True)
class StepRecord:
    t: float
    hand: bool
    action: list[float]
    reward: float
    state: str
    episode: int

    def as_dict(self) -> dict:
        return {"t": self.t, "hand": self.hand, "action": self.action, "reward": self.reward,
                "state": self.state, "episode": self.episode}


class HandSession:
    """One arena driven by one hand controller (or any other decision); records every step."""

    def __init__(self, arena: Arena, controller: HandController, t0: float = 0.0) -> None:
        self.arena = arena
        self.controller = controller
        self.clock = StepClock(arena.dt, t0)
        self.records: list[StepRecord] = []
        self.decision = Decision(_centre(arena.env.action_space), 0.0, "lost", False)

    def observe(self, t: float, landmarks: np.ndarray | None) -> Decision:
        """A new hand frame at time t: steps before t keep the old decision, then the new one holds."""
        self.advance(t, inclusive=False)
        self.decision = self.controller.decide(t, landmarks)
        self.advance(t, inclusive=True)
        return self.decision

    def use(self, decision: Decision) -> None:
        """Drive with another decision from now on (keyboard or mouse when the hand is lost)."""
        self.decision = decision

    def advance(self, t: float, inclusive: bool = True) -> int:
        """Take every step due by time t with the current decision; returns how many were taken."""
        n = self.clock.due(t, inclusive)
        d = self.decision
        for _ in range(n):
            t_k = round(self.clock.step_time() - self.clock.t0, 6)
            episode = len(self.arena.episodes) - 1
            reward, _ = self.arena.step(d.action)
            self.clock.advance()
            self.records.append(
                StepRecord(t_k, d.hand, action_as_list(d.action), round(reward, 6), d.state, episode)
            )
        return n


def _centre(space) -> np.ndarray | int:
    if hasattr(space, "low"):
        return ((space.low + space.high) / 2).astype(space.dtype)
    return 0
