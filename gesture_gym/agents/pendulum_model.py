"""Pendulum-v1 rolled out in batches: many starts under many actors at once, in torch.

The arithmetic is Gymnasium's `PendulumEnv.step` (a float64 state, float32 observations and
actions), so a batched return equals `evaluate`'s to rounding; the polish (gesture_gym.agents.polish)
scores hundreds of thousands of steps a second with it. A delay of D steps is `DelayedAction`'s.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import gymnasium as gym
import numpy as np
import torch

from gesture_gym.agents.networks import Actor

PENDULUM_ID = "Pendulum-v1"


@dataclass(frozen=True)
class ActorLayers:
    """A population of P actors of one shape: per layer a weight (P, out, in) and a bias (P, out)."""

    weights: tuple[torch.Tensor, ...]
    biases: tuple[torch.Tensor, ...]
    scale: torch.Tensor
    offset: torch.Tensor

    def __call__(self, obs: torch.Tensor) -> torch.Tensor:
        """Actions (P, B, act_dim) for observations (P, B, obs_dim): Actor.forward, batched."""
        x = obs
        last = len(self.weights) - 1
        for i, (w, b) in enumerate(zip(self.weights, self.biases, strict=True)):
            x = torch.baddbmm(b.unsqueeze(1), x, w.transpose(1, 2))
            if i < last:
                x = torch.relu(x)
        return torch.tanh(x) * self.scale + self.offset


def flat_parameters(actor: Actor) -> torch.Tensor:
    """The actor's weights and biases as one float32 vector (the order of `actor.net`)."""
    return torch.cat([p.detach().reshape(-1) for p in actor.net.parameters()]).float()


def load_flat(actor: Actor, vector: torch.Tensor) -> None:
    """Write a vector made by `flat_parameters` back into `actor`."""
    torch.nn.utils.vector_to_parameters(vector.to(torch.float32), actor.net.parameters())


def population(actor: Actor, vectors: torch.Tensor) -> ActorLayers:
    """The P actors whose parameter vectors are the rows of `vectors` (P, n), shaped as `actor`."""
    shapes = [tuple(p.shape) for p in actor.net.parameters()]
    parts, i = [], 0
    for shape in shapes:
        k = math.prod(shape)
        parts.append(vectors[:, i:i + k].reshape(vectors.shape[0], *shape))
        i += k
    if i != vectors.shape[1]:
        raise ValueError(f"a parameter vector of {vectors.shape[1]} values does not fit this actor ({i})")
    return ActorLayers(tuple(parts[0::2]), tuple(parts[1::2]), actor.action_scale, actor.action_offset)


@dataclass(frozen=True)
class PendulumModel:
    """Pendulum-v1's constants, read from a made env; `returns` rolls out whole episodes."""

    g: float
    m: float
    length: float
    dt: float
    max_speed: float
    max_torque: float
    steps: int

    @classmethod
    def of_env(cls, env: gym.Env) -> PendulumModel:
        if env.spec is None or env.spec.id != PENDULUM_ID:
            raise ValueError(f"the batched model is of {PENDULUM_ID} only")
        u = env.unwrapped
        return cls(float(u.g), float(u.m), float(u.l), float(u.dt), float(u.max_speed),
                   float(u.max_torque), int(env.spec.max_episode_steps or 200))

    def sample_starts(self, rng: np.random.Generator, n: int) -> np.ndarray:
        """`n` starts (angle, angular velocity) drawn as `reset()` draws them."""
        return np.stack([rng.uniform(-np.pi, np.pi, n), rng.uniform(-1.0, 1.0, n)], axis=1)

    def returns(self, actors: ActorLayers, starts: np.ndarray, delay: int = 0) -> torch.Tensor:
        """Undiscounted returns (P, B) of each of P actors from each of B starts (B, 2)."""
        p = actors.weights[0].shape[0]
        th = torch.as_tensor(starts[:, 0], dtype=torch.float64).repeat(p, 1)
        thdot = torch.as_tensor(starts[:, 1], dtype=torch.float64).repeat(p, 1)
        in_flight = [torch.zeros(p, th.shape[1], 1) for _ in range(delay)]  # neutral: no torque
        total = torch.zeros_like(th)
        for _ in range(self.steps):
            obs = torch.stack([torch.cos(th), torch.sin(th), thdot], dim=-1).float()
            chosen = actors(torch.cat([obs, *in_flight], dim=-1) if delay else obs)
            chosen = chosen.clamp(-self.max_torque, self.max_torque)
            if delay:
                in_flight.append(chosen)
                chosen = in_flight.pop(0)
            u = chosen[..., 0].double()
            angle = torch.remainder(th + np.pi, 2 * np.pi) - np.pi
            total -= angle**2 + 0.1 * thdot**2 + 0.001 * u**2
            accel = 3 * self.g / (2 * self.length) * torch.sin(th) + 3.0 / (self.m * self.length**2) * u
            thdot = (thdot + accel * self.dt).clamp(-self.max_speed, self.max_speed)
            th = th + thdot * self.dt
        return total


def seeded_starts(env: gym.Env, seeds: Sequence[int]) -> np.ndarray:
    """The start state of `env.reset(seed=s)` for each seed: the episodes `evaluate` plays."""
    rows = []
    for s in seeds:
        env.reset(seed=int(s))
        rows.append(np.asarray(env.unwrapped.state, dtype=np.float64))
    return np.stack(rows)
