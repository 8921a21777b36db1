"""Modes where hand and agent drive one lane: your push added to the agent's (disturb), or the two
blended (assist)."""

from __future__ import annotations

from gesture_gym.game.modes.base import Mode
from gesture_gym.game.outcome import Outcome
from gesture_gym.game.plans import AGENT, LanePlan


class Disturb(Mode):
    """The humans win a round by knocking the agent over; the agent by holding."""

    name = "disturb"
    help = "your torque is added to the agent's: knock it over"
    turn_line = "knock the agent over!"
    board_title = "disturbers (lowest agent return first)"
    board_owner = AGENT
    board_lowest_first = True
    team_winner = "humans"
    compares_agent = False
    rated_as_team = True

    def turns(self, people, agents):
        return [(LanePlan((AGENT, *people), "add"),)]

    def round_winner(self, scores, complete, family):
        agent = scores.get(AGENT)
        if agent is None:
            return None
        return AGENT if family.held(agent) else "humans"

    def decide(self, totals, wins, played):
        lost, held = wins.get("humans", 0), wins.get(AGENT, 0)
        return Outcome("disturb", totals=totals, rounds_won=wins, rounds_played=played,
                       winner="humans" if lost > held else AGENT)

    def goal_line(self, family):
        return family.disturb_tip


class Assist(Mode):
    """One blended lane: the team's score, no winner."""

    name = "assist"
    help = "your action and the agent's blended"
    turn_line = "you and the agent together"
    ranks = False
    board_title = "teams with the agent"
    board_owner = "team"
    rated = False
    shares = True

    def turns(self, people, agents):
        return [(LanePlan((*people, AGENT), "blend"),)]
