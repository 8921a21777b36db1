"""How long the after-round pictures take to draw with the project's pygame panels.

    .venv/bin/python bench/round_plots.py [--repeat 20]

Draws a 10 s Pendulum round of two players (trajectory plot 1200x800) and the phase portrait over a
121x81 value map (1200x640), and computes that map from a policy and critic. Prints medians in ms.
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import time
from pathlib import Path

os.environ.setdefault("SDL_VIDEODRIVER", "dummy")
REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))

import numpy as np  # noqa: E402

from gesture_gym.agents.mlp import MLP  # noqa: E402
from gesture_gym.agents.value_map import value_map  # noqa: E402
from gesture_gym.envs import make  # noqa: E402
from gesture_gym.game.classic import pendulum_controller  # noqa: E402
from gesture_gym.game.trajectory import PlayerTrack, plot_data  # noqa: E402
from gesture_gym.ui.round_plots import phase_surface, trajectory_surface  # noqa: E402


def ms(fn, repeat: int) -> float:
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append((time.perf_counter() - t0) * 1000)
    return statistics.median(times)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=20)
    args = ap.parse_args()
    act = pendulum_controller()
    tracks = []
    for player, seed in (("p1", 1), ("agent", 2)):
        env, track = make("pendulum"), PlayerTrack(player)
        obs, _ = env.reset(seed=seed)
        for k in range(200):
            a = act(obs)
            track.add(k * 0.05, obs, a)
            obs, *_ = env.step(a)
        tracks.append(track)
    data = plot_data("pendulum", tracks)
    critic = MLP([4, 128, 128, 1], np.random.default_rng(0))
    actor = MLP([3, 128, 128, 1], np.random.default_rng(1))

    def batch_act(obs: np.ndarray) -> np.ndarray:  # a 2x128 actor, as a policy file holds
        return np.tanh(actor(obs)) * 2.0

    vm = value_map(batch_act, critic)
    print(f"trajectory plot 1200x800: {ms(lambda: trajectory_surface(data), args.repeat):.1f} ms")
    print(f"phase portrait 1200x640: {ms(lambda: phase_surface(vm, data), args.repeat):.1f} ms")
    print(f"value map 121x81: {ms(lambda: value_map(batch_act, critic), args.repeat):.1f} ms"
          " (actor and critic 2x128, untrained weights)")


if __name__ == "__main__":
    main()
