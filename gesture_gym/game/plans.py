"""The modes of a match and its plan: rounds, turns, and who drives each lane. Pure logic."""

from __future__ import annotations

from dataclasses import dataclass

from gesture_gym.errors import UserError
from gesture_gym.game.outcome import AGENT

MODES = ("solo", "watch", "turns", "versus", "disturb", "assist", "league")
MODE_HELP = {
    "solo": "you alone",
    "watch": "the agent alone",
    "turns": "you and the agent take turns from the same start",
    "versus": "you and the agent at once, same start",
    "disturb": "your torque is added to the agent's: knock it over",
    "assist": "your action and the agent's blended",
    "league": "up to six agents from files (and your hands) at once, same start",
}
HUMANS = ("p1", "p2")
LEAGUE_MAX = 6  # agents a league shows side by side


def league_agent(i: int) -> str:
    """The driver id of the league's agent i (from 1): 'agent:1'."""
    return f"{AGENT}:{i}"


def is_agent(player: str) -> bool:
    return player == AGENT or player.startswith(f"{AGENT}:")
ROUND_SEED_STRIDE = 100  # round r starts from seed + 100 (r - 1); its episodes use seed + j
UNLIMITED_SECONDS = 1e9  # a turn that runs as long as its clip (about 32 years)


@dataclass(frozen=True)
class LanePlan:
    """One env on screen: who drives it, and how their actions combine (single, add, blend)."""

    drivers: tuple[str, ...]
    combine: str = "single"

    @property
    def owner(self) -> str:
        """Whose score the lane is: its driver; the agent under disturbance; 'team' when blended."""
        if self.combine == "add":
            return AGENT
        if self.combine == "blend":
            return "team"
        return self.drivers[0]


@dataclass(frozen=True)
class TurnPlan:
    """One turn: round number and turn within it (from 1), the seed, and the lanes."""

    round: int
    turn: int
    seed: int
    lanes: tuple[LanePlan, ...]

    @property
    def players(self) -> tuple[str, ...]:
        return tuple(dict.fromkeys(p for lane in self.lanes for p in lane.drivers))

    @property
    def humans(self) -> tuple[str, ...]:
        return tuple(p for p in self.players if not is_agent(p))


def plan_turns(mode: str, rounds: int, seed: int = 0, players: int = 1, agents: int = 1) -> list[TurnPlan]:
    """The turns of a match, in order."""
    if mode not in MODES:
        raise UserError(f"unknown mode {mode!r}: choose one of {', '.join(MODES)}")
    if rounds < 1:
        raise UserError(f"a match needs at least one round, not {rounds}: use --rounds 1 or more")
    if players not in (1, 2) and not (mode == "league" and players == 0):
        raise UserError(f"1 or 2 players can play, not {players}: use --players 1 or 2")
    if mode == "league" and not 1 <= agents <= LEAGUE_MAX:
        raise UserError(f"a league in the window has 1 to {LEAGUE_MAX} agents, not {agents}: rank more "
                        "with `gesture-gym league DIR`")
    people = HUMANS[:players]
    out: list[TurnPlan] = []
    for r in range(1, rounds + 1):
        s = seed + ROUND_SEED_STRIDE * (r - 1)
        if mode == "solo":
            out.append(TurnPlan(r, 1, s, tuple(LanePlan((p,)) for p in people)))
        elif mode == "watch":
            out.append(TurnPlan(r, 1, s, (LanePlan((AGENT,)),)))
        elif mode == "turns":
            out.extend(TurnPlan(r, i + 1, s, (LanePlan((p,)),)) for i, p in enumerate((*people, AGENT)))
        elif mode == "versus":
            out.append(TurnPlan(r, 1, s, tuple(LanePlan((p,)) for p in (*people, AGENT))))
        elif mode == "league":
            racers = (*people, *(league_agent(i + 1) for i in range(agents)))
            out.append(TurnPlan(r, 1, s, tuple(LanePlan((p,)) for p in racers)))
        elif mode == "disturb":
            out.append(TurnPlan(r, 1, s, (LanePlan((AGENT, *people), "add"),)))
        else:  # assist
            out.append(TurnPlan(r, 1, s, (LanePlan((*people, AGENT), "blend"),)))
    return out


def needs_agent(mode: str) -> bool:
    return mode != "solo"
