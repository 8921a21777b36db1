"""The three-way chooser (Acrobot: torque -1, 0, +1) and the controllers that use it."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest

from gesture_gym import envs
from gesture_gym.envs.choosers import Hysteresis, ThreeWay, chooser
from gesture_gym.game.controllers import HandController, KeyController


def test_a_ramp_switches_at_on_going_out_and_at_off_coming_back():
    up = np.linspace(-1.0, 1.0, 201)  # steps of 0.01
    w = ThreeWay(on=0.4, off=0.2)
    choices = w.over(np.concatenate([up, up[::-1]]))
    going, coming = choices[:201], choices[201:][::-1]  # both indexed by the value `up`
    np.testing.assert_array_equal(going[up < -0.2 - 1e-9], 0)  # holds torque -1 until |v| < off
    np.testing.assert_array_equal(going[np.abs(up) < 0.2 - 1e-9], 1)
    np.testing.assert_array_equal(going[(up > -0.2 + 1e-9) & (up < 0.4 - 1e-9)], 1)
    np.testing.assert_array_equal(going[up > 0.4 + 1e-9], 2)  # enters +1 only past on
    np.testing.assert_array_equal(coming[up > 0.2 + 1e-9], 2)  # and holds it down to off
    np.testing.assert_array_equal(coming[(up < 0.2 - 1e-9) & (up > -0.4 + 1e-9)], 1)
    np.testing.assert_array_equal(coming[up < -0.4 - 1e-9], 0)
    assert choices.dtype == np.int64 and set(choices) == {0, 1, 2}


def test_jitter_inside_a_band_keeps_the_choice():
    rng = np.random.default_rng(3)
    w = ThreeWay()
    for start, band, expected in ((0.0, (0.21, 0.39), 1), (0.5, (0.21, 0.39), 2),
                                  (-0.5, (-0.39, -0.21), 0), (0.0, (-0.39, -0.21), 1)):
        w.reset()
        w(start)
        assert set(w.over(rng.uniform(*band, 500))) == {expected}
    # A noisy hand crossing a boundary switches once, not on every frame
    w.reset()
    values = np.linspace(0.0, 0.6, 300) + rng.normal(0.0, 0.05, 300)
    changes = np.count_nonzero(np.diff(w.over(values)))
    assert changes <= 2
    naive = np.count_nonzero(np.diff(np.digitize(values, [-0.3, 0.3])))
    assert naive > 5 * changes  # a plain threshold at the band's middle chatters


def test_a_fast_swing_goes_straight_from_minus_to_plus():
    w = ThreeWay()
    assert w.over(np.array([-0.9, 0.9, -0.9])).tolist() == [0, 2, 0]


def test_first_choice_is_the_nearest_zone_and_reset_forgets():
    w = ThreeWay(on=0.4, off=0.2)
    assert w(0.31) == 2 and not w.centred  # band middle 0.3
    w.reset()
    assert w(0.29) == 1 and w.centred
    w.reset()
    assert w(-0.31) == 0
    with pytest.raises(ValueError):
        ThreeWay(on=0.2, off=0.3)
    with pytest.raises(ValueError):
        ThreeWay(on=1.0, off=0.2)


def test_chooser_picks_by_the_number_of_actions():
    assert isinstance(chooser(2), Hysteresis) and isinstance(chooser(3), ThreeWay)
    with pytest.raises(ValueError, match="2 or 3"):
        chooser(4)


def test_keys_drive_a_three_way_env_through_all_torques():
    space = gym.spaces.Discrete(3)
    keys = KeyController(envs.get_spec("acrobot-discrete"), space, ramp=4.0)
    seen = [keys.decide(0.05 * k, left=False, right=True).action for k in range(10)]  # 0 -> +1
    assert seen[0] == 1 and seen[-1] == 2 and sorted(set(seen)) == [1, 2]
    seen = [keys.decide(0.5 + 0.05 * k, left=False, right=False).action for k in range(1, 20)]
    assert seen[-1] == 1  # released: eases back to no torque
    seen = [keys.decide(1.5 + 0.05 * k, left=True, right=False).action for k in range(1, 20)]
    assert seen[-1] == 0
    assert keys.decide(3.0, False, False, pointer=0.9).action == 2


def test_hand_controller_uses_three_way_for_acrobot_and_two_way_for_cartpole():
    three = HandController(envs.get_spec("acrobot-discrete"), gym.spaces.Discrete(3))
    two = HandController(envs.get_spec("cartpole-discrete"), gym.spaces.Discrete(2))
    assert isinstance(three.hysteresis, ThreeWay) and isinstance(two.hysteresis, Hysteresis)
    assert HandController(envs.get_spec("acrobot"), envs.make("acrobot").action_space).hysteresis is None


# Mutants: Tests written to kill the survivors of the mutation bench
# (bench/mutation.py; the README lists the ones left, with why each is equivalent): settings' edges, defaults
# a user relies on, shapes and clamps of the mapper, the choosers' lines, the continuous CartPole's spaces,
# DDPG's refusals.


@pytest.mark.mutant
def test_chooser_bands_may_touch_zero_and_each_other_and_start_centred():
    Hysteresis(on=0.2, off=0.0)
    Hysteresis(on=0.2, off=0.2)
    with pytest.raises(ValueError, match="Hysteresis needs 0 <= off <= on < 1"):
        Hysteresis(on=0.1, off=0.2)
    h = Hysteresis()
    h(0.9)
    h.reset()
    assert h.centred is True and h.choice is None


@pytest.mark.mutant
def test_three_way_lines_are_exact():
    t = ThreeWay()  # on 0.4, off 0.2, first-call boundaries at +/-0.3
    assert t(0.3) == 1 and ThreeWay()(-0.3) == 1 and ThreeWay()(0.3001) == 2 and ThreeWay()(-0.3001) == 0
    assert t(0.4) == 1 and t(0.4001) == 2
    assert t(0.2) == 2 and t(0.1999) == 1
    assert t(-0.4) == 1 and t(-0.4001) == 0
    assert t(-0.2) == 0 and t(-0.1999) == 1


# Mutants: Tests written for the mutation bench's survivors in
# gesture_gym/envs (the registry, Competence, EnvSpec, the choosers, the checked env of a policy file,
# continuous Acrobot): values by hand, refusals word for word, and Gymnasium's own Acrobot-v1 as the reference
# of the wrapped one.


@pytest.mark.mutant
def test_a_first_value_of_zero_pushes_right() -> None:
    assert Hysteresis()(0.0) == 1 and Hysteresis()(-1e-9) == 0


@pytest.mark.mutant
def test_a_first_value_on_a_three_way_boundary_is_the_middle() -> None:
    # on 0.5, off 0.25: the zones meet at +/-0.375 exactly
    assert ThreeWay(0.5, 0.25)(0.375) == 1 and ThreeWay(0.5, 0.25)(-0.375) == 1
    assert ThreeWay(0.5, 0.25)(0.376) == 2 and ThreeWay(0.5, 0.25)(-0.376) == 0


@pytest.mark.mutant
def test_choices_over_values_are_int64_even_for_none() -> None:
    assert Hysteresis().over(np.array([])).dtype == np.int64
    assert ThreeWay().over([]).dtype == np.int64
    assert ThreeWay().over(np.array([[0.9], [0.1], [-0.9]])).tolist() == [2, 1, 0]


# Edges: The edges of the control layer that the mutation bench
# (bench/mutation.py) found untested: calibration's percentiles and both-sided span, its refusals, the
# hysteresis lines themselves, the choosers' output type, openness at its ends, and mirroring.


def test_hysteresis_switches_only_past_the_line_not_on_it():
    h = Hysteresis()  # on 0.2, off 0.1 (README: switching only past +/-0.2)
    assert h(-0.5) == 0
    assert h(0.2) == 0  # on the line: kept
    assert h(0.2001) == 1
    assert h(-0.2) == 1
    assert h(-0.2001) == 0
    h(0.1)
    assert h.centred  # |value| <= off is the centre band, the line included
    h(0.1001)
    assert not h.centred


def test_choices_come_out_as_integers():
    out = Hysteresis().over([0.5, -0.5, 0.0])
    assert out.dtype == np.int64 and out.tolist() == [1, 0, 0]
