"""DDPG's two gradients as their docstrings state them, each against torch autograd (the update test
compares whole Adam steps, which a constant scale of a gradient would pass): the critic's of
mean((Q - target)^2), the actor's of -mean(Q(s, mu(s))), and the critic's left alone by the actor's."""

from __future__ import annotations

import numpy as np
import pytest
import torch
import torch.nn.functional as F

from app.agents.ddpg import DDPG, DDPGConfig
from tests.test_ddpg_update import random_batch, torch_mlp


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
