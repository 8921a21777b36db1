import itertools
import math

import numpy as np
import pytest

from gesture_gym.control import geometry
from gesture_gym.game.arena import Arena


def test_pendulum_steps_at_its_dt_and_seeds_each_episode():
    a, b = Arena("pendulum", seed=7), Arena("pendulum", seed=7)
    assert a.dt == 0.05
    np.testing.assert_array_equal(a.obs, b.obs)
    assert not np.array_equal(a.obs, Arena("pendulum", seed=8).obs)


def test_episodes_that_end_are_reset_and_counted():
    arena = Arena("cartpole", seed=0, render_mode=None)
    assert arena.dt == 0.02
    ends = 0
    for _ in range(300):
        _, ended = arena.step(np.array([1.0], dtype=np.float32))  # full push: falls fast
        ends += ended
    finished = arena.episodes[:-1]
    assert ends == len(finished) >= 3
    assert all(e.terminated for e in finished)
    assert [e.seed for e in arena.episodes] == list(range(len(arena.episodes)))
    assert sum(e.steps for e in arena.episodes) == 300


def test_render_gives_an_image():
    img = Arena("pendulum").render()
    assert img.ndim == 3 and img.shape[2] == 3 and img.std() > 0


def test_panels_still_draw_after_an_env_closes_pygame():
    import pygame

    from gesture_gym.ui import theme

    pygame.init()
    theme.font(30).render("before", True, theme.TEXT)
    arena = Arena("pendulum")
    arena.render()
    arena.close()  # Gymnasium's close() calls pygame.quit()
    pygame.init()  # and something initialises pygame again before the next frame is drawn
    assert theme.font(30).render("after", True, theme.TEXT).get_width() > 0
    again = Arena("pendulum")
    again.render()
    again.close()  # a second quit is noticed too
    pygame.init()
    assert theme.font(30).render("again", True, theme.TEXT).get_width() > 0


# Mutants: Tests written to kill the survivors of the mutation bench
# (bench/mutation.py; the README lists the ones left, with why each is equivalent): settings' edges, defaults
# a user relies on, shapes and clamps of the mapper, the choosers' lines, the continuous CartPole's spaces,
# DDPG's refusals.


def hand(x: float = 0.5, roll_deg: float = 0.0) -> np.ndarray:
    h = geometry.synthetic_hand(wrist=(0.5, 0.75), roll_rad=math.radians(roll_deg), scale=0.15)
    h[:, 0] += x - geometry.palm_centre(h)[0]
    return h


@pytest.mark.mutant
def test_step_and_episode_records_are_what_results_files_hold():
    from gesture_gym.game.arena import Episode, StepRecord

    rec = StepRecord(0.05, True, [1.5], -0.25, "tracking", 0)
    assert rec.as_dict() == {"t": 0.05, "hand": True, "action": [1.5], "reward": -0.25,
                             "state": "tracking", "episode": 0}
    ep = Episode(7, ret=-12.3456789123, steps=200, terminated=False, truncated=True)
    assert ep.as_dict() == {"seed": 7, "return": -12.345679, "steps": 200, "terminated": False,
                            "truncated": True}


@pytest.mark.mutant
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


# Mutants: What the core group's mutation run left (bench/mutation.py
# --group core): a picture or a video checked whole before it gets its name, the scoreboard's fallback board,
# leagues and day, an env closed under a live window, the rate limit's edges, the mapper's refusals and
# openness on a wide image, an episode cut by its time limit, CartPole drawn in human mode.


@pytest.mark.mutant
def test_an_arena_passes_its_overrides_to_the_env() -> None:
    arena = Arena("pendulum", overrides={"g": 3.5})
    assert arena.env.unwrapped.g == 3.5
    assert Arena("pendulum").env.unwrapped.g == 9.81
    arena.close()


@pytest.mark.mutant
def test_an_episode_cut_by_its_time_limit_says_truncated() -> None:
    arena = Arena("pendulum", seed=3)
    ended = [arena.step(np.zeros(1, np.float32))[1] for _ in range(200)]
    assert ended == [False] * 199 + [True]
    first = arena.episodes[0].as_dict()
    assert first["truncated"] is True and first["terminated"] is False and first["steps"] == 200
    assert arena.episode.seed == 4 and arena.episode.steps == 0
    arena.close()
