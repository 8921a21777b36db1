"""n-step returns: each stored transition sums up to n rewards, r_t + gamma r_t+1 + ... +
gamma^(k-1) r_t+k-1, and bootstraps from the state k steps on with gamma^k (k = n, fewer at an
episode's end; no bootstrap after a termination). n = 1 is the plain one-step transition.

The replay buffer's terminal column carries the discount: 1 - gamma^(k-1), so that the TD target's
`gamma * (1 - terminal)` is gamma^k (0 for one step, 1 for a termination).
"""

from __future__ import annotations

from collections import deque

import numpy as np

from gesture_gym.agents.buffer import ReplayBuffer


class NStepWriter:
    """Collects one episode's steps and writes each n-step transition to the buffer as soon as
    its n rewards are in (the last ones when the episode ends)."""

    def __init__(self, buffer: ReplayBuffer, n: int, gamma: float) -> None:
        if n < 1:
            raise ValueError("n-step returns need n >= 1")
        self.buffer, self.n, self.gamma = buffer, int(n), float(gamma)
        self._pending: deque[tuple[np.ndarray, np.ndarray, float]] = deque()

    def clear(self) -> None:
        """Forget the steps of an episode that did not finish."""
        self._pending.clear()

    def add(self, obs: np.ndarray, action: np.ndarray, reward: float, next_obs: np.ndarray,
            terminal: bool, episode_end: bool) -> None:
        """One env step; `terminal`: `next_obs` has no future value; `episode_end`: the episode
        is over (terminated or truncated), so every pending transition is written now."""
        self._pending.append((np.array(obs, copy=True), np.array(action, copy=True), float(reward)))
        if episode_end:
            while self._pending:
                self._write(next_obs, terminal)
        elif len(self._pending) == self.n:
            self._write(next_obs, False)

    def _write(self, next_obs: np.ndarray, terminal: bool) -> None:
        obs, action, _ = self._pending[0]
        ret = 0.0
        for k, (_, _, r) in enumerate(self._pending):
            ret += self.gamma ** k * r
        extra = self.gamma ** (len(self._pending) - 1)  # the discount beyond the first gamma
        self.buffer.add(obs, action, ret, next_obs, terminal, bootstrap=extra)
        self._pending.popleft()
