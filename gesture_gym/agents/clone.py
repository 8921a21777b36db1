"""The class clone: behaviour cloning of the humans' observation -> action pairs into our actor network.

Whole players (the episodes' `player`; single episodes where there are fewer than two players) are held
out, so no held-out step comes from a hand the clone learnt from. Which network (a linear map, a small
or a 64-64 MLP) and how many epochs are chosen by cross-validation grouped the same way over the
training episodes, the untrained start (the training actions' mean) among the candidates; the chosen
one is then fitted on all of them. Pure numbers in, an Actor out: the files live in commands/clone.py.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
import torch

from gesture_gym.agents.networks import Actor


@dataclass(frozen=True)
class CloneConfig:
    """How the clone is fitted (every field is in its manifest)."""

    models: tuple[tuple[int, ...], ...] = ((), (16,), (64, 64))  # candidate hidden sizes; () is linear
    lr: float = 1e-2  # full-batch Adam
    max_epochs: int = 400
    checkpoints: tuple[int, ...] = (10, 25, 50, 100, 200, 400)  # epochs the cross-validation compares
    folds: int = 5  # grouped folds of the training episodes (one per player where there are fewer)
    held_out: float = 0.25  # share of players (of episodes, with under two players) kept out to measure on
    weight_decay: float = 1e-3  # L2 penalty on the weights (not the biases), inputs standardised
    seed: int = 0
    best_share: float = 1.0  # filtered cloning: learn from only this share of episodes, best returns first
    min_gain: float = 0.02  # a trained candidate must beat the constant's cross-validated error by this share


@dataclass
class Split:
    """Which episodes train the clone and which measure it."""

    train: list[int]
    held_out: list[int]


@dataclass
class CloneResult:
    actor: Actor
    split: Split
    hidden: tuple[int, ...]  # the chosen network's hidden sizes
    epochs: int  # the chosen epoch count (0: the constant)
    train_mse: float
    validation_mse: float  # the chosen candidate's cross-validated error
    constant_validation_mse: float  # the constant's, on the same folds
    held_out_mse: float  # the clone's error on the held-out episodes' actions
    baseline_mse: float  # a constant action (the training actions' mean) on the same
    used_episodes: list[int] = field(default_factory=list)
    folds: int = 0
    cross_validation: dict[str, list[float]] = field(default_factory=dict)  # per model, per checkpoint


def units_of(episodes: Sequence[int], groups: Sequence[str] | None) -> list[list[int]]:
    """The episodes bundled by group (in first-seen order) when they span two or more groups, else one each."""
    keys = [groups[i] for i in episodes] if groups is not None else []
    if len(set(keys)) < 2:
        return [[i] for i in episodes]
    order = list(dict.fromkeys(keys))
    return [[i for i, k in zip(episodes, keys, strict=True) if k == g] for g in order]


def split_episodes(n: int, held_out: float, seed: int, groups: Sequence[str] | None = None) -> Split:
    """A seeded split of episodes 0..n-1 by whole groups: at least one held out, one to train (n >= 2);
    seeds 0, 1, .. hold out each group once before any twice (a grouped k-fold, then reshuffled)."""
    if n < 2:
        raise ValueError("cloning needs at least two episodes (one to learn from, one to check on)")
    units = units_of(range(n), groups)
    k = min(len(units) - 1, max(1, round(held_out * len(units))))
    blocks = len(units) // k  # consecutive seeds hold out disjoint blocks of one seeded order
    order = np.random.default_rng(seed // blocks).permutation(len(units)).tolist()
    held = sorted(i for u in order[seed % blocks * k:(seed % blocks + 1) * k] for i in units[u])
    return Split(sorted(set(range(n)) - set(held)), held)


def best_episodes(returns: Sequence[float], candidates: Sequence[int], share: float) -> list[int]:
    """The `share` of `candidates` with the best returns (at least one), in episode order."""
    k = max(1, round(share * len(candidates)))
    ranked = sorted(candidates, key=lambda i: returns[i], reverse=True)
    return sorted(ranked[:k])


def fold_rows(used: list[int], lengths: Sequence[int], groups: Sequence[str] | None, folds: int,
              rng: np.random.Generator) -> list[np.ndarray]:
    """Row indices (into the used episodes' rows) of each validation fold: whole groups (or episodes);
    a single episode is cut into `folds` consecutive blocks, so no fold is its twin steps' neighbour."""
    starts = np.cumsum([0] + [lengths[i] for i in used])
    row_of = {e: np.arange(starts[k], starts[k + 1]) for k, e in enumerate(used)}
    units = units_of(used, groups)
    if len(units) < 2:
        return [b for b in np.array_split(np.arange(int(starts[-1])), folds) if len(b)]
    order = rng.permutation(len(units))
    parts = np.array_split(order, min(folds, len(units)))
    return [np.concatenate([row_of[e] for u in part for e in units[u]]) for part in parts]


def _fold_inputs(actor: Actor, mu: np.ndarray, sd: np.ndarray) -> None:
    """Fold the inputs' standardisation (x - mu) / sd into the first layer: the actor takes raw observations."""
    first = actor.net[0]
    with torch.no_grad():
        w = first.weight / torch.as_tensor(sd)
        first.bias.sub_(w @ torch.as_tensor(mu))
        first.weight.copy_(w)


@dataclass
class _Run:
    """One network shape trained side by side on several row sets: its answers, and the last set's weights."""

    answers: list[torch.Tensor]  # per look: (sets, rows, act_dim)
    weights: list[list[tuple[torch.Tensor, torch.Tensor]]]  # per look: the last set's (W, b) per layer
    mu: np.ndarray  # the last set's input standardisation
    sd: np.ndarray


def _side_by_side(x: np.ndarray, y: np.ndarray, masks: np.ndarray, hidden: tuple[int, ...], low, high,
                  config: CloneConfig, looks: Sequence[int]) -> _Run:
    """One net per row of `masks` (the rows it learns from), all from the same seeded start at their own
    rows' mean action, inputs standardised on their own rows, trained at once by full-batch Adam (each
    net's gradient is its own: the same as training them one by one, in one pass)."""
    m = torch.from_numpy(masks.astype(np.float32))
    n = m.sum(1, keepdim=True)
    xt, yt = torch.from_numpy(x), torch.from_numpy(y)
    mu = (m[:, :, None] * xt).sum(1) / n
    sd = torch.sqrt((m[:, :, None] * (xt[None] - mu[:, None]) ** 2).sum(1) / n) + 1e-6
    z = (xt[None] - mu[:, None]) / sd[:, None]
    torch.manual_seed(config.seed)
    template = Actor(x.shape[1], y.shape[1], hidden, low, high)
    scale, offset = template.action_scale, template.action_offset
    linears = [layer for layer in template.net if isinstance(layer, torch.nn.Linear)]
    ws = [lin.weight.detach().T.expand(len(m), -1, -1).clone() for lin in linears]
    bs = [lin.bias.detach().expand(len(m), 1, -1).clone() for lin in linears]
    ws[-1].zero_()  # the start answers the mean everywhere: epoch 0 is the constant
    bs[-1][:, 0] = torch.atanh(((m[:, :, None] * yt).sum(1) / n - offset) / scale).clamp(-3.8, 3.8)
    params = [p.requires_grad_() for p in ws + bs]

    def forward() -> torch.Tensor:
        h = z
        for i, (w, b) in enumerate(zip(ws, bs, strict=True)):
            h = torch.baddbmm(b, h, w)
            h = torch.relu(h) if i < len(ws) - 1 else h
        return torch.tanh(h) * scale + offset

    opt = torch.optim.Adam(params, lr=config.lr)
    run = _Run([], [], mu[-1].numpy(), sd[-1].numpy())
    for epoch in range(looks[-1] + 1):
        if epoch in looks:
            with torch.no_grad():
                run.answers.append(forward())
                run.weights.append([(w[-1].T.clone(), b[-1, 0].clone()) for w, b in zip(ws, bs, strict=True)])
        if epoch == looks[-1]:
            break
        err = (((forward() - yt) / scale) ** 2).mean(-1)
        loss = ((err * m).sum(1) / n[:, 0]).sum() + config.weight_decay * sum((w ** 2).sum() for w in ws)
        opt.zero_grad()
        loss.backward()
        opt.step()
    return run


def _actor(run: _Run, look: int, hidden: tuple[int, ...], obs_dim: int, act_dim: int, low, high) -> Actor:
    """The last row set's net at `look` as an Actor that takes raw observations."""
    actor = Actor(obs_dim, act_dim, hidden, low, high)
    linears = [layer for layer in actor.net if isinstance(layer, torch.nn.Linear)]
    with torch.no_grad():
        for lin, (w, b) in zip(linears, run.weights[look], strict=True):
            lin.weight.copy_(w)
            lin.bias.copy_(b)
    _fold_inputs(actor, run.mu, run.sd)
    return actor


def cross_validate(x: np.ndarray, y: np.ndarray, folds: list[np.ndarray], low, high,
                   config: CloneConfig) -> tuple[dict[str, list[float]], dict[tuple[int, ...], _Run]]:
    """Each candidate network's pooled validation error (in half-ranges squared) at epoch 0 and each look,
    its nets on the folds trained beside its net on all rows (whose weights are kept at each look)."""
    looks = [0, *sorted({c for c in config.checkpoints if c < config.max_epochs} | {config.max_epochs})]
    val = np.zeros((len(folds), len(x)), bool)
    for k, rows in enumerate(folds):
        val[k, rows] = True
    masks = np.vstack([~val, np.ones((1, len(x)), bool)])
    scale = torch.as_tensor((np.asarray(high, np.float32) - np.asarray(low, np.float32)) / 2)
    vm, yt = torch.from_numpy(val.astype(np.float32)), torch.from_numpy(y)
    table: dict[str, list[float]] = {"epochs": [float(e) for e in looks]}
    runs = {}
    for hidden in config.models:
        runs[hidden] = run = _side_by_side(x, y, masks, hidden, low, high, config, looks)
        table[model_name(hidden)] = [float(((((a[:-1] - yt) / scale) ** 2).mean(-1) * vm).sum() / vm.sum())
                                for a in run.answers]
    return table, runs


def model_name(hidden: tuple[int, ...], mlp: str = "") -> str:
    """A candidate network's name: 'linear', or its hidden sizes ('64-64'), after `mlp` ('MLP ')."""
    return mlp + "-".join(map(str, hidden)) if hidden else "linear"


def choose(table: dict[str, list[float]], models: Sequence[tuple[int, ...]],
           min_gain: float) -> tuple[tuple[int, ...], int, float, float]:
    """The (network, epochs) of least cross-validated error if that is under the constant's (epochs 0) by
    `min_gain` of it, else the constant; with the chosen error and the constant's."""
    looks = [int(e) for e in table["epochs"]]
    constant = table[model_name(models[0])][0]
    best = (models[0], 0, constant)
    for hidden in models:
        for epoch, err in zip(looks[1:], table[model_name(hidden)][1:], strict=True):
            if err < best[2] and err < constant * (1 - min_gain):
                best = (hidden, epoch, err)
    return best[0], best[1], best[2], constant


def fit(obs: Sequence[np.ndarray], actions: Sequence[np.ndarray], returns: Sequence[float],
        low: np.ndarray, high: np.ndarray, config: CloneConfig = CloneConfig(),
        groups: Sequence[str] | None = None) -> CloneResult:
    """Fit an Actor to episodes' (observation, action) pairs; obs[i] has one row per step of episode i,
    groups[i] its player. Where the observation tells nothing of the action the clone stays the constant."""
    split = split_episodes(len(obs), config.held_out, config.seed, groups)
    used = best_episodes(returns, split.train, config.best_share)
    x = np.concatenate([obs[i] for i in used]).astype(np.float32)
    y = np.concatenate([actions[i] for i in used]).astype(np.float32)
    folds = fold_rows(used, [len(o) for o in obs], groups, config.folds, np.random.default_rng(config.seed))
    table, runs = cross_validate(x, y, folds, low, high, config)
    hidden, epochs, cv, constant = choose(table, config.models, config.min_gain)
    look = [int(e) for e in table["epochs"]].index(epochs)
    actor = _actor(runs[hidden], look, hidden, x.shape[1], y.shape[1], low, high)
    scale = (np.asarray(high, np.float32) - np.asarray(low, np.float32)) / 2

    def mse(xs: np.ndarray, ys: np.ndarray) -> float:
        with torch.no_grad():
            return float((((actor(torch.from_numpy(xs)).numpy() - ys) / scale) ** 2).mean())

    hx = np.concatenate([obs[i] for i in split.held_out]).astype(np.float32)
    hy = np.concatenate([actions[i] for i in split.held_out]).astype(np.float32)
    return CloneResult(actor, split, tuple(hidden), epochs, mse(x, y), cv, constant, mse(hx, hy),
                       float((((y.mean(axis=0) - hy) / scale) ** 2).mean()), used, len(folds), table)
