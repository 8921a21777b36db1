"""Tests of gesture_gym/envs/checked.py (a test's marker says its campaign: mutant, hardening, property)."""

from __future__ import annotations

import inspect

import pytest

from gesture_gym import envs
from gesture_gym.envs import ACROBOT_CONTINUOUS_ID, ENVS, checked
from gesture_gym.envs.checked import _parameters, _type_ok, checked_env

# Mutants: Tests written for the mutation bench's survivors in
# gesture_gym/envs (the registry, Competence, EnvSpec, the choosers, the checked env of a policy file,
# continuous Acrobot): values by hand, refusals word for word, and Gymnasium's own Acrobot-v1 as the reference
# of the wrapped one.


@pytest.mark.mutant
def test_an_envs_parameters_are_its_keywords_but_render_mode() -> None:
    params = _parameters("Pendulum-v1")
    assert set(params) == {"g"} and params["g"].default == 10.0
    assert set(_parameters(ACROBOT_CONTINUOUS_ID)) == {"on", "off"}
    assert _parameters("NoSuchEnv-v0") is None


@pytest.mark.mutant
@pytest.mark.parametrize(("value", "default", "ok"), [
    (1.5, 9.81, True), (10, 9.81, True), (1.5, 10, False), (7, 10, True),
    (True, 9.81, False), (1.0, True, False), (True, False, True),
    ("a", "b", True), (1, "b", False), ([1], 9.81, False), ({"a": 1}, None, False),
    (float("nan"), 1.0, False), (float("inf"), None, False), (3, None, True),
    (3, inspect.Parameter.empty, True), ("x", inspect.Parameter.empty, True), (None, 1.0, False),
])
def test_a_kwarg_value_must_be_a_finite_scalar_like_the_default(value, default, ok: bool) -> None:
    assert _type_ok(value, default) is ok


@pytest.mark.mutant
def test_a_policy_files_own_kwargs_pass_not_only_the_registrys() -> None:
    assert checked_env("pendulum", "Pendulum-v1", {"g": 4}) is ENVS["pendulum"]
    assert checked_env("acrobot", ACROBOT_CONTINUOUS_ID, {"on": 0.5, "off": 0.1}) is ENVS["acrobot"]
    assert checked_env("cartpole", envs.CARTPOLE_CONTINUOUS_ID, {}) is ENVS["cartpole"]


@pytest.mark.mutant
def test_an_env_that_cannot_be_inspected_takes_only_its_registry_kwargs(
        monkeypatch: pytest.MonkeyPatch) -> None:
    """As for a Box2D env with Box2D absent: only the registry's own kwargs, every one of them checked."""
    monkeypatch.setattr(checked, "_parameters", lambda env_id: None)
    assert checked_env("pendulum", "Pendulum-v1", {"g": 9.81}) is ENVS["pendulum"]
    for kwargs, key in [({"g": 4.0}, "g"), ({"x": None}, "x"), ({"g": 9.81, "evil": 1}, "evil")]:
        with pytest.raises(ValueError) as info:
            checked_env("pendulum", "Pendulum-v1", kwargs)
        assert str(info.value) == f"env kwarg {key!r} cannot be checked here: only pendulum's own are taken"
