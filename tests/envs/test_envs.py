import math
import subprocess
import sys

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

from gesture_gym import envs
from gesture_gym.envs import ACROBOT_CONTINUOUS_ID, ENVS, Competence, EnvSpec, get_spec
from gesture_gym.envs.checked import checked_env
from gesture_gym.errors import UserError
from gesture_gym.game.classic import cartpole_controller, cartpole_gain, pendulum_controller
from gesture_gym.game.opponents import classic_opponent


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


# Mutants: Tests written to kill the survivors of the mutation bench
# (bench/mutation.py; docs/experiments/mutation.md lists the ones left, with why each is equivalent):
# settings' edges, defaults
# a user relies on, shapes and clamps of the mapper, the choosers' lines, the continuous CartPole's spaces,
# DDPG's refusals.


class _Still(gym.Env):
    """An env with no dt or tau: the arena steps it at its render rate."""

    observation_space = gym.spaces.Box(-1.0, 1.0, (1,), np.float32)
    action_space = gym.spaces.Box(-1.0, 1.0, (1,), np.float32)

    def __init__(self, metadata: dict, dt: float | None = None) -> None:
        self.metadata = metadata
        if dt is not None:
            self.dt = dt


@pytest.mark.mutant
def test_the_continuous_cartpole_spaces_are_the_documented_ones():
    env = envs.make("cartpole", render_mode="rgb_array")
    assert env.action_space == gym.spaces.Box(-1.0, 1.0, (1,), np.float32)
    high = np.array([4.8, np.inf, math.radians(12) * 2, np.inf], np.float32)
    assert env.observation_space == gym.spaces.Box(-high, high, dtype=np.float32)
    obs, _ = env.reset(seed=0)
    assert env.render().shape[2] == 3  # rgb_array reaches the base class
    obs, *_ = env.step(np.array([[3.0]]))  # out of range and 2-D: clipped to a full push right
    ref = envs.make("cartpole")
    ref.reset(seed=0)
    np.testing.assert_array_equal(obs, ref.step(np.array([1.0], np.float32))[0])
    assert obs.dtype == np.float32 and env.unwrapped.state.dtype == np.float64
    low = envs.make("cartpole")
    low.reset(seed=0)
    ref.reset(seed=0)
    np.testing.assert_array_equal(low.step(np.array([-7.0]))[0], ref.step(np.array([-1.0], np.float32))[0])


@pytest.mark.mutant
def test_the_cart_ends_the_episode_past_2_4_m():
    env = envs.make("cartpole").unwrapped
    env.reset(seed=0)
    env.state = np.array([2.39, 1.0, 0.0, 0.0])
    assert env.step(np.array([0.0]))[2] is True  # 2.39 + 0.02 = 2.41 > 2.4
    env.state = np.array([2.3, 1.0, 0.0, 0.0])
    assert env.step(np.array([0.0]))[2] is False


@pytest.mark.mutant
def test_the_step_period_is_dt_or_tau_else_the_render_rate():
    from gesture_gym.envs import step_period

    assert step_period(envs.make("pendulum")) == 0.05 and step_period(envs.make("cartpole")) == 0.02
    cart = envs.make("cartpole")
    cart.metadata = {**cart.metadata, "render_fps": 25}  # tau wins over the render rate
    assert step_period(cart) == 0.02
    assert step_period(_Still({"render_fps": 40})) == 0.025
    assert step_period(_Still({})) == pytest.approx(1 / 30)  # no render rate either: 30 a second
    assert step_period(_Still({"render_fps": 40}, dt=0.0)) == 0.025  # a zero dt is no period


# Mutants: Tests written for the mutation bench's survivors in
# gesture_gym/game/opponents.py and controllers.py: the classic controllers against hand-computed torques and
# the LQR gain of the env's own linearisation, what the screen says about a policy and where it was trained,
# which policies are refused, the fallbacks; the hand's and the keys' controllers.


Q, R = np.diag([1.0, 1.0, 10.0, 1.0]), 0.05  # the weights cartpole_gain documents


