"""DDPG's two gradients as their docstrings state them, each against torch autograd (the update test
compares whole Adam steps, which a constant scale of a gradient would pass): the critic's of
mean((Q - target)^2), the actor's of -mean(Q(s, mu(s))), and the critic's left alone by the actor's."""

from __future__ import annotations

import numpy as np
import pytest
import torch
import torch.nn.functional as F

from gesture_gym.agents.ddpg import DDPG, DDPGConfig
from tests.agents.test_ddpg import random_batch, torch_mlp


def grads(module: torch.nn.Module) -> np.ndarray:
    return torch.cat([p.grad.reshape(-1) for p in module.parameters()]).numpy()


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


def test_learning_rates_set_mid_run_are_the_ones_the_next_update_uses():
    agent = DDPG(3, np.array([-2.0]), np.array([2.0]), DDPGConfig(hidden=(8,)), np.random.default_rng(1))
    batches = [random_batch(np.random.default_rng(s), 16, 3, 1) for s in range(2)]
    actor, critic = agent.actor.flat.copy(), agent.critic.flat.copy()
    agent.set_learning_rates(0.0, 0.0)
    agent.update(batches[0])
    assert np.array_equal(agent.actor.flat, actor) and np.array_equal(agent.critic.flat, critic)
    agent.set_learning_rates(1e-3, 0.0)  # the actor learns, the critic holds
    agent.update(batches[1])
    assert not np.array_equal(agent.actor.flat, actor) and np.array_equal(agent.critic.flat, critic)
