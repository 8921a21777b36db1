"""A fair agent: delays counted in env steps, a training wrapper whose actions reach the env late
(the actions still in flight are in the observation), and a delayed actor for play.

An action delay of D steps and an observation delay of D steps pose the same problem: a state, then
the D actions already on their way from it, then the choice. So a policy trained under
`DelayedAction(env, D)` plays through `DelayedActor(act, D)` (which sees D steps late) unchanged.
"""

from __future__ import annotations

import math
from collections import deque
from collections.abc import Callable
from typing import Any

import gymnasium as gym
import numpy as np

FloatArray = np.ndarray


def delay_steps(ms: float, dt: float) -> int:
    """`ms` milliseconds in whole env steps of `dt` seconds (rounded half up)."""
    if ms < 0:
        raise ValueError("a delay cannot be negative")
    return math.floor(ms / (1000.0 * dt) + 0.5)


def neutral_action(space: gym.spaces.Box) -> FloatArray:
    """The middle of a Box action space (no torque, no force, Tc 300 K): what is 'in flight' at a
    start, before any action was chosen."""
    return ((space.low + space.high) / 2).astype(np.float32)


def manifest_delay(manifest: dict[str, Any]) -> int:
    """The delay in steps a policy was trained under (0 for an ordinary policy)."""
    hyper = manifest.get("hyperparameters") or {}
    return int(hyper.get("delay_steps", 0) or 0)


class DelayedAction(gym.Wrapper):
    """Each action reaches the env `steps` steps after it is chosen; the observation is the env's
    followed by the actions in flight, oldest first (neutral ones after a reset)."""

    def __init__(self, env: gym.Env, steps: int) -> None:
        super().__init__(env)
        space = env.action_space
        if not isinstance(space, gym.spaces.Box) or not isinstance(env.observation_space,
                                                                   gym.spaces.Box):
            raise ValueError("DelayedAction needs Box observation and action spaces")
        if steps < 0:
            raise ValueError("a delay cannot be negative")
        self.steps = int(steps)
        self._neutral = neutral_action(space)
        obs = env.observation_space
        reps = self.steps
        self.observation_space = gym.spaces.Box(
            np.concatenate([obs.low.ravel(), np.tile(space.low.ravel(), reps)]).astype(np.float32),
            np.concatenate([obs.high.ravel(), np.tile(space.high.ravel(), reps)]).astype(np.float32),
            dtype=np.float32)
        self._queue: deque[FloatArray] = deque()

    def _observe(self, obs: FloatArray) -> FloatArray:
        parts = [np.asarray(obs, np.float32).ravel(), *self._queue]
        return np.concatenate(parts).astype(np.float32)

    def reset(self, **kwargs: Any) -> tuple[FloatArray, dict[str, Any]]:
        obs, info = self.env.reset(**kwargs)
        self._queue = deque(self._neutral.copy() for _ in range(self.steps))
        return self._observe(obs), info

    def step(self, action: Any) -> tuple[FloatArray, float, bool, bool, dict[str, Any]]:
        space = self.env.action_space
        chosen = np.clip(np.asarray(action, np.float32).reshape(space.shape), space.low, space.high)
        self._queue.append(chosen)
        applied = self._queue.popleft()
        obs, reward, terminated, truncated, info = self.env.step(applied)
        info = {**info, "applied_action": applied}
        return self._observe(obs), float(reward), terminated, truncated, info


class DelayedActor:
    """`act` playing on what it saw `steps` env steps ago; with `augmented`, it is also given the
    actions it chose since (a policy trained under DelayedAction). Call `reset()` at a new episode."""

    def __init__(self, act: Callable[[FloatArray], Any], steps: int, neutral: FloatArray,
                 augmented: bool = False) -> None:
        if steps < 0:
            raise ValueError("a delay cannot be negative")
        self.act, self.steps, self.augmented = act, int(steps), augmented
        self.neutral = np.asarray(neutral, np.float32).ravel()
        self.reset()

    def reset(self) -> None:
        self._seen: deque[FloatArray] = deque(maxlen=self.steps + 1)
        self._actions: deque[FloatArray] = deque(
            (self.neutral.copy() for _ in range(self.steps)), maxlen=max(self.steps, 1))

    @property
    def seen(self) -> FloatArray | None:
        """The observation the agent acts on now (None before the first)."""
        return self._seen[0] if self._seen else None

    def __call__(self, obs: FloatArray) -> FloatArray:
        self._seen.append(np.asarray(obs, np.float32).ravel().copy())
        x = self._seen[0]  # D steps old once D + 1 have been seen; the first one before that
        if self.augmented and self.steps:
            x = np.concatenate([x, *self._actions])
        a = np.asarray(self.act(x), np.float32).ravel()
        if self.steps:
            self._actions.append(a.copy())
        return a


def evaluate_delayed(act: Callable[[FloatArray], Any], make_env: Callable[[], gym.Env], steps: int,
                     augmented: bool = False, episodes: int = 100, seed: int = 1000):
    """`gesture_gym.agents.evaluate.evaluate` for an agent that sees `steps` env steps late."""
    from gesture_gym.agents.evaluate import evaluate

    probe = make_env()
    actor = DelayedActor(act, steps, neutral_action(probe.action_space), augmented)
    probe.close()
    return evaluate(actor, make_env, episodes, seed, on_reset=actor.reset)
