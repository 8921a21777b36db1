"""Tests of gesture_gym/agents/ddpg.py (a test's marker says its campaign: mutant, hardening, property)."""

from __future__ import annotations

import numpy as np
import pytest

from gesture_gym.agents.ddpg import DDPG, DDPGConfig
from tests.agents.test_ddpg import random_batch

# Mutants: DDPG's two gradients as their docstrings state them, each
# against torch autograd (the update test compares whole Adam steps, which a constant scale of a gradient
# would pass): the critic's of mean((Q - target)^2), the actor's of -mean(Q(s, mu(s))), and the critic's left
# alone by the actor's.


@pytest.mark.mutant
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
