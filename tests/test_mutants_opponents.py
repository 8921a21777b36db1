"""Tests written for the mutation bench's survivors in gesture_gym/game/opponents.py and controllers.py: the
classic controllers against hand-computed torques and the LQR gain of the env's own linearisation, what
the screen says about a policy and where it was trained, which policies are refused, the fallbacks;
the hand's and the keys' controllers."""

from __future__ import annotations

import math
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest
import torch

from gesture_gym import envs
from gesture_gym.agents import policy as policy_mod
from gesture_gym.agents.networks import Actor
from gesture_gym.agents.policy import load_policy, save_policy, shipped_policy
from gesture_gym.control.calibration import Calibration
from gesture_gym.control.geometry import synthetic_hand
from gesture_gym.control.mapper import MapperConfig
from gesture_gym.control.two_axis import TwoAxisConfig
from gesture_gym.errors import UserError
from gesture_gym.game.classic import cartpole_controller, cartpole_gain, pendulum_controller
from gesture_gym.game.controllers import HandController, KeyController, action_as_list, config_for
from gesture_gym.game.opponents import _policy_env, classic_opponent, load_opponent, policy_opponent

Q, R = np.diag([1.0, 1.0, 10.0, 1.0]), 0.05  # the weights cartpole_gain documents


# --- the classic controllers ----------------------------------------------------------------------

def torque(act, c: float, s: float, w: float) -> float:
    a = act(np.array([c, s, w], dtype=np.float64))
    assert gym.spaces.Box(-2.0, 2.0, (1,), np.float32).contains(a)  # Pendulum's own action space
    return float(a[0])


def test_pendulum_controller_torques_by_hand():
    act = pendulum_controller(g=9.81)  # top energy 1.5 g = 14.715
    th = 0.05  # near the top: PD, -10 theta - 2 w
    assert torque(act, math.cos(th), math.sin(th), 0.1) == pytest.approx(-10 * 0.05 - 2 * 0.1, abs=1e-6)
    # energy pumping: 2 (14.715 - 0.5 w^2 - 1.5 g c) in the direction of w
    e = 0.5 * 3.7 ** 2 + 1.5 * 9.81 * 0.5
    assert torque(act, 0.5, math.sqrt(0.75), 3.7) == pytest.approx(2 * (14.715 - e), abs=1e-5)
    assert torque(act, 0.5, math.sqrt(0.75), -3.7) == pytest.approx(-2 * (14.715 - e), abs=1e-5)
    assert torque(act, 0.84, math.sqrt(1 - 0.84 ** 2), 0.5) == 2.0  # slow, short of the top: full push
    assert torque(act, 0.84, math.sqrt(1 - 0.84 ** 2), -0.5) == -2.0
    assert torque(act, 0.8, 0.6, 0.0) == 2.0  # at rest below the top it pushes (positive) to start
    # the PD takes over strictly above cos 0.85 (31.8 degrees): at 0.85 it still pumps
    assert torque(act, 0.85, math.sqrt(1 - 0.85 ** 2), 0.0) == 2.0


def test_pendulum_controller_defaults_are_the_pendulum_presets_physics():
    env = envs.make("pendulum").unwrapped
    assert env.g == 9.81 and env.max_torque == 2.0
    default, own = pendulum_controller(), pendulum_controller(g=env.g)
    for c, w in ((0.5, 3.7), (0.7, 3.0), (-0.2, 5.3)):
        obs = np.array([c, math.sqrt(1 - c * c), w])
        assert default(obs)[0] == own(obs)[0]
    obs = np.array([0.5, 0.866, 3.7])
    assert pendulum_controller(g=10.0)(obs)[0] != default(obs)[0]


