"""The source page's other envs: Acrobot (three-way), MountainCarContinuous, LunarLanderContinuous and
BipedalWalker (Box2D): they make, step, render, a real clip drives them, and shipped policies play."""

from __future__ import annotations

import itertools
import math
import warnings
from functools import cache
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

from gesture_gym import envs
from gesture_gym.envs.choosers import ThreeWay
from gesture_gym.errors import UserError
from gesture_gym.game.options import HandOptions
from gesture_gym.replay.run import ReplayOptions, run_replay

BOX2D = ("lunarlander", "bipedalwalker")
NEW = ("acrobot", "acrobot-discrete", "mountaincar", *BOX2D)


def need_box2d(name: str) -> None:
    if name in BOX2D:
        pytest.importorskip("Box2D", reason="Box2D is absent (optional extra: pip install -e \".[box2d]\")")


@pytest.mark.parametrize("name", NEW)
def test_env_makes_steps_and_renders(name):
    need_box2d(name)
    env = envs.make(name, render_mode="rgb_array")
    obs, _ = env.reset(seed=0)
    assert env.observation_space.contains(obs)
    first = env.render()
    env.action_space.seed(0)
    for _ in range(20):  # a full push where the action is a force, so the scene surely moves
        action = env.action_space.high if isinstance(env.action_space, gym.spaces.Box) \
            else env.action_space.sample()
        obs, reward, terminated, truncated, _ = env.step(action)
        assert np.isfinite(reward) and env.observation_space.contains(obs)
        if terminated or truncated:
            break
    frame = env.render()
    assert frame.ndim == 3 and frame.shape[2] == 3 and frame.shape[0] >= 400
    assert frame.std() > 5 and not np.array_equal(frame, first)  # a drawn scene, and it moved
    env.close()


@pytest.mark.parametrize("name", ["acrobot", "lunarlander"])
def test_env_passes_the_checker(name):
    need_box2d(name)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        check_env(envs.make(name).unwrapped)


def test_acrobot_wrapper_is_acrobot_v1_through_the_three_way_chooser():
    env, ref = envs.make("acrobot"), gym.make("Acrobot-v1")
    assert env.spec.id == envs.ACROBOT_CONTINUOUS_ID and env.spec.max_episode_steps == 500
    assert env.action_space == gym.spaces.Box(-1.0, 1.0, (1,), np.float32)
    values = np.random.default_rng(5).uniform(-1.0, 1.0, 300)
    choices = ThreeWay().over(values)  # the wrapper's defaults, its state carried along
    a, _ = env.reset(seed=9)
    b, _ = ref.reset(seed=9)
    np.testing.assert_array_equal(a, b)
    for v, c in zip(values, choices, strict=True):
        a, ra, ta, tra, info = env.step(np.array([v], np.float32))
        b, rb, tb, trb, _ = ref.step(int(c))
        np.testing.assert_array_equal(a, b)
        assert (ra, ta, tra) == (rb, tb, trb) and info["choice"] == c
        assert info["torque"] == (-1.0, 0.0, 1.0)[c]
    # reset forgets the held choice: 0.3 is in the +band, nearest zone on a fresh start is +1
    env.step(np.array([-0.9], np.float32))
    env.reset(seed=1)
    assert env.step(np.array([0.35], np.float32))[4]["choice"] == 2
    with pytest.raises(ValueError, match="one finite"):
        env.step(np.array([np.nan], np.float32))


def test_acrobot_steps_at_its_physical_rate():
    from gesture_gym.envs import step_period

    assert step_period(envs.make("acrobot")) == pytest.approx(0.2)
    assert step_period(envs.make("acrobot-discrete")) == pytest.approx(0.2)


def test_box2d_missing_is_a_user_error(monkeypatch):
    def no_box2d(*args, **kwargs):
        raise gym.error.DependencyNotInstalled('Box2D is not installed, run `pip install "gymnasium[box2d]"`')

    monkeypatch.setattr(gym, "make", no_box2d)
    with pytest.raises(UserError, match=r"lunarlander needs Box2D.*pip install -e \"\.\[box2d\]\""):
        envs.make("lunarlander")


# Replay: a real clip through MediaPipe, the mapper and the arena ----------------------------------

@pytest.fixture(scope="module")
def replay(media, model_path, tmp_path_factory):
    @cache
    def run(clip: str, env: str, mapping: str | None = None):
        out = tmp_path_factory.mktemp(f"{Path(clip).stem}-{env}")
        return run_replay(ReplayOptions(video=str(media / clip), env=env, hand=HandOptions(mapping),
                                        out=str(out), model=str(model_path), write_video=False,
                                        progress=False))

    return run


def steps_expected(manifest: dict, clip: str, dt: float) -> int:
    m = manifest[clip]
    return math.floor((m["frames"] - 1) / m["fps"] / dt + 1e-9) + 1


