"""The refusals' words (killing the mutation bench's "error message text" survivors): a user's flag
error names the setting and its limit and ends "fix the mapper setting"; a programmer's ValueError
names what was given wrong. Each whole message is matched, case and all."""

from __future__ import annotations

import re

import numpy as np
import pytest

from gesture_gym.agents.ddpg import DDPG, DDPGConfig
from gesture_gym.control.calibration import Calibrator
from gesture_gym.control.filters import OneEuroFilter
from gesture_gym.control.mapper import GestureMapper, MapperConfig
from gesture_gym.envs.cartpole_continuous import ContinuousCartPoleEnv
from gesture_gym.errors import UserError
from gesture_gym.game.clock import StepClock


def whole(message: str) -> str:
    return "^" + re.escape(message) + "$"


@pytest.mark.parametrize(("kwargs", "message"), [
    ({"grace": -0.1}, "grace and ease must be >= 0 seconds"),
    ({"ease": -0.1}, "grace and ease must be >= 0 seconds"),
    ({"max_rate": 0.0}, "max rate must be > 0 per second"),
    ({"min_cutoff": 0.0}, "min cutoff must be > 0 Hz"),
    ({"beta": -0.5}, "beta must be >= 0"),
])
def test_a_bad_mapper_setting_is_named_to_the_user(kwargs, message):
    # --min-cutoff, --beta and --max-rate reach these checks; the CLI prints the message as it is
    with pytest.raises(UserError, match=whole(f"{message}: fix the mapper setting")):
        MapperConfig(**kwargs)


@pytest.mark.parametrize(("low", "high", "message"), [
    (-np.inf, 1.0, "the action space must be bounded to map a hand onto it"),
    (-1.0, np.nan, "the action space must be bounded to map a hand onto it"),
    (1.0, -1.0, "the action space needs low <= high"),
])
def test_the_mapper_says_which_action_space_it_refuses(low, high, message):
    with pytest.raises(ValueError, match=whole(message)):
        GestureMapper(np.array([low]), np.array([high]))


def test_filter_calibrator_clock_and_ddpg_refusals_say_what_is_wrong():
    with pytest.raises(ValueError, match=whole("One Euro needs min_cutoff > 0, d_cutoff > 0 and beta >= 0")):
        OneEuroFilter(min_cutoff=0.0)
    for kwargs in ({"seconds": 0.0}, {"min_span": 0.0}):
        with pytest.raises(ValueError, match=whole("Calibrator needs seconds > 0 and min_span > 0")):
            Calibrator(**kwargs)
    with pytest.raises(ValueError, match=whole("no hand was seen while calibrating")):
        Calibrator(1.0).result()
    with pytest.raises(ValueError, match=whole("dt must be a positive number, got 0.0")):
        StepClock(0.0)
    with pytest.raises(ValueError, match=whole("DDPG needs a bounded continuous (Box) action space")):
        DDPG(3, np.array([-np.inf]), np.array([1.0]), DDPGConfig(), np.random.default_rng(0))


def test_cartpole_stepped_before_reset_says_to_reset():
    env = ContinuousCartPoleEnv()
    with pytest.raises(AssertionError, match=whole("Call reset before using step method.")):
        env.step(np.array([0.0], dtype=np.float32))
