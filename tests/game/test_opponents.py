"""Tests of gesture_gym/game/opponents.py (a test's marker says its campaign: mutant, hardening, property)."""

from __future__ import annotations

import math
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest
import torch

from gesture_gym import envs
from gesture_gym.agents.networks import Actor
from gesture_gym.agents.policy import load_policy, save_policy, shipped_policy
from gesture_gym.game.contest import (
    delayed,
)
from gesture_gym.game.opponents import Opponent, _policy_env, classic_opponent, load_opponent, policy_opponent
from tests.game.opponents_kit import OBS, message, probe

# Mutants: Tests written for the mutation bench's survivors in
# gesture_gym/game/contest.py: the shipped ladder's levels as the screen names them, a delay in ms and the
# fair policies trained under one, and the policy whose critic draws Pendulum's value map. The reference is
# the shipped files' own JSON.


@pytest.mark.mutant
def test_delays_in_whole_steps_named_on_screen():
    base, _ = probe()
    assert delayed(base, "pendulum", 1000.0).note == "a note; sees 1000 ms late"  # 20 steps of 50 ms
    bare = Opponent("bare", base.act)
    assert delayed(bare, "cartpole", 1000.0).note == "sees 1000 ms late"  # 50 steps of 20 ms
    assert message(delayed, base, "cartpole-discrete", 100.0) == \
        "--agent-delay needs a continuous env, not cartpole-discrete"
    assert message(delayed, base, "pendulum", 0.0, 20) == \
        "this policy was trained under 1000 ms of delay: play it with --agent-delay 1000"
    assert message(delayed, base, "pendulum", 100.0, 1) == \
        "this policy was trained under 50 ms of delay: play it with --agent-delay 50"


# Mutants: Tests written for the mutation bench's survivors in
# gesture_gym/game/opponents.py and controllers.py: the classic controllers against hand-computed torques and
# the LQR gain of the env's own linearisation, what the screen says about a policy and where it was trained,
# which policies are refused, the fallbacks; the hand's and the keys' controllers.


def torque(act, c: float, s: float, w: float) -> float:
    a = act(np.array([c, s, w], dtype=np.float64))
    assert gym.spaces.Box(-2.0, 2.0, (1,), np.float32).contains(a)  # Pendulum's own action space
    return float(a[0])


PEND = {"name": "pendulum", "id": "Pendulum-v1", "kwargs": {"g": 9.81}}


CART_ID = envs.CARTPOLE_CONTINUOUS_ID


def policy_file(folder: Path, name: str, env: dict, obs_dim: int, low: list[float], high: list[float]) -> Path:
    """A policy written by the app's own save_policy (a small untrained actor)."""
    torch.manual_seed(0)
    actor = Actor(obs_dim, len(low), [8], low, high)
    manifest = {"algorithm": "DDPG", "env": env, "action_low": low, "action_high": high,
                "observation_dim": obs_dim, "network": {"hidden": [8]}}
    return save_policy(folder / f"{name}.pt", actor.state_dict(), manifest)


@pytest.mark.mutant
def test_the_classic_pendulum_controller_pumps_to_the_presets_own_top():
    for name in ("pendulum", "pendulum-gentle"):
        opp = classic_opponent(name)
        assert (opp.name, opp.note) == ("classic controller", "no trained policy found: a hand-written one")
        g = envs.make(name).unwrapped.g  # Gymnasium's env as the preset makes it
        c, w = 0.5, math.sqrt(2 * (1.5 * g - 1.5 * g * 0.5 - 0.4))  # 0.4 short of the top energy
        assert torque(opp.act, c, math.sqrt(0.75), w) == pytest.approx(0.8, abs=1e-5)
        assert torque(opp.act, c, math.sqrt(0.75), -w) == pytest.approx(-0.8, abs=1e-5)
    assert classic_opponent("cstr") is None and classic_opponent("cartpole-discrete") is None


@pytest.mark.mutant
@pytest.mark.parametrize(("env", "named"), [
    (PEND, "pendulum"),
    ({"name": "pendulum-gentle", "id": "Pendulum-v1", "kwargs": {"g": 4.0}}, "pendulum-gentle"),
    ({"name": "pendulum", "kwargs": {"g": 9.81}}, "pendulum"),  # by its name alone
    ({"name": "cartpole"}, "cartpole"),  # no kwargs: the preset without any
    ({"name": "pendulum", "id": "Pendulum-v1", "kwargs": {"g": 4.0}}, "pendulum-gentle"),  # by id + kwargs
    ({"name": "my-pendulum", "id": "Pendulum-v1", "kwargs": {"g": 9.81}}, "pendulum"),
    ({"id": CART_ID}, "cartpole"),
    ({"name": "tetris", "id": CART_ID, "kwargs": None}, "cartpole"),
    ({"name": "tetris", "id": "Pendulum-v1", "kwargs": {"g": 7.0}}, None),  # g 7 is no preset
    ({"name": "tetris", "id": "Pendulum-v1", "kwargs": {}}, None),
    ({"name": "tetris", "id": "Tetris-v0"}, None),
    ("pendulum", None),  # not an object
])
def test_the_env_a_policy_manifest_names(env, named):
    assert _policy_env({"env": env}) == named


@pytest.mark.mutant
def test_a_manifest_without_an_env_names_none():
    assert _policy_env({}) is None and _policy_env({"ENV": PEND, "XXenvXX": PEND}) is None


@pytest.mark.mutant
def test_a_policy_of_an_env_that_is_no_preset(tmp_path):
    path = policy_file(tmp_path, "g7", {"name": "pendulum", "id": "Pendulum-v1", "kwargs": {"g": 7.0}},
                       3, [-2.0], [2.0])
    opp = policy_opponent("pendulum", path)
    assert (opp.name, opp.trained_env) == ("DDPG agent", None)
    assert opp.note == "trained on an unknown env: off its training conditions on pendulum"


@pytest.mark.mutant
def test_an_sb3_or_cleanrl_file_plays_the_env_the_user_names(cleanrl):
    for env in ("pendulum", "pendulum-gentle"):
        opp = policy_opponent(env, cleanrl)
        assert (opp.name, opp.note) == ("CleanRL DDPG agent", "from student.cleanrl_model")
        assert opp.trained_env == env


@pytest.mark.mutant
def test_a_preset_or_a_gymnasium_id_falls_back_on_its_familys_shipped_policy():
    for name in ("pendulum-gentle", "Pendulum-v1"):
        opp = load_opponent(name)
        assert (opp.name, opp.trained_env) == ("DDPG agent", "pendulum")
        np.testing.assert_array_equal(opp.act(OBS), load_policy(shipped_policy("pendulum")).act(OBS))
    # a Gymnasium id names its preset: the pendulum preset is the policy's own training env
    assert load_opponent("Pendulum-v1").note == "trained on pendulum"
    assert policy_opponent("Pendulum-v1", shipped_policy("pendulum")).note == "trained on pendulum"
