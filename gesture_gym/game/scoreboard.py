"""The scoreboard kept across runs: SQLite in the per-user data folder, one transaction per entry.

WAL journaling with synchronous=FULL: an entry is either wholly in the file or not at all, even when
the process dies mid-write. A file that is not a scoreboard is moved aside, never overwritten.
"""

from __future__ import annotations

import os
import sqlite3
import sys
import tempfile
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import TypeVar

from gesture_gym.game import modes as game_modes
from gesture_gym.game.ratings import SCHEMA as RATINGS_SCHEMA
from gesture_gym.game.ratings import Competitor, RatedMatch, Rating, RatingTable
from gesture_gym.paths import data_dir

T = TypeVar("T")
FILE_NAME = "scoreboard.sqlite3"
SCHEMA = """
CREATE TABLE IF NOT EXISTS scores (
    id INTEGER PRIMARY KEY AUTOINCREMENT,
    created REAL NOT NULL,
    name TEXT NOT NULL,
    env TEXT NOT NULL,
    mode TEXT NOT NULL,
    rounds INTEGER NOT NULL,
    seed INTEGER NOT NULL,
    slowmo REAL NOT NULL,
    ret REAL NOT NULL,
    score REAL,
    upright_s REAL NOT NULL,
    result TEXT NOT NULL,
    level INTEGER
);
CREATE INDEX IF NOT EXISTS scores_env ON scores (env, ret DESC);
CREATE TABLE IF NOT EXISTS league (
    id INTEGER PRIMARY KEY AUTOINCREMENT,
    created REAL NOT NULL,
    league REAL NOT NULL,
    env TEXT NOT NULL,
    episodes INTEGER NOT NULL,
    seed INTEGER NOT NULL,
    rank INTEGER NOT NULL,
    name TEXT NOT NULL,
    agent TEXT NOT NULL,
    points REAL NOT NULL,
    wins INTEGER NOT NULL,
    mean REAL NOT NULL,
    std REAL NOT NULL
);
"""
LEAGUE_COLUMNS = ("league", "env", "episodes", "seed", "rank", "name", "agent", "points", "wins", "mean",
                  "std")
MAX_NAME = 24
_INSERT = (
    "INSERT INTO scores (created, name, env, mode, rounds, seed, slowmo, ret, score, upright_s, result,"
    " level) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)"
)


@dataclass(frozen=True)
class Entry:
    """One player's match, per round: the return, the score (Pendulum 0-100, CartPole the longest
    balance in s, else None), seconds upright or balanced."""

    name: str
    env: str
    mode: str
    rounds: int
    seed: int
    slowmo: float
    ret: float
    score: float | None
    upright_s: float
    result: str  # "won", "lost", "draw" or "-" (no contest)
    created: float = 0.0
    level: int | None = None  # the agent ladder's level played against (None: the shipped agent)

    @property
    def beaten(self) -> int | None:
        """The ladder level this match beat, if it beat one."""
        return self.level if self.result == "won" else None


def clean_name(name: str, default: str = "Player 1") -> str:
    """A typed name, trimmed to printable characters and MAX_NAME long; `default` when empty."""
    text = "".join(ch for ch in name if ch.isprintable()).strip()[:MAX_NAME]
    return text or default


def _row(e: Entry) -> tuple:
    return (e.created or time.time(), clean_name(e.name), e.env, e.mode, e.rounds, e.seed, e.slowmo,
            e.ret, e.score, e.upright_s, e.result, e.level)


