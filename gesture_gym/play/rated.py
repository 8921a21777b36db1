"""The ratings' side of a played match: who played, in what order they finished, and the ladder
level matched to a player next (the one whose predicted chance of beating them is nearest 50 %)."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

from gesture_gym.errors import UserError
from gesture_gym.game.ladder import Level, ladder_priors, load_ladder
from gesture_gym.game.plans import AGENT, HUMANS
from gesture_gym.game.ratings import (
    Competitor,
    RatedMatch,
    Rating,
    agent,
    delayed,
    each_alone,
    nearest_even,
    player,
    ranks_by,
    updated,
    with_prior,
)
from gesture_gym.game.scoreboard import clean_name

HANDICAPS_MS = (0, 100, 200, 300)  # how late a ladder level may be offered seeing, to match a player


@dataclass(frozen=True)
class Matched:
    """The level to play next and the predicted chance that it beats the player."""

    level: int | None  # None: `policy`, a shipped agent trained under `delay_ms` of delay
    chance: float
    player: str
    delay_ms: float = 0.0  # the handicap: the level sees this late
    policy: str | None = None

    @property
    def line(self) -> str:
        late = f" seeing {self.delay_ms:.0f} ms late" if self.delay_ms else ""
        who = f"agent level {self.level}{late}" if self.level is not None else \
            f"the agent {Path(self.policy or '').stem} (trained to see {self.delay_ms:.0f} ms late)"
        return f"next: {who}, predicted to beat {self.player} {100 * self.chance:.0f} % of the time (L)"


def competitor(s: Any, owner: str) -> Competitor | None:
    """The rated identity of a lane's owner: a human by typed name, an agent by its file."""
    if owner in HUMANS:
        return player(clean_name(s.match.names[owner]))
    agent_of = s.league.get(owner) if owner != AGENT else s.opponent
    return getattr(agent_of, "who", None)


def rated_match(s: Any) -> RatedMatch | None:
    """This match as teams in finishing order (None: nothing to rate)."""
    mode = s.config.mode
    if not s.config.game_mode.rated or not s.match.results:
        return None
    out = s.match.outcome()
    if s.config.game_mode.rated_as_team:  # the humans together against the agent
        humans = tuple(c for h in dict.fromkeys(p for r in s.match.results for p in r.plan.humans)
                       if (c := competitor(s, h)) is not None)
        them = competitor(s, AGENT)
        if not humans or them is None:
            return None
        return RatedMatch(s.spec.name, mode, (humans, (them,)), (0, 1) if out.winner == "humans" else (1, 0))
    if out.decided in ("nothing", "alone"):
        return None
    owners = [o for o in out.totals if competitor(s, o) is not None]
    if len(owners) < 2:
        return None
    ranks = ranks_by([(out.rounds_won.get(o, 0), out.totals[o].points) for o in owners])
    return each_alone(s.spec.name, mode, [(competitor(s, o), r) for o, r in zip(owners, ranks, strict=True)])


def ratings_now(s: Any, who: list[Competitor]) -> dict[str, Rating]:
    """The ratings of `who` on this env, this match counted even before it is saved."""
    board = s.scoreboard
    now = {c.id: board.rating(s.spec.name, c) for c in who}
    match = rated_match(s)
    if not s.results_saved and match is not None and match.rateable:
        before = {c.id: board.rating(s.spec.name, c) for team in match.teams for c in team}
        now.update({r.id: r for r in updated(match, before, 0.0) if r.id in now})
    return now


def level_competitors(s: Any) -> list[tuple[Level | Path, float, Competitor]]:
    """Each ladder level of this env as it could play here: at once, and handicapped to see each of
    HANDICAPS_MS (and the delay asked for now) late; and each shipped agent trained under a delay
    (its file), at that delay; with its prior where the bench measured one."""
    from gesture_gym.game.contest import delay_pool, seen_late_ms

    try:
        levels = load_ladder(s.spec.name)
    except UserError:
        return []
    priors = ladder_priors(s.spec.name)
    delays = sorted({seen_late_ms(s.spec.name, ms) for ms in (*HANDICAPS_MS, s.opts.agent_delay_ms)})
    out: list[tuple[Level | Path, float, Competitor]] = []
    for lv in levels:
        if not lv.policy.is_file():
            continue
        c = agent(lv.policy, f"level {lv.level} ({s.spec.name})")
        out += [(lv, ms, with_prior(delayed(c, ms), priors)) for ms in delays]
    for steps, path, _ in delay_pool(s.spec.name):  # as contest.fair_opponent names them
        ms = steps * envs_dt(s.spec.name) * 1000
        out.append((path, ms, with_prior(delayed(agent(path, f"fair {path.name}"), ms), priors)))
    return out


def envs_dt(env_name: str) -> float:
    """The env's step in seconds."""
    from gesture_gym import envs

    return envs.spaces(env_name).dt


def matched_level(s: Any) -> Matched | None:
    """The level whose predicted chance of beating player 1 is nearest 50 % (None: no ladder, no board);
    worked out once per state of the match (the screens ask every frame)."""
    state = (id(s.match), len(s.match.results), s.results_saved, tuple(s.match.names.items()), s.spec.name)
    cached = getattr(s, "_matched", None)
    if cached is None or cached[0] != state:
        cached = s._matched = (state, _matched_level(s))
    return cached[1]


def _matched_level(s: Any) -> Matched | None:
    if s.scoreboard is None or not s.config.game_mode.matches_level or not s.humans:
        return None
    levels = level_competitors(s)
    if not levels:
        return None
    me = competitor(s, HUMANS[0])
    now = ratings_now(s, [me, *(c for *_, c in levels)])
    # a level never played here and never measured by the bench says nothing yet
    known = [now[c.id] for *_, c in levels if now[c.id].matches or c.prior is not None]
    if len(known) < 2:
        return None  # the ladder's own rule (beat it to climb) until two levels are rated here
    best = nearest_even(now[me.id], known)
    if best is None:
        return None
    rating, chance = best
    who, ms = next((lv, ms) for lv, ms, c in levels if c.id == rating.id)
    if isinstance(who, Path):
        return Matched(None, chance, me.label, ms, str(who))
    return Matched(who.level, chance, me.label, ms)


def rating_lines(s: Any, limit: int = 5) -> list[str]:
    """The scoreboard screen's ratings: this env's best, and what this match did to its players'."""
    if s.scoreboard is None:
        return []
    best = s.scoreboard.ratings(s.spec.name)[:limit]
    if not best:
        return []
    lines = ["ratings (mu - 3 sigma):  " + "   ".join(f"{i + 1}. {r.label} {r.ordinal:.1f}"
                                                     for i, r in enumerate(best))]
    if s.ratings_after:
        lines.append("this match:  " + "   ".join(f"{r.label} {r.ordinal:.1f} ({r.matches} rated)"
                                                  for r in s.ratings_after))
    return lines
