"""The class clone: behaviour cloning of the humans' observation -> action pairs into our actor network.

Episodes (not steps) are split into training and held-out ones, so no held-out step has a near twin in
training; a quarter of the training episodes (or, with too few, of the steps) stops the fit early and
its best weights are kept, the untrained start (the training actions' mean) among them.
Pure numbers in, an Actor out: the dataset reading and the files live in gesture_gym/commands/clone.py.
"""

from __future__ import annotations

import copy
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
import torch

from gesture_gym.agents.networks import Actor


@dataclass(frozen=True)
class CloneConfig:
    """How the clone is fitted (every field is in its manifest)."""

    hidden: tuple[int, ...] = (64, 64)
    lr: float = 1e-3
    batch: int = 256
    max_epochs: int = 400
    patience: int = 30  # epochs without a better validation error before stopping
    held_out: float = 0.25  # share of episodes kept out of training, to measure the clone on
    validation: float = 0.25  # share of the training episodes (of its steps, with under 3) that stop the fit
    weight_decay: float = 1e-4
    seed: int = 0
    best_share: float = 1.0  # filtered cloning: learn from only this share of episodes, best returns first
    min_gain: float = 0.02  # a trained epoch must beat the constant start's validation error by this share


@dataclass
class Split:
    """Which episodes train the clone and which measure it."""

    train: list[int]
    held_out: list[int]


@dataclass
class CloneResult:
    actor: Actor
    split: Split
    epochs: int
    best_epoch: int
    train_mse: float
    validation_mse: float
    held_out_mse: float  # the clone's error on the held-out episodes' actions
    baseline_mse: float  # a constant action (the training actions' mean) on the same
    used_episodes: list[int] = field(default_factory=list)


def split_episodes(n: int, held_out: float, seed: int) -> Split:
    """A seeded split of episodes 0..n-1: at least one held out and one for training (n >= 2)."""
    if n < 2:
        raise ValueError("cloning needs at least two episodes (one to learn from, one to check on)")
    order = np.random.default_rng(seed).permutation(n).tolist()
    k = min(n - 1, max(1, round(held_out * n)))
    return Split(sorted(order[k:]), sorted(order[:k]))


def best_episodes(returns: Sequence[float], candidates: Sequence[int], share: float) -> list[int]:
    """The `share` of `candidates` with the best returns (at least one), in episode order."""
    k = max(1, round(share * len(candidates)))
    ranked = sorted(candidates, key=lambda i: returns[i], reverse=True)
    return sorted(ranked[:k])


def _validation(used: list[int], obs: Sequence[np.ndarray], share: float, rng) -> tuple[np.ndarray, np.ndarray]:
    """Row indices (into the used episodes' rows) that train, and that stop the fit: a `share` of the
    training episodes (at least one) when there are three or more, else that share of the steps."""
    starts = np.cumsum([0] + [len(obs[i]) for i in used])
    rows = [np.arange(starts[k], starts[k + 1]) for k in range(len(used))]
    if len(used) >= 3:
        val_eps = set(rng.permutation(len(used))[:max(1, round(share * len(used)))].tolist())
        return (np.concatenate([r for k, r in enumerate(rows) if k not in val_eps]),
                np.concatenate([r for k, r in enumerate(rows) if k in val_eps]))
    perm = rng.permutation(int(starts[-1]))
    n_val = max(1, round(share * len(perm)))
    return perm[n_val:], perm[:n_val]


def _start_at_the_mean(actor: Actor, mean: np.ndarray) -> None:
    """The untrained net answers the training actions' mean everywhere: epoch 0 is the constant."""
    last = actor.net[-1]
    unit = (torch.as_tensor(mean) - actor.action_offset) / actor.action_scale
    with torch.no_grad():
        last.weight.zero_()
        last.bias.copy_(torch.atanh(unit.clamp(-0.999, 0.999)))


def _fold_inputs(actor: Actor, mu: np.ndarray, sd: np.ndarray) -> None:
    """Fold the inputs' standardisation (x - mu) / sd into the first layer: the actor takes raw observations."""
    first = actor.net[0]
    with torch.no_grad():
        w = first.weight / torch.as_tensor(sd)
        first.bias.sub_(w @ torch.as_tensor(mu))
        first.weight.copy_(w)


def fit(obs: Sequence[np.ndarray], actions: Sequence[np.ndarray], returns: Sequence[float],
        low: np.ndarray, high: np.ndarray, config: CloneConfig = CloneConfig()) -> CloneResult:
    """Fit an Actor to episodes' (observation, action) pairs; obs[i] has one row per step of episode i.

    Inputs are standardised on the training rows (folded into the first layer after); the net starts
    at the training actions' mean, and that start is a candidate of the early stopping, so where the
    observation tells nothing of the action the clone stays the constant."""
    split = split_episodes(len(obs), config.held_out, config.seed)
    used = best_episodes(returns, split.train, config.best_share)
    rng = np.random.default_rng(config.seed)
    x = np.concatenate([obs[i] for i in used]).astype(np.float32)
    y = np.concatenate([actions[i] for i in used]).astype(np.float32)
    tr, val = _validation(used, obs, config.validation, rng)
    mu, sd = x[tr].mean(axis=0), x[tr].std(axis=0) + 1e-6
    torch.manual_seed(config.seed)
    actor = Actor(x.shape[1], y.shape[1], config.hidden, low, high)
    _start_at_the_mean(actor, y.mean(axis=0))  # the constant it is measured against
    opt = torch.optim.Adam(actor.parameters(), lr=config.lr, weight_decay=config.weight_decay)
    xt, yt = torch.from_numpy((x - mu) / sd), torch.from_numpy(y)
    scale = torch.as_tensor((np.asarray(high, np.float32) - np.asarray(low, np.float32)) / 2)

    def mse(idx) -> float:
        with torch.no_grad():
            return float((((actor(xt[idx]) - yt[idx]) / scale) ** 2).mean())

    start = mse(val)
    best, best_state, best_epoch, epoch = start * (1 - config.min_gain), copy.deepcopy(actor.state_dict()), 0, 0
    for epoch in range(1, config.max_epochs + 1):
        order = torch.from_numpy(rng.permutation(tr))
        for start in range(0, len(order), config.batch):
            b = order[start:start + config.batch]
            loss = (((actor(xt[b]) - yt[b]) / scale) ** 2).mean()
            opt.zero_grad()
            loss.backward()
            opt.step()
        v = mse(val)
        if v < best - 1e-9:
            best, best_state, best_epoch = v, copy.deepcopy(actor.state_dict()), epoch
        elif epoch - best_epoch >= config.patience:
            break
    actor.load_state_dict(best_state)
    best = best if best_epoch else start
    train_mse = mse(tr)
    _fold_inputs(actor, mu, sd)
    hx = np.concatenate([obs[i] for i in split.held_out]).astype(np.float32)
    hy = np.concatenate([actions[i] for i in split.held_out]).astype(np.float32)
    sc = scale.numpy()
    with torch.no_grad():
        pred = actor(torch.from_numpy(hx)).numpy()
    return CloneResult(actor, split, epoch, best_epoch, train_mse, best,
                       float((((pred - hy) / sc) ** 2).mean()),
                       float((((y.mean(axis=0) - hy) / sc) ** 2).mean()), used)
