"""One rating for hands and agents, per env: openskill's Weng-Lin Plackett-Luce model.

Every competitor (a player by typed name, an agent by its file's content hash) has a rating per env,
(mu, sigma) on openskill's scale. A match is teams in finishing order; the table and the log of rated
matches live in the scoreboard's SQLite file, updated in the transaction that stores the match.
"""

from __future__ import annotations

import functools
import hashlib
import json
import os
import sqlite3
import time
from collections.abc import Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path

from openskill.models import PlackettLuce

from gesture_gym.errors import UserError

MODEL = PlackettLuce()
SCHEMA = """
CREATE TABLE IF NOT EXISTS ratings (
    env TEXT NOT NULL,
    id TEXT NOT NULL,
    label TEXT NOT NULL,
    kind TEXT NOT NULL,
    mu REAL NOT NULL,
    sigma REAL NOT NULL,
    matches INTEGER NOT NULL,
    updated REAL NOT NULL,
    PRIMARY KEY (env, id)
);
CREATE TABLE IF NOT EXISTS rated_matches (
    id INTEGER PRIMARY KEY AUTOINCREMENT,
    created REAL NOT NULL,
    env TEXT NOT NULL,
    mode TEXT NOT NULL,
    teams TEXT NOT NULL,
    ranks TEXT NOT NULL
);
"""
HASH_CHARS = 16


@dataclass(frozen=True)
class Competitor:
    """Who plays: a stable id ('player:Ann', 'agent:<sha256 prefix>'), what the screen calls them,
    and their kind ('player' or 'agent')."""

    id: str
    label: str
    kind: str
    prior: tuple[float, float] | None = field(default=None, compare=False)  # (mu, sigma) before any match

    def fresh(self, env: str) -> Rating:
        """The rating it starts from on `env`: its prior, else openskill's newcomer's."""
        if self.prior is None:
            return Rating(env, self.id, self.label, self.kind)
        return Rating(env, self.id, self.label, self.kind, float(self.prior[0]), float(self.prior[1]))


@dataclass(frozen=True)
class Rating:
    """A competitor's rating on one env: openskill's mu and sigma, and how many matches made it."""

    env: str
    id: str
    label: str
    kind: str
    mu: float = MODEL.mu
    sigma: float = MODEL.sigma
    matches: int = 0
    updated: float = field(default=0.0, compare=False)  # when, not what: ratings equal without it

    @property
    def ordinal(self) -> float:
        """The shown rating: mu - 3 sigma (low until the matches make the rating sure)."""
        return self.mu - 3.0 * self.sigma

    def of_model(self):
        return MODEL.create_rating([self.mu, self.sigma], name=self.id)


@dataclass(frozen=True)
class RatedMatch:
    """One match to rate: teams of competitors and each team's place (0 first; equal places tie)."""

    env: str
    mode: str
    teams: tuple[tuple[Competitor, ...], ...]
    ranks: tuple[int, ...]

    def __post_init__(self) -> None:
        if len(self.teams) != len(self.ranks):
            raise ValueError("one rank per team")

    @property
    def rateable(self) -> bool:
        """At least two teams, nobody in two places at once (a name typed for both players)."""
        ids = [c.id for team in self.teams for c in team]
        return len(self.teams) >= 2 and all(self.teams) and len(ids) == len(set(ids))


def each_alone(env: str, mode: str, places: Sequence[tuple[Competitor, int]]) -> RatedMatch:
    """A match of single competitors at their places; one seen twice (the same file twice) counts once."""
    seen: dict[str, tuple[Competitor, int]] = {}
    for c, rank in places:
        seen.setdefault(c.id, (c, rank))
    return RatedMatch(env, mode, tuple((c,) for c, _ in seen.values()), tuple(r for _, r in seen.values()))


def player(name: str) -> Competitor:
    """A player by the typed name (already cleaned by the scoreboard's rules)."""
    return Competitor(f"player:{name}", name, "player")


