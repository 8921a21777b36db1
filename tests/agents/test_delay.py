"""The delay wrapper and the delayed actor: an action reaches the env exactly D steps late."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest

from gesture_gym.agents.delay import DelayedAction, DelayedActor, delay_steps, evaluate_delayed
from gesture_gym.envs import make


class Recorder(gym.Wrapper):
    """Keeps every action the inner env receives."""

    def __init__(self, env: gym.Env) -> None:
        super().__init__(env)
        self.applied: list[float] = []

    def step(self, action):
        self.applied.append(float(np.ravel(action)[0]))
        return self.env.step(action)


@pytest.mark.parametrize("d", [0, 1, 3])
def test_action_reaches_env_exactly_d_steps_late(d: int) -> None:
    rec = Recorder(make("pendulum"))
    env = DelayedAction(rec, d)
    obs, _ = env.reset(seed=0)
    assert obs.shape == (3 + d,) and env.observation_space.contains(obs)
    chosen = [0.1 * (k + 1) for k in range(10)]
    for k, a in enumerate(chosen):
        obs, *_ = env.step(np.array([a], np.float32))
        # the in-flight actions, oldest first, are the last d chosen
        assert np.allclose(obs[3:], ([0.0] * d + chosen[:k + 1])[len(chosen[:k + 1]):])
    assert rec.applied == pytest.approx([0.0] * d + chosen[:10 - d])


def test_reset_refills_the_queue_with_neutral_actions() -> None:
    env = DelayedAction(make("cstr"), 2)
    env.reset(seed=0)
    env.step(np.array([0.5], np.float32))
    obs, _ = env.reset(seed=1)
    assert np.allclose(obs[-2:], 0.0)  # the middle of [-1, 1]: Tc 300 K


def test_delayed_actor_acts_on_the_observation_d_steps_old() -> None:
    seen: list[float] = []
    actor = DelayedActor(lambda x: seen.append(float(x[0])) or np.array([x[0]]), 2, np.zeros(1))
    for k in range(5):
        actor(np.array([float(k)]))
    assert seen == [0.0, 0.0, 0.0, 1.0, 2.0]
    actor.reset()
    actor(np.array([9.0]))
    assert seen[-1] == 9.0


def test_augmented_actor_gets_the_actions_it_chose_since() -> None:
    inputs: list[np.ndarray] = []

    def act(x: np.ndarray) -> np.ndarray:
        inputs.append(x.copy())
        return np.array([10.0 + len(inputs)])

    actor = DelayedActor(act, 2, np.zeros(1), augmented=True)
    for k in range(4):
        actor(np.array([float(k)]))
    assert np.allclose(inputs[0], [0.0, 0.0, 0.0])
    assert np.allclose(inputs[3], [1.0, 12.0, 13.0])  # obs of step 1, then the actions of 2 and 3


def test_delay_in_steps_rounds_half_up() -> None:
    assert [delay_steps(ms, 0.05) for ms in (0, 24, 25, 50, 100, 150, 200)] == [0, 0, 1, 1, 2, 3, 4]
    assert delay_steps(50, 0.02) == 3
    with pytest.raises(ValueError):
        delay_steps(-1, 0.05)


def test_a_delay_hurts_a_controller() -> None:
    from gesture_gym.game.classic import pendulum_controller

    act = pendulum_controller()
    prompt = evaluate_delayed(act, lambda: make("pendulum"), 0, episodes=5).mean
    late = evaluate_delayed(act, lambda: make("pendulum"), 4, episodes=5).mean
    assert late < prompt - 50
