"""Who won a match, in numbers: each owner's totals, rounds won, the winner and how it was decided.

The words on screen (headlines, margins) are gesture_gym.ui.text's; this module only decides.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from gesture_gym.game.scoring import Score

# how a match was decided: no rounds; one score alone; disturb (did the agent hold?); a draw; more
# rounds won; or one round's margin (or equal rounds and a better total)
DECIDED = ("nothing", "alone", "disturb", "draw", "rounds", "margin")


@dataclass
class Outcome:
    """The winner ('p1', 'agent', 'humans' under disturbance, None), the runner-up, and the numbers."""

    decided: str
    totals: dict[str, Score] = field(default_factory=dict)
    rounds_won: dict[str, int] = field(default_factory=dict)
    winner: str | None = None
    runner_up: str | None = None
    rounds_played: int = 0


def decide(results, round_winner, mode) -> Outcome:
    """The outcome of played `results` (TurnResults); `round_winner(r)` says who won round r, and
    the `mode` (gesture_gym.game.modes) decides from the totals and rounds won."""
    played = sorted({res.plan.round for res in results})
    per_owner: dict[str, list[Score]] = {}
    for res in results:
        for owner, s in res.scores.items():
            per_owner.setdefault(owner, []).append(s)
    totals = {owner: Score.total(scores) for owner, scores in per_owner.items()}
    if not totals:
        return Outcome("nothing")
    wins: dict[str, int] = {}
    for r in played:
        w = round_winner(r)
        if w is not None:
            wins[w] = wins.get(w, 0) + 1
    return mode.decide(totals, wins, len(played))


def race(totals: dict[str, Score], wins: dict[str, int], played: int) -> Outcome:
    """A race's outcome: more rounds won, then the better total, win; one score alone is reported."""
    base = {"totals": totals, "rounds_won": wins, "rounds_played": played}
    if len(totals) == 1:  # one player, or a match stopped before a second one played
        return Outcome("alone", totals=totals, rounds_played=played)
    ranked = sorted(totals.items(), key=lambda kv: (wins.get(kv[0], 0), kv[1].points), reverse=True)
    (first, s1), (second, s2) = ranked[0], ranked[1]
    if wins.get(first, 0) == wins.get(second, 0) and s1.points == s2.points:
        return Outcome("draw", **base)
    by_rounds = played > 1 and wins.get(first, 0) != wins.get(second, 0)
    return Outcome("rounds" if by_rounds else "margin", winner=first, runner_up=second, **base)
