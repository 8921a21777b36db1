"""Tests of gesture_gym/game/controllers.py (a test's marker says its campaign: mutant, hardening, property)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from gesture_gym import envs
from gesture_gym.control.calibration import Calibration
from gesture_gym.control.geometry import synthetic_hand
from gesture_gym.control.mapper import MapperConfig
from gesture_gym.control.two_axis import TwoAxisConfig
from gesture_gym.errors import UserError
from gesture_gym.game.controllers import HandController, KeyController, action_as_list, config_for

# Mutants: Tests written for the mutation bench's survivors in
# gesture_gym/game/opponents.py and controllers.py: the classic controllers against hand-computed torques and
# the LQR gain of the env's own linearisation, what the screen says about a policy and where it was trained,
# which policies are refused, the fallbacks; the hand's and the keys' controllers.


CAL = Calibration(neutral=0.1, span=0.4)


@pytest.mark.mutant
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


@pytest.mark.mutant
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


@pytest.mark.mutant
def test_action_as_list_rounds_to_six_digits():
    assert action_as_list(np.array([0.12345678], np.float64)) == [0.123457]
    assert action_as_list(1) == [1.0]


@pytest.mark.mutant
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
