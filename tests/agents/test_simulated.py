"""The bench's simulated student (#27): seeded, sees late by its reaction, plays worse the later it sees."""

from __future__ import annotations

import numpy as np

from gesture_gym.agents.simulated import SimulatedPlayer, Style
from gesture_gym.envs import make


def episode(player: SimulatedPlayer, seed: int, steps: int = 200) -> float:
    env = make("pendulum")
    obs, _ = env.reset(seed=seed)
    total = 0.0
    player.reset()
    for _ in range(steps):
        obs, reward, *_ = env.step(player(obs))
        total += float(reward)
    env.close()
    return total


def test_the_same_seed_plays_the_same_and_another_differs() -> None:
    a, b, c = (SimulatedPlayer(100, seed=s) for s in (7, 7, 8))
    assert episode(a, 1) == episode(b, 1) != episode(c, 1)


def test_it_acts_on_what_it_saw_its_reaction_ago() -> None:
    quiet = Style(noise=0.0)
    p = SimulatedPlayer(150, seed=0, style=quiet)  # 3 steps of 50 ms
    assert p.steps == 3
    seen = [np.array([np.cos(th), np.sin(th), w], np.float32) for th, w in
            ((0.1, 0.0), (-0.2, 1.0), (0.3, -2.0), (3.0, 0.5), (-3.0, -0.5), (0.05, 0.2))]
    out = [float(p(o)[0]) for o in seen]
    want = [np.clip(p.intent(seen[max(0, k - 3)]), -2, 2) for k in range(len(seen))]
    assert np.allclose(out, want, atol=1e-6)
    assert out[3] == out[0] and out[4] != out[3]  # the swing at step 3 is first seen at step 6


def test_motor_noise_has_the_spread_it_is_given() -> None:
    p = SimulatedPlayer(0, seed=3, style=Style(noise=0.2))
    upright = np.array([1.0, 0.0, 0.0], np.float32)  # the rule wants no torque here
    pushes = np.array([float(p(upright)[0]) for _ in range(4000)]) / 2.0
    assert abs(pushes.std() - 0.2) < 0.03 and abs(pushes.mean()) < 0.05


def test_it_swings_up_and_balances_and_a_slower_one_does_worse() -> None:
    quick = np.mean([episode(SimulatedPlayer(0, seed=s), 1000 + s) for s in range(4)])
    slow = np.mean([episode(SimulatedPlayer(300, seed=s), 1000 + s) for s in range(4)])
    assert quick > -400 > slow  # doing nothing scores about -1200 on these starts
