"""Keep a classroom comfortable for the least energy: a heat pump on a 3R2C building model.

The building, its weather and its heat pump are in `hvac_model` (the physics, each value with its
source). This module is the Gymnasium env over it.
"""

from __future__ import annotations

import math
from collections import deque
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from gesture_gym.envs import hvac_model as m

W_COMFORT = 1.0  # cost units per K*h outside the comfort band
STEPS_PER_DAY = 288
MAX_SUBSTEPS = 100  # RK4 steps per 5-minute step: 2 are exact to 1e-4 K; 10**9 would never return


def _action(action: Any) -> float:
    """The heat pump's share in [-1, 1] from a one-value action; NaN, None, several or no values refused."""
    try:
        a = np.asarray(action, dtype=np.float64).reshape(-1)
    except (TypeError, ValueError):
        raise ValueError(f"the HVAC action is one number in [-1, 1], not {action!r:.40}") from None
    if a.size != 1 or not np.isfinite(a[0]):
        raise ValueError(f"the HVAC action is one finite number in [-1, 1], not {action!r:.40}")
    return float(np.clip(a[0], -1.0, 1.0))


def _state(state: Any) -> tuple[float, float]:
    """(T_in, T_m) from reset's options: two finite temperatures, -40..60 degC."""
    try:
        t_in, t_m = (float(v) for v in state)
    except (TypeError, ValueError):
        raise ValueError(f"options['state'] is (T_in, T_m) in degC, not {state!r:.40}") from None
    if not all(math.isfinite(v) and -40.0 <= v <= 60.0 for v in (t_in, t_m)):
        raise ValueError(f"options['state'] temperatures must be -40..60 degC, not {state!r:.40}")
    return t_in, t_m


