"""Tests written to kill the survivors of the mutation bench (bench/mutation.py; the README lists the
ones left, with why each is equivalent): settings' edges, defaults a user relies on, shapes and
clamps of the mapper, the choosers' lines, the continuous CartPole's spaces, DDPG's refusals."""

from __future__ import annotations

import itertools
import math

import gymnasium as gym
import numpy as np
import pytest

from gesture_gym import envs
from gesture_gym.agents.ddpg import DDPG, DDPGConfig, terminal_flag
from gesture_gym.control import geometry
from gesture_gym.control.calibration import Calibration, Calibrator
from gesture_gym.control.filters import OneEuroFilter
from gesture_gym.control.mapper import GestureMapper, MapperConfig, clip_action
from gesture_gym.envs.choosers import Hysteresis, ThreeWay
from gesture_gym.errors import UserError


def hand(x: float = 0.5, roll_deg: float = 0.0) -> np.ndarray:
    h = geometry.synthetic_hand(wrist=(0.5, 0.75), roll_rad=math.radians(roll_deg), scale=0.15)
    h[:, 0] += x - geometry.palm_centre(h)[0]
    return h


# --- the mapper -----------------------------------------------------------------------------------

@pytest.mark.parametrize(("kwargs", "ok"), [
    ({"grace": 0.0}, True), ({"ease": 0.0}, True), ({"grace": -0.1}, False), ({"ease": -0.1}, False),
    ({"max_rate": 0.5}, True), ({"max_rate": 0.0}, False), ({"min_cutoff": 0.5}, True),
    ({"min_cutoff": 0.0}, False), ({"beta": 0.0}, True), ({"beta": 0.5}, True), ({"beta": -0.1}, False),
    ({"aspect": 0.0}, False), ({"aspect": 0.5}, True),
])
def test_mapper_settings_edges(kwargs, ok):
    if ok:
        MapperConfig(**kwargs)
    else:
        with pytest.raises(UserError, match=r": fix the mapper setting$"):
            MapperConfig(**kwargs)


def test_an_unknown_mapping_lists_the_choices():
    choices = "choose one of roll, position, height, openness"
    with pytest.raises(UserError, match=f"unknown mapping 'wave': {choices}"):
        MapperConfig(mapping="wave")


def test_clip_action_without_time_does_not_move_and_clamps_both_ends():
    assert clip_action(1.0, -1.0, 1.0, last=0.25, max_rate=2.0)[()] == 0.25  # dt defaults to 0
    assert clip_action(-5.0, -2.0, 2.0)[()] == -2.0 and clip_action(5.0, -2.0, 2.0)[()] == 2.0
    assert clip_action(np.array([-3.0, 3.0]), np.array([-1.0, 0.0]), np.array([1.0, 2.0])).tolist() == [-1, 2]


def test_mapper_spaces_broadcast_and_are_checked():
    assert GestureMapper(np.array([-1.0, -2.0]), 3.0).to_action(0.0).tolist() == [1.0, 0.5]
    assert GestureMapper(-1.0, np.array([1.0, 3.0])).to_action(1.0).tolist() == [1.0, 3.0]
    assert GestureMapper(0.5, 0.5).to_action(0.3).tolist() == 0.5  # a fixed action is allowed
    for low, high in ((-1.0, math.inf), (-math.inf, 1.0), (1.0, -1.0)):
        with pytest.raises(ValueError):
            GestureMapper(low, high)


def test_recalibrating_while_tracking_restarts_the_roll_cleanly():
    m = GestureMapper(-1.0, 1.0, MapperConfig("roll", dead_zone=0.0))
    for i in range(10):
        m.update(i / 30, hand(roll_deg=10.0))
    m.calibrate(Calibration(neutral=math.radians(10.0), span=math.radians(20.0)))
    assert m.update(10 / 30, hand(roll_deg=20.0)).value == pytest.approx(0.5, abs=1e-6)
    assert m.calibrator().seconds == 3.0


@pytest.mark.parametrize("mapping", ["roll", "height", "openness"])
def test_each_mapping_reads_its_own_feature_with_the_aspect(mapping):
    h = hand(roll_deg=30.0)
    m = GestureMapper(-1.0, 1.0, MapperConfig(mapping, aspect=1.7))
    expected = {"roll": geometry.roll(h, 1.7), "height": geometry.height(h),
                "openness": geometry.openness(h, 1.7)}[mapping]
    assert m.feature(h) == pytest.approx(expected)
    assert m.update(0.0, h).raw == pytest.approx(expected)


