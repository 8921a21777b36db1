"""Hand-written controllers for the classic envs (the "classic controller" opponent): energy pumping
for Pendulum, LQR for CartPole. Pure numpy; the env families' rules and the opponents read them."""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np


def pendulum_controller(g: float = 9.81, max_torque: float = 2.0) -> Callable[[np.ndarray], np.ndarray]:
    """Energy pumping far from the top, PD near it (Pendulum-v1: m = l = 1, theta 0 = up)."""
    top = 1.5 * g  # the energy 0.5 w^2 + 1.5 g cos(theta) of resting at the top

    def act(obs: np.ndarray) -> np.ndarray:
        c, s, w = (float(v) for v in obs[:3])
        theta = math.atan2(s, c)
        if c > 0.85:
            u = -10.0 * theta - 2.0 * w
        else:
            energy = 0.5 * w * w + 1.5 * g * c
            u = 2.0 * (top - energy) * (1.0 if w >= 0 else -1.0)
        return np.array([np.clip(u, -max_torque, max_torque)], dtype=np.float32)

    return act


def cartpole_gain(gravity: float = 9.8, length: float = 0.5, force_mag: float = 10.0,
                  tau: float = 0.02, q: tuple[float, ...] = (1.0, 1.0, 10.0, 1.0), r: float = 0.05,
                  ) -> np.ndarray:
    """The discrete LQR gain of CartPole-v1's equations linearised at upright (Euler, step tau)."""
    mc, mp = 1.0, 0.1
    m = mc + mp
    denom = length * (4.0 / 3.0 - mp / m)
    a = np.zeros((4, 4))
    a[0, 1] = a[2, 3] = 1.0
    a[3, 2] = gravity / denom
    a[1, 2] = -mp * length / m * a[3, 2]
    b = np.zeros((4, 1))
    b[3, 0] = -force_mag / m / denom
    b[1, 0] = force_mag / m - mp * length / m * b[3, 0]
    a, b = np.eye(4) + tau * a, tau * b
    qm, p = np.diag(q), np.diag(q)
    for _ in range(5000):  # Riccati iteration to its fixed point
        k = np.linalg.solve(r + b.T @ p @ b, b.T @ p @ a)
        p_next = qm + a.T @ p @ (a - b @ k)
        if np.allclose(p_next, p, rtol=1e-10, atol=1e-10):
            break
        p = p_next
    return k.ravel()


def cartpole_controller(**physics: float) -> Callable[[np.ndarray], np.ndarray]:
    """LQR balance of the continuous CartPole with its physics (gravity, length, force_mag)."""
    k = cartpole_gain(**{n: float(v) for n, v in physics.items() if n in ("gravity", "length",
                                                                          "force_mag")})

    def act(obs: np.ndarray) -> np.ndarray:
        u = -float(np.dot(k, np.asarray(obs[:4], dtype=np.float64)))
        return np.array([np.clip(u, -1.0, 1.0)], dtype=np.float32)

    return act
