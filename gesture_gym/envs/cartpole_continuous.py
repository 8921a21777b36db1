"""CartPole with a continuous force on the cart: CartPole-v1 physics, action in [-1, 1] times 10 N."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from gymnasium import spaces
from gymnasium.envs.classic_control.cartpole import CartPoleEnv


class ContinuousCartPoleEnv(CartPoleEnv):
    """CartPole-v1 with `Box(-1, 1, (1,))` actions: force = action * force_mag on the cart.

    The physics, termination (|theta| > 12 deg, |x| > 2.4), reward (+1 a step) and rendering are
    CartPole-v1's. Keyword arguments give gentler presets (a longer pole, lower gravity, wider limits).
    """

    def __init__(
        self,
        render_mode: str | None = None,
        gravity: float = 9.8,
        length: float = 0.5,
        force_mag: float = 10.0,
        x_threshold: float = 2.4,
        theta_threshold_deg: float = 12.0,
    ) -> None:
        super().__init__(render_mode=render_mode)
        self.gravity = gravity
        self.length = length
        self.polemass_length = self.masspole * length
        self.force_mag = force_mag
        self.x_threshold = x_threshold
        self.theta_threshold_radians = math.radians(theta_threshold_deg)
        high = np.array(
            [x_threshold * 2, np.inf, self.theta_threshold_radians * 2, np.inf], dtype=np.float32
        )
        self.observation_space = spaces.Box(-high, high, dtype=np.float32)
        self.action_space = spaces.Box(-1.0, 1.0, shape=(1,), dtype=np.float32)

    def step(self, action: Any) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        assert self.state is not None, "Call reset before using step method."
        u = float(np.clip(np.asarray(action, dtype=np.float64).reshape(-1)[0], -1.0, 1.0))
        force = u * self.force_mag
        x, x_dot, theta, theta_dot = self.state
        costheta, sintheta = math.cos(theta), math.sin(theta)
        temp = (force + self.polemass_length * theta_dot**2 * sintheta) / self.total_mass
        thetaacc = (self.gravity * sintheta - costheta * temp) / (
            self.length * (4.0 / 3.0 - self.masspole * costheta**2 / self.total_mass)
        )
        xacc = temp - self.polemass_length * thetaacc * costheta / self.total_mass
        x += self.tau * x_dot
        x_dot += self.tau * xacc
        theta += self.tau * theta_dot
        theta_dot += self.tau * thetaacc
        self.state = np.array((x, x_dot, theta, theta_dot), dtype=np.float64)

        terminated = bool(
            abs(x) > self.x_threshold or abs(theta) > self.theta_threshold_radians
        )
        if self.render_mode == "human":
            self.render()
        return np.array(self.state, dtype=np.float32), 1.0, terminated, False, {}
