"""Plain events the session emits (for sounds or other presenters): what happened, when, to whom."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

COUNTDOWN_TICK = "countdown_tick"  # data: seconds left (3, 2, 1)
TURN_STARTED = "turn_started"  # data: round, turn
PLAY_STARTED = "play_started"  # the countdown is over (or there is none): the turn's clock runs
FELL = "fell"  # an episode of a lane ended by failing; data: owner
SWUNG_UP = "swung_up"  # a lane's pendulum came upright; data: owner
DROPPED = "dropped"  # a lane's pendulum left the top; data: owner
TURN_OVER = "turn_over"  # data: round, turn
ROUND_WON = "round_won"  # a human won the round; data: round, winner
ROUND_LOST = "round_lost"  # the agent won the round (or it held under disturbance); data: round, winner
ROUND_DRAWN = "round_drawn"  # data: round
MATCH_OVER = "match_over"  # data: winner (None: no winner)


@dataclass(frozen=True)
class Event:
    kind: str
    t: float
    data: dict[str, Any] = field(default_factory=dict)
