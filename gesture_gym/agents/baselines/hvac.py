"""What a building has, to compare the HVAC agent with: an on/off thermostat and a tuned PI.

Both follow the same schedule: the occupied band's set points from an hour before the class
arrives (a fixed pre-heat, as a school's time switch does), the empty band's otherwise. Neither
knows the price or the weather forecast. `python -m gesture_gym.agents.baselines.hvac` prints their KPIs.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from gesture_gym.envs import hvac_model as m
from gesture_gym.envs.hvac import HVACEnv

PREHEAT_HOURS = 1.0
HEAT_MARGIN, COOL_MARGIN = 1.0, 0.5  # K inside the band: heat to 21, cool to 23.5 while occupied


def set_points(hour: float) -> tuple[float, float]:
    """(heat-to, cool-to) degC at `hour`, switching to the occupied band PREHEAT_HOURS early."""
    low, high = m.comfort_band(hour + PREHEAT_HOURS)
    return low + HEAT_MARGIN, high - COOL_MARGIN


def _state(obs: np.ndarray) -> tuple[float, float]:
    """(T_in degC, hour) from an HVACEnv observation."""
    hour = (np.arctan2(float(obs[3]), float(obs[4])) / (2.0 * np.pi) * 24.0) % 24.0
    return 22.0 + 10.0 * float(obs[0]), float(hour)


@dataclass
class Thermostat:
    """On/off with a hysteresis of +/- `band` K around each set point: full heat, off, or full cool."""

    band: float = 0.5
    mode: float = 0.0

    def reset(self) -> None:
        self.mode = 0.0

    def act(self, obs: np.ndarray) -> np.ndarray:
        t_in, hour = _state(obs)
        heat_to, cool_to = set_points(hour)
        if t_in < heat_to - self.band:
            self.mode = 1.0
        elif t_in > cool_to + self.band:
            self.mode = -1.0
        elif (self.mode > 0 and t_in > heat_to + self.band) or (self.mode < 0 and t_in < cool_to - self.band):
            self.mode = 0.0
        return np.array([self.mode], dtype=np.float32)


@dataclass
class PIThermostat:
    """Two PI loops (heating to the lower set point, cooling to the upper) with anti-windup.

    Output is the heat pump's share of full power. Gains from a grid search on seeds 0-19
    (`python -m gesture_gym.agents.baselines.hvac --tune`).
    """

    kp: float = 5.0  # share of full power per K of error
    ki: float = 2.5  # share of full power per K*h of integrated error
    dt_hours: float = 5.0 / 60.0
    integral: dict[str, float] = field(default_factory=lambda: {"heat": 0.0, "cool": 0.0})

    def reset(self) -> None:
        self.integral = {"heat": 0.0, "cool": 0.0}

    def _loop(self, name: str, error: float) -> float:
        """Output in [0, 1] for a positive-is-demand error; integrates only while unsaturated."""
        raw = self.kp * error + self.ki * (self.integral[name] + error * self.dt_hours)
        if 0.0 < raw < 1.0 or (raw >= 1.0) == (error < 0):
            self.integral[name] = max(self.integral[name] + error * self.dt_hours, 0.0)
        return float(np.clip(self.kp * error + self.ki * self.integral[name], 0.0, 1.0))

    def act(self, obs: np.ndarray) -> np.ndarray:
        t_in, hour = _state(obs)
        heat_to, cool_to = set_points(hour)
        heat = self._loop("heat", heat_to - t_in)
        cool = self._loop("cool", t_in - cool_to)
        return np.array([heat - cool], dtype=np.float32)


@dataclass(frozen=True)
class DayKPIs:
    """One day's key figures: discomfort (K*h occupied and total), energy (kWh), cost, combined."""

    discomfort_kh: float
    energy_kwh: float
    cost: float

    @property
    def combined(self) -> float:
        """The env's own objective: W_COMFORT * discomfort + cost (= minus the return)."""
        from gesture_gym.envs.hvac import W_COMFORT

        return W_COMFORT * self.discomfort_kh + self.cost


def run_day(policy: Callable[[np.ndarray], np.ndarray], seed: int, env: HVACEnv | None = None) -> DayKPIs:
    """Run one seeded day under `policy` (obs -> action) and add up its KPIs."""
    env = env or HVACEnv()
    obs, _ = env.reset(seed=seed)
    totals = np.zeros(3)
    truncated = False
    while not truncated:
        obs, _, _, truncated, info = env.step(policy(obs))
        totals += (info["discomfort_kh"], info["energy_kwh"], info["cost"])
    return DayKPIs(*map(float, totals))


def evaluate(make_policy: Callable[[], object], seeds: range) -> list[DayKPIs]:
    """KPIs of a fresh controller (an object with reset and act) on each seeded day."""
    env, out = HVACEnv(), []
    for seed in seeds:
        ctl = make_policy()
        ctl.reset()  # type: ignore[attr-defined]
        out.append(run_day(ctl.act, seed, env))  # type: ignore[attr-defined]
    return out


def summary(days: list[DayKPIs]) -> dict[str, float]:
    """Mean and std of each KPI over days."""
    arr = np.array([(d.discomfort_kh, d.energy_kwh, d.cost, d.combined) for d in days])
    names = ("discomfort_kh", "energy_kwh", "cost", "combined")
    return {**{n: float(arr[:, i].mean()) for i, n in enumerate(names)},
            **{f"{n}_std": float(arr[:, i].std()) for i, n in enumerate(names)}}


if __name__ == "__main__":
    import argparse

    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--tune", action="store_true", help="grid-search the PI gains on seeds 0-19")
    parser.add_argument("--seeds", type=int, default=100, help="evaluation days from seed 1000")
    args = parser.parse_args()
    if args.tune:
        best = None
        for kp in (1.0, 2.5, 5.0, 10.0, 20.0):
            for ki in (0.0, 2.5, 5.0, 10.0, 20.0):
                s = summary(evaluate(lambda kp=kp, ki=ki: PIThermostat(kp=kp, ki=ki), range(20)))
                print(f"kp {kp:4.1f} ki {ki:4.1f}: combined {s['combined']:.3f}")
                if best is None or s["combined"] < best[0]:
                    best = (s["combined"], kp, ki)
        print(f"best kp {best[1]} ki {best[2]}: {best[0]:.3f}")
    for name, make in (("thermostat", Thermostat), ("PI", PIThermostat)):
        s = summary(evaluate(make, range(1000, 1000 + args.seeds)))
        print(f"{name:10s} discomfort {s['discomfort_kh']:.2f} K*h, energy {s['energy_kwh']:.2f} kWh, "
              f"cost {s['cost']:.3f}, combined {s['combined']:.3f} +/- {s['combined_std']:.3f}")
