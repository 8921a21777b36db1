"""Tests written for the mutation bench's survivors in gesture_gym/envs (the registry, Competence, EnvSpec,
the choosers, the checked env of a policy file, continuous Acrobot): values by hand, refusals word
for word, and Gymnasium's own Acrobot-v1 as the reference of the wrapped one."""

from __future__ import annotations

import inspect

import gymnasium as gym
import numpy as np
import pytest

from gesture_gym import envs
from gesture_gym.envs import ACROBOT_CONTINUOUS_ID, ENVS, Competence, EnvSpec, checked, get_spec
from gesture_gym.envs.checked import _parameters, _type_ok, checked_env
from gesture_gym.envs.choosers import Hysteresis, ThreeWay
from gesture_gym.errors import UserError

# --- Competence: when a class's agent may be challenged -------------------------------------------


def test_a_share_of_a_positive_shipped_score_by_hand() -> None:
    c = Competence.of_shipped(0.9, 788.3)
    assert c == Competence(709.5, basis="90% of the shipped policy's 788.3")  # 709.47 to one place
    assert (c.rule, c.share, c.episodes, c.seed, c.check_every) == ("mean", 1.0, 20, 100_000, 5)
    assert Competence.of_shipped(0.5, 1.0).target == 0.5  # a positive score under 1 is still a share
    assert Competence.of_shipped(0.5, 0.0).target == 0.0


def test_a_share_of_a_cost_divides_it() -> None:
    # Acrobot's -87.8 (steps to swing up): 80% as good is -87.8 / 0.8, -109.74999999999999 in floating
    # point, -109.7 to one place (as the README's table of targets says)
    c = Competence.of_shipped(0.8, -87.8, episodes=10)
    assert (c.target, c.episodes, c.basis) == (-109.7, 10, "80% of the shipped policy's -87.8")
    assert Competence.of_shipped(0.8, -87.8, basis="the README's figure").basis == "the README's figure"


def test_the_registry_targets_are_the_readmes() -> None:
    targets = {n: ENVS[n].competence.target for n in ("cstr", "mountaincar", "acrobot", "hvac", "pendulum")}
    assert targets == {"cstr": 709.5, "mountaincar": 84.2, "acrobot": -109.7, "hvac": -1.3, "pendulum": -200.0}


def test_the_mean_rule_meets_its_target_at_equality() -> None:
    c = Competence(-200.0)
    assert c.met([-100.0, -300.0]) is True and c.met([-100.0, -300.5]) is False
    assert c.met([]) is False and c.met([-100.0]) is True
    assert c.score([-100.0, -300.0]) == -200.0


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


def test_the_mean_rule_described() -> None:
    assert Competence(-200.0).describe() == "validation mean >= -200 on 20 starts"
    assert Competence(709.5, episodes=10).describe() == "validation mean >= 709.5 on 10 starts"


# --- EnvSpec and the registry ---------------------------------------------------------------------

def test_an_env_family_is_its_names_stem_unless_given() -> None:
    assert EnvSpec("cartpole-gentle", "X").family == "cartpole"
    assert EnvSpec("hvac", "X").family == "hvac"
    assert EnvSpec("acrobot-discrete", "X", family="swing").family == "swing"
    assert {n: s.family for n, s in ENVS.items()}["acrobot-discrete"] == "acrobot"


def test_an_unknown_env_lists_the_choices() -> None:
    with pytest.raises(UserError) as info:
        get_spec("pendulum-evil")
    assert str(info.value) == f"unknown env 'pendulum-evil': choose one of {', '.join(ENVS)}"
    assert str(info.value).startswith("unknown env 'pendulum-evil': choose one of pendulum, cartpole, ")


def test_a_missing_package_other_than_box2d_is_named(monkeypatch: pytest.MonkeyPatch) -> None:
    def no_package(*args, **kwargs):
        raise gym.error.DependencyNotInstalled("pygame is not installed")

    monkeypatch.setattr(gym, "make", no_package)
    with pytest.raises(UserError) as info:
        envs.make("pendulum")
    assert str(info.value) == "pendulum needs a package that is not installed: pygame is not installed"


# --- choosers --------------------------------------------------------------------------------------

def test_a_first_value_of_zero_pushes_right() -> None:
    assert Hysteresis()(0.0) == 1 and Hysteresis()(-1e-9) == 0


def test_a_first_value_on_a_three_way_boundary_is_the_middle() -> None:
    # on 0.5, off 0.25: the zones meet at +/-0.375 exactly
    assert ThreeWay(0.5, 0.25)(0.375) == 1 and ThreeWay(0.5, 0.25)(-0.375) == 1
    assert ThreeWay(0.5, 0.25)(0.376) == 2 and ThreeWay(0.5, 0.25)(-0.376) == 0