def test_the_classic_pendulum_controller_pumps_to_the_presets_own_top():
    for name in ("pendulum", "pendulum-gentle"):
        opp = classic_opponent(name)
        assert (opp.name, opp.note) == ("classic controller", "no trained policy found: a hand-written one")
        g = envs.make(name).unwrapped.g  # Gymnasium's env as the preset makes it
        c, w = 0.5, math.sqrt(2 * (1.5 * g - 1.5 * g * 0.5 - 0.4))  # 0.4 short of the top energy
        assert torque(opp.act, c, math.sqrt(0.75), w) == pytest.approx(0.8, abs=1e-5)
        assert torque(opp.act, c, math.sqrt(0.75), -w) == pytest.approx(-0.8, abs=1e-5)
    assert classic_opponent("cstr") is None and classic_opponent("cartpole-discrete") is None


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


def test_the_cartpole_gain_is_the_lqr_gain_of_the_envs_own_linearisation():
    np.testing.assert_allclose(cartpole_gain(), reference_gain("cartpole"), rtol=1e-6)
    gentle = envs.get_spec("cartpole-gentle").kwargs
    np.testing.assert_allclose(cartpole_gain(gravity=gentle["gravity"], length=gentle["length"]),
                               reference_gain("cartpole-gentle"), rtol=1e-6)
    np.testing.assert_allclose(cartpole_gain(force_mag=20.0), reference_gain("cartpole", force_mag=20.0),
                               rtol=1e-6)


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


# --- which env a policy manifest names -------------------------------------------------------------

PEND = {"name": "pendulum", "id": "Pendulum-v1", "kwargs": {"g": 9.81}}
CART_ID = envs.CARTPOLE_CONTINUOUS_ID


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


def test_a_manifest_without_an_env_names_none():
    assert _policy_env({}) is None and _policy_env({"ENV": PEND, "XXenvXX": PEND}) is None


# --- the policy as an opponent -----------------------------------------------------------------------

def policy_file(folder: Path, name: str, env: dict, obs_dim: int, low: list[float], high: list[float]) -> Path:
    """A policy written by the app's own save_policy (a small untrained actor)."""
    torch.manual_seed(0)
    actor = Actor(obs_dim, len(low), [8], low, high)
    manifest = {"algorithm": "DDPG", "env": env, "action_low": low, "action_high": high,
                "observation_dim": obs_dim, "network": {"hidden": [8]}}
    return save_policy(folder / f"{name}.pt", actor.state_dict(), manifest)


OBS = np.array([0.3, 0.95, 0.1], np.float32)


def test_the_shipped_policy_as_the_opponent_says_where_it_was_trained():
    path = shipped_policy("pendulum")
    opp = policy_opponent("pendulum", path)
    assert (opp.name, opp.note, opp.trained_env) == ("DDPG agent", "trained on pendulum", "pendulum")
    np.testing.assert_array_equal(opp.act(OBS), load_policy(path).act(OBS))
    off = policy_opponent("pendulum-gentle", path)
    assert (off.name, off.trained_env) == ("DDPG agent", "pendulum")
    assert off.note == "trained on pendulum: off its training conditions on pendulum-gentle"
    given = load_opponent("pendulum", path)
    assert (given.note, given.trained_env) == ("trained on pendulum", "pendulum")
    given = load_opponent("pendulum-gentle", str(path))
    assert given.note == "trained on pendulum: off its training conditions on pendulum-gentle"


def test_a_policy_of_an_env_that_is_no_preset(tmp_path):
    path = policy_file(tmp_path, "g7", {"name": "pendulum", "id": "Pendulum-v1", "kwargs": {"g": 7.0}},
                       3, [-2.0], [2.0])
    opp = policy_opponent("pendulum", path)
    assert (opp.name, opp.trained_env) == ("DDPG agent", None)
    assert opp.note == "trained on an unknown env: off its training conditions on pendulum"


def refusal(env: str, path: Path) -> str:
    with pytest.raises(UserError) as info:
        policy_opponent(env, path)
    return str(info.value)


