"""What every game mode says: how a round's turns are planned, who wins, what the screens show.

The base rules are a race: each lane has one driver, the best points win a round, and more rounds
won (or the better total) win the match. Subclass `Mode` for a mode with rules of its own.
"""

from __future__ import annotations

from typing import Any

from gesture_gym.errors import UserError
from gesture_gym.game.outcome import Outcome, race
from gesture_gym.game.plans import AGENT, HUMANS, LanePlan


class Mode:
    """A game mode's rules; class attributes are its settings."""

    name = ""
    help = ""  # what it is, for --mode's help and the info line
    turn_line = ""  # the top bar's line for one player
    turn_line_two = ""  # ... and for two (empty: the same)
    needs_agent = True  # an agent plays (a policy is loaded)
    humans_play = True  # the humans drive a lane (watch: nobody does)
    ranks = True  # rounds have a winner by points
    board_group: tuple[str, ...] = ()  # the modes whose scores share a scoreboard (empty: this one)
    board_title = "best hands"
    board_owner: str | None = None  # whose score a human's board entry is (None: their own)
    board_lowest_first = False  # the board ranks the lowest figure first (disturb: the agent's)
    team_winner: str | None = None  # a winner that counts as every human's win (disturb: 'humans')
    draws_count = False  # a match with no winner is a draw on the board even without rounds won
    compares_agent = True  # the board notes the agent's figure this match
    after_training: str | None = None  # the mode a freshly trained agent is challenged in (None: this)
    from_files = False  # the agents are files raced side by side (league)
    shares = False  # Up / Down change the human's share of a blended action
    rated = True  # a played match updates the ratings (False: nobody to beat)
    rated_as_team = False  # the humans rated together against the agent (else each owner alone)
    matches_level = False  # the level predicted nearest an even chance is offered (turns, versus)
    fixed_tips: tuple[str, ...] = ()  # tips that replace the env's and the input's
    lane_order_humans_first = False  # turns: the lanes shown in turn order, the agent's last

    def __repr__(self) -> str:
        return f"{type(self).__name__}({self.name!r})"

    def check(self, players: int, agents: int) -> None:
        """Refuse a player or agent count the mode cannot play, in one line."""
        if players not in (1, 2):
            raise UserError(f"1 or 2 players can play, not {players}: use --players 1 or 2")

    def turns(self, people: tuple[str, ...], agents: int) -> list[tuple[LanePlan, ...]]:
        """A round's turns in order, each its lanes: here everyone at once, one lane each."""
        return [tuple(LanePlan((p,)) for p in (*people, AGENT))]

    def round_winner(self, scores: dict[str, Any], complete: bool, family: Any) -> str | None:
        """Who won a round from its competitors' scores (None: a tie or no contest)."""
        if not self.ranks or len(scores) < 2 or not complete:
            return None
        ranked = sorted(scores.items(), key=lambda kv: kv[1].points, reverse=True)
        if ranked[0][1].points == ranked[1][1].points:
            return None
        return ranked[0][0]

    def decide(self, totals: dict[str, Any], wins: dict[str, int], played: int) -> Outcome:
        """The match's outcome from each owner's totals and rounds won."""
        return race(totals, wins, played)

    def goal_line(self, family: Any) -> str:
        """The tip that says what to do on this env."""
        return family.goal

    def turn_text(self, first: str, players: int, names: dict[str, str]) -> str:
        """The top bar's line while `first` drives the turn."""
        return self.turn_line_two if players == 2 and self.turn_line_two else self.turn_line

    def lane_order(self, live: list[str], players: int) -> list[str]:
        """The owners shown, in order, given those of the turn being played."""
        return [*HUMANS[:players], AGENT] if self.lane_order_humans_first else live