def file_hash(path: str | Path) -> str:
    """The content hash that names an agent file (the same file anywhere, a retrained one anew)."""
    st = os.stat(path)
    return _hash(str(Path(path).resolve()), st.st_mtime_ns, st.st_size)


@functools.lru_cache(maxsize=256)
def _hash(path: str, mtime_ns: int, size: int) -> str:
    digest = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()[:HASH_CHARS]


def agent(path: str | Path, label: str) -> Competitor:
    """An agent from a file (ours, SB3, CleanRL): its id is the file's content hash."""
    return Competitor(f"agent:{file_hash(path)}", label, "agent")


def delayed(c: Competitor, ms: float) -> Competitor:
    """The same agent seeing `ms` late: another competitor (0 ms: itself)."""
    if ms <= 0:
        return c
    return Competitor(f"{c.id}@{ms:.0f}ms", f"{c.label} ({ms:.0f} ms late)", c.kind, c.prior)


def ranks_by(values: Sequence[float | tuple]) -> tuple[int, ...]:
    """Places from values where higher is better: equal values share a place (0 first)."""
    order = sorted(range(len(values)), key=lambda i: values[i], reverse=True)
    ranks = [0] * len(values)
    for pos, i in enumerate(order):
        ranks[i] = ranks[order[pos - 1]] if pos and values[i] == values[order[pos - 1]] else pos
    return tuple(ranks)


def updated(match: RatedMatch, before: dict[str, Rating], now: float) -> list[Rating]:
    """Every competitor's rating after `match`, from `before` (missing ones start fresh)."""
    start = [[before.get(c.id) or c.fresh(match.env) for c in team]
             for team in match.teams]
    after = MODEL.rate([[r.of_model() for r in team] for team in start], ranks=list(match.ranks))
    return [Rating(match.env, r.id, c.label, c.kind, float(m.mu), float(m.sigma), r.matches + 1, now)
            for team, new, members in zip(start, after, match.teams, strict=True)
            for r, m, c in zip(team, new, members, strict=True)]


def win_chance(a: Rating, b: Rating) -> float:
    """The model's chance that `a` finishes ahead of `b` in a match of the two."""
    return float(MODEL.predict_win([[a.of_model()], [b.of_model()]])[0])


def nearest_even(me: Rating, others: Sequence[Rating]) -> tuple[Rating, float] | None:
    """The opponent whose chance of beating `me` is nearest 50 %, and that chance (None: no others)."""
    best = None
    for o in others:
        chance = win_chance(o, me)
        if best is None or abs(chance - 0.5) < abs(best[1] - 0.5):
            best = (o, chance)
    return best


_COLUMNS = "env, id, label, kind, mu, sigma, matches, updated"