def reference_gain(name: str, **overrides: float) -> np.ndarray:
    """The LQR gain (weights Q, R) of the env's own step linearised at upright by central
    differences, from the discrete Riccati equation solved by the stable eigenvectors of its
    symplectic matrix (no iteration)."""
    env = envs.make(name, **overrides).unwrapped
    env.reset(seed=0)

    def step(x: np.ndarray, u: float) -> np.ndarray:
        env.state = np.array(x, dtype=np.float64)
        env.step(np.array([u], dtype=np.float64))
        return np.array(env.state, dtype=np.float64)

    eps = 1e-6
    a = np.column_stack([(step(eps * e, 0.0) - step(-eps * e, 0.0)) / (2 * eps) for e in np.eye(4)])
    b = ((step(np.zeros(4), eps) - step(np.zeros(4), -eps)) / (2 * eps)).reshape(4, 1)
    env.close()
    g = b @ b.T / R
    ait = np.linalg.inv(a).T
    z = np.block([[a + g @ ait @ Q, -g @ ait], [-ait @ Q, ait]])
    vals, vecs = np.linalg.eig(z)
    stable = vecs[:, np.abs(vals) < 1.0]
    p = np.real(stable[4:] @ np.linalg.inv(stable[:4]))
    return (np.linalg.solve(R + b.T @ p @ b, b.T @ p @ a)).ravel()


@pytest.mark.mutant
def test_pendulum_controller_defaults_are_the_pendulum_presets_physics():
    env = envs.make("pendulum").unwrapped
    assert env.g == 9.81 and env.max_torque == 2.0
    default, own = pendulum_controller(), pendulum_controller(g=env.g)
    for c, w in ((0.5, 3.7), (0.7, 3.0), (-0.2, 5.3)):
        obs = np.array([c, math.sqrt(1 - c * c), w])
        assert default(obs)[0] == own(obs)[0]
    obs = np.array([0.5, 0.866, 3.7])
    assert pendulum_controller(g=10.0)(obs)[0] != default(obs)[0]


@pytest.mark.mutant
def test_the_cartpole_gain_is_the_lqr_gain_of_the_envs_own_linearisation():
    np.testing.assert_allclose(cartpole_gain(), reference_gain("cartpole"), rtol=1e-6)
    gentle = envs.get_spec("cartpole-gentle").kwargs
    np.testing.assert_allclose(cartpole_gain(gravity=gentle["gravity"], length=gentle["length"]),
                               reference_gain("cartpole-gentle"), rtol=1e-6)
    np.testing.assert_allclose(cartpole_gain(force_mag=20.0), reference_gain("cartpole", force_mag=20.0),
                               rtol=1e-6)


@pytest.mark.mutant
def test_the_cartpole_controllers_use_the_presets_physics_and_clip_to_the_action_space():
    rng = np.random.default_rng(0)
    space = envs.make("cartpole").action_space
    cases = [(classic_opponent("cartpole").act, reference_gain("cartpole")),
             (classic_opponent("cartpole-gentle").act, reference_gain("cartpole-gentle")),
             (cartpole_controller(force_mag=20.0), reference_gain("cartpole", force_mag=20.0))]
    for act, k in cases:
        for x in rng.normal(0.0, 0.01, (5, 4)):
            a = act(x.astype(np.float32))
            assert space.contains(a)
            assert a[0] == pytest.approx(-k @ x, rel=1e-5, abs=1e-6)
        assert act(np.array([0.0, 0.0, 0.5, 0.0], np.float32))[0] == 1.0  # leaning right: push right
        assert act(np.array([0.0, 0.0, -0.5, 0.0], np.float32))[0] == -1.0
    lean = np.array([0.0, 0.0, 0.01, 0.0], np.float32)
    gentle, plain = classic_opponent("cartpole-gentle").act(lean), classic_opponent("cartpole").act(lean)
    assert gentle[0] != pytest.approx(plain[0])


# Mutants: Tests written for the mutation bench's survivors in
# gesture_gym/envs (the registry, Competence, EnvSpec, the choosers, the checked env of a policy file,
# continuous Acrobot): values by hand, refusals word for word, and Gymnasium's own Acrobot-v1 as the reference
# of the wrapped one.


