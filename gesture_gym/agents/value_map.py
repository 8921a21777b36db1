"""Pendulum's phase plane as the agent sees it: the critic's value V(s) = Q(s, mu(s)) and the
policy's torque mu(s) on a grid of angle (from upright) and angular velocity."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from gesture_gym.agents.mlp import MLP
from gesture_gym.agents.snapshots import q_values

MAX_SPEED = 8.0  # Pendulum-v1's speed limit (rad/s)


@dataclass(frozen=True)
class ValueMap:
    """`value[i, j]` and `torque[i, j]` at angle `theta[j]` and speed `speed[i]`."""

    theta: np.ndarray
    speed: np.ndarray
    value: np.ndarray
    torque: np.ndarray


def pendulum_obs(theta: np.ndarray, speed: np.ndarray) -> np.ndarray:
    """Rows (cos, sin, speed): Pendulum-v1's observation of angles and speeds."""
    theta, speed = np.asarray(theta, np.float64).ravel(), np.asarray(speed, np.float64).ravel()
    return np.stack([np.cos(theta), np.sin(theta), speed], axis=1).astype(np.float32)


def value_and_torque(act, critic: MLP, theta, speed) -> tuple[np.ndarray, np.ndarray]:
    """V(s) and mu(s) at paired angles and speeds (what the live overlay asks for one state)."""
    obs = pendulum_obs(theta, speed)
    torque = np.asarray(act(obs), np.float32).reshape(len(obs), -1)
    return q_values(critic, obs, torque), torque[:, 0]


def value_map(act, critic: MLP, n_theta: int = 121, n_speed: int = 81) -> ValueMap:
    """The grid over angle [-pi, pi] and speed [-8, 8] rad/s (the whole reachable plane)."""
    theta = np.linspace(-np.pi, np.pi, n_theta)
    speed = np.linspace(-MAX_SPEED, MAX_SPEED, n_speed)
    tt, ss = np.meshgrid(theta, speed)
    value, torque = value_and_torque(act, critic, tt, ss)
    return ValueMap(theta, speed, value.reshape(tt.shape), torque.reshape(tt.shape))
