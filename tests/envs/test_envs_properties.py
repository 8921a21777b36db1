"""Tests of gesture_gym/envs/__init__.py (a test's marker says its campaign: mutant, hardening, property)."""

from __future__ import annotations

import math

import gymnasium as gym
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from gesture_gym.envs import ACROBOT_CONTINUOUS_ID, CARTPOLE_CONTINUOUS_ID, CSTR_ID, HVAC_ID

# Properties: #30: property-based tests (Hypothesis) over the pure parts:
# the mapper, the One Euro filter, calibration, scoring and who won, the custom envs' step contract, the
# results and session schemas. No exception but the documented ones; outputs finite and inside their spaces;
# round trips exact.


ENV_IDS = [CARTPOLE_CONTINUOUS_ID, CSTR_ID, ACROBOT_CONTINUOUS_ID, HVAC_ID]


@pytest.mark.property
@pytest.mark.parametrize("env_id", ENV_IDS)
def test_the_step_contract_of_our_envs(env_id: str) -> None:
    env = gym.make(env_id)

    @settings(max_examples=15, deadline=None, database=None)
    @given(seed=st.integers(0, 2**31 - 1), actions=st.lists(st.floats(-1, 1), min_size=1, max_size=30))
    def check(seed, actions) -> None:
        obs, info = env.reset(seed=seed)
        assert env.observation_space.contains(obs) and isinstance(info, dict)
        low, high = env.action_space.low, env.action_space.high
        for u in actions:
            a = (low + (u + 1) / 2 * (high - low)).astype(env.action_space.dtype)
            obs, reward, terminated, truncated, info = env.step(a)
            assert env.observation_space.contains(obs), obs
            assert math.isfinite(reward) and isinstance(terminated, bool) and isinstance(truncated, bool)
            if terminated or truncated:
                break

    try:
        check()
    finally:
        env.close()