@pytest.mark.mutant
def test_a_share_of_a_positive_shipped_score_by_hand() -> None:
    c = Competence.of_shipped(0.9, 788.3)
    assert c == Competence(709.5, basis="90% of the shipped policy's 788.3")  # 709.47 to one place
    assert (c.rule, c.share, c.episodes, c.seed, c.check_every) == ("mean", 1.0, 20, 100_000, 5)
    assert Competence.of_shipped(0.5, 1.0).target == 0.5  # a positive score under 1 is still a share
    assert Competence.of_shipped(0.5, 0.0).target == 0.0


@pytest.mark.mutant
def test_a_share_of_a_cost_divides_it() -> None:
    # Acrobot's -87.8 (steps to swing up): 80% as good is -87.8 / 0.8, -109.74999999999999 in floating
    # point, -109.7 to one place (as docs/train.md's table of targets says)
    c = Competence.of_shipped(0.8, -87.8, episodes=10)
    assert (c.target, c.episodes, c.basis) == (-109.7, 10, "80% of the shipped policy's -87.8")
    assert Competence.of_shipped(0.8, -87.8, basis="the README's figure").basis == "the README's figure"


@pytest.mark.mutant
def test_the_registry_targets_are_the_documented_ones() -> None:
    targets = {n: ENVS[n].competence.target for n in ("cstr", "mountaincar", "acrobot", "hvac", "pendulum")}
    assert targets == {"cstr": 709.5, "mountaincar": 84.2, "acrobot": -109.7, "hvac": -1.3, "pendulum": -200.0}


@pytest.mark.mutant
def test_the_mean_rule_meets_its_target_at_equality() -> None:
    c = Competence(-200.0)
    assert c.met([-100.0, -300.0]) is True and c.met([-100.0, -300.5]) is False
    assert c.met([]) is False and c.met([-100.0]) is True
    assert c.score([-100.0, -300.0]) == -200.0


@pytest.mark.mutant
def test_the_share_rule_counts_returns_at_the_target_as_met() -> None:
    c = Competence(500.0, rule="share", share=0.7, episodes=10)  # 0.7 * 10 is 7.000000000000001
    assert c.met([500.0] * 7 + [499.9] * 3) is True
    assert c.met([500.0] * 6 + [499.9] * 4) is False
    assert c.met([600.0] * 10) is True and c.met([]) is False
    assert c.score([500.0] * 7 + [0.0] * 3) == pytest.approx(0.7)
    assert c.score([500.0]) == 1.0 and c.score([499.0]) == 0.0 and c.score([]) == 0.0
    assert c.describe() == "return 500 on 7 of 10 validation starts"
    assert Competence(500.0, rule="share", share=0.55, episodes=10).describe() == \
        "return 500 on 6 of 10 validation starts"


@pytest.mark.mutant
def test_the_mean_rule_described() -> None:
    assert Competence(-200.0).describe() == "validation mean >= -200 on 20 starts"
    assert Competence(709.5, episodes=10).describe() == "validation mean >= 709.5 on 10 starts"


@pytest.mark.mutant
def test_an_env_family_is_its_names_stem_unless_given() -> None:
    assert EnvSpec("cartpole-gentle", "X").family == "cartpole"
    assert EnvSpec("hvac", "X").family == "hvac"
    assert EnvSpec("acrobot-discrete", "X", family="swing").family == "swing"
    assert {n: s.family for n, s in ENVS.items()}["acrobot-discrete"] == "acrobot"


@pytest.mark.mutant
def test_an_unknown_env_lists_the_choices() -> None:
    with pytest.raises(UserError) as info:
        get_spec("pendulum-evil")
    assert str(info.value) == f"unknown env 'pendulum-evil': choose one of {', '.join(ENVS)}"
    assert str(info.value).startswith("unknown env 'pendulum-evil': choose one of pendulum, cartpole, ")


@pytest.mark.mutant
def test_a_missing_package_other_than_box2d_is_named(monkeypatch: pytest.MonkeyPatch) -> None:
    def no_package(*args, **kwargs):
        raise gym.error.DependencyNotInstalled("pygame is not installed")

    monkeypatch.setattr(gym, "make", no_package)
    with pytest.raises(UserError) as info:
        envs.make("pendulum")
    assert str(info.value) == "pendulum needs a package that is not installed: pygame is not installed"


