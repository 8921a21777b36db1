"""A continuous stirred tank reactor (CSTR): exothermic A -> B, cooled through a jacket.

The model is Henson & Seborg's, as in APMonitor's StirredReactor (time in minutes):

    V dCa/dt       = q (Caf - Ca) - k0 V exp(-E/(R T)) Ca
    rho Cp V dT/dt = q rho Cp (Tf - T) + mdelH V k0 exp(-E/(R T)) Ca + UA (Tc - T)

At Tc = 300 K it has three steady states: a stable one (Ca 0.877, T 324.5 K), a saddle (Ca 0.500,
T 350.0 K) and an unstable focus (Ca 0.209, T 369.7 K). Holding the reactor between 340 and 370 K
is balancing it on an unstable equilibrium, which is what makes it a game.

Design decisions:
- Action: `Box(-1, 1, (1,))`, the coolant temperature Tc = 300 + 50 a K (250-350 K). A hand value in
  [-1, 1] maps to it one to one (neutral hand = 300 K, the nominal coolant), and DDPG's
  `tanh * max_action` fits a symmetric box. Tc directly, not its rate of change: every setpoint in
  320-370 K needs a steady Tc of 297-303 K, so a held hand is a held operating point, and a rate
  action would add an integrator (more lag) to a loop that is already short of phase.
- Observation: `[Ca, (T - 350) / 50, (Tsp - 350) / 50]`, each within about [-1, 1] so an MLP needs no
  normaliser; the physical values are in `info` (`Ca`, `T`, `Tc`, `T_setpoint`). Tc is not observed:
  the jacket follows the action at once, so it is not state.
- Reward: exp(-|T - Tsp| / 10 K) a step (1 on target, 0.37 at 10 K off), scaled down to 0 as T climbs
  from 385 K to 400 K. A runaway (T >= 400 K) terminates and forfeits the rest of the episode, as a
  fallen pole does in CartPole: with rewards in [0, 1] no terminal penalty is needed.
- Time: a step is 0.01 min of reactor time, integrated by classic RK4 in 2 substeps of 0.005 min
  (halving the substep moves a trajectory by < 1e-7 K in play, < 1e-4 K on the way to a runaway:
  tests check it). An episode is 800 steps (8 min).
  The game steps it at `render_fps` = 20 a second, 0.2 reactor-minutes a second (40 s a round).
  Not faster: near 360 K the open-loop reactor diverges at 3.4 /min and oscillates at 4-6 rad/min
  under feedback. The tuned PI (agents/baselines/cstr_pi) survives 0.04 min of loop delay but runs away
  in 50 of 50 episodes with 0.08 min; a human's ~0.3 s (reaction + camera + tracking) is 0.06 min
  at this pace, and would be 0.3 min at 1 min/s.
- Start and setpoints: seeded. The reactor starts near the stable steady state (Ca 0.877 +- 0.03,
  T 324.5 +- 3 K); the setpoint has four plateaus (`setpoint_schedule`) joined by 30 K/min ramps, one
  plateau in the unstable band 345-365 K. Ramps, not jumps: after a 40 K jump a controller heats
  hard, the reaction ignites while Ca is still high, and even full cooling (250 K) cannot stop it.
"""

from __future__ import annotations

import math
from collections import deque
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces

# Henson & Seborg / APMonitor StirredReactor parameters (APMonitor's units; time in minutes).
Q, V, RHO, CP = 100.0, 100.0, 1000.0, 0.239
MDELH, E_OVER_R, K0, UA = 5e4, 8750.0, 7.2e10, 5e4
CAF, TF = 1.0, 350.0

TC_NOMINAL, TC_SPAN = 300.0, 50.0  # Tc = 300 + 50 a, a in [-1, 1]: 250-350 K
T_RUNAWAY = 400.0
T_PENALTY_FROM = 385.0
SETPOINT_LOW, SETPOINT_HIGH = 320.0, 370.0
SETPOINT_RATE = 30.0  # K/min: setpoints ramp, as an operator moves them (a jump runs away)

_FLOW = Q / V  # 1/min
_HEAT = MDELH / (RHO * CP)  # K per (mol/m^3) reacted
_COOL = UA / (V * RHO * CP)  # 1/min


