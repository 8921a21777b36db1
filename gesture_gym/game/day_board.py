"""The day's leaderboard across envs: each env played today, its best players (each once, at their
best), from the scoreboard's entries. Pure: entries in, rows out."""

from __future__ import annotations

import time
from collections.abc import Iterable
from dataclasses import dataclass

from gesture_gym.errors import UserError
from gesture_gym.game import families, modes
from gesture_gym.game.scoreboard import Entry

DAY_MODES = modes.get("solo").board_group  # a human alone: the scores that compare across students


@dataclass(frozen=True)
class EnvBoard:
    """One env's column: what its figure is and its best players, best first (name, figure)."""

    env: str
    figure: str
    rows: tuple[tuple[str, str], ...]


def midnight(now: float | None = None) -> float:
    """The start of today (local time): the day the board covers."""
    t = time.localtime(time.time() if now is None else now)
    return time.mktime((t.tm_year, t.tm_mon, t.tm_mday, 0, 0, 0, 0, 0, -1))


def _figure(e: Entry) -> float:
    return e.ret if e.score is None else e.score  # the scoreboard's order: its figure, else the return


def day_board(entries: Iterable[Entry], top: int = 5) -> list[EnvBoard]:
    """Each env's best `top` players of `entries` (a human's modes only), most played env first."""
    best: dict[str, dict[str, Entry]] = {}
    plays: dict[str, int] = {}
    for e in entries:
        if e.mode not in DAY_MODES:
            continue
        plays[e.env] = plays.get(e.env, 0) + 1
        mine = best.setdefault(e.env, {})
        if e.name not in mine or _figure(e) > _figure(mine[e.name]):
            mine[e.name] = e
    out = []
    for env in sorted(best, key=lambda env: (-plays[env], env)):
        try:
            fig = families.of_env(env).figures
        except (UserError, KeyError):  # an env this version no longer knows: its return
            fig = families.DEFAULT.figures
        ranked = sorted(best[env].values(), key=lambda e: (-_figure(e), e.created))[:top]
        rows = tuple((e.name, f"{e.ret:.0f}" if e.score is None else fig.board(e.score)) for e in ranked)
        out.append(EnvBoard(env, fig.board_column if any(e.score is not None for e in ranked) else "Return",
                            rows))
    return out
