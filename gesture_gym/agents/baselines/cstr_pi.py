"""A tuned PI controller for the CSTR: the baseline a DDPG policy on the reactor is compared with.

Tc = 300 K + Kp e + Ki * integral(e dt), e = Tsp - T (K, minutes), clipped to 250-350 K, with
conditional integration (the integral stops while the output is saturated in e's direction).
It knows no model: no feedforward, only the nominal coolant 300 K as bias.
Gains from a grid search on seeds 0-19 (kp 3-40, ki 0-32): return rises with kp, but above kp 12
a 0.04 min lag in the loop starts runaways; kp 12, ki 8 keeps that margin (766.5 of 800, none).
`python -m gesture_gym.agents.baselines.cstr_pi` evaluates it on held-out seeds.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from gesture_gym.envs.cstr import TC_NOMINAL, TC_SPAN, CSTREnv

TC_LOW, TC_HIGH = TC_NOMINAL - TC_SPAN, TC_NOMINAL + TC_SPAN


@dataclass
class PIController:
    """PI on reactor temperature with anti-windup; `act(obs)` is a policy on CSTREnv observations."""

    kp: float = 12.0  # K of coolant per K of error
    ki: float = 8.0  # K of coolant per K·min of integrated error
    dt: float = 0.01  # min, the env's step
    integral: float = 0.0

    def reset(self) -> None:
        self.integral = 0.0

    def tc(self, t: float, setpoint: float) -> float:
        """The coolant temperature (K) for reactor temperature t and setpoint (K); updates state."""
        e = setpoint - t
        raw = TC_NOMINAL + self.kp * e + self.ki * (self.integral + e * self.dt)
        if TC_LOW < raw < TC_HIGH or (raw >= TC_HIGH) == (e < 0):
            self.integral += e * self.dt
        return float(np.clip(TC_NOMINAL + self.kp * e + self.ki * self.integral, TC_LOW, TC_HIGH))

    def act(self, obs: np.ndarray) -> np.ndarray:
        """The env action for a CSTREnv observation [Ca, (T-350)/50, (Tsp-350)/50]."""
        t, setpoint = 350.0 + 50.0 * float(obs[1]), 350.0 + 50.0 * float(obs[2])
        return np.array([(self.tc(t, setpoint) - TC_NOMINAL) / TC_SPAN], dtype=np.float32)


def episode_return(
    policy: Callable[[np.ndarray], np.ndarray],
    seed: int,
    env: CSTREnv | None = None,
    delay: int = 0,
) -> tuple[float, bool]:
    """Return of one seeded episode under `policy` (obs -> action), and whether it ran away.

    `delay` steps of loop lag (as a player's reaction adds) apply each action that many steps late.
    """
    env = env or CSTREnv()
    obs, _ = env.reset(seed=seed)
    queue = [np.zeros(1, np.float32)] * delay
    total = 0.0
    for _ in range(env.episode_steps):
        queue.append(policy(obs))
        obs, reward, terminated, _, _ = env.step(queue.pop(0))
        total += reward
        if terminated:
            return total, True
    return total, False


def evaluate(
    seeds: range, kp: float = 12.0, ki: float = 8.0, delay: int = 0
) -> tuple[float, float, int]:
    """Mean and std of the PI's return over `seeds`, and how many episodes ran away."""
    env = CSTREnv()
    results = []
    for seed in seeds:
        pi = PIController(kp, ki, env.step_minutes)
        results.append(episode_return(pi.act, seed, env, delay))
    returns = np.array([r for r, _ in results])
    return float(returns.mean()), float(returns.std()), sum(ran for _, ran in results)


if __name__ == "__main__":
    held_out = range(100, 150)
    const = [episode_return(lambda obs: np.zeros(1, np.float32), s) for s in held_out]
    print(f"Tc held at 300 K over seeds 100-149: {np.mean([r for r, _ in const]):.1f}, "
          f"runaways {sum(ran for _, ran in const)} (best possible: 800)")
    for delay in (0, 4, 8):
        mean, std, runaways = evaluate(held_out, delay=delay)
        print(f"PI (kp 12, ki 8), {delay * 0.01:.2f} min loop delay: {mean:.1f} +/- {std:.1f}, "
              f"runaways {runaways} of {len(held_out)}")
