"""The game modes, by name: each says how a round's turns are planned, who wins, what is shown.

A new mode is a module here with a `Mode` subclass and one line in the registration below.
"""

from __future__ import annotations

from gesture_gym.errors import UserError
from gesture_gym.game.modes.alone import Solo, Watch
from gesture_gym.game.modes.base import Mode
from gesture_gym.game.modes.race import League, Turns, Versus
from gesture_gym.game.modes.together import Assist, Disturb
from gesture_gym.game.plans import HUMANS, ROUND_SEED_STRIDE, TurnPlan

__all__ = ["MODES", "Mode", "get", "help_text", "needs_agent", "plan_turns", "register"]

MODES: dict[str, Mode] = {}


def register(mode: Mode) -> Mode:
    """Add (or replace) a mode under its name; returns it."""
    MODES[mode.name] = mode
    return mode


def get(name: str) -> Mode:
    """The mode called `name`, or a UserError listing the choices."""
    if name not in MODES:
        raise UserError(f"unknown mode {name!r}: choose one of {', '.join(MODES)}")
    return MODES[name]


def help_text() -> str:
    """Every mode and what it is: 'solo: you alone; watch: ...'."""
    return "; ".join(f"{m.name}: {m.help}" for m in MODES.values())


def needs_agent(name: str) -> bool:
    return get(name).needs_agent


def plan_turns(mode: str, rounds: int, seed: int = 0, players: int = 1, agents: int = 1) -> list[TurnPlan]:
    """The turns of a match, in order; round r starts from seed + ROUND_SEED_STRIDE (r - 1)."""
    rules = get(mode)
    if rounds < 1:
        raise UserError(f"a match needs at least one round, not {rounds}: use --rounds 1 or more")
    rules.check(players, agents)
    people = HUMANS[:players]
    out: list[TurnPlan] = []
    for r in range(1, rounds + 1):
        s = seed + ROUND_SEED_STRIDE * (r - 1)
        out.extend(TurnPlan(r, i + 1, s, lanes) for i, lanes in enumerate(rules.turns(people, agents)))
    return out


for _mode in (Solo(), Watch(), Turns(), Versus(), Disturb(), Assist(), League()):
    register(_mode)