class Scoreboard:
    """`Scoreboard()` opens (or creates) the file in data_dir(); `add(entry)`; `top(env)`.

    A board that cannot be used (a folder, locked, read-only) is left alone: the scores go to a
    fallback board whose path `note` names (also written to stderr); only a file that really is a
    damaged database is moved aside.
    """

    def __init__(self, path: str | Path | None = None, timeout: float = 5.0) -> None:
        self.path = Path(path) if path is not None else data_dir() / FILE_NAME
        self.note = ""  # set when a damaged file was moved aside or the board could not be used
        self.timeout = timeout
        self.fallback: Path | None = None  # where the scores go when `path` cannot take them
        try:
            self._db = self._open_board()
        except _Unusable as exc:
            self._db = self._use_fallback(str(exc))

    def _open_board(self) -> sqlite3.Connection:
        if self.path.exists() and not self.path.is_file():
            raise _Unusable("it is not a file")
        try:
            self.path.parent.mkdir(parents=True, exist_ok=True)
            return self._open(self.path)
        except sqlite3.OperationalError as exc:  # locked, read-only, cannot open: not damage
            raise _Unusable(str(exc)) from None
        except OSError as exc:
            raise _Unusable(exc.strerror or str(exc)) from None
        except sqlite3.DatabaseError:  # not a database, or corrupt: the one case to move aside
            pass
        aside = self.path.with_name(f"{self.path.name}.damaged-{int(time.time())}")
        try:
            self.path.replace(aside)
            for extra in ("-wal", "-shm"):
                Path(f"{self.path}{extra}").unlink(missing_ok=True)
            db = self._open(self.path)
        except (OSError, sqlite3.DatabaseError) as exc:
            raise _Unusable(f"it is damaged and could not be moved aside: {exc}") from None
        self._tell(f"the scoreboard file was damaged: moved to {aside}, started a new one")
        return db

    def _use_fallback(self, why: str) -> sqlite3.Connection:
        """A board of its own for this session's scores, in the data folder or else the temp folder."""
        stamp = time.strftime("%Y%m%d-%H%M%S")
        for folder in (data_dir(), Path(tempfile.gettempdir())):
            n = 1
            candidate = folder / f"scoreboard-unsaved-{stamp}-{os.getpid()}.sqlite3"
            while candidate.exists() or candidate == self.path:
                n += 1
                candidate = folder / f"scoreboard-unsaved-{stamp}-{os.getpid()}-{n}.sqlite3"
            try:
                folder.mkdir(parents=True, exist_ok=True)
                db = self._open(candidate)
            except (OSError, sqlite3.DatabaseError):
                continue
            self.fallback = candidate
            self._tell(f"scoreboard {self.path} cannot be used ({why}): this session's scores go "
                       f"to {candidate}")
            return db
        self._tell(f"scoreboard {self.path} cannot be used ({why}) and no folder takes a new one: "
                   "scores are kept until the game closes")
        return self._open(":memory:")

    def _tell(self, line: str) -> None:
        self.note = line
        sys.stderr.write(f"gesture-gym: {line}\n")

    def _open(self, path: Path | str) -> sqlite3.Connection:
        db = sqlite3.connect(path, timeout=self.timeout, isolation_level=None)
        try:
            db.execute("PRAGMA journal_mode=WAL")
            db.execute("PRAGMA synchronous=FULL")
            if db.execute("PRAGMA quick_check").fetchone()[0] != "ok":
                raise sqlite3.DatabaseError("quick_check failed")
            db.executescript(SCHEMA)
            db.executescript(RATINGS_SCHEMA)  # an existing board gains the ratings here
            columns = {row[1] for row in db.execute("PRAGMA table_info(scores)")}
            if "level" not in columns:  # a board from before the agent ladder
                db.execute("ALTER TABLE scores ADD COLUMN level INTEGER")
        except sqlite3.DatabaseError:
            db.close()
            raise
        return db

    def add(self, entry: Entry) -> int:
        """Store one entry in its own transaction; returns its id."""
        def write() -> int:
            with self._transaction():
                return int(self._db.execute(_INSERT, _row(entry)).lastrowid)
        return self._kept(write)

    def add_many(self, entries: list[Entry], rated: RatedMatch | None = None) -> list[Rating]:
        """Store several entries, and rate their match, in one transaction: all of it or none.
        Returns the new ratings ([] when not rated)."""
        def write() -> list[Rating]:
            with self._transaction():
                self._db.executemany(_INSERT, [_row(e) for e in entries])
                return RatingTable(self._db).record(rated) if rated is not None else []
        return self._kept(write)

    def _kept(self, write: Callable[[], T]) -> T:
        """`write()`; if the board refuses it (locked, read-only, full), on a fallback board."""
        try:
            return write()
        except sqlite3.OperationalError as exc:
            if self.fallback is not None:
                raise
            self._db.close()
            self._db = self._use_fallback(str(exc))
            return write()

    def _transaction(self):
        return _Transaction(self._db)

    def top(self, env: str, limit: int = 10, modes: tuple[str, ...] | None = None) -> list[Entry]:
        """The best entries for `env` (and `modes`) by score (else return) per round, best first;
        lowest first where every mode asks so (disturb: the agent's, the best disturbers first).
        Ties: earliest first."""
        modes = modes or tuple({m for (m,) in self._db.execute("SELECT DISTINCT mode FROM scores")})
        lowest = bool(modes) and all(getattr(game_modes.MODES.get(m), "board_lowest_first", False)
                                     for m in modes)
        order = "ASC" if lowest else "DESC"
        marks = ", ".join("?" * len(modes)) or "''"
        rows = self._db.execute(
            "SELECT name, env, mode, rounds, seed, slowmo, ret, score, upright_s, result, created, level"
            f" FROM scores WHERE env = ? AND mode IN ({marks}) ORDER BY COALESCE(score, ret) {order}, created"
            " LIMIT ?", (env, *modes, limit),
        ).fetchall()
        return [Entry(*row) for row in rows]

    def add_league(self, rows: list[dict], rated: RatedMatch | None = None) -> list[Rating]:
        """One league's standings (dicts with LEAGUE_COLUMNS; `league` is its start time), and its
        rating as one multi-player match, in one transaction."""
        marks = ", ".join("?" * (len(LEAGUE_COLUMNS) + 1))
        with self._transaction():
            self._db.executemany(
                f"INSERT INTO league (created, {', '.join(LEAGUE_COLUMNS)}) VALUES ({marks})",
                [(time.time(), *(r[c] for c in LEAGUE_COLUMNS)) for r in rows])
            return RatingTable(self._db).record(rated) if rated is not None else []

    def ratings(self, env: str | None = None, kind: str | None = None) -> list[Rating]:
        """The ratings (of `env`, of `kind`: 'player' or 'agent'), best first."""
        return RatingTable(self._db).table(env, kind)

    def rated_envs(self, since: float = 0.0, until: float = float("inf")) -> list[str]:
        """The envs with matches rated between `since` and `until` (times)."""
        return RatingTable(self._db).envs(since, until)

    def rating(self, env: str, who: Competitor) -> Rating:
        """`who`'s rating on `env` (a fresh one if they never played it)."""
        return RatingTable(self._db).get(env, who)

    def leagues(self, since: float = 0.0) -> list[list[dict]]:
        """The leagues run since `since` (a time), oldest first, each its standings by rank."""
        rows = self._db.execute(f"SELECT {', '.join(LEAGUE_COLUMNS)} FROM league WHERE league >= ? "
                                "ORDER BY league, rank, id", (since,)).fetchall()
        out: dict[float, list[dict]] = {}
        for row in rows:
            out.setdefault(row[0], []).append(dict(zip(LEAGUE_COLUMNS, row, strict=True)))
        return list(out.values())

    def since(self, since: float) -> list[Entry]:
        """The entries made since `since` (a time), oldest first."""
        rows = self._db.execute(
            "SELECT name, env, mode, rounds, seed, slowmo, ret, score, upright_s, result, created, level"
            " FROM scores WHERE created >= ? ORDER BY created, id", (since,)).fetchall()
        return [Entry(*row) for row in rows]

    def count(self) -> int:
        return int(self._db.execute("SELECT COUNT(*) FROM scores").fetchone()[0])

    def close(self) -> None:
        self._db.close()


class _Transaction:
    """BEGIN IMMEDIATE ... COMMIT, or ROLLBACK on error."""

    def __init__(self, db: sqlite3.Connection) -> None:
        self.db = db

    def __enter__(self) -> sqlite3.Connection:
        self.db.execute("BEGIN IMMEDIATE")
        return self.db

    def __exit__(self, exc_type, *rest) -> None:
        self.db.execute("ROLLBACK" if exc_type else "COMMIT")


class _Unusable(Exception):
    """The board's file cannot be used now (not a file, locked, read-only): never moved aside."""
