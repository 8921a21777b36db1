"""Tests of gesture_gym/envs/hvac.py (a test's marker says its campaign: mutant, hardening, property)."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest

from gesture_gym.envs.hvac import HVACEnv

# Hardening: #30 class 10: the HVAC env refuses what would poison or
# hang it (NaN, None, two values or none as the action, 10**9 substeps, options that are not a dict), leaving
# its state as it was; and `import gesture_gym` alone registers the GestureGym/ ids.


@pytest.mark.hardening
@pytest.mark.parametrize("action", [np.array([np.nan]), None, [np.inf], np.array([0.5, -0.5]),
                                    np.array([]), "warm", [[0.1, 0.2]]])
def test_an_action_that_is_not_one_finite_value_is_refused_and_the_state_kept(action) -> None:
    env = HVACEnv()
    env.reset(seed=3)
    before = (env.t_in, env.t_m, env.steps)
    with pytest.raises(ValueError, match="one"):
        env.step(action)
    assert (env.t_in, env.t_m, env.steps) == before
    obs, reward, *_ = env.step(np.array([0.5], np.float32))  # and it plays on, finite
    assert np.isfinite(obs).all() and np.isfinite(reward)


@pytest.mark.hardening
def test_a_scalar_and_an_out_of_range_value_still_play() -> None:
    env = HVACEnv()
    env.reset(seed=1)
    assert np.isfinite(env.step(0.3)[1]) and env.step(np.array([7.0]))[4]["power_kw"] == pytest.approx(1.5)


@pytest.mark.hardening
@pytest.mark.parametrize("substeps", [0, 10**9])
def test_substeps_are_bounded(substeps: int) -> None:
    with pytest.raises(ValueError, match="substeps"):
        HVACEnv(substeps=substeps)
    with pytest.raises(ValueError, match="substeps"):
        gym.make("GestureGym/HVAC-v0", substeps=substeps)


@pytest.mark.hardening
@pytest.mark.parametrize("options", [5, "state", [18.0, 17.0]])
def test_options_that_are_not_a_dict_are_a_value_error(options) -> None:
    with pytest.raises(ValueError, match="options must be a dict"):
        HVACEnv().reset(seed=0, options=options)


@pytest.mark.hardening
@pytest.mark.parametrize("state", [(np.nan, 18.0), (18.0,), "hot", (1e9, 18.0)])
def test_a_start_state_must_be_two_plausible_temperatures(state) -> None:
    with pytest.raises(ValueError, match="state"):
        HVACEnv().reset(seed=0, options={"state": state})