def test_a_policy_for_another_env_is_refused_saying_which_to_play(tmp_path):
    cart, pend = shipped_policy("cartpole"), shipped_policy("pendulum")
    # CSTR: 3 observations like Pendulum, 1 action in [-1, 1] like CartPole
    assert refusal("cstr", cart) == f"{cart} was trained on cartpole, not cstr: play it with --env cartpole"
    assert refusal("cstr", pend).endswith("not cstr: play it with --env pendulum")
    # one end of the action range differs: refused too, without sending the user to the env they chose
    for low, high in (([-2.0], [1.0]), ([-1.0], [2.0])):
        path = policy_file(tmp_path, f"p{high[0]:.0f}", PEND, 3, low, high)
        assert refusal("pendulum", path) == (f"{path} does not fit pendulum (another observation size or "
                                             "action range): give a policy trained on pendulum")
    two = policy_file(tmp_path, "two", PEND, 3, [-2.0, -2.0], [2.0, 2.0])
    said = refusal("pendulum", two)
    assert "--env pendulum" not in said and "does not fit pendulum" in said


def test_an_sb3_or_cleanrl_file_plays_the_env_the_user_names(cleanrl):
    for env in ("pendulum", "pendulum-gentle"):
        opp = policy_opponent(env, cleanrl)
        assert (opp.name, opp.note) == ("CleanRL DDPG agent", "from student.cleanrl_model")
        assert opp.trained_env == env


# --- the fallbacks ---------------------------------------------------------------------------------

def test_a_preset_or_a_gymnasium_id_falls_back_on_its_familys_shipped_policy():
    for name in ("pendulum-gentle", "Pendulum-v1"):
        opp = load_opponent(name)
        assert (opp.name, opp.trained_env) == ("DDPG agent", "pendulum")
        np.testing.assert_array_equal(opp.act(OBS), load_policy(shipped_policy("pendulum")).act(OBS))
    # a Gymnasium id names its preset: the pendulum preset is the policy's own training env
    assert load_opponent("Pendulum-v1").note == "trained on pendulum"
    assert policy_opponent("Pendulum-v1", shipped_policy("pendulum")).note == "trained on pendulum"


def test_without_shipped_policies_a_classic_controller_or_a_one_line_refusal(tmp_path, monkeypatch):
    monkeypatch.setattr(policy_mod, "policies_dir", lambda: tmp_path)
    opp = load_opponent("pendulum-gentle")
    assert opp.name == "classic controller"
    obs = np.array([0.5, math.sqrt(0.75), 1.0])
    assert opp.act(obs)[0] == pendulum_controller(g=4.0)(obs)[0]
    with pytest.raises(UserError) as info:
        load_opponent("cstr")
    assert str(info.value) == ("no agent can play cstr: train one with `gesture-gym train --env cstr`, "
                               "or use --mode solo")


# --- controllers -----------------------------------------------------------------------------------

CAL = Calibration(neutral=0.1, span=0.4)


def test_config_for_keeps_what_belongs_to_the_mapping():
    roll = config_for("roll", MapperConfig("roll", calibration=CAL, gain=2.0), 16 / 9)
    assert (roll.mapping, roll.calibration, roll.gain, roll.aspect) == ("roll", CAL, 2.0, 16 / 9)
    pos = config_for("position", MapperConfig("roll", calibration=CAL, gain=2.0), 1.5)
    assert (pos.mapping, pos.calibration, pos.gain, pos.aspect) == ("position", None, 2.0, 1.5)
    assert config_for("roll", None, 1.25) == MapperConfig(aspect=1.25)
    pair = TwoAxisConfig("roll+openness", (MapperConfig("roll", calibration=CAL, gain=2.0),
                                           MapperConfig("openness", gain=3.0)))
    one = config_for("roll", pair, 1.5)  # the first axis' settings, its calibration with it
    assert (one.mapping, one.calibration, one.gain, one.aspect) == ("roll", CAL, 2.0, 1.5)
    same = config_for("roll+openness", pair, 0.75)
    assert same.axes[0].calibration == CAL and [c.gain for c in same.axes] == [2.0, 3.0]
    assert [c.aspect for c in same.axes] == [0.75, 0.75]
    other = config_for("roll+height", pair, 0.5)  # the first axis' settings on both, no calibration
    assert [(c.mapping, c.gain, c.calibration, c.aspect) for c in other.axes] == [
        ("roll", 2.0, None, 0.5), ("height", 2.0, None, 0.5)]
    fresh = config_for("position+height", MapperConfig("roll", dead_zone=0.2), 2.0)
    assert [(c.mapping, c.dead_zone, c.aspect) for c in fresh.axes] == [("position", 0.2, 2.0),
                                                                         ("height", 0.2, 2.0)]


