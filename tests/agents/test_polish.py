"""The polish (`train --polish N`): Pendulum batched as Gymnasium steps it, the ES estimate and its
Adam step, and a Polisher that keeps its best validation's weights."""

from __future__ import annotations

from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest
import torch

from gesture_gym.agents.delay import DelayedAction
from gesture_gym.agents.evaluate import evaluate
from gesture_gym.agents.pendulum_model import (
    PendulumModel,
    flat_parameters,
    load_flat,
    population,
    seeded_starts,
)
from gesture_gym.agents.policy import load_policy
from gesture_gym.agents.polish import AdamAscent, PolishConfig, Polisher, ascent, centered_ranks
from gesture_gym.envs import make

POLICIES = Path(__file__).resolve().parents[2] / "policies"


def _model_returns(policy, seeds, delay: int = 0, **env_kwargs) -> np.ndarray:
    env = make("pendulum", **env_kwargs)
    model = PendulumModel.of_env(env)
    starts = seeded_starts(env, seeds)
    one = population(policy.actor, flat_parameters(policy.actor).unsqueeze(0))
    return model.returns(one, starts, delay)[0].numpy()


def test_the_batched_model_scores_each_start_as_gymnasium_does() -> None:
    policy = load_policy(POLICIES / "pendulum.pt")
    got = _model_returns(policy, range(1000, 1020))
    want = evaluate(policy.act, policy.make_env, 20, 1000).returns
    np.testing.assert_allclose(got, want, atol=1e-3)
    assert got.std() > 50  # starts near the top and hanging ones: the returns differ widely


def test_the_batched_model_reads_gravity_from_the_env() -> None:
    policy = load_policy(POLICIES / "pendulum.pt")
    want = evaluate(policy.act, lambda: make("pendulum-gentle"), 5, 1000).returns
    assert PendulumModel.of_env(make("pendulum-gentle")).g == 4.0
    np.testing.assert_allclose(_model_returns(policy, range(1000, 1005), g=4.0), want, atol=1e-3)


def test_the_batched_model_delays_actions_as_the_delay_wrapper_does() -> None:
    policy = load_policy(POLICIES / "pendulum-fair.pt")
    got = _model_returns(policy, range(1000, 1010), delay=1)
    want = evaluate(policy.act, lambda: DelayedAction(make("pendulum"), 1), 10, 1000).returns
    np.testing.assert_allclose(got, want, atol=0.5)  # float32 rounding, amplified on a swing


def test_only_pendulum_has_a_batched_model() -> None:
    with pytest.raises(ValueError, match="Pendulum-v1"):
        PendulumModel.of_env(make("cartpole"))
    assert PendulumModel.of_env(gym.make("Pendulum-v1")).steps == 200


def test_a_population_row_is_the_actor_it_came_from() -> None:
    policy = load_policy(POLICIES / "pendulum.pt")
    actor = policy.actor
    theta = flat_parameters(actor)
    obs = torch.randn(7, 3)
    rows = torch.stack([theta, theta * 0.5])
    out = population(actor, rows)(obs.expand(2, 7, 3).contiguous())
    torch.testing.assert_close(out[0], actor(obs))
    assert not torch.allclose(out[1], actor(obs))
    with pytest.raises(ValueError, match="does not fit"):
        population(actor, torch.zeros(1, theta.numel() + 1))
    copy = load_policy(POLICIES / "pendulum.pt").actor
    load_flat(copy, theta * 0.5)
    torch.testing.assert_close(copy(obs), out[1])


def test_centered_ranks_span_minus_a_half_to_a_half_in_fitness_order() -> None:
    r = centered_ranks(torch.tensor([10.0, -3.0, 7.0, 100.0, 0.0]))
    assert r.tolist() == [0.25, -0.5, 0.0, 0.5, -0.25]
    assert centered_ranks(torch.tensor([5.0])).tolist() == [0.0]


def test_the_es_estimate_points_up_the_fitness_slope() -> None:
    gen = torch.Generator().manual_seed(0)
    target = torch.tensor([1.0, -2.0, 0.5, 3.0])
    theta = torch.zeros(4)
    noise = torch.randn(200, 4, generator=gen)

    def fitness(x: torch.Tensor) -> torch.Tensor:
        return -((x - target) ** 2).sum(dim=1)

    sigma = 0.1
    d = ascent(noise, fitness(theta + sigma * noise), fitness(theta - sigma * noise), sigma)
    cosine = float(d @ target / (d.norm() * target.norm()))
    assert cosine > 0.9
    flipped = ascent(noise, fitness(theta - sigma * noise), fitness(theta + sigma * noise), sigma)
    torch.testing.assert_close(flipped, -d)


def test_adams_first_step_moves_each_weight_by_the_rate_along_the_direction() -> None:
    adam = AdamAscent(3, lr=0.01)
    out = adam.step(torch.tensor([1.0, 1.0, 1.0]), torch.tensor([5.0, -0.001, 0.0]))
    torch.testing.assert_close(out, torch.tensor([1.01, 0.99, 1.0]), atol=1e-6, rtol=0)


@pytest.mark.parametrize("field,value", [("generations", 0), ("pairs", 0), ("sigma", 0.0),
                                         ("lr", float("nan")), ("starts", 0), ("every", 0),
                                         ("val_episodes", 0), ("sigma", float("inf"))])
def test_a_bad_polish_setting_is_refused_by_name(field: str, value: float) -> None:
    settings = {"generations": 1, field: value}
    with pytest.raises(ValueError, match=f"invalid polish setting: {field}"):
        PolishConfig(**settings)


def _polisher(seed: int, generations: int = 6) -> Polisher:
    policy = load_policy(POLICIES / "ladder" / "pendulum-2.pt")  # -744: plenty to gain
    env = make("pendulum")
    config = PolishConfig(generations=generations, pairs=6, sigma=0.02, lr=0.01, starts=24,
                          every=2, val_episodes=24)
    return Polisher(policy.actor, PendulumModel.of_env(env), config, seed,
                    seeded_starts(env, range(100_000, 100_024)))


def test_polishing_a_weak_policy_raises_its_validation_and_keeps_the_best() -> None:
    p = _polisher(0)
    before = flat_parameters(p.actor).clone()
    stats = list(p.run())
    assert [s.generation for s in stats] == [1, 2, 3, 4, 5, 6]
    vals = [s.validation for s in stats]
    assert vals[0] is None and all(v is not None for v in vals[1::2])
    assert stats[-1].best_validation == max([p.start_validation, *vals[1::2]])
    assert stats[-1].best_validation > p.start_validation + 5
    torch.testing.assert_close(flat_parameters(p.actor), before)  # the actor itself is untouched
    kept = load_policy(POLICIES / "ladder" / "pendulum-2.pt").actor
    kept.load_state_dict(p.best_state())
    assert p.validate(flat_parameters(kept)) == pytest.approx(stats[-1].best_validation)
    record = p.record()
    assert record["kept_generation"] == stats[-1].best_generation
    assert record["validation_before"] == round(p.start_validation, 4)


def test_a_polish_is_seeded_and_stops_when_asked() -> None:
    a, b, c = _polisher(1, 4), _polisher(1, 4), _polisher(2, 4)
    list(a.run())
    list(b.run())
    list(c.run())
    assert torch.equal(a.theta, b.theta)
    assert not torch.equal(a.theta, c.theta)
    d = _polisher(1, 4)
    for s in d.run():
        if s.generation == 2:
            d.request_stop()
    assert d.generation == 2
