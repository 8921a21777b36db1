"""A match's plan: rounds, turns, and who drives each lane (the modes, gesture_gym.game.modes, make it)."""

from __future__ import annotations

from dataclasses import dataclass

AGENT = "agent"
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
