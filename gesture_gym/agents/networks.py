"""The actor as a torch module: the form a policy file is loaded into and played from."""

from __future__ import annotations

import itertools
from collections.abc import Sequence

import numpy as np
import torch
from torch import nn


class Actor(nn.Module):
    """obs -> Linear/ReLU x len(hidden) -> Linear -> tanh, rescaled to the action space."""

    def __init__(
        self, obs_dim: int, act_dim: int, hidden: Sequence[int], low: Sequence[float],
        high: Sequence[float],
    ) -> None:
        super().__init__()
        sizes = [int(obs_dim), *(int(h) for h in hidden), int(act_dim)]
        layers: list[nn.Module] = []
        for i, (a, b) in enumerate(itertools.pairwise(sizes)):
            layers.append(nn.Linear(a, b))
            if i < len(sizes) - 2:
                layers.append(nn.ReLU())
        self.net = nn.Sequential(*layers)
        low_t = torch.as_tensor(np.asarray(low, np.float32).reshape(-1))
        high_t = torch.as_tensor(np.asarray(high, np.float32).reshape(-1))
        self.register_buffer("action_scale", (high_t - low_t) / 2)
        self.register_buffer("action_offset", (high_t + low_t) / 2)

    def forward(self, obs: torch.Tensor) -> torch.Tensor:
        return torch.tanh(self.net(obs)) * self.action_scale + self.action_offset
