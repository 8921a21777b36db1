"""What a lesson report shows, gathered from what the day left: the scoreboard, the day's session
folder (leagues, matches), results JSON files with their round pictures, agents trained in class."""

from __future__ import annotations

import csv
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from gesture_gym import schema
from gesture_gym.errors import UserError
from gesture_gym.game import journal
from gesture_gym.game.ratings import Rating
from gesture_gym.game.scoreboard import Entry, Scoreboard


@dataclass
class TrainedAgent:
    name: str
    env: str
    created: str
    episodes: int
    seconds: float
    evaluation: float | None
    returns: list[float]  # the learning curve, one return an episode
    moving_avg: list[float]
    picture: Path | None  # NAME-curve.png where train wrote one


@dataclass
class Match:
    """A results JSON of `play --results` or `replay` (or a match the session recorded)."""

    path: Path
    data: dict[str, Any]
    pictures: list[Path] = field(default_factory=list)  # round pictures saved beside it


@dataclass
class Lesson:
    day: str
    board: list[Entry]  # the scoreboard's entries of the day, oldest first
    top: dict[str, list[Entry]]  # per env played today: the scoreboard's best
    leagues: list[dict[str, Any]]
    matches: list[Match]
    agents: list[TrainedAgent]
    created: float = field(default_factory=time.time)
    ratings: list[Rating] = field(default_factory=list)  # of the envs rated that day, as they stand now
    skipped: list[tuple[Path, str]] = field(default_factory=list)  # damaged files left out, and why

    @property
    def empty(self) -> bool:
        return not (self.board or self.leagues or self.matches or self.agents or self.ratings)


def _floats(rows: list[dict[str, str]], key: str) -> list[float]:
    out = []
    for r in rows:
        try:
            out.append(float(r[key]))
        except (KeyError, TypeError, ValueError):
            continue
    return out


def trained_agent(manifest_file: Path) -> TrainedAgent | None:
    """An agent `gesture-gym train` wrote (NAME.json with NAME-log.csv beside it), or None."""
    try:
        m = schema.load(manifest_file, schema.ANY_OBJECT, schema.MANIFEST_LIMIT)
        if m.get("format") != "gesture-gym-policy" or schema.check(m, schema.KEPT) is not None:
            return None
        stem = manifest_file.with_suffix("")
        log = manifest_file.with_name(f"{stem.name}-log.csv")
        rows = list(csv.DictReader(log.open(encoding="utf-8"))) if log.is_file() else []
        training = m.get("training") or {}
        ev = (m.get("evaluation") or {}).get("mean")
        picture = manifest_file.with_name(f"{stem.name}-curve.png")
        # `train` writes NAME-log.csv; an agent kept from the game (T) has its curve in the manifest
        returns = _floats(rows, "return") or [float(r) for r in m.get("curve") or []]
        return TrainedAgent(stem.name, str(m["env"]["name"]), str(m.get("created", "")),
                            int(training.get("episodes", len(returns))),
                            float(training.get("wall_seconds", 0.0)),
                            None if ev is None else float(ev), returns,
                            _floats(rows, "moving_avg"), picture if picture.is_file() else None)
    except (OSError, ValueError, KeyError, TypeError, AttributeError):
        return None


def _agents(day: str, folders: list[Path]) -> list[TrainedAgent]:
    """Agents created on `day` in `folders` (and their subfolders one deep), oldest first."""
    seen, out = set(), []
    for folder in folders:
        files = [*folder.glob("*.json"), *folder.glob("*/*.json")] if folder.is_dir() else []
        for f in files:
            agent = trained_agent(f)
            if agent is not None and agent.created.startswith(day) and f.resolve() not in seen:
                seen.add(f.resolve())
                out.append(agent)
    return sorted(out, key=lambda a: (a.created, a.name))


def match(path: Path, skipped: list[tuple[Path, str]] | None = None) -> Match | None:
    """A results JSON (or a session's match record) checked against its schema; a damaged one goes to
    `skipped` with its reason (None: refused in one line, as a file the user named)."""
    try:
        data = schema.load(path, schema.RESULTS)
    except (OSError, ValueError) as exc:
        why = exc.strerror if isinstance(exc, OSError) and exc.strerror else str(exc)
        if skipped is None:
            raise UserError(f"--results {path} is not a results JSON of play ({why}): give a file "
                            "written by `gesture-gym play --results`") from None
        skipped.append((path, why))
        return None
    return Match(path, data, _pictures(path))


def _pictures(results: Path) -> list[Path]:
    """The round pictures `play --results` saved beside its file."""
    return sorted(p for p in results.parent.glob(f"{results.stem}*.png"))


def _leagues(day: str, skipped: list[tuple[Path, str]]) -> list[dict[str, Any]]:
    out = []
    for p, data in journal.records(day, "league", skipped):
        problem = schema.check(data, schema.LEAGUE)
        if problem is None:
            out.append(data)
        else:
            skipped.append((p, problem))
    return out


def gather(day: str | None = None, scoreboard: str | Path | None = None, results: list[Path] = (),
           agent_folders: list[Path] = ()) -> Lesson:
    """Everything the report shows for `day` (default today)."""
    from gesture_gym.agents.kept import agents_dir

    day = day or journal.today()
    start = journal.day_start(day)
    board = Scoreboard(scoreboard)
    try:
        entries = [e for e in board.since(start) if e.created < start + 86400]
        top = {env: board.top(env) for env in dict.fromkeys(e.env for e in entries)}
        ratings = [r for env in board.rated_envs(start, start + 86400) for r in board.ratings(env)]
    finally:
        board.close()
    skipped: list[tuple[Path, str]] = []
    given = [match(p) for p in results]  # the files named on the command line: refused in one line
    leagues = _leagues(day, skipped)
    matches, seen = [], set()
    for p, data in journal.records(day, "match"):  # the unreadable ones noted once, with the leagues
        if (m := match(p, skipped)) is None:  # the session's record: the results and the window's context
            continue
        file = data.get("results_file")
        kept = Path(file) if isinstance(file, str) and file else None
        if kept is not None and kept.is_file():  # named by its --results file, its pictures beside it
            seen.add(kept.resolve())
            m = Match(kept, m.data, _pictures(kept))
        matches.append(m)
    matches += [m for m in given if m.path.resolve() not in seen]
    agents = _agents(day, [agents_dir(), *agent_folders])
    return Lesson(day, entries, top, leagues, matches, agents, ratings=ratings, skipped=skipped)
