"""The HVAC table: on/off thermostat, tuned PI and the shipped DDPG policy on the same seeded days.

    .venv/bin/python bench/hvac.py [--days 100] [--picture docs/envs/hvac.png]

Prints discomfort (K*h outside the band), energy (kWh), cost and the combined objective per
controller, means over days 1000-1099; with --picture saves a frame of the policy mid-day.
"""

from __future__ import annotations

import argparse
import os
import time

import numpy as np

os.environ.setdefault("SDL_VIDEODRIVER", "dummy")

from gesture_gym.agents.baselines.hvac import PIThermostat, Thermostat, evaluate, run_day, summary
from gesture_gym.agents.policy import load_policy, shipped_policy


class _Agent:
    """The shipped policy as a controller with reset/act."""

    def __init__(self) -> None:
        self.policy = load_policy(shipped_policy("hvac"))

    def reset(self) -> None:
        pass

    def act(self, obs: np.ndarray) -> np.ndarray:
        return self.policy.act(obs)


def picture(path: str, seed: int = 1004, steps: int = 160) -> None:
    """A frame of the shipped policy's day at step `steps`, saved atomically as a PNG."""
    import pygame

    from gesture_gym import envs
    from gesture_gym.atomic import atomic_path

    agent = _Agent()
    env = envs.make("hvac", render_mode="rgb_array")
    obs, _ = env.reset(seed=seed)
    for _ in range(steps):
        obs, *_ = env.step(agent.act(obs))
    frame = env.render()
    with atomic_path(path) as tmp:
        pygame.image.save(pygame.surfarray.make_surface(frame.transpose(1, 0, 2)), str(tmp))
    print(f"saved {path}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--days", type=int, default=100)
    parser.add_argument("--picture", default=None)
    args = parser.parse_args()
    seeds = range(1000, 1000 + args.days)
    print(f"{'controller':12s} {'discomfort K*h':>16s} {'energy kWh':>12s} {'cost':>8s} {'combined':>16s}")
    rows = {}
    for name, make in (("thermostat", Thermostat), ("PI", PIThermostat), ("DDPG", _Agent)):
        t0 = time.perf_counter()
        s = rows[name] = summary(evaluate(make, seeds))
        print(f"{name:12s} {s['discomfort_kh']:10.2f} +/- {s['discomfort_kh_std']:4.2f} "
              f"{s['energy_kwh']:12.2f} {s['cost']:8.3f} {s['combined']:9.3f} +/- {s['combined_std']:.3f}"
              f"   ({time.perf_counter() - t0:.1f} s)")
    best = min(rows["thermostat"]["combined"], rows["PI"]["combined"])
    print(f"DDPG's combined cost is {100 * (1 - rows['DDPG']['combined'] / best):.0f} % below the better "
          f"baseline's over {args.days} days")
    off = summary([run_day(lambda o: np.zeros(1, dtype=np.float32), s) for s in seeds])
    print(f"heat pump off: discomfort {off['discomfort_kh']:.2f} K*h, combined {off['combined']:.3f}")
    if args.picture:
        picture(args.picture)


if __name__ == "__main__":
    main()
