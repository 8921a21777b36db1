"""A class round on the desktop game's own scoreboard: the same entries and the same rated match a
versus round played in the window leaves (gesture_gym.play.report / play.rated), so the ratings and
`gesture-gym report` read class rounds as they read the window's."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from gesture_gym.envs import EnvSpec
from gesture_gym.game.ladder import Level
from gesture_gym.game.match import Match, MatchConfig
from gesture_gym.game.opponents import Opponent
from gesture_gym.game.ratings import Rating, player
from gesture_gym.game.scoreboard import Scoreboard, clean_name


@dataclass
class LaneMatch:
    """One student's finished round as the game's match-saving code reads a session."""

    match: Match
    config: MatchConfig
    spec: EnvSpec
    opponent: Opponent
    level: Level | None = None
    league: dict[str, Any] = field(default_factory=dict)  # a class lane races one agent, no league


def keep(board: Scoreboard, lane: LaneMatch, name: str) -> Rating | None:
    """Store the lane's round and rate it, in one transaction; returns `name`'s rating after it."""
    from gesture_gym.play.rated import rated_match
    from gesture_gym.play.report import entries

    rows = entries(lane)  # type: ignore[arg-type]  # LaneMatch has what entries reads of a Session
    ratings = board.add_many(rows, rated_match(lane)) if rows else []
    me = player(clean_name(name)).id
    return next((r for r in ratings if r.id == me), None)
