"""Tests of gesture_gym/control/mapper.py (a test's marker says its campaign: mutant, hardening, property)."""

from __future__ import annotations

import re

import numpy as np
import pytest

from gesture_gym.control.mapper import GestureMapper, MapperConfig, clip_action
from gesture_gym.errors import UserError

# Mutants: What the core group's mutation run left (bench/mutation.py
# --group core): a picture or a video checked whole before it gets its name, the scoreboard's fallback board,
# leagues and day, an env closed under a live window, the rate limit's edges, the mapper's refusals and
# openness on a wide image, an episode cut by its time limit, CartPole drawn in human mode.


def whole(message: str) -> str:
    return "^" + re.escape(message) + "$"


@pytest.mark.mutant
def test_a_rate_limit_of_zero_holds_and_a_slow_one_moves_slowly() -> None:
    np.testing.assert_allclose(clip_action(0.9, -1.0, 1.0, last=0.2, max_rate=0.0, dt=0.1), 0.2)
    np.testing.assert_allclose(clip_action(0.9, -1.0, 1.0, last=0.2, max_rate=0.5, dt=0.1), 0.25)
    np.testing.assert_allclose(clip_action(np.array([-2.0]), np.array([-2.0]), np.array([2.0]),
                                           last=np.array([0.0]), max_rate=0.5, dt=0.2), [-0.2])
    with pytest.raises(ValueError, match=whole("max rate must be a number >= 0 per second, got -1.0")):
        clip_action(0.5, -1.0, 1.0, last=0.0, max_rate=-1.0, dt=0.1)


@pytest.mark.mutant
@pytest.mark.parametrize(("last", "expected"), [(5.0, 1.9), (-7.0, -1.9)])
def test_a_last_action_outside_the_space_is_counted_from_its_edge(last: float, expected: float) -> None:
    # a step of 0.1: from the edge (2 or -2), not from the last action given
    got = clip_action(-expected * 10, -2.0, 2.0, last=last, max_rate=0.1, dt=0.5)
    np.testing.assert_allclose(got, expected, rtol=1e-6)


@pytest.mark.mutant
@pytest.mark.parametrize("shape", [(21,), (63,), (20, 3), (21, 1), (1, 21, 3)])
def test_the_mapper_refuses_a_wrong_shape_even_when_it_holds_nan(shape: tuple[int, ...]) -> None:
    mapper = GestureMapper(-2.0, 2.0)
    for fill in (0.5, np.nan):
        with pytest.raises(ValueError, match=whole(f"landmarks must be a (21, 2|3) array, got shape {shape}")):
            mapper.update(0.0, np.full(shape, fill))


# Mutants: The refusals' words (killing the mutation bench's "error
# message text" survivors): a user's flag error names the setting and its limit and ends "fix the mapper
# setting"; a programmer's ValueError names what was given wrong. Each whole message is matched, case and all.


@pytest.mark.mutant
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


@pytest.mark.mutant
@pytest.mark.parametrize(("low", "high", "message"), [
    (-np.inf, 1.0, "the action space must be bounded to map a hand onto it"),
    (-1.0, np.nan, "the action space must be bounded to map a hand onto it"),
    (1.0, -1.0, "the action space needs low <= high"),
])
def test_the_mapper_says_which_action_space_it_refuses(low, high, message):
    with pytest.raises(ValueError, match=whole(message)):
        GestureMapper(np.array([low]), np.array([high]))
