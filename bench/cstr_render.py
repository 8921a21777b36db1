"""The CSTR picture: render time (640x640) and a frame saved (docs/cstr.png).

    .venv/bin/python bench/cstr_render.py [out.png]

Mid-episode under a PI with a hand's lag and jitter, so the trends wobble as a player's do.
"""

from __future__ import annotations

import os
import sys
import time

import numpy as np

os.environ.setdefault("SDL_VIDEODRIVER", "dummy")
import pygame

from gesture_gym.agents.baselines.cstr_pi import PIController
from gesture_gym.atomic import atomic_path
from gesture_gym.envs.cstr import CSTREnv
from gesture_gym.envs.cstr_render import HEIGHT, WIDTH


def main() -> None:
    """Time 200 renders, print the median and p95, and save one frame."""
    env = CSTREnv(render_mode="rgb_array")
    obs, _ = env.reset(seed=2)
    pi, rng = PIController(kp=7.0, ki=2.0), np.random.default_rng(0)
    queue, hand = [np.zeros(1)] * 3, np.zeros(1)
    for _ in range(480):
        queue.append(pi.act(obs))
        hand = 0.7 * hand + 0.3 * (queue.pop(0) + rng.normal(0.0, 0.03))
        obs, *_ = env.step(hand.astype(np.float32))
    frame = env.render()
    times = []
    for _ in range(200):
        t0 = time.perf_counter()
        env.render()
        times.append(time.perf_counter() - t0)
    print(f"render {WIDTH}x{HEIGHT}: median {np.median(times) * 1e3:.2f} ms, "
          f"p95 {np.percentile(times, 95) * 1e3:.2f} ms over 200 frames")
    out = sys.argv[1] if len(sys.argv) > 1 else "docs/cstr.png"
    with atomic_path(out) as tmp:
        pygame.image.save(pygame.surfarray.make_surface(frame.transpose(1, 0, 2)), str(tmp))
    print(f"saved {out} (T {env.t:.1f} K, setpoint {env.setpoint:.1f} K)")


if __name__ == "__main__":
    main()
