"""The game's colours as plain RGB (Okabe-Ito, colour-blind safe): the window, the round pictures and
the lesson report read them from here, so a player is one colour everywhere. No pygame."""

from __future__ import annotations

HUMAN = (230, 159, 0)  # orange: player 1
PLAYER2 = (204, 121, 167)  # reddish purple: player 2
AGENT = (86, 180, 233)  # sky blue
GOOD = (0, 158, 115)  # bluish green
TEAM = GOOD  # assist mode: the hand and the agent on one lane
# a league's agents, after the hands' orange and purple: blue, sky blue, green, yellow, vermillion, grey
LEAGUE_COLOURS = ((0, 114, 178), (86, 180, 233), (0, 158, 115), (240, 228, 66), (213, 94, 0),
                  (190, 190, 200))
OWNER_COLOURS = {"p1": HUMAN, "p2": PLAYER2, "agent": AGENT, "team": TEAM,
                 **{f"agent:{i + 1}": c for i, c in enumerate(LEAGUE_COLOURS)}}
OTHER = (190, 190, 200)


def owner_colour(owner: str) -> tuple[int, int, int]:
    """The colour of a lane's owner ('p1', 'agent', 'agent:3', ...)."""
    return OWNER_COLOURS.get(owner, OTHER)


def hex_colour(rgb: tuple[int, int, int]) -> str:
    return "#{:02x}{:02x}{:02x}".format(*rgb)
