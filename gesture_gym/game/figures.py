"""A match's figures in one place: each player's per-round figures as the results table, the
scoreboard, the results JSON and the report give them (the same numbers under the same names)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from gesture_gym.game import families
from gesture_gym.game.scoring import Score


@dataclass(frozen=True)
class PlayerFigures:
    """One owner's match: the rounds played, the results table's cells, the scoreboard's figures (each
    the mean per round) and the rounds won."""

    owner: str
    rounds: int
    cells: dict[str, str]  # the results table's column -> its text ('Score': '41')
    ret: float  # the return per round (the scoreboard's Return)
    board_score: float | None  # the scoreboard's figure per round (Score, Longest, Total), None if none
    upright_s: float  # seconds upright (CartPole: the longest balance) per round
    rounds_won: int
    points: float  # what decides who won, over all rounds (the standings' order)

    def as_dict(self, name: str) -> dict[str, Any]:
        """For the results JSON: the table's cells under its column titles, and the board's numbers."""
        return {"owner": self.owner, "name": name, "rounds": self.rounds, "figures": dict(self.cells),
                "rounds_won": self.rounds_won, "return": round(self.ret, 6),
                "board_score": None if self.board_score is None else round(self.board_score, 6),
                "upright_s": round(self.upright_s, 6)}


def match_figures(results, env: str, rounds_won: dict[str, int]) -> dict[str, PlayerFigures]:
    """Each owner's figures over the played `results` (TurnResults) of a match on `env`."""
    fig = families.of_env(env).figures
    scores: dict[str, list[Score]] = {}
    for res in results:
        for owner, sc in res.scores.items():
            scores.setdefault(owner, []).append(sc)
    out = {}
    for owner, mine in scores.items():
        n = len(mine)
        board = [sc.board_score for sc in mine if sc.board_score is not None]
        out[owner] = PlayerFigures(owner, n, dict(zip(fig.columns, fig.cells(mine), strict=True)),
                                   sum(sc.ret for sc in mine) / n, sum(board) / n if board else None,
                                   sum(sc.upright_s for sc in mine) / n, rounds_won.get(owner, 0),
                                   sum(sc.points for sc in mine))
    return out