def derivatives(ca: float, t: float, tc: float) -> tuple[float, float]:
    """dCa/dt (mol/m^3/min) and dT/dt (K/min) at state (ca, t) with coolant at tc."""
    rate = K0 * math.exp(-E_OVER_R / t) * ca
    return _FLOW * (CAF - ca) - rate, _FLOW * (TF - t) + _HEAT * rate + _COOL * (tc - t)


def rk4_step(ca: float, t: float, tc: float, h: float) -> tuple[float, float]:
    """One classic fourth-order Runge-Kutta step of length h minutes."""
    a1, b1 = derivatives(ca, t, tc)
    a2, b2 = derivatives(ca + 0.5 * h * a1, t + 0.5 * h * b1, tc)
    a3, b3 = derivatives(ca + 0.5 * h * a2, t + 0.5 * h * b2, tc)
    a4, b4 = derivatives(ca + h * a3, t + h * b3, tc)
    return (
        ca + h / 6.0 * (a1 + 2.0 * a2 + 2.0 * a3 + a4),
        t + h / 6.0 * (b1 + 2.0 * b2 + 2.0 * b3 + b4),
    )


def steady_state(t: float) -> tuple[float, float]:
    """The steady state at reactor temperature t: its (Ca, Tc). Every t has exactly one."""
    k = K0 * math.exp(-E_OVER_R / t)
    ca = CAF * _FLOW / (_FLOW + k)
    tc = t - (_FLOW * (TF - t) + _HEAT * k * ca) / _COOL
    return ca, tc


def tracking_reward(t: float, setpoint: float) -> float:
    """exp(-|T - Tsp| / 10 K), scaled down to 0 as T climbs from 385 K to the 400 K runaway."""
    danger = min(max((t - T_PENALTY_FROM) / (T_RUNAWAY - T_PENALTY_FROM), 0.0), 1.0)
    return math.exp(-abs(t - setpoint) / 10.0) * (1.0 - danger**2)


def tc_to_action(tc: float) -> float:
    """The action that sets the coolant to tc kelvin (clipped to the action box)."""
    return float(np.clip((tc - TC_NOMINAL) / TC_SPAN, -1.0, 1.0))


def setpoint_schedule(rng: np.random.Generator, n_steps: int, dt: float) -> np.ndarray:
    """Per-step temperature setpoints (K): seeded plateaus joined by ramps of SETPOINT_RATE K/min.

    Four plateaus of 1.6-2.4 min: the first in 320-330 K, then moves of 10-35 K within 320-370 K,
    one of them to the unstable band 345-365 K.
    """
    n_segments = 4
    values = [rng.uniform(SETPOINT_LOW, 330.0)]
    unstable = rng.integers(1, n_segments)
    while len(values) < n_segments:
        low, high = (345.0, 365.0) if len(values) == unstable else (SETPOINT_LOW, SETPOINT_HIGH)
        v = rng.uniform(low, high)
        if 10.0 <= abs(v - values[-1]) <= 35.0:
            values.append(v)
    ends = np.cumsum(rng.uniform(1.6, 2.4, n_segments)) / dt
    idx = np.minimum(np.searchsorted(ends, np.arange(n_steps), side="right"), n_segments - 1)
    targets = np.asarray(values)[idx]
    out = np.empty(n_steps)
    out[0], most = targets[0], SETPOINT_RATE * dt
    for k in range(1, n_steps):
        out[k] = out[k - 1] + min(max(targets[k] - out[k - 1], -most), most)
    return out


