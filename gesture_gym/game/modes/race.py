"""Races from the same start: in turns, at once (versus), or agents from files (league)."""

from __future__ import annotations

from gesture_gym.errors import UserError
from gesture_gym.game.modes.base import Mode
from gesture_gym.game.plans import AGENT, LEAGUE_MAX, LanePlan, league_agent


class Turns(Mode):
    name = "turns"
    help = "you and the agent take turns from the same start"
    board_group = ("solo", "turns", "versus")
    draws_count = True
    matches_level = True
    lane_order_humans_first = True

    def turns(self, people, agents):
        return [(LanePlan((p,)),) for p in (*people, AGENT)]

    def turn_text(self, first, players, names):
        if first == AGENT:
            return "AGENT'S TURN"
        return "YOUR TURN" if players == 1 else f"{names[first].upper()}'S TURN"


class Versus(Mode):
    name = "versus"
    help = "you and the agent at once, same start"
    turn_line = "everyone at once, same start"
    board_group = ("solo", "turns", "versus")
    draws_count = True
    matches_level = True


class League(Mode):
    name = "league"
    help = "up to six agents from files (and your hands) at once, same start"
    turn_line = "everyone races from the same start"
    from_files = True

    def check(self, players, agents):
        if players != 0:
            super().check(players, agents)
        if not 1 <= agents <= LEAGUE_MAX:
            raise UserError(f"a league in the window has 1 to {LEAGUE_MAX} agents, not {agents}: rank more "
                            "with `gesture-gym league DIR`")

    def turns(self, people, agents):
        racers = (*people, *(league_agent(i + 1) for i in range(agents)))
        return [tuple(LanePlan((p,)) for p in racers)]
