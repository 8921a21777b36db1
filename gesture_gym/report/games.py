"""A results JSON as the report shows it: its turns cut into the games played (Tab and L change the env
and the agent between turns, a finished match is followed by the next), each player by their typed
name, each env family with the results screen's columns. Pure: plain dicts in, plain rows out."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

from gesture_gym.errors import UserError
from gesture_gym.game import families

DEFAULT_NAMES = {"p1": "Player 1", "p2": "Player 2", "agent": "Agent", "team": "Team"}


def _total(d: dict[str, Any]) -> float | None:
    return None if d.get("return") is None else -float(d["return"])


# the results screen's column titles (each family's `figures.columns`) -> the figure in a lane's score dict
CELLS: dict[str, Callable[[dict[str, Any]], Any]] = {
    "Score": lambda d: d.get("score"), "Upright": lambda d: d.get("upright_s"),
    "Return": lambda d: d.get("return"), "Longest balance": lambda d: d.get("upright_s"),
    "Falls": lambda d: d.get("falls"), "Discomfort": lambda d: d.get("discomfort_kh"),
    "Energy": lambda d: d.get("energy_kwh"), "Cost": lambda d: d.get("cost"), "Total": _total,
}
UNITS = {"Upright": "s", "Longest balance": "s", "Discomfort": "K·h", "Energy": "kWh", "Score": "/ 100"}


def columns(env: str) -> tuple[str, ...]:
    """The figure columns of `env`'s family, as the results screen titles them."""
    try:
        return families.of_env(env).figures.columns
    except (UserError, KeyError):  # an env this version does not know: its return only
        return families.DEFAULT.figures.columns


@dataclass
class Lane:
    round: int
    turn: int
    owner: str
    name: str
    score: dict[str, Any]
    steps: list[dict[str, Any]]
    finished: bool


@dataclass
class Game:
    """Turns of one env, mode and agent in a row: one match, or the part of one before a change."""

    env: str
    mode: str
    agent: str | None
    lanes: list[Lane] = field(default_factory=list)
    headline: str = ""

    @property
    def rounds(self) -> int:
        return len({lane.round for lane in self.lanes})

    @property
    def columns(self) -> tuple[str, ...]:
        return columns(self.env)

    @property
    def title(self) -> str:
        against = f" against {self.agent}" if self.agent else ""
        return f"{self.mode} on {self.env}{against}: {self.headline}"

    def rows(self) -> list[list[Any]]:
        """round, player, then the family's figures: one row a lane of each turn."""
        return [[lane.round, lane.name, *(CELLS.get(c, lambda d: None)(lane.score) for c in self.columns)]
                for lane in self.lanes]


    def per_round(self) -> list[list[Any]]:
        """Each player's figures per round over the finished rounds (their mean), as the results screen
        and the scoreboard give them: 'per round', player, then the family's figures."""
        out = []
        for owner in dict.fromkeys(lane.owner for lane in self.lanes):
            mine = [lane for lane in self.lanes if lane.owner == owner and lane.finished]
            if len(mine) < 2:
                continue
            cells = []
            for c in self.columns:
                values = [v for lane in mine if (v := CELLS.get(c, lambda d: None)(lane.score)) is not None]
                cells.append(sum(values) / len(values) if len(values) == len(mine) else None)
            out.append(["per round", mine[0].name, *cells])
        return out


def names_of(data: dict[str, Any], context: dict[str, Any] | None = None) -> dict[str, str]:
    """Owner -> the name a class knows: typed names, league agents' names, else 'Player 1', 'Agent'."""
    names = dict(DEFAULT_NAMES)
    names.update({a["lane"]: a["name"] for a in data.get("league") or [] if a.get("lane")})
    names.update((context or {}).get("names") or {})
    return names


def games(data: dict[str, Any]) -> list[Game]:
    """The games in a results JSON (with the lesson context the window keeps beside it, if any)."""
    lesson = data.get("lesson") or {}
    contexts = lesson.get("turns") or []
    agent = (data.get("agent") or {}).get("name")
    if data.get("league"):
        agent = f"{len(data['league'])} agents"
    out: list[Game] = []
    last_round = 0
    for i, turn in enumerate(data.get("turns", [])):
        ctx = contexts[i] if i < len(contexts) else {}
        env, mode = ctx.get("env", data.get("env", "?")), ctx.get("mode", data.get("mode", "?"))
        who = agent if data.get("league") else ctx.get("agent", agent)
        r = int(turn.get("round", 1))
        fresh = not out or (out[-1].env, out[-1].mode, out[-1].agent) != (env, mode, who) or (
            r < last_round or (r == last_round and turn.get("turn", 1) == 1 and r == 1))
        if fresh:
            out.append(Game(env, mode, who))
        last_round = r
        names = names_of(data, ctx)
        for lane in turn.get("lanes", []):
            owner = str(lane.get("owner", "?"))
            out[-1].lanes.append(Lane(r, int(turn.get("turn", 1)), owner, names.get(owner, owner),
                                      lane.get("score") or {}, lane.get("steps") or [],
                                      bool(turn.get("finished", True))))
    headline = (data.get("outcome") or {}).get("headline", "")
    for g in out:
        g.headline = f"{g.rounds} round{'s' if g.rounds != 1 else ''} played"
    if out:  # the results' outcome is the last match's, and so are the names as typed at its end
        last = out[-1]
        final = names_of(data, lesson)
        for lane in last.lanes:
            lane.name = final.get(lane.owner, lane.name)
        unfinished = not all(lane.finished for lane in last.lanes)
        if headline and "No rounds played" not in headline:  # ('Cut short after 0 of 3 rounds: ...')
            last.headline = headline
        elif unfinished:
            last.headline = f"stopped in round {last.lanes[-1].round}"
    return out
