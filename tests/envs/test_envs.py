import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

from gesture_gym import envs
from gesture_gym.errors import UserError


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


@pytest.mark.parametrize("seed", [0, 5])
def test_continuous_force_is_the_action_times_10_newtons(seed):
    # Against Gymnasium's own CartPole-v1 with its push set to |a| x 10 N (its action picks the sign):
    # the force is linear in the action, and the rest of the physics is CartPole-v1's.
    from gymnasium.envs.classic_control.cartpole import CartPoleEnv

    rng = np.random.default_rng(seed)
    cont, ref = envs.make("cartpole").unwrapped, CartPoleEnv()
    cont.reset(seed=seed)
    ref.reset(seed=seed)
    for a in rng.uniform(-1, 1, 40).astype(np.float32):
        ref.force_mag = abs(float(a)) * 10.0
        ours, _, term, _, _ = cont.step(np.array([a]))
        theirs, _, ref_term, _, _ = ref.step(int(a > 0))
        np.testing.assert_allclose(ours, theirs, rtol=1e-5, atol=1e-6)
        assert term == ref_term
        if term:
            break
    # and linear from one state: the change in cart speed for a is a times the one for full force
    env = envs.make("cartpole").unwrapped
    env.reset(seed=seed)
    start = env.state.copy()

    def dv(a: float) -> float:
        env.state = start.copy()
        env.step(np.array([a], dtype=np.float32))
        return float(env.state[1] - start[1])

    zero, full = dv(0.0), dv(1.0)
    for a in (-1.0, -0.3, 0.25, 0.5):
        assert dv(a) - zero == pytest.approx(a * (full - zero), rel=1e-5)
    assert full - zero == pytest.approx(0.02 * 10.0 * (4 / 3) / (4 / 3 * 1.1 - 0.1 * np.cos(start[2]) ** 2),
                                        rel=1e-3)