def test_the_first_frame_is_not_rate_limited_and_late_frames_do_not_widen_the_limit():
    m = GestureMapper(-1.0, 1.0, MapperConfig("position", Calibration(0.5, 0.25), dead_zone=0.0, max_rate=1.0))
    assert m.update(1.0, hand(x=0.7)).value == pytest.approx(0.8, abs=1e-6)
    m.update(0.5, hand(x=0.3))  # a frame from the past: nothing may move
    out = m.update(1.05, hand(x=0.3))
    assert out.value >= 0.8 - 1.0 * 0.05 - 1e-9


def test_landmarks_with_two_columns_count_and_a_missing_depth_does_not_lose_the_hand():
    m = GestureMapper(-1.0, 1.0, MapperConfig("position", Calibration(0.5, 0.25), dead_zone=0.0))
    assert m.update(0.0, hand(x=0.6)[:, :2]).state == "tracking"
    h = hand(x=0.6)
    h[:, 2] = np.nan
    assert m.update(0.1, h).state == "tracking"


def test_the_filter_input_is_held_just_past_full_output():
    m = GestureMapper(-1.0, 1.0, MapperConfig("position", Calibration(0.5, 0.25), dead_zone=0.05, gain=2.0))
    for i in range(30):
        m.update(i / 30, hand(x=0.99))  # x = 2 spans past neutral
    bound = 0.05 + (1 - 0.05) / 2.0 + 0.25
    assert m._filter.value == pytest.approx(bound, abs=1e-3)
    for i in range(30, 90):
        m.update(i / 30, hand(x=0.01))
    assert m._filter.value == pytest.approx(-bound, abs=1e-3)


def test_at_exactly_the_grace_the_hand_is_still_held():
    m = GestureMapper(-1.0, 1.0, MapperConfig("position", Calibration(0.5, 0.25), dead_zone=0.0, grace=0.25))
    m.update(1.0, hand(x=0.6))
    assert m.update(1.25, None).state == "holding"
    assert m.update(1.26, None).state == "lost"


# --- calibration, choosers, filter, geometry -----------------------------------------------------

def test_calibrations_are_finite_with_a_positive_span():
    for neutral, span in ((math.nan, 1.0), (0.0, math.inf), (0.0, 0.0), (math.inf, 1.0), (0.0, -1.0)):
        with pytest.raises(ValueError, match="calibration needs a finite neutral and a span > 0"):
            Calibration(neutral, span)
    assert Calibrator.for_mapping("roll").seconds == 3.0


def test_chooser_bands_may_touch_zero_and_each_other_and_start_centred():
    Hysteresis(on=0.2, off=0.0)
    Hysteresis(on=0.2, off=0.2)
    with pytest.raises(ValueError, match="Hysteresis needs 0 <= off <= on < 1"):
        Hysteresis(on=0.1, off=0.2)
    h = Hysteresis()
    h(0.9)
    h.reset()
    assert h.centred is True and h.choice is None


def test_three_way_lines_are_exact():
    t = ThreeWay()  # on 0.4, off 0.2, first-call boundaries at +/-0.3
    assert t(0.3) == 1 and ThreeWay()(-0.3) == 1 and ThreeWay()(0.3001) == 2 and ThreeWay()(-0.3001) == 0
    assert t(0.4) == 1 and t(0.4001) == 2
    assert t(0.2) == 2 and t(0.1999) == 1
    assert t(-0.4) == 1 and t(-0.4001) == 0
    assert t(-0.2) == 0 and t(-0.1999) == 1


def test_one_euro_refuses_a_zero_speed_cutoff():
    with pytest.raises(ValueError, match="d_cutoff > 0"):
        OneEuroFilter(1.0, 0.0, d_cutoff=0.0)


def test_geometry_takes_two_columns_and_a_degenerate_hand_has_no_roll():
    h = hand(roll_deg=25.0)
    assert geometry.roll(h[:, :2]) == pytest.approx(geometry.roll(h))
    assert geometry.roll(np.full((21, 3), 0.5)) == 0.0


def test_the_synthetic_hand_is_a_rigid_upright_open_palm_by_default():
    def dists(h):
        xy = h[:, :2]
        return np.linalg.norm(xy[:, None] - xy[None], axis=2)

    upright = geometry.synthetic_hand()
    assert geometry.roll(upright) == pytest.approx(0.0, abs=1e-9)
    assert geometry.openness(upright) == 1.0
    np.testing.assert_allclose(dists(geometry.synthetic_hand(roll_rad=0.7)), dists(upright), atol=1e-12)
    np.testing.assert_allclose(geometry.synthetic_hand(open_=2.0), upright)
    np.testing.assert_allclose(geometry.synthetic_hand(open_=-1.0), geometry.synthetic_hand(open_=0.0))
    palm = np.linalg.norm(upright[9, :2] - upright[0, :2])
    assert 0.1 < palm < 0.3  # scale 0.2 of the picture, not 1.2