class CSTREnv(gym.Env):
    """Hold a CSTR's temperature on a setpoint by choosing the coolant temperature."""

    metadata = {"render_modes": ["human", "rgb_array"], "render_fps": 20}  # noqa: RUF012

    def __init__(
        self,
        render_mode: str | None = None,
        step_minutes: float = 0.01,
        substeps: int = 2,
        episode_steps: int = 800,
        trend_steps: int = 300,
    ) -> None:
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode must be one of {self.metadata['render_modes']}")
        self.render_mode = render_mode
        self.step_minutes = float(step_minutes)  # not `dt`: the arena reads dt as seconds
        self.substeps = int(substeps)
        self.episode_steps = int(episode_steps)
        self.action_space = spaces.Box(-1.0, 1.0, shape=(1,), dtype=np.float32)
        self.observation_space = spaces.Box(
            np.array([0.0, -2.0, -1.0], dtype=np.float32),
            np.array([1.0, 2.0, 1.0], dtype=np.float32),
            dtype=np.float32,
        )
        self.ca, self.t, self.tc = 0.877, 324.5, TC_NOMINAL
        self.setpoints = np.full(self.episode_steps, 325.0)
        self.steps = 0
        self.history: deque[tuple[float, float, float, float]] = deque(maxlen=trend_steps)
        self._renderer: Any = None

    @property
    def setpoint(self) -> float:
        """The temperature setpoint now (K); after the schedule ends its last value holds."""
        return float(self.setpoints[min(self.steps, len(self.setpoints) - 1)])

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        """Seeded start near the stable steady state and a seeded setpoint schedule.

        `options` may give `state=(Ca, T)` and `setpoints` (one value, or one per step).
        """
        super().reset(seed=seed)
        options = options or {}
        if "state" in options:
            self.ca, self.t = (float(v) for v in options["state"])
        else:
            self.ca = 0.877 + float(self.np_random.uniform(-0.03, 0.03))
            self.t = 324.5 + float(self.np_random.uniform(-3.0, 3.0))
        if "setpoints" in options:
            sp = np.atleast_1d(np.asarray(options["setpoints"], dtype=np.float64))
            self.setpoints = np.resize(sp, self.episode_steps) if sp.size == 1 else sp
        else:
            self.setpoints = setpoint_schedule(self.np_random, self.episode_steps, self.step_minutes)
        self.tc = TC_NOMINAL
        self.steps = 0
        self.history.clear()
        self.history.append((self.t, self.ca, self.tc, self.setpoint))
        if self.render_mode == "human":
            self.render()
        return self._obs(), self._info()

    def step(self, action: Any) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        a = float(np.clip(np.asarray(action, dtype=np.float64).reshape(-1)[0], -1.0, 1.0))
        self.tc = TC_NOMINAL + TC_SPAN * a
        setpoint = self.setpoint
        h = self.step_minutes / self.substeps
        ca, t = self.ca, self.t
        for _ in range(self.substeps):
            ca, t = rk4_step(ca, t, self.tc, h)
            if t >= T_RUNAWAY or not math.isfinite(t):
                break
        self.ca, self.t = min(max(ca, 0.0), CAF), t
        self.steps += 1
        terminated = not (self.t < T_RUNAWAY)
        reward = 0.0 if terminated else tracking_reward(self.t, setpoint)
        self.history.append((self.t, self.ca, self.tc, self.setpoint))
        if self.render_mode == "human":
            self.render()
        return self._obs(), float(reward), terminated, False, self._info()

    def _obs(self) -> np.ndarray:
        obs = np.array(
            [self.ca, (self.t - 350.0) / 50.0, (self.setpoint - 350.0) / 50.0], dtype=np.float32
        )
        return np.clip(obs, self.observation_space.low, self.observation_space.high)

    def _info(self) -> dict[str, Any]:
        return {"Ca": self.ca, "T": self.t, "Tc": self.tc, "T_setpoint": self.setpoint}

    def render(self) -> np.ndarray | None:
        if self.render_mode is None:
            gym.logger.warn(
                'render() without a render_mode: make the env with render_mode="rgb_array"'
            )
            return None
        if self._renderer is None:
            from gesture_gym.envs.cstr_render import CSTRRenderer

            self._renderer = CSTRRenderer(self.render_mode, self.metadata["render_fps"])
        return self._renderer.draw(self.snapshot())

    def snapshot(self):
        """The state and its trends as plain numbers, for the renderer."""
        from gesture_gym.envs.cstr_render import Snapshot

        hist = np.asarray(self.history, dtype=np.float64).reshape(-1, 4)
        return Snapshot(self.t, self.ca, self.tc, self.setpoint, self.steps, self.step_minutes, hist,
                        self.history.maxlen or len(hist))

    def close(self) -> None:
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None
