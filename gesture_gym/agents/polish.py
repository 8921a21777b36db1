"""Polish a trained actor by evolution strategies on its return (Salimans et al. 2017).

DDPG leaves a Pendulum policy a few points short of the best on a handful of starts where one
step's timing decides two swings or three (see the README's "The master"). The polish searches the
actor's weights directly: each generation perturbs them by `sigma` times Gaussian noise in
antithetic pairs, scores every perturbed actor on the same fresh random starts (gesture_gym.agents.
pendulum_model), steps Adam along the rank-weighted noise, and keeps the weights of the best
validation (seeds apart from the evaluation's).
"""

from __future__ import annotations

import copy
from collections.abc import Iterator
from dataclasses import dataclass

import numpy as np
import torch

from gesture_gym.agents.networks import Actor
from gesture_gym.agents.pendulum_model import PendulumModel, flat_parameters, load_flat, population
from gesture_gym.agents.polish_config import PolishConfig


def centered_ranks(x: torch.Tensor) -> torch.Tensor:
    """Ranks of `x` scaled to [-0.5, 0.5] (ties broken by position): fitness shaping."""
    if x.numel() < 2:
        return torch.zeros_like(x, dtype=torch.float32)
    ranks = torch.empty(x.numel(), dtype=torch.float32)
    ranks[torch.argsort(x, stable=True)] = torch.arange(x.numel(), dtype=torch.float32)
    return ranks / (x.numel() - 1) - 0.5


def ascent(noise: torch.Tensor, plus: torch.Tensor, minus: torch.Tensor, sigma: float) -> torch.Tensor:
    """The ES estimate of the fitness gradient from pairs (theta + sigma e, theta - sigma e):
    rank-shaped differences weighting each noise row `e` of `noise` (pairs, n)."""
    ranks = centered_ranks(torch.cat([plus, minus]))
    weights = ranks[: len(plus)] - ranks[len(plus):]
    return (weights @ noise) / (2 * len(plus) * sigma)


class AdamAscent:
    """Adam (Kingma and Ba 2015) on one parameter vector, stepping up the given direction."""

    def __init__(self, size: int, lr: float, beta1: float = 0.9, beta2: float = 0.999) -> None:
        self.lr, self.beta1, self.beta2 = lr, beta1, beta2
        self.m = torch.zeros(size)
        self.v = torch.zeros(size)
        self.t = 0

    def step(self, theta: torch.Tensor, direction: torch.Tensor) -> torch.Tensor:
        self.t += 1
        self.m = self.beta1 * self.m + (1 - self.beta1) * direction
        self.v = self.beta2 * self.v + (1 - self.beta2) * direction**2
        m_hat = self.m / (1 - self.beta1**self.t)
        v_hat = self.v / (1 - self.beta2**self.t)
        return theta + self.lr * m_hat / (v_hat.sqrt() + 1e-8)


@dataclass(frozen=True)
class PolishStats:
    """One generation: the mean return of its perturbed actors; the validation when it ran."""

    generation: int
    population_mean: float
    validation: float | None
    best_validation: float
    best_generation: int

    def to_row(self) -> dict[str, object]:
        val = "" if self.validation is None else round(self.validation, 4)
        return {"generation": self.generation, "population_mean": round(self.population_mean, 4),
                "validation_mean": val, "best_validation_mean": round(self.best_validation, 4),
                "best_generation": self.best_generation}


class Polisher:
    """ES on `actor`'s weights under `model` (the actor is left as it was; `best_state()` is the
    kept one). Seeded: the same seed, actor and config give the same weights."""

    def __init__(self, actor: Actor, model: PendulumModel, config: PolishConfig, seed: int,
                 val_starts: np.ndarray, delay: int = 0) -> None:
        self.actor, self.model, self.config, self.delay = actor, model, config, int(delay)
        self.theta = flat_parameters(actor)
        self.val_starts = val_starts
        self.rng = np.random.default_rng([int(seed), 0x9011])
        self.noise_gen = torch.Generator().manual_seed(int(seed) * 7919 + 17)
        self.adam = AdamAscent(self.theta.numel(), config.lr)
        self.generation = 0
        self.start_validation = self.validate(self.theta)
        self.best = (self.start_validation, self.theta.clone(), 0)
        self._stop = False

    def request_stop(self) -> None:
        self._stop = True

    def mean_returns(self, vectors: torch.Tensor, starts: np.ndarray) -> torch.Tensor:
        return self.model.returns(population(self.actor, vectors), starts, self.delay).mean(dim=1)

    def validate(self, theta: torch.Tensor) -> float:
        return float(self.mean_returns(theta.unsqueeze(0), self.val_starts)[0])

    def step(self) -> PolishStats:
        c = self.config
        starts = self.model.sample_starts(self.rng, c.starts)
        noise = torch.randn(c.pairs, self.theta.numel(), generator=self.noise_gen)
        scores = self.mean_returns(torch.cat([self.theta + c.sigma * noise,
                                              self.theta - c.sigma * noise]), starts)
        self.theta = self.adam.step(self.theta, ascent(noise, scores[: c.pairs], scores[c.pairs:],
                                                       c.sigma))
        self.generation += 1
        val = None
        if self.generation % c.every == 0 or self.generation == c.generations:
            val = self.validate(self.theta)
            if val > self.best[0]:
                self.best = (val, self.theta.clone(), self.generation)
        return PolishStats(self.generation, float(scores.mean()), val, self.best[0], self.best[2])

    def run(self) -> Iterator[PolishStats]:
        while self.generation < self.config.generations and not self._stop:
            yield self.step()

    def best_state(self) -> dict[str, torch.Tensor]:
        """The actor's state dict with the best validation's weights (the start's if none beat it)."""
        kept = copy.deepcopy(self.actor)
        load_flat(kept, self.best[1])
        return {k: v.detach().clone() for k, v in kept.state_dict().items()}

    def record(self) -> dict[str, object]:
        """What the manifest keeps of the polish."""
        return {"method": "evolution strategies (antithetic pairs, centered ranks, Adam)",
                "model": "Pendulum-v1 batched (gesture_gym.agents.pendulum_model)",
                "config": self.config.to_dict(), "generations_run": self.generation,
                "delay_steps": self.delay,
                "validation_before": round(self.start_validation, 4),
                "kept_generation": self.best[2], "validation_after": round(self.best[0], 4)}

