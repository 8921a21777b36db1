"""How long an untouched pole stands: CartPole against its gentler game preset.

    .venv/bin/python bench/presets.py [--seeds 200]

Zero force from each seeded start until the episode terminates; prints the median and quartiles of
the time to fall, in simulated seconds.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from gesture_gym import envs
from gesture_gym.envs import step_period


def fall_times(name: str, seeds: int) -> np.ndarray:
    env = envs.make(name)
    dt, zero = step_period(env), np.zeros(env.action_space.shape, dtype=np.float32)
    times = []
    for seed in range(seeds):
        env.reset(seed=seed)
        steps, done = 0, False
        while not done:
            _, _, terminated, truncated, _ = env.step(zero)
            steps, done = steps + 1, terminated or truncated
        times.append(steps * dt)
    return np.array(times)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=200)
    args = ap.parse_args()
    for name in ("cartpole", "cartpole-gentle"):
        t = fall_times(name, args.seeds)
        q1, med, q3 = np.percentile(t, [25, 50, 75])
        print(f"{name:16s} untouched pole falls after {med:.2f} s median (quartiles {q1:.2f}-{q3:.2f} s), "
              f"{args.seeds} seeds")


if __name__ == "__main__":
    main()
