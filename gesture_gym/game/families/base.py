"""What every env family's rules say, and the base rules: a round scored by its return.

A family's rules take a round's `Score` (gesture_gym.game.scoring) and read it: who is ahead, the
figures on screen and on the board, the plot's panels. Subclass `Family` for a family with rules
of its own; an instance of it (with a name and a goal) suits a family scored by its return.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np


@dataclass(frozen=True)
class Axis:
    """One panel of the round's plot: the series drawn on it, their unit, and a label."""

    label: str
    unit: str
    series: tuple[str, ...]
    range: tuple[float, float] | None = None  # always shown (e.g. the whole circle, the limits)
    wraps: bool = False  # an angle that jumps from +180 to -180 is not drawn across the panel


@dataclass(frozen=True)
class Figures:
    """How a family reads on the results table and the scoreboard."""

    columns: tuple[str, ...]  # the results table's figure columns
    cells: Callable[[list], list[str]]  # one player's rounds -> those figures
    board_column: str  # the scoreboard's figure column
    board: Callable[[float], str]  # a scoreboard entry's figure
    agent: Callable[[Any, int], str]  # the agent's total over n rounds, for comparison


def mean(scores: Sequence[Any], key: Callable[[Any], float]) -> float:
    return sum(key(s) for s in scores) / len(scores)


def mean_return(scores: Sequence[Any]) -> str:
    return f"{mean(scores, lambda s: s.ret):.0f}"


def mean_upright(scores: Sequence[Any]) -> str:
    return f"{mean(scores, lambda s: s.upright_s):.1f} s"


def by(gap: float, digits: int, unit: str = "", one: str | None = None) -> str:
    """'by 2.4 s'; a gap that shows as zero at this precision reads 'by less than 0.1 s'."""
    shown = f"{gap:.{digits}f}"
    if gap > 0 and float(shown) == 0:
        return f"by less than {10.0 ** -digits:.{digits}f}{unit if one is None else one}"
    return f"by {shown}{unit}"


def return_row(s: Any) -> tuple[str, str]:
    return "Return", f"{s.ret:.0f}" if abs(s.ret) >= 100 else f"{s.ret:.1f}"


RETURN_FIGURES = Figures(("Return",), lambda sc: [mean_return(sc)], "Longest", lambda v: f"{v:.1f} s",
                         lambda a, n: f"{a.ret / n:.0f}")


class Family:
    """An env family's rules; these base rules score a round by its return.

    Class attributes are the family's settings; an instance may override any of them by keyword
    (`Family("mountaincar", goal="Rock the car up to the flag")`)."""

    name = "other"
    goal = ""  # the tip line that says what to do
    round_seconds = 20.0  # a round's default length
    return_range: tuple[float | None, float | None] = (None, None)  # the learning curve's scale
    tab = False  # whether Tab visits the family's envs
    axes: tuple[Axis, ...] = ()  # the round plot's panels, top to bottom (none: no plot)
    info_sums: tuple[str, ...] = ()  # info keys a round adds up (HVAC's bill)
    counts_crossings = False  # count swing-ups and knockdowns (Pendulum)
    shows_fall = False  # a lane reads FELL while its env restarts after a fall (CartPole)
    upright_word = "upright"  # the disturb mode's headline: 'Agent wins: upright 6.1 of 10 s'
    disturb_tip = "Push the agent's pole over!"
    lead_unit = "in return"  # the unit of the lead and margin ('points' for a 0-100 score, 's' for a balance)
    value_map = False  # V draws the agent's critic over the state space (Pendulum's two dimensions)
    drawer = "numbers"  # the class page's drawer of a lane (a key of classroom/static/draw.js' DRAWERS)
    figures = RETURN_FIGURES

    def __init__(self, name: str | None = None, **settings: Any) -> None:
        if name is not None:
            self.name = name
        for key, value in settings.items():
            if not hasattr(type(self), key):
                raise TypeError(f"{type(self).__name__} has no setting {key!r}")
            setattr(self, key, value)

    def __repr__(self) -> str:
        return f"{type(self).__name__}({self.name!r})"

    # --- the tally -------------------------------------------------------------------------------
    def anchors(self, env_name: str | None) -> tuple[float, float]:
        """The raw figures a normalised score puts at 0 and 100 (unused by the base rules)."""
        return 0.0, 100.0

    def upright(self, obs: np.ndarray) -> bool:
        """Whether the state counts as upright (time upright is counted on steps that did not fail)."""
        return True

    def upright_s(self, score: Any) -> float:
        """Seconds upright."""
        return score.upright_steps * score.dt

    def normalised(self, score: Any) -> float | None:
        """A 0-100 score, or None where the family has none."""
        return None

    def points(self, score: Any) -> float:
        """What decides who won (higher is better)."""
        return score.ret

    def board_score(self, score: Any) -> float | None:
        """The scoreboard's figure, or None."""
        return None

    def held(self, score: Any) -> bool:
        """Under disturbance: whether the agent held (upright most of the round)."""
        return score.upright_s >= 0.5 * score.seconds

    def knocks(self, score: Any) -> int:
        """Under disturbance: how often the agent was knocked over."""
        return score.knockdowns

    def ladder_score(self, env_name: str, mean_return: float) -> float | None:
        """A mean episode return on the ladder's 0-100 game scale (None: the family has none)."""
        return None

    def classic(self, spec: Any) -> Any:
        """A hand-written controller for the env (`spec`, an EnvSpec) as act(obs), or None."""
        return None

    def extra(self, score: Any) -> dict[str, float]:
        """The family's own figures in a score's dict (after the common ones)."""
        return {}

    # --- the words -------------------------------------------------------------------------------
    def headline(self, score: Any) -> tuple[str, str]:
        """The big figure and what it is."""
        return f"{score.ret:.1f}", "return"

    def rows(self, s: Any, headline: bool = True) -> list[tuple[str, str]]:
        """Label / value rows for a score panel (without the headline figure if not `headline`)."""
        return [return_row(s)]

    def margin(self, a: Any, b: Any) -> str:
        """How much better `a` did than `b`, in the unit a class reads."""
        return f"{by(abs(a.ret - b.ret), 1, ' ' + self.lead_unit)} ({a.ret:.1f} vs {b.ret:.1f})"

    def summary(self, s: Any) -> str:
        """One player's whole match in a line."""
        return f"return {s.ret:.1f}"

    # --- the plot --------------------------------------------------------------------------------
    def series(self, obs: np.ndarray, actions: np.ndarray, discrete: bool) -> dict[str, np.ndarray]:
        """The named series in physical units from rows of observations and actions."""
        raise ValueError(f"no plot for env family {self.name!r}")

    def extra_series(self, obs: list[list[float]]) -> dict[str, list[float]]:
        """Series a plot carries beside its panels' (Pendulum: the speed, for the value map)."""
        return {}
