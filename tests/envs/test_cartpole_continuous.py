"""Tests of gesture_gym/envs/cartpole_continuous.py (a test's marker says its campaign)."""

from __future__ import annotations

import re

import numpy as np
import pygame
import pytest

from gesture_gym.envs import close_under_window as close_env
from gesture_gym.envs.cartpole_continuous import ContinuousCartPoleEnv
from gesture_gym.game.arena import Arena

# Mutants: What the core group's mutation run left (bench/mutation.py
# --group core): a picture or a video checked whole before it gets its name, the scoreboard's fallback board,
# leagues and day, an env closed under a live window, the rate limit's edges, the mapper's refusals and
# openness on a wide image, an episode cut by its time limit, CartPole drawn in human mode.


@pytest.mark.mutant
def test_closing_an_env_that_drew_leaves_the_window_open() -> None:
    pygame.init()
    try:
        window = pygame.display.set_mode((80, 60))
        for name in ("pendulum", "cartpole", "cstr"):  # classic envs have a screen; the CSTR has not
            arena = Arena(name)
            assert arena.render().ndim == 3
            arena.close()
            assert pygame.display.get_init() and pygame.display.get_surface() is window
        env = ContinuousCartPoleEnv(render_mode="rgb_array")
        env.reset(seed=0)
        env.render()
        close_env(env)
        assert env.screen is None and pygame.display.get_surface() is window
    finally:
        pygame.quit()


@pytest.mark.mutant
def test_cartpole_draws_each_step_in_human_mode_only() -> None:
    try:
        for mode, draws in (("human", 3), ("rgb_array", 0)):
            env = ContinuousCartPoleEnv(render_mode=mode)
            env.reset(seed=0)
            drawn = []
            draw = env.render
            env.render = lambda draw=draw, drawn=drawn: drawn.append(1) or draw()  # type: ignore[method-assign]
            for _ in range(3):
                env.step(np.array([0.3], np.float32))
            assert len(drawn) == draws, mode
            if mode == "human":
                assert pygame.display.get_surface() is not None
            env.close()
    finally:
        pygame.quit()


# Mutants: The refusals' words (killing the mutation bench's "error
# message text" survivors): a user's flag error names the setting and its limit and ends "fix the mapper
# setting"; a programmer's ValueError names what was given wrong. Each whole message is matched, case and all.


def whole(message: str) -> str:
    return "^" + re.escape(message) + "$"


@pytest.mark.mutant
def test_cartpole_stepped_before_reset_says_to_reset():
    env = ContinuousCartPoleEnv()
    with pytest.raises(AssertionError, match=whole("Call reset before using step method.")):
        env.step(np.array([0.0], dtype=np.float32))