class HVACEnv(gym.Env):
    """Heat or cool a classroom through a school day, trading comfort against the electricity bill.

    ## Action space
    `Box(-1, 1, (1,))`: the heat pump's electric power as a share of its 1.5 kW, heating when positive,
    cooling when negative (a thermostat knob from "full cool" to "full heat"). The heat delivered is
    the power times the COP (heating) or EER (cooling) at the moment's indoor and outdoor
    temperatures: about 3-4.5 in this weather.

    ## Observation space
    `Box((7,))`, each entry within about [-1, 1]:
    `[(T_in - 22)/10, (T_m - 22)/10, (T_out - 10)/20, sin(2 pi h/24), cos(2 pi h/24), occupied, price/0.36]`
    with T_in the indoor air, T_m the building's mass (walls, floor, roof slab), T_out outdoors (degC),
    h the hour of day, occupied 0 or 1, price per kWh. Physical values are in `info`.

    ## Rewards
    Each 5-minute step: `-(W_COMFORT * discomfort + cost)` where discomfort is the K*h the air spends
    outside the comfort band (20-24 degC while the class is in, 08:00-16:00; 16-28 degC while empty)
    and cost is the electric kWh times the time-of-use price (0.12 at night 22-07, 0.36 at the peaks
    07-10 and 17-21, 0.24 otherwise). W_COMFORT = 1 per K*h: one degree too cold through a lesson costs
    as much as about 4 kWh at peak price, the heat pump's whole output for 2.7 hours, so comfort is
    never traded away for small savings, while a night's pre-heating at a third of the peak price pays.
    A day of the on/off thermostat costs about 1-3 of each (see the README's HVAC table).

    ## Starting state
    Midnight of a seeded day: the day's mean outdoor temperature 0-18 degC with a 3-6 K swing peaking at
    15:00, hourly noise and a clearness 0.15-1 for the sun; indoor air at 15-19 degC, the mass
    0-1 K colder. `options` may give `state=(T_in, T_m)`.

    ## Episode end
    Never terminates; truncates itself after `days` days (288 steps a day).

    ## Arguments
    `days` (1 or 2) and `step_minutes` (5); `render_mode` "rgb_array" or "human" (10 steps a
    second: a school day in 29 s).
    """

    metadata = {"render_modes": ["human", "rgb_array"], "render_fps": 10}  # noqa: RUF012

    def __init__(
        self, render_mode: str | None = None, days: int = 1, step_minutes: float = 5.0,
        substeps: int = 2, trend_steps: int = STEPS_PER_DAY,
    ) -> None:
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode must be one of {self.metadata['render_modes']}")
        if int(days) not in (1, 2) or not 0.5 <= float(step_minutes) <= 30.0 \
                or not 1 <= int(substeps) <= MAX_SUBSTEPS:
            raise ValueError(f"days must be 1 or 2, step_minutes 0.5-30, substeps 1-{MAX_SUBSTEPS}")
        self.render_mode = render_mode
        self.days = int(days)
        self.step_minutes = float(step_minutes)  # not `dt`: the arena reads dt as seconds
        self.substeps = int(substeps)
        self.episode_steps = round(self.days * 24 * 60 / self.step_minutes)
        self.action_space = spaces.Box(-1.0, 1.0, shape=(1,), dtype=np.float32)
        high = np.array([3.0, 3.0, 3.0, 1.0, 1.0, 1.0, 1.0], dtype=np.float32)
        low = np.array([-3.0, -3.0, -3.0, -1.0, -1.0, 0.0, 0.0], dtype=np.float32)
        self.observation_space = spaces.Box(low, high, dtype=np.float32)
        self.day = m.Day(t_out=np.full(25, 10.0), clearness=0.5)
        self.t_in, self.t_m, self.steps = 18.0, 17.5, 0
        self.last: dict[str, float] = {}
        self.ledger: dict[str, float] = {}  # J brought into the building by each flow this episode
        self.history: deque[tuple[float, ...]] = deque(maxlen=trend_steps)
        self._renderer: Any = None

    @property
    def hour(self) -> float:
        """Hours since the episode's midnight."""
        return self.steps * self.step_minutes / 60.0

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        """A seeded day and indoor start; `options` may give `state=(T_in, T_m)`."""
        if options is not None and not isinstance(options, dict):
            raise ValueError(f"options must be a dict such as {{'state': (18.0, 17.5)}}, not {options!r:.40}")
        super().reset(seed=seed)
        options = options or {}
        self.day = m.seeded_day(self.np_random)
        self.t_in = float(self.np_random.uniform(15.0, 19.0))
        self.t_m = self.t_in - float(self.np_random.uniform(0.0, 1.0))
        if "state" in options:
            self.t_in, self.t_m = _state(options["state"])
        self.steps = 0
        self.ledger = dict.fromkeys(m.EXTERNAL_FLOWS, 0.0)
        self.last = {"power_kw": 0.0, "heat_kw": 0.0, "energy_kwh": 0.0, "cost": 0.0, "discomfort_kh": 0.0}
        self.history.clear()
        self._remember()
        if self.render_mode == "human":
            self.render()
        return self._obs(), self._info()

    def step(self, action: Any) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        a = _action(action)  # one finite value, or ValueError before the state is touched
        hour0 = self.hour
        electric, q_hp = m.heat_pump(a, self.t_in, self.day.outdoor(hour0))
        occ = m.occupied(hour0)
        h = self.step_minutes * 60.0 / self.substeps
        discomfort = 0.0
        for k in range(self.substeps):
            t0 = hour0 + k * h / 3600.0
            self.t_in, self.t_m = self._rk4(t0, h, q_hp, occ)
            low, high = m.comfort_band(hour0)
            discomfort += (max(low - self.t_in, 0.0) + max(self.t_in - high, 0.0)) * h / 3600.0
        energy = electric * self.step_minutes / 60.0 / 1000.0
        cost = energy * m.price(hour0)
        self.steps += 1
        reward = -(W_COMFORT * discomfort + cost)
        self.last = {"power_kw": math.copysign(electric, a) / 1000.0, "heat_kw": q_hp / 1000.0,
                     "energy_kwh": energy, "cost": cost, "discomfort_kh": discomfort}
        self._remember()
        if self.render_mode == "human":
            self.render()
        truncated = self.steps >= self.episode_steps
        return self._obs(), float(reward), False, truncated, self._info()

    def _rk4(self, hour: float, h: float, q_hp: float, occ: bool) -> tuple[float, float]:
        """One RK4 step of h seconds from `hour`; weather at each stage's time, heat pump held."""

        stages: list[m.Flows] = []

        def f(t_in: float, t_m: float, dt: float) -> tuple[float, float]:
            at = hour + dt / 3600.0
            stages.append(m.flows(t_in, t_m, self.day.outdoor(at), q_hp, self.day.solar(at), occ))
            return stages[-1].derivatives()

        x, y = self.t_in, self.t_m
        a1, b1 = f(x, y, 0.0)
        a2, b2 = f(x + 0.5 * h * a1, y + 0.5 * h * b1, 0.5 * h)
        a3, b3 = f(x + 0.5 * h * a2, y + 0.5 * h * b2, 0.5 * h)
        a4, b4 = f(x + h * a3, y + h * b3, h)
        for name in self.ledger:  # the heat each flow brought in over the step, RK4-weighted
            values = [getattr(s, name) for s in stages]
            self.ledger[name] += h / 6.0 * (values[0] + 2 * values[1] + 2 * values[2] + values[3])
        return x + h / 6.0 * (a1 + 2 * a2 + 2 * a3 + a4), y + h / 6.0 * (b1 + 2 * b2 + 2 * b3 + b4)

    def _remember(self) -> None:
        low, high = m.comfort_band(self.hour)
        self.history.append((self.hour, self.t_in, self.day.outdoor(self.hour), low, high,
                             m.price(self.hour), self.last["power_kw"]))

    def _obs(self) -> np.ndarray:
        h, t_out = self.hour, self.day.outdoor(self.hour)
        angle = 2.0 * math.pi * (h % 24.0) / 24.0
        obs = np.array([(self.t_in - 22.0) / 10.0, (self.t_m - 22.0) / 10.0, (t_out - 10.0) / 20.0,
                        math.sin(angle), math.cos(angle), float(m.occupied(h)),
                        m.price(h) / m.PRICE_PEAK], dtype=np.float32)
        return np.clip(obs, self.observation_space.low, self.observation_space.high)

    def _info(self) -> dict[str, Any]:
        h = self.hour
        low, high = m.comfort_band(h)
        return {"T_in": self.t_in, "T_m": self.t_m, "T_out": self.day.outdoor(h), "hour": h,
                "occupied": m.occupied(h), "price": m.price(h), "comfort_low": low, "comfort_high": high,
                **self.last}

    def snapshot(self) -> dict[str, Any]:
        """What a renderer draws: the info, the sun, the trends and the day's length."""
        return {**self._info(), "solar_w": self.day.solar(self.hour), "history": list(self.history),
                "trend_capacity": self.history.maxlen, "hours": self.days * 24.0}

    def render(self) -> np.ndarray | None:
        if self.render_mode is None:
            gym.logger.warn('render() without a render_mode: make the env with render_mode="rgb_array"')
            return None
        if self._renderer is None:
            from gesture_gym.envs.hvac_render import HVACRenderer

            self._renderer = HVACRenderer(self.render_mode, self.metadata["render_fps"])
        return self._renderer.draw(self.snapshot())

    def close(self) -> None:
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None
