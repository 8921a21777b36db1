"""Small schemas for the JSON files the app reads back (results, session records, manifests): checked
once, where the file comes in, so the code after them meets only the types it expects.

`check(value, schema)` returns None or the first problem as a path and a reason ("turns[1].lanes[0]
.score.return: 'abc' is not a number"). `read_json(path, schema, what)` reads, bounds and checks a file.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from gesture_gym.errors import UserError

NUMBER_MAX = 1e12  # any figure of these files (returns, seconds, seeds, times) is far below
READ_LIMIT = 32 << 20  # a results JSON of a long match is a few MB
MANIFEST_LIMIT = 4 << 20


class Invalid(Exception):
    """The first place a value breaks its schema."""


@dataclass(frozen=True)
class Num:
    """A finite number (not a bool) with |x| <= NUMBER_MAX; `whole`: an integer."""

    whole: bool = False
    low: float = -NUMBER_MAX

    def check(self, v: Any, at: str) -> None:
        if isinstance(v, bool) or not isinstance(v, int | float) or (self.whole and not isinstance(v, int)):
            raise Invalid(f"{at}: {_short(v)} is not {'a whole number' if self.whole else 'a number'}")
        if (isinstance(v, float) and not math.isfinite(v)) or not self.low <= v <= NUMBER_MAX:  # no float()
            raise Invalid(f"{at}: {_short(v)} is out of range")


@dataclass(frozen=True)
class Str:
    most: int = 10_000

    def check(self, v: Any, at: str) -> None:
        if not isinstance(v, str) or len(v) > self.most:
            raise Invalid(f"{at}: {_short(v)} is not a text of at most {self.most} characters")


@dataclass(frozen=True)
class Bool:
    def check(self, v: Any, at: str) -> None:
        if not isinstance(v, bool):
            raise Invalid(f"{at}: {_short(v)} is not true or false")


@dataclass(frozen=True)
class Maybe:
    """The schema, or null."""

    inner: Any

    def check(self, v: Any, at: str) -> None:
        if v is not None:
            self.inner.check(v, at)


@dataclass(frozen=True)
class List:
    item: Any
    most: int = 1_000_000
    exactly: int | None = None

    def check(self, v: Any, at: str) -> None:
        wrong_size = self.exactly is not None and len(v) != self.exactly if isinstance(v, list) else True
        if not isinstance(v, list) or len(v) > self.most or wrong_size:
            size = f"{self.exactly} " if self.exactly is not None else ""
            raise Invalid(f"{at}: {_short(v)} is not a list of {size}entries")
        for i, x in enumerate(v):
            self.item.check(x, f"{at}[{i}]")


@dataclass(frozen=True)
class Map:
    """An object of any keys, each value of one schema."""

    value: Any

    def check(self, v: Any, at: str) -> None:
        if not isinstance(v, dict):
            raise Invalid(f"{at}: {_short(v)} is not an object")
        for k, x in v.items():
            self.value.check(x, f"{at}.{k}")


@dataclass(frozen=True)
class Obj:
    """An object with `need` keys (and `may` keys where present); other keys are left alone."""

    need: dict[str, Any] = field(default_factory=dict)
    may: dict[str, Any] = field(default_factory=dict)

    def check(self, v: Any, at: str) -> None:
        if not isinstance(v, dict):
            raise Invalid(f"{at or 'the file'}: {_short(v)} is not an object")
        for k, s in self.need.items():
            if k not in v:
                raise Invalid(f"{at or 'the file'}: no {k!r}")
            s.check(v[k], f"{at}.{k}" if at else k)
        for k, s in self.may.items():
            if k in v:
                s.check(v[k], f"{at}.{k}" if at else k)


def check(value: Any, schema: Any) -> str | None:
    """None when `value` fits `schema`, else where and why it does not."""
    try:
        schema.check(value, "")
    except Invalid as exc:
        return str(exc)
    except RecursionError:
        return "nested too deep"
    return None


def parse(raw: bytes) -> Any:
    """JSON from bytes; ValueError (with the reason) for bad UTF-8, bad JSON or nesting too deep."""
    try:
        return json.loads(raw.decode("utf-8"))
    except UnicodeDecodeError:
        raise ValueError("not UTF-8 text") from None
    except json.JSONDecodeError as exc:
        raise ValueError(f"not JSON ({exc.msg} at line {exc.lineno})") from None
    except RecursionError:
        raise ValueError("JSON nested too deep") from None


def load(path: Path, schema: Any, limit: int = READ_LIMIT) -> Any:
    """The file's JSON when it fits `schema`; ValueError saying why not (OSError as it comes)."""
    if path.stat().st_size > limit:
        raise ValueError(f"{path.stat().st_size >> 20} MB, more than the {limit >> 20} MB such a file may be")
    value = parse(path.read_bytes())
    problem = check(value, schema)
    if problem is not None:
        raise ValueError(problem)
    return value


