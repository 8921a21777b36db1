import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

from app import envs
from app.errors import UserError


def test_continuous_cartpole_passes_the_checker():
    env = envs.make("cartpole")
    check_env(env.unwrapped)
    assert env.action_space.shape == (1,)
    assert env.spec.max_episode_steps == 500


def test_continuous_cartpole_matches_cartpole_v1_at_full_force():
    cont, disc = envs.make("cartpole"), envs.make("cartpole-discrete")
    a, _ = cont.reset(seed=3)
    b, _ = disc.reset(seed=3)
    np.testing.assert_array_equal(a, b)
    for k in range(200):
        push = k % 7 < 3
        a, ra, ta, _, _ = cont.step(np.array([1.0 if push else -1.0], dtype=np.float32))
        b, rb, tb, _, _ = disc.step(1 if push else 0)
        np.testing.assert_allclose(a, b, rtol=1e-6, atol=1e-6)
        assert (ra, ta) == (rb, tb)
        if ta:
            break
    assert ta, "the alternating pushes should topple the pole within 200 steps"


def test_continuous_force_scales_with_action():
    env = envs.make("cartpole")
    env.reset(seed=0)
    state = env.unwrapped.state.copy()
    env.step(np.array([0.5], dtype=np.float32))
    half = env.unwrapped.state[1] - state[1]
    env.unwrapped.state = state.copy()
    env.step(np.array([1.0], dtype=np.float32))
    full = env.unwrapped.state[1] - state[1]
    assert full > half > 0


def test_pendulum_uses_the_source_page_gravity():
    assert envs.make("pendulum").unwrapped.g == pytest.approx(9.81)


def test_unknown_env_is_a_user_error():
    with pytest.raises(UserError, match="unknown env 'lunar'"):
        envs.get_spec("lunar")


def test_gauge_readouts_speak_physical_units():
    def show(env, a):
        return envs.get_spec(env).describe(np.array([a], dtype=np.float32))

    assert show("pendulum", -1.5) == "-1.50 N·m"
    assert show("cartpole", 0.5) == "+5.00 N"
    assert show("cstr", 0.5) == "Tc 325.0 K"
    assert envs.get_spec("cartpole-discrete").describe(1) == "push right"