def test_a_hand_controller_before_and_through_its_calibration():
    spec, space = envs.get_spec("pendulum"), envs.make("pendulum").action_space
    hc = HandController(spec, space, "roll", MapperConfig(gain=2.0))
    assert hc.mapper.config.gain == 2.0 and hc.mapper.config.aspect == 1.0  # the default: square
    assert hc.last is None and hc.calibrated is None  # the session reads both as "none yet"
    assert hc.finish_calibration() is None  # none started
    with pytest.raises(UserError) as info:
        hc.start_calibration(0)
    assert str(info.value) == "calibration needs a positive number of seconds, got 0"
    hc.start_calibration()
    assert hc.calibrator.seconds == 3.0  # README: hold it over its range for 3 s
    hand = synthetic_hand(wrist=(0.5, 0.75), roll_rad=math.radians(20.0), scale=0.15)
    d = hc.decide(0.0, hand)  # one frame is enough to calibrate from
    assert d.value == hc.last.value and isinstance(d.value, float) and d.hand
    cal = hc.finish_calibration()
    assert cal is not None and hc.calibrated == cal
    discrete = envs.get_spec("cartpole-discrete")
    with pytest.raises(UserError) as info:
        HandController(discrete, envs.make("cartpole-discrete").action_space, "roll+height")
    assert str(info.value) == "roll+height gives two values: cartpole-discrete takes one; use roll or position"


def test_action_as_list_rounds_to_six_digits():
    assert action_as_list(np.array([0.12345678], np.float64)) == [0.123457]
    assert action_as_list(1) == [1.0]


def test_keys_ramp_at_four_per_second_and_ease_back():
    pend = envs.make("pendulum").action_space
    kc = KeyController(envs.get_spec("pendulum"), pend)
    d = kc.decide(10.0, False, True)
    assert (d.value, d.state, d.hand) == (0.0, "tracking", False)
    assert kc.decide(10.1, False, True).value == pytest.approx(0.4)  # 4 per second
    assert kc.decide(10.3, False, True).value == pytest.approx(1.0)
    d = kc.decide(10.4, False, False)  # released: back towards 0 at the same rate
    assert d.value == pytest.approx(0.6)
    assert pend.contains(d.action) and d.action[0] == pytest.approx(1.2)
    assert kc.decide(10.35, True, False).value == pytest.approx(0.6)  # time going back: no step
    for pointer, value, torque_ in ((0.3, 0.3, 0.6), (1.5, 1.0, 2.0), (-1.5, -1.0, -2.0), (0.0, 0.0, 0.0)):
        d = kc.decide(11.0, False, False, pointer)
        assert d.value == value and d.action[0] == pytest.approx(torque_)
    assert kc.to_action(-0.5)[0] == pytest.approx(-1.0) and kc.to_action(0.5)[0] == pytest.approx(1.0)
    discrete = KeyController(envs.get_spec("cartpole-discrete"), envs.make("cartpole-discrete").action_space)
    assert discrete.decide(0.0, False, False, 1.0).action == 1
    assert discrete.decide(0.1, False, False, -1.0).action == 0
