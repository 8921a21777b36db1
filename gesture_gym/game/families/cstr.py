"""The CSTR's rules: scored by its return; plotted as the reactor's temperature, its setpoint and the
coolant Tc (K)."""

from __future__ import annotations

import numpy as np

from gesture_gym.game.families.base import Axis, Family


class CSTR(Family):
    """The base scoring, with a plot."""

    name = "cstr"
    goal = "Hold the reactor on its setpoint"
    axes = (Axis("reactor temperature (white: setpoint)", "K", ("T", "setpoint")),
            Axis("coolant Tc", "K", ("Tc",), (250.0, 350.0)))

    def series(self, obs: np.ndarray, actions: np.ndarray, discrete: bool) -> dict[str, np.ndarray]:
        return {"T": 350.0 + 50.0 * obs[:, 1], "setpoint": 350.0 + 50.0 * obs[:, 2],
                "Tc": 300.0 + 50.0 * actions[:, 0]}