class RatingTable:
    """The ratings in an open scoreboard connection; `record` runs inside the caller's transaction."""

    def __init__(self, db: sqlite3.Connection) -> None:
        self.db = db

    def get(self, env: str, c: Competitor) -> Rating:
        row = self.db.execute(f"SELECT {_COLUMNS} FROM ratings WHERE env = ? AND id = ?",
                              (env, c.id)).fetchone()
        return Rating(*row) if row else c.fresh(env)

    def record(self, match: RatedMatch, now: float | None = None) -> list[Rating]:
        """Rate `match` and log it; [] when it cannot be rated (see RatedMatch.rateable)."""
        if not match.rateable:
            return []
        now = time.time() if now is None else now
        people = [c for team in match.teams for c in team]
        before = {c.id: self.get(match.env, c) for c in people}
        after = updated(match, before, now)
        self.db.executemany(
            f"INSERT OR REPLACE INTO ratings ({_COLUMNS}) VALUES (?, ?, ?, ?, ?, ?, ?, ?)",
            [(r.env, r.id, r.label, r.kind, r.mu, r.sigma, r.matches, r.updated) for r in after])
        teams = [[[c.id, c.label, c.kind, c.prior] for c in team] for team in match.teams]
        self.db.execute("INSERT INTO rated_matches (created, env, mode, teams, ranks) VALUES (?, ?, ?, ?, ?)",
                        (now, match.env, match.mode, json.dumps(teams), json.dumps(list(match.ranks))))
        return after

    def table(self, env: str | None = None, kind: str | None = None) -> list[Rating]:
        """The ratings (of `env`, of `kind`), best shown rating first."""
        rows = self.db.execute(
            f"SELECT {_COLUMNS} FROM ratings WHERE (? IS NULL OR env = ?) AND (? IS NULL OR kind = ?)",
            (env, env, kind, kind)).fetchall()
        return sorted((Rating(*r) for r in rows), key=lambda r: (r.env, -r.ordinal, r.label))

    def envs(self, since: float = 0.0, until: float = float("inf")) -> list[str]:
        """The envs with matches rated between `since` and `until` (times), by name."""
        rows = self.db.execute("SELECT DISTINCT env FROM rated_matches WHERE created >= ? AND created < ?"
                               " ORDER BY env", (since, until)).fetchall()
        return [env for (env,) in rows]

    def matches(self, env: str | None = None) -> list[RatedMatch]:
        """The rated matches (of `env`), oldest first: the ratings are these replayed."""
        rows = self.db.execute("SELECT env, mode, teams, ranks FROM rated_matches WHERE (? IS NULL OR env = ?)"
                               " ORDER BY id", (env, env)).fetchall()
        return [RatedMatch(e, m, tuple(tuple(_competitor(*c) for c in team) for team in json.loads(t)),
                           tuple(json.loads(r))) for e, m, t, r in rows]


def _competitor(cid: str, label: str, kind: str, prior: list[float] | None = None) -> Competitor:
    return Competitor(cid, label, kind, tuple(prior) if prior else None)


def with_prior(c: Competitor, priors: dict[str, tuple[float, float]]) -> Competitor:
    """`c` starting from its prior in `priors` (by id), if it has one there."""
    prior = priors.get(c.id)
    return replace(c, prior=prior) if prior is not None else c


def read_priors(path: Path) -> dict[str, tuple[float, float]]:
    """The starting ratings in a priors file (bench/ratings.py --prior) by id; {} when absent or bad."""
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
        return {str(r["id"]): (float(r["mu"]), float(r["sigma"])) for r in data["ratings"]
                if float(r["sigma"]) > 0}
    except (OSError, ValueError, KeyError, TypeError):
        return {}


def replayed(matches: Sequence[RatedMatch]) -> dict[tuple[str, str], Rating]:
    """The ratings that rating `matches` in order from nothing gives, by (env, id)."""
    out: dict[tuple[str, str], Rating] = {}
    for m in matches:
        if not m.rateable:
            continue
        before = {c.id: out[(m.env, c.id)] for team in m.teams for c in team if (m.env, c.id) in out}
        for r in updated(m, before, 0.0):
            out[(m.env, r.id)] = r
    return out


def read_table(path: str | Path, env: str | None = None) -> list[Rating]:
    """The ratings in the scoreboard file at `path`, read only (UserError if it is not one)."""
    path = Path(path)
    if not path.is_file():
        raise UserError(f"no scoreboard at {path}: play a match first, or give --scoreboard FILE")
    try:
        db = sqlite3.connect(f"{path.resolve().as_uri()}?mode=ro", uri=True)
        try:
            have = {n for (n,) in db.execute("SELECT name FROM sqlite_master WHERE type = 'table'")}
            return RatingTable(db).table(env) if "ratings" in have else []
        finally:
            db.close()
    except sqlite3.DatabaseError as exc:
        raise UserError(f"{path} is not a readable scoreboard ({exc}): give the scoreboard.sqlite3 "
                        "the game writes") from None