# --- envs and DDPG -------------------------------------------------------------------------------

def test_the_continuous_cartpole_spaces_are_the_readmes():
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


def test_the_cart_ends_the_episode_past_2_4_m():
    env = envs.make("cartpole").unwrapped
    env.reset(seed=0)
    env.state = np.array([2.39, 1.0, 0.0, 0.0])
    assert env.step(np.array([0.0]))[2] is True  # 2.39 + 0.02 = 2.41 > 2.4
    env.state = np.array([2.3, 1.0, 0.0, 0.0])
    assert env.step(np.array([0.0]))[2] is False


def test_ddpg_refuses_unbounded_or_empty_spaces_and_seeds_its_networks():
    cfg = DDPGConfig(hidden=(8,))
    for low, high in (([-1.0], [np.inf]), ([-np.inf], [1.0]), ([1.0], [1.0]), ([1.0], [-1.0])):
        with pytest.raises(ValueError, match="bounded continuous"):
            DDPG(2, np.array(low), np.array(high), cfg, np.random.default_rng(0))
    a, b, c = (DDPG(2, np.array([-1.0]), np.array([1.0]), cfg, np.random.default_rng(s)) for s in (0, 0, 1))
    np.testing.assert_array_equal(a.actor.flat, b.actor.flat)
    assert not np.array_equal(a.actor.flat, c.actor.flat) and np.abs(a.actor.flat).max() > 0
    assert terminal_flag(False, True) is False and terminal_flag(True, False) is True


# --- the arena -----------------------------------------------------------------------------------

class _Still(gym.Env):
    """An env with no dt or tau: the arena steps it at its render rate."""

    observation_space = gym.spaces.Box(-1.0, 1.0, (1,), np.float32)
    action_space = gym.spaces.Box(-1.0, 1.0, (1,), np.float32)

    def __init__(self, metadata: dict, dt: float | None = None) -> None:
        self.metadata = metadata
        if dt is not None:
            self.dt = dt


def test_the_step_period_is_dt_or_tau_else_the_render_rate():
    from gesture_gym.envs import step_period

    assert step_period(envs.make("pendulum")) == 0.05 and step_period(envs.make("cartpole")) == 0.02
    cart = envs.make("cartpole")
    cart.metadata = {**cart.metadata, "render_fps": 25}  # tau wins over the render rate
    assert step_period(cart) == 0.02
    assert step_period(_Still({"render_fps": 40})) == 0.025
    assert step_period(_Still({})) == pytest.approx(1 / 30)  # no render rate either: 30 a second
    assert step_period(_Still({"render_fps": 40}, dt=0.0)) == 0.025  # a zero dt is no period


def test_step_and_episode_records_are_what_results_files_hold():
    from gesture_gym.game.arena import Episode, StepRecord

    rec = StepRecord(0.05, True, [1.5], -0.25, "tracking", 0)
    assert rec.as_dict() == {"t": 0.05, "hand": True, "action": [1.5], "reward": -0.25,
                             "state": "tracking", "episode": 0}
    ep = Episode(7, ret=-12.3456789123, steps=200, terminated=False, truncated=True)
    assert ep.as_dict() == {"seed": 7, "return": -12.345679, "steps": 200, "terminated": False,
                            "truncated": True}


def test_the_arena_sums_each_episodes_return_and_bumps_its_version_on_every_change():
    from gesture_gym.game.arena import Arena

    arena = Arena("cartpole", seed=0, render_mode=None)
    assert arena.spec.name == "cartpole" and arena.env.render_mode is None
    assert Arena("pendulum", render_mode="rgb_array").env.render_mode == "rgb_array"
    versions, rewards = [arena.version], []
    for _ in range(40):
        reward, _ = arena.step(np.array([1.0], np.float32))  # falls, resets, falls again
        rewards.append(reward)
        versions.append(arena.version)
    assert all(b > a for a, b in itertools.pairwise(versions))  # every step and reset
    first = arena.episodes[0]
    assert first.terminated and first.ret == pytest.approx(sum(rewards[: first.steps]))
    second = arena.episodes[1]
    assert second.ret == pytest.approx(sum(rewards[first.steps : first.steps + second.steps]))
