"""Pendulum's rules: a 0-100 score from the return, time upright, swing-ups and knockdowns.

The normalised score puts doing nothing (about -1210 an episode, ../shared/ANCHORS.md) at 0 and
near the best possible (about -150) at 100, per 200-step episode, so rounds of any length compare.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from gesture_gym.game.families.base import (
    Axis,
    Family,
    Figures,
    by,
    mean,
    mean_return,
    mean_upright,
    return_row,
)

PENDULUM_NOTHING = -1210.0  # zero torque, random starts, g = 9.81 (mean episode return)
PENDULUM_BEST = -150.0  # near the best possible on average
# (doing nothing, near the best) per Pendulum preset. g = 4, measured here over seeds 0-199: zero
# torque -1088.7, the energy-pump + PD controller (gesture_gym.game.opponents) -84.2 (at g = 9.81 the same
# measurement gives -1225.5 and -149.8, in line with the reference figures above).
PENDULUM_ANCHORS = {"pendulum": (PENDULUM_NOTHING, PENDULUM_BEST), "pendulum-gentle": (-1089.0, -84.0)}
PENDULUM_EPISODE_STEPS = 200
UPRIGHT_DEG = 20.0  # the pendulum counts as upright within this many degrees of the top


def pendulum_score(ret: float, steps: int, nothing: float = PENDULUM_NOTHING,
                   best: float = PENDULUM_BEST) -> float:
    """0 = doing nothing, 100 = near the best possible; the return scaled to a 200-step episode."""
    if steps <= 0:
        return 0.0
    per_episode = ret / steps * PENDULUM_EPISODE_STEPS
    return 100.0 * (per_episode - nothing) / (best - nothing)


class Pendulum(Family):
    """Scored 0-100 against doing nothing and near the best; upright within 20 degrees of the top."""

    name = "pendulum"
    drawer = "pendulum"  # the class page draws the pendulum itself
    goal = "Swing it up, keep it upright"
    round_seconds = 10.0
    return_range = (-1600.0, 0.0)
    tab = True
    axes = (Axis("angle from upright", "deg", ("angle",), (-180.0, 180.0), wraps=True),
            Axis("torque", "N·m", ("torque",), (-2.0, 2.0)))
    counts_crossings = True
    disturb_tip = "Push the agent's pendulum over!"
    value_map = True
    lead_unit = "points"
    figures = Figures(("Score", "Upright", "Return"),
                      lambda sc: [f"{mean(sc, lambda s: s.normalised):.0f}", mean_upright(sc), mean_return(sc)],
                      "Score", lambda v: f"{v:.0f}", lambda a, n: f"{a.normalised:.0f} / 100")

    def anchors(self, env_name: str | None) -> tuple[float, float]:
        return PENDULUM_ANCHORS.get(env_name or "pendulum", PENDULUM_ANCHORS["pendulum"])

    def upright(self, obs: np.ndarray) -> bool:
        return float(obs[0]) >= math.cos(math.radians(UPRIGHT_DEG))

    def normalised(self, score: Any) -> float:
        return pendulum_score(score.ret, score.steps, *score.anchors)

    def board_score(self, score: Any) -> float:
        return self.normalised(score)

    def ladder_score(self, env_name: str, mean_return: float) -> float:
        """Pendulum's score of a 200-step episode's mean return."""
        return pendulum_score(mean_return, PENDULUM_EPISODE_STEPS, *self.anchors(env_name))

    def classic(self, spec: Any) -> Any:
        """The energy-pump swing-up and PD balance, for the preset's gravity."""
        from gesture_gym.game.classic import pendulum_controller

        return pendulum_controller(g=float(spec.kwargs.get("g", 10.0)))

    def extra(self, score: Any) -> dict[str, float]:
        return {"score": round(float(self.normalised(score)), 3)}

    def headline(self, score: Any) -> tuple[str, str]:
        return f"{score.normalised:.0f}", "score / 100"

    def rows(self, s: Any, headline: bool = True) -> list[tuple[str, str]]:
        rows = [return_row(s), ("Upright", f"{s.upright_s:.1f} s")]
        if headline:
            rows.append(("Score", f"{s.normalised:.0f} / 100"))
        return rows

    def margin(self, a: Any, b: Any) -> str:
        gap = by(abs(a.normalised - b.normalised), 0, " points", " point")
        return f"{gap} ({a.ret:.0f} vs {b.ret:.0f})"

    def summary(self, s: Any) -> str:
        return f"score {s.normalised:.0f} / 100, upright {s.upright_s:.1f} s"

    def series(self, obs: np.ndarray, actions: np.ndarray, discrete: bool) -> dict[str, np.ndarray]:
        return {"angle": np.degrees(np.arctan2(obs[:, 1], obs[:, 0])), "torque": actions[:, 0]}

    def extra_series(self, obs: list[list[float]]) -> dict[str, list[float]]:
        return {"speed": [round(o[2], 5) for o in obs]} if obs else {}