@pytest.mark.mutant
def test_a_policy_files_env_is_checked_word_for_word() -> None:
    names = ", ".join(ENVS)
    for name in ("pendulum-evil", ["pendulum"], 5):
        with pytest.raises(ValueError) as info:
            checked_env(name, "Pendulum-v1", {})
        assert str(info.value) == f"env {name!r} is not one of gesture-gym's envs ({names})"
    with pytest.raises(ValueError) as info:
        checked_env("pendulum", "CartPole-v1", {})
    assert str(info.value) == "env id 'CartPole-v1' is not pendulum's (Pendulum-v1)"
    with pytest.raises(ValueError) as info:
        checked_env("pendulum", "Pendulum-v1", "g=1")
    assert str(info.value) == "env kwargs must be an object"
    with pytest.raises(ValueError) as info:
        checked_env("pendulum", "Pendulum-v1", {"g": 9.81, "gravity_of_mars": 3.7})
    assert str(info.value) == "pendulum has no parameter 'gravity_of_mars'"
    with pytest.raises(ValueError) as info:
        checked_env("pendulum", "Pendulum-v1", {"render_mode": "human"})
    assert str(info.value) == "pendulum has no parameter 'render_mode'"
    with pytest.raises(ValueError) as info:
        checked_env("pendulum", "Pendulum-v1", {"g": "9.81"})
    assert str(info.value) == "pendulum's g cannot be '9.81' (expects a value like 10.0)"


@pytest.mark.mutant
def test_acrobot_continuous_action_space() -> None:
    env = gym.make(ACROBOT_CONTINUOUS_ID)
    space = env.action_space
    assert (space.shape, space.dtype) == ((1,), np.float32)
    assert (float(space.low[0]), float(space.high[0])) == (-1.0, 1.0)
    env.close()


@pytest.mark.mutant
def test_acrobot_reset_options_reach_acrobot_v1() -> None:
    ours, theirs = gym.make(ACROBOT_CONTINUOUS_ID), gym.make("Acrobot-v1")
    options = {"low": 0.2, "high": 0.3}
    a, _ = ours.reset(seed=5, options=options)
    b, _ = theirs.reset(seed=5, options=options)
    assert np.array_equal(a, b)
    state = ours.unwrapped.state
    assert np.all((state >= 0.2) & (state <= 0.3))
    ours.close(), theirs.close()


@pytest.mark.mutant
def test_acrobot_takes_one_value_in_any_shape_and_refuses_two() -> None:
    env = gym.make(ACROBOT_CONTINUOUS_ID).unwrapped
    env.reset(seed=0)
    for action in (0.9, [0.9], np.array([[0.9]], np.float32)):
        assert env.step(action)[4]["torque"] == 1.0
    with pytest.raises(ValueError) as info:
        env.step([0.5, 0.5])
    assert str(info.value) == "expected one finite action value, got [0.5, 0.5]"
    env.close()


@pytest.mark.mutant
def test_acrobot_chooser_takes_its_band_from_the_kwargs() -> None:
    env = gym.make(ACROBOT_CONTINUOUS_ID, on=0.5, off=0.05).unwrapped
    env.reset(seed=0)
    assert [env.step([v])[4]["torque"] for v in (0.6, 0.1, 0.04)] == [1.0, 1.0, 0.0]
    env.close()


# Hardening: #30 class 10: the HVAC env refuses what would poison or
# hang it (NaN, None, two values or none as the action, 10**9 substeps, options that are not a dict), leaving
# its state as it was; and `import gesture_gym` alone registers the GestureGym/ ids.


@pytest.mark.hardening
def test_importing_the_package_alone_registers_the_envs() -> None:
    code = ("import gymnasium, gesture_gym; "
            "print(sorted(k for k in gymnasium.registry if k.startswith('GestureGym/')))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120, check=True)
    assert "GestureGym/HVAC-v0" in out.stdout and "GestureGym/CSTR-v0" in out.stdout
