"""Tests of gesture_gym/agents/ddpg_config.py (a test's marker says its campaign)."""

from __future__ import annotations

import math
import re

import numpy as np
import pytest
import torch
import torch.nn.functional as F

from gesture_gym.agents.ddpg import DDPG, DDPGConfig, terminal_flag
from tests.agents.test_ddpg import random_batch, torch_mlp

# Mutants: Tests written to kill the survivors of the mutation bench
# (bench/mutation.py; the README lists the ones left, with why each is equivalent): settings' edges, defaults
# a user relies on, shapes and clamps of the mapper, the choosers' lines, the continuous CartPole's spaces,
# DDPG's refusals.


@pytest.mark.mutant
def test_ddpg_refuses_unbounded_or_empty_spaces_and_seeds_its_networks():
    cfg = DDPGConfig(hidden=(8,))
    for low, high in (([-1.0], [np.inf]), ([-np.inf], [1.0]), ([1.0], [1.0]), ([1.0], [-1.0])):
        with pytest.raises(ValueError, match="bounded continuous"):
            DDPG(2, np.array(low), np.array(high), cfg, np.random.default_rng(0))
    a, b, c = (DDPG(2, np.array([-1.0]), np.array([1.0]), cfg, np.random.default_rng(s)) for s in (0, 0, 1))
    np.testing.assert_array_equal(a.actor.flat, b.actor.flat)
    assert not np.array_equal(a.actor.flat, c.actor.flat) and np.abs(a.actor.flat).max() > 0
    assert terminal_flag(False, True) is False and terminal_flag(True, False) is True


# Mutants: What the core group's mutation run left (bench/mutation.py
# --group core): a picture or a video checked whole before it gets its name, the scoreboard's fallback board,
# leagues and day, an env closed under a live window, the rate limit's edges, the mapper's refusals and
# openness on a wide image, an episode cut by its time limit, CartPole drawn in human mode.


def whole(message: str) -> str:
    return "^" + re.escape(message) + "$"


@pytest.mark.mutant
@pytest.mark.parametrize("name", ["actor_lr", "critic_lr", "noise", "noise_final"])
def test_an_infinite_ddpg_setting_is_refused_by_its_name(name: str) -> None:
    with pytest.raises(ValueError, match=whole(f"invalid DDPG setting(s): {name}")):
        DDPGConfig(**{name: math.inf})
    assert getattr(DDPGConfig(**{name: 1e6}), name) == 1e6  # large is allowed


# Mutants: DDPG's two gradients as their docstrings state them, each
# against torch autograd (the update test compares whole Adam steps, which a constant scale of a gradient
# would pass): the critic's of mean((Q - target)^2), the actor's of -mean(Q(s, mu(s))), and the critic's left
# alone by the actor's.


def grads(module: torch.nn.Module) -> np.ndarray:
    return torch.cat([p.grad.reshape(-1) for p in module.parameters()]).numpy()


@pytest.mark.mutant
def test_critic_and_actor_gradients_match_autograd():
    cfg = DDPGConfig(hidden=(16, 16))
    agent = DDPG(3, np.array([-2.0, -1.0]), np.array([2.0, 3.0]), cfg, np.random.default_rng(5))
    batch = random_batch(np.random.default_rng(6), 32, 3, 2)
    target = np.random.default_rng(7).standard_normal((32, 1)).astype(np.float32)
    critic, actor = torch_mlp(agent.critic), torch_mlp(agent.actor)
    s, a = torch.from_numpy(batch.obs.copy()), torch.from_numpy(batch.action.copy())
    loss = F.mse_loss(critic(torch.cat([s, a], 1)), torch.from_numpy(target))
    loss.backward()
    critic_ref = grads(critic)
    assert agent.critic_gradient(batch, target) == pytest.approx(loss.item(), rel=1e-5)
    np.testing.assert_allclose(agent.critic.grad, critic_ref, rtol=1e-4, atol=1e-7)
    critic.zero_grad()
    scale, offset = torch.tensor([2.0, 2.0]), torch.tensor([0.0, 1.0])
    (-critic(torch.cat([s, torch.tanh(actor(s)) * scale + offset], 1)).mean()).backward()
    agent.actor_gradient(batch.obs)
    np.testing.assert_allclose(agent.actor.grad, grads(actor), rtol=1e-4, atol=1e-7)
    np.testing.assert_allclose(agent.critic.grad, critic_ref, rtol=1e-4, atol=1e-7)  # untouched


@pytest.mark.mutant
def test_bad_settings_are_named_together():
    with pytest.raises(ValueError, match=r"^invalid DDPG setting\(s\): gamma, tau$"):
        DDPGConfig(gamma=1.5, tau=0.0)
    with pytest.raises(ValueError, match=r"^invalid DDPG setting\(s\): actor_lr$"):
        DDPGConfig(actor_lr=float("nan"))
    with pytest.raises(ValueError, match=r"^invalid DDPG setting\(s\): critic_lr, gamma, tau, noise$"):
        DDPGConfig(critic_lr=float("inf"), gamma=float("nan"), tau=float("nan"), noise=float("inf"))
    with pytest.raises(ValueError, match=r"^invalid DDPG setting\(s\): noise_final$"):
        DDPGConfig(noise_final=float("inf"))
    with pytest.raises(ValueError, match=r"^invalid DDPG setting\(s\): buffer_size$"):
        DDPGConfig(batch_size=8, buffer_size=7)
    with pytest.raises(ValueError, match=r"^invalid DDPG setting\(s\): critic_warmup$"):
        DDPGConfig(critic_warmup=-1)
    assert DDPGConfig(batch_size=1, buffer_size=1).buffer_size == 1  # one transition is enough for one
