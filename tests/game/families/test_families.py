"""The env-family registry: every env finds its family's rules through its EnvSpec's `family`."""

from __future__ import annotations

import numpy as np
import pytest

from gesture_gym import envs
from gesture_gym.game import families
from gesture_gym.game.families import Family
from gesture_gym.game.scoring import Score


def test_every_env_finds_its_familys_rules_by_its_spec():
    found = {name: families.of_env(name).name for name in envs.ENVS}
    assert found["pendulum-gentle"] == "pendulum" and found["cartpole-discrete"] == "cartpole"
    assert found["cstr"] == "cstr" and found["hvac"] == "hvac" and found["mountaincar"] == "mountaincar"
    assert all(families.get(spec.family) is families.of_env(name) for name, spec in envs.ENVS.items())
    assert families.get("no such family") is families.DEFAULT and families.DEFAULT.name == "other"


def test_tab_visits_the_continuous_pendulum_and_cartpole_envs_plain_ones_first():
    assert families.tab_envs() == ["pendulum", "cartpole", "pendulum-gentle", "cartpole-gentle"]


def test_a_family_setting_is_checked_by_name():
    assert Family("x", goal="Go").goal == "Go" and Family().goal == ""
    with pytest.raises(TypeError, match="no setting 'gaol'"):
        Family("x", gaol="Go")


def test_a_score_is_read_by_its_familys_rules():
    cart, pend = Score.for_env("cartpole", 0.02), Score.for_env("pendulum", 0.05)
    for k in range(4):
        cart.add(np.zeros(4), 1.0, terminated=k == 1)
        pend.add(np.array([1.0, 0.0, 0.0]), -1.0, False)
    assert cart.points == cart.upright_s == pytest.approx(0.04) and pend.points == -4.0
    assert families.get("cartpole").held(cart) is False and families.get("pendulum").held(pend) is True
    assert cart.rules.knocks(cart) == 1 and pend.rules.headline(pend)[1] == "score / 100"
