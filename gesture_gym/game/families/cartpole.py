"""CartPole's rules: a round may span several episodes (a fallen pole restarts at once), so it is
scored by its longest balance, and the falls are counted."""

from __future__ import annotations

from typing import Any

import numpy as np

from gesture_gym.game.families.base import Axis, Family, Figures, by, mean_return, mean_upright


def mean_falls(scores) -> str:
    """Falls per round, as every figure of the table ('2', '1.5')."""
    m = sum(s.falls for s in scores) / len(scores)
    return f"{m:.0f}" if m == int(m) else f"{m:.1f}"


EPISODE_STEPS = 500  # a full continuous-CartPole episode: 10 s balanced


class CartPole(Family):
    """Scored by the longest balance; under disturbance the agent holds if it never falls."""

    name = "cartpole"
    drawer = "cartpole"  # the class page draws the cartpole itself
    goal = "Keep the pole from falling"
    round_seconds = 15.0
    return_range = (0.0, 500.0)
    tab = True
    axes = (Axis("pole angle", "deg", ("angle",), (-12.0, 12.0)),
            Axis("cart position", "m", ("position",), (-2.4, 2.4)),
            Axis("force", "N", ("force",), (-10.0, 10.0)))
    shows_fall = True
    upright_word = "balanced"
    lead_unit = "s"
    figures = Figures(("Longest balance", "Falls", "Return"),
                      lambda sc: [mean_upright(sc), mean_falls(sc), mean_return(sc)],
                      "Longest", lambda v: f"{v:.1f} s", lambda a, n: f"{a.upright_s / n:.1f} s")

    def upright_s(self, score: Any) -> float:
        """The longest balance without a fall."""
        return score.best_streak * score.dt

    def points(self, score: Any) -> float:
        """The longest balance: the return only counts steps, and a fallen pole restarts."""
        return score.upright_s

    def board_score(self, score: Any) -> float:
        return score.upright_s

    def held(self, score: Any) -> bool:
        return score.falls == 0

    def knocks(self, score: Any) -> int:
        return score.falls

    def ladder_score(self, env_name: str, mean_return: float) -> float:
        """The share of the 10 s episode balanced."""
        return 100.0 * mean_return / EPISODE_STEPS

    def classic(self, spec: Any) -> Any:
        """The LQR-like balance for the preset's physics (none for the two-way CartPole-v1)."""
        if spec.discrete:
            return None
        from gesture_gym.game.classic import cartpole_controller

        return cartpole_controller(**spec.kwargs)

    def headline(self, score: Any) -> tuple[str, str]:
        return f"{score.upright_s:.1f} s", "longest balance"

    def rows(self, s: Any, headline: bool = True) -> list[tuple[str, str]]:
        rows = [("Longest", f"{s.upright_s:.1f} s")] if headline else []
        return [*rows, ("Falls", str(s.falls)), ("Now up", f"{s.streak * s.dt:.1f} s")]

    def margin(self, a: Any, b: Any) -> str:
        gap = by(abs(a.upright_s - b.upright_s), 1, " s of balance")
        return f"{gap} ({a.upright_s:.1f} vs {b.upright_s:.1f} s)"

    def summary(self, s: Any) -> str:
        falls = f"{s.falls:g} fall" + ("" if s.falls == 1 else "s")
        return f"longest balance {s.upright_s:.1f} of {s.seconds:.1f} s, {falls}"

    def series(self, obs: np.ndarray, actions: np.ndarray, discrete: bool) -> dict[str, np.ndarray]:
        """`discrete`: CartPole-v1's push left/right (0/1) rather than a force in [-1, 1]."""
        force = (2.0 * actions[:, 0] - 1.0) * 10.0 if discrete else actions[:, 0] * 10.0
        return {"angle": np.degrees(obs[:, 2]), "position": obs[:, 0], "force": force}
