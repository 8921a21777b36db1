"""A simulated student for the bench: swing up and balance Pendulum, seeing late and with a shaky hand.

The strategy is a person's rule of thumb: far from the top, push the way it swings until it has the
energy to reach the top; near the top, push it back up against its lean and its speed. The person
sees the pendulum `reaction_ms` late (whole env steps, as the agents' delay), and the hand adds
motor noise that drifts (an Ornstein-Uhlenbeck process, a share of the full torque). Seeded.
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass

import numpy as np

from gesture_gym.agents.delay import delay_steps


@dataclass(frozen=True)
class Style:
    """How the student plays: balance gains, how big the swing pushes, how shaky the hand."""

    balance_angle: float = 0.55  # rad from the top where balancing takes over from swinging
    k_angle: float = 8.0  # torque per rad of lean
    k_speed: float = 1.6  # torque per rad/s
    pump: float = 1.0  # the swing's push as a share of the full torque
    noise: float = 0.15  # motor noise's spread, a share of the full torque
    noise_tau: float = 0.3  # s: how long the hand's error lasts


class SimulatedPlayer:
    """`act(obs)` a torque for Pendulum-v1 (`g`, `max_torque`) chosen on what it saw `reaction_ms` ago."""

    def __init__(self, reaction_ms: float, seed: int, dt: float = 0.05, style: Style = Style(),
                 g: float = 9.81, max_torque: float = 2.0) -> None:
        self.steps = delay_steps(reaction_ms, dt)
        self.reaction_ms = reaction_ms
        self.dt, self.style, self.g, self.max_torque = dt, style, g, max_torque
        self.seed = seed
        self.rng = np.random.default_rng(seed)
        self.reset()

    def reset(self) -> None:
        """A new round: nothing seen, the hand at rest (the noise goes on from the same generator)."""
        self._seen: deque[np.ndarray] = deque(maxlen=self.steps + 1)
        self._error = 0.0

    def intent(self, obs: np.ndarray) -> float:
        """The torque the rule of thumb wants for observation (cos, sin, speed), before the hand."""
        c, s, w = (float(v) for v in np.ravel(obs)[:3])
        theta = math.atan2(s, c)
        st = self.style
        if abs(theta) < st.balance_angle:
            return -st.k_angle * theta - st.k_speed * w
        energy = 0.5 * w * w / 3.0 + 0.5 * self.g * c  # (1/2) I w^2 + m g (l/2) cos, m = l = 1, I = 1/3
        top = 0.5 * self.g
        if energy > top:  # enough already: let it coast up, braking a little
            return -0.3 * self.max_torque * math.copysign(1.0, w)
        return st.pump * self.max_torque * (1.0 if w >= 0 else -1.0)

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        self._seen.append(np.asarray(obs, np.float64).ravel().copy())
        late = self._seen[0]  # `steps` old once that many were seen; the first one before that
        st = self.style
        keep = math.exp(-self.dt / st.noise_tau)
        self._error = keep * self._error + math.sqrt(1 - keep * keep) * st.noise * self.rng.standard_normal()
        u = self.intent(late) + self._error * self.max_torque
        return np.array([np.clip(u, -self.max_torque, self.max_torque)], dtype=np.float32)