def test_choices_over_values_are_int64_even_for_none() -> None:
    assert Hysteresis().over(np.array([])).dtype == np.int64
    assert ThreeWay().over([]).dtype == np.int64
    assert ThreeWay().over(np.array([[0.9], [0.1], [-0.9]])).tolist() == [2, 1, 0]


# --- the env a policy file names -------------------------------------------------------------------

def test_an_envs_parameters_are_its_keywords_but_render_mode() -> None:
    params = _parameters("Pendulum-v1")
    assert set(params) == {"g"} and params["g"].default == 10.0
    assert set(_parameters(ACROBOT_CONTINUOUS_ID)) == {"on", "off"}
    assert _parameters("NoSuchEnv-v0") is None


@pytest.mark.parametrize(("value", "default", "ok"), [
    (1.5, 9.81, True), (10, 9.81, True), (1.5, 10, False), (7, 10, True),
    (True, 9.81, False), (1.0, True, False), (True, False, True),
    ("a", "b", True), (1, "b", False), ([1], 9.81, False), ({"a": 1}, None, False),
    (float("nan"), 1.0, False), (float("inf"), None, False), (3, None, True),
    (3, inspect.Parameter.empty, True), ("x", inspect.Parameter.empty, True), (None, 1.0, False),
])
def test_a_kwarg_value_must_be_a_finite_scalar_like_the_default(value, default, ok: bool) -> None:
    assert _type_ok(value, default) is ok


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


def test_a_policy_files_own_kwargs_pass_not_only_the_registrys() -> None:
    assert checked_env("pendulum", "Pendulum-v1", {"g": 4}) is ENVS["pendulum"]
    assert checked_env("acrobot", ACROBOT_CONTINUOUS_ID, {"on": 0.5, "off": 0.1}) is ENVS["acrobot"]
    assert checked_env("cartpole", envs.CARTPOLE_CONTINUOUS_ID, {}) is ENVS["cartpole"]


def test_an_env_that_cannot_be_inspected_takes_only_its_registry_kwargs(
        monkeypatch: pytest.MonkeyPatch) -> None:
    """As for a Box2D env with Box2D absent: only the registry's own kwargs, every one of them checked."""
    monkeypatch.setattr(checked, "_parameters", lambda env_id: None)
    assert checked_env("pendulum", "Pendulum-v1", {"g": 9.81}) is ENVS["pendulum"]
    for kwargs, key in [({"g": 4.0}, "g"), ({"x": None}, "x"), ({"g": 9.81, "evil": 1}, "evil")]:
        with pytest.raises(ValueError) as info:
            checked_env("pendulum", "Pendulum-v1", kwargs)
        assert str(info.value) == f"env kwarg {key!r} cannot be checked here: only pendulum's own are taken"


# --- continuous Acrobot against Gymnasium's own Acrobot-v1 -----------------------------------------

def test_acrobot_continuous_action_space() -> None:
    env = gym.make(ACROBOT_CONTINUOUS_ID)
    space = env.action_space
    assert (space.shape, space.dtype) == ((1,), np.float32)
    assert (float(space.low[0]), float(space.high[0])) == (-1.0, 1.0)
    env.close()


def test_acrobot_reset_options_reach_acrobot_v1() -> None:
    ours, theirs = gym.make(ACROBOT_CONTINUOUS_ID), gym.make("Acrobot-v1")
    options = {"low": 0.2, "high": 0.3}
    a, _ = ours.reset(seed=5, options=options)
    b, _ = theirs.reset(seed=5, options=options)
    assert np.array_equal(a, b)
    state = ours.unwrapped.state
    assert np.all((state >= 0.2) & (state <= 0.3))
    ours.close(), theirs.close()


def test_acrobot_takes_one_value_in_any_shape_and_refuses_two() -> None:
    env = gym.make(ACROBOT_CONTINUOUS_ID).unwrapped
    env.reset(seed=0)
    for action in (0.9, [0.9], np.array([[0.9]], np.float32)):
        assert env.step(action)[4]["torque"] == 1.0
    with pytest.raises(ValueError) as info:
        env.step([0.5, 0.5])
    assert str(info.value) == "expected one finite action value, got [0.5, 0.5]"
    env.close()


def test_acrobot_chooser_takes_its_band_from_the_kwargs() -> None:
    env = gym.make(ACROBOT_CONTINUOUS_ID, on=0.5, off=0.05).unwrapped
    env.reset(seed=0)
    assert [env.step([v])[4]["torque"] for v in (0.6, 0.1, 0.04)] == [1.0, 1.0, 0.0]
    env.close()