def test_a_rolled_hand_swings_the_acrobot_through_the_chooser(replay, manifest):
    r = replay("one_hand_roll.mp4", "acrobot")
    assert r["env_id"] == envs.ACROBOT_CONTINUOUS_ID and r["mapping"] == "roll"
    assert r["dt"] == pytest.approx(0.2)
    assert len(r["steps"]) == steps_expected(manifest, "one_hand_roll.mp4", 0.2)
    values = np.array([s["action"][0] for s in r["steps"]])
    assert values.min() >= -1.0 and values.max() <= 1.0 and values.max() - values.min() > 0.8
    choices = ThreeWay().over(values)
    assert len(set(choices.tolist())) >= 2  # the roll reaches full torque one way and back to none
    assert r["episode_return"] == -len(r["steps"])  # 5 s cannot swing it up: -1 per step


def test_a_hand_picks_the_acrobot_torques_without_chatter(replay, manifest):
    # The roll clip turns one way (full torque -1 and back to none), the sweep goes right (+1).
    seen = set()
    for clip, mapping, expected in (("one_hand_roll.mp4", "roll", {0, 1}),
                                    ("one_hand_sweep.mp4", "position", {1, 2})):
        r = replay(clip, "acrobot-discrete", mapping)
        assert len(r["steps"]) == steps_expected(manifest, clip, 0.2)
        choices = [int(s["action"][0]) for s in r["steps"]]
        assert set(choices) == expected
        switches = sum(a != b for a, b in itertools.pairwise(choices))
        assert 1 <= switches <= len(choices) // 4  # held through the bands
        seen |= set(choices)
    assert seen == {0, 1, 2}


@pytest.mark.parametrize(("env", "dt", "dims"), [("mountaincar", 1 / 30, 1), ("lunarlander", 1 / 50, 2)])
def test_a_swept_hand_drives_the_env_on_the_video_clock(replay, manifest, env, dt, dims):
    need_box2d(env)
    r = replay("one_hand_sweep.mp4", env, "position")
    assert r["dt"] == pytest.approx(dt)
    assert len(r["steps"]) == steps_expected(manifest, "one_hand_sweep.mp4", dt)
    act = np.array([s["action"] for s in r["steps"] if s["state"] == "tracking"])
    assert act.shape[1] == dims and act.max() - act.min() >= 1.0
    assert sum(e["steps"] for e in r["episodes"]) == len(r["steps"])


# Shipped policies: a short evaluation on seeds they were not evaluated on -----------------------

POLICIES = {  # env -> (10-episode mean it must beat, what random actions score on seeds 1000-1099)
    "acrobot": -150.0,  # random -488, never acting -500
    "mountaincar": 80.0,  # random -33, never pushing 0 (what Gaussian noise 0.1-1.0 learns); 90 solves
    "cstr": 700.0,  # Tc held at 300 K: 284, the tuned PI 765, best possible 800
    "lunarlander": 100.0,  # random -216, engines off -131; 200 counts as solved
    "bipedalwalker": 0.0,  # random -98, standing still -92; seeds 2000-2009 scored 63.9 when shipped
}


@pytest.mark.parametrize("env", sorted(POLICIES))
def test_shipped_policy_beats_its_threshold(env):
    from gesture_gym.agents.evaluate import evaluate
    from gesture_gym.agents.policy import load_policy, shipped_policy

    need_box2d(env)
    policy = load_policy(shipped_policy(env))
    assert policy.env_name == env
    result = evaluate(policy.act, policy.make_env, episodes=10, seed=2000)
    assert result.mean > POLICIES[env], result.line()


def test_gauge_names_the_acrobot_torque():
    spec = envs.get_spec("acrobot-discrete")
    assert [spec.describe(c) for c in (0, 1, 2)] == [
        "torque -1 N·m", "no torque", "torque +1 N·m"]
    assert envs.get_spec("cartpole-discrete").describe(0) == "push left"


def test_shipped_cstr_policy_beats_the_tuned_pi_on_the_same_schedules():
    from gesture_gym.agents.baselines import cstr_pi
    from gesture_gym.agents.evaluate import evaluate
    from gesture_gym.agents.policy import load_policy, shipped_policy

    policy = load_policy(shipped_policy("cstr"))
    ddpg = evaluate(policy.act, policy.make_env, episodes=10, seed=2000)
    pi_mean, _, runaways = cstr_pi.evaluate(range(2000, 2010))
    assert ddpg.mean > pi_mean and runaways == 0
    # The manifest holds the comparison on its own evaluation seeds (bench/more_envs.py cstr-vs-pi)
    base, ev = policy.manifest["baseline"], policy.manifest["evaluation"]
    assert base["seeds"] == [ev["seed"], ev["seed"] + ev["episodes"] - 1]
    assert base["ddpg"]["mean"] == pytest.approx(ev["mean"], abs=1e-3)
    assert base["pi"]["mean"] < base["ddpg"]["mean"] and base["pi"]["runaways"] == 0