def read_json(path: Path, schema: Any, what: str, hint: str) -> Any:
    """`load`, with any failure one line: '{path} is not {what} (why): {hint}'."""
    try:
        return load(path, schema)
    except (OSError, ValueError) as exc:
        why = exc.strerror if isinstance(exc, OSError) and exc.strerror else str(exc)
        raise UserError(f"{path} is not {what} ({why}): {hint}") from None


def _short(v: Any, most: int = 40) -> str:
    try:
        text = repr(v)
    except RecursionError:
        text = "a value nested too deep"
    return text if len(text) <= most else text[:most] + "..."


# ---- the app's files ------------------------------------------------------------------------

NUM, INT, TEXT = Num(), Num(whole=True), Str()
ANY_OBJECT = Obj()
STEP = Obj(may={"t": NUM, "reward": NUM})
SCORE = Obj(may={"return": Maybe(NUM), "score": Maybe(NUM), "upright_s": Maybe(NUM)})
LANE = Obj(may={"owner": TEXT, "score": Maybe(SCORE), "steps": List(STEP)})
TURN = Obj(may={"round": INT, "turn": INT, "finished": Bool(), "lanes": List(LANE, most=64)})
# what the window keeps beside a results file for the lesson report: each turn's env, mode, agent, names
CONTEXT = Obj(may={"env": TEXT, "mode": TEXT, "agent": Maybe(TEXT), "names": Map(TEXT)})
LESSON = Obj(may={"names": Map(TEXT), "turns": List(CONTEXT, most=10_000)})
RESULTS = Obj(need={"turns": List(TURN, most=10_000)},
              may={"env": TEXT, "mode": TEXT, "outcome": Maybe(Obj(may={"headline": TEXT})),
                   "agent": Maybe(Obj(may={"name": TEXT})),
                   "league": Maybe(List(Obj(may={"lane": TEXT, "name": TEXT}))),
                   "results_file": Maybe(TEXT), "lesson": Maybe(LESSON),
                   "partial": Maybe(Obj(may={"rounds": INT, "rounds_finished": INT, "why": TEXT}))})
STANDING = Obj(need={"rank": INT, "name": TEXT, "label": TEXT, "points": NUM, "wins": INT, "mean": NUM,
                     "std": NUM, "min": NUM, "max": NUM})
LEAGUE = Obj(need={"standings": List(STANDING, most=100_000)},
             may={"env": TEXT, "episodes": INT, "seeds": List(INT, exactly=2), "created": TEXT,
                  "returns": Map(List(NUM)), "refused": List(Obj(need={"file": TEXT, "reason": TEXT}))})
KEPT = Obj(need={"env": Obj(need={"name": TEXT})},
           may={"created": TEXT, "training": Maybe(Obj(may={"episodes": INT, "wall_seconds": NUM})),
                "competence": Maybe(Obj(may={"seconds": NUM, "result": TEXT})),
                "evaluation": Maybe(Obj(may={"mean": Maybe(NUM)})), "curve": Maybe(List(NUM))})
