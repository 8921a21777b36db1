"""The replay buffer: one preallocated float32 table, a row per transition, oldest overwritten."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
import torch

F32 = np.float32


class Batch(NamedTuple):
    """Column views of a sampled batch: shapes (B, obs), (B, act), (B, 1), (B, obs), (B, 1)."""

    obs: np.ndarray
    action: np.ndarray
    reward: np.ndarray
    next_obs: np.ndarray
    terminal: np.ndarray  # 1.0 where the next state has no future value (not a time limit);
    # an n-step transition of k rewards: 1 - gamma^(k-1), so gamma * (1 - terminal) = gamma^k


class ReplayBuffer:
    """A ring of `capacity` rows `[obs | action | reward | next_obs | terminal]`."""

    def __init__(self, capacity: int, obs_dim: int, act_dim: int) -> None:
        if capacity < 1:
            raise ValueError("the replay buffer needs a capacity of at least 1")
        self.capacity = int(capacity)
        self.obs_dim, self.act_dim = int(obs_dim), int(act_dim)
        o, a = self.obs_dim, self.act_dim
        self._cols = (slice(0, o), slice(o, o + a), slice(o + a, o + a + 1),
                      slice(o + a + 1, 2 * o + a + 1), slice(2 * o + a + 1, 2 * o + a + 2))
        self.width = 2 * o + a + 2
        self.data = np.zeros((self.capacity, self.width), F32)
        self.pos = 0  # the row the next transition goes to
        self.size = 0
        self._batch: np.ndarray | None = None
        self._undo: list[tuple[int, np.ndarray]] | None = None  # rows overwritten since mark()
        self._mark = (0, 0)

    def __len__(self) -> int:
        return self.size

    def add(
        self, obs: np.ndarray, action: np.ndarray, reward: float, next_obs: np.ndarray,
        terminal: bool, bootstrap: float = 1.0,
    ) -> None:
        """One transition; `bootstrap`: the next state's discount beyond one gamma (gamma^(k-1)
        for an n-step transition of k rewards, gesture_gym.agents.nstep)."""
        row = self.data[self.pos]
        if self._undo is not None and self.pos < self.size:
            self._undo.append((self.pos, row.copy()))
        c = self._cols
        row[c[0]] = obs
        row[c[1]] = action
        row[c[2]] = reward
        row[c[3]] = next_obs
        row[c[4]] = 1.0 if terminal else 1.0 - bootstrap
        self.pos = (self.pos + 1) % self.capacity
        self.size = min(self.size + 1, self.capacity)

    def mark(self) -> None:
        """Remember the buffer as it is now, so that `rewind()` can bring it back."""
        self._mark = (self.pos, self.size)
        self._undo = []

    def rewind(self) -> None:
        """Undo every `add` since `mark()` (an interrupted episode leaves no trace)."""
        for pos, row in reversed(self._undo or []):
            self.data[pos] = row
        self.pos, self.size = self._mark
        self._undo = []

    def split(self, rows: np.ndarray) -> Batch:
        """Column views of a `(B, width)` table of rows."""
        return Batch(*(rows[:, c] for c in self._cols))

    def sample(self, rng: np.random.Generator, batch_size: int) -> Batch:
        """`batch_size` rows drawn uniformly with replacement (into a reused array)."""
        if self.size == 0:
            raise ValueError("cannot sample from an empty replay buffer")
        if self._batch is None or self._batch.shape[0] != batch_size:
            self._batch = np.empty((batch_size, self.width), F32)
        idx = rng.integers(0, self.size, batch_size)
        np.take(self.data, idx, axis=0, out=self._batch)
        return self.split(self._batch)

    def state_dict(self) -> dict[str, object]:
        return {"data": torch.from_numpy(self.data[: self.size].copy()), "pos": self.pos,
                "size": self.size, "capacity": self.capacity}

    def load_state_dict(self, state: dict) -> None:
        if int(state["capacity"]) != self.capacity or state["data"].shape[1] != self.width:
            raise ValueError("replay buffer state does not match this buffer's shape")
        self.size = int(state["size"])
        self.pos = int(state["pos"])
        self.data[: self.size] = state["data"].numpy()
