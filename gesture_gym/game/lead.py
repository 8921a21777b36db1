"""Who is ahead in the round being played, as a class reads it at a glance: a score that builds up from
0 over the round to the round's own figure, and the running margin between the lanes. Pure logic."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

TIE = 0.5  # a gap below this (in the figure's unit) reads "level"


def round_points(score: Any, total_steps: int) -> float:
    """A 0-100 score weighted by the share of the round played: 0 at the start, the round's score at its
    end, moving a little each step (not the score of the steps so far, which swings early on); a family
    without a 0-100 score: its points (the return, CartPole's longest balance), which only build up."""
    if score.normalised is not None:
        return float(score.normalised) * score.steps / max(1, total_steps)
    return float(score.points)


@dataclass(frozen=True)
class Lead:
    leader: str | None  # the owner ahead, None when level
    gap: float  # in the figure's unit
    unit: str  # "points", "s", ""


def lead(scores: Mapping[str, Any], total_steps: int) -> Lead:
    """The lane ahead now and by how much, from each lane's round points so far."""
    if len(scores) < 2:
        return Lead(None, 0.0, "")
    any_score = next(iter(scores.values()))
    unit = any_score.rules.lead_unit
    ranked = sorted(scores, key=lambda o: round_points(scores[o], total_steps), reverse=True)
    gap = round_points(scores[ranked[0]], total_steps) - round_points(scores[ranked[1]], total_steps)
    return Lead(None if gap < TIE else ranked[0], gap, unit)


def lead_text(d: Lead, name_of) -> str:
    """'AGENT ahead by 12 points', 'YOU ahead by 1.4 s', 'level'."""
    if d.leader is None:
        return "level pegging"
    gap = f"{d.gap:.0f} points" if d.unit == "points" else f"{d.gap:.1f} {d.unit}".rstrip()
    return f"{name_of(d.leader)} ahead by {gap}"
