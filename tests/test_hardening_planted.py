"""#30's planted bugs the suite missed or caught only by accident, each pinned here by a test that fails
on it: the in-class budget in wall time (not CPU time), the position mapping on the palm centre (not the
wrist), the DDPG soft update's direction and the actor's sign (each by a second assertion, independent
of the autograd comparison in test_ddpg_update). The report's escaping: test_hardening_records."""

from __future__ import annotations

import time

import numpy as np
import pytest

from gesture_gym.agents.buffer import Batch
from gesture_gym.agents.competence import CompetenceRun, class_config
from gesture_gym.agents.ddpg import DDPG, DDPGConfig
from gesture_gym.agents.mlp import MLP
from gesture_gym.agents.train import Trainer
from gesture_gym.control import geometry
from gesture_gym.control.mapper import GestureMapper, MapperConfig
from gesture_gym.envs import Competence


def test_the_class_budget_is_wall_time_not_cpu_time() -> None:
    """A run that waits (a window drawing, a busy machine) spends its budget all the same: 20 ms asleep
    a step and a 0.3 s budget is about 15 steps; on CPU time it would be hundreds."""
    trainer = Trainer("pendulum", class_config("pendulum", warmup_steps=0, hidden=(8, 8)), seed=0)
    run = CompetenceRun(trainer, budget=0.3, target=Competence(1.0, episodes=1, check_every=100))
    t0 = time.perf_counter()
    list(run.run(on_step=lambda t: time.sleep(0.02)))
    wall = time.perf_counter() - t0
    trainer.close()
    assert run.outcome.reason == "budget"
    assert trainer.steps <= 16 and wall < 3.0, (trainer.steps, wall)
    assert run.outcome.seconds == pytest.approx(wall, abs=0.25)


def _tilted_hand() -> np.ndarray:
    """A hand rolled 40 degrees with its wrist at x = 0.5: the palm centre lies well to one side."""
    return geometry.synthetic_hand(roll_rad=np.radians(40), wrist=(0.5, 0.7), scale=0.2)


def test_position_reads_the_palm_centre_not_the_wrist() -> None:
    hand = _tilted_hand()
    palm = hand[[0, 5, 9, 13, 17], 0].mean()  # wrist and the four finger MCPs, as MediaPipe numbers them
    assert abs(palm - hand[0, 0]) > 0.05  # the two differ on this hand
    mapper = GestureMapper(-2.0, 2.0, MapperConfig(mapping="position"))
    assert mapper.feature(hand) == pytest.approx(palm, abs=1e-9)
    assert GestureMapper(-2.0, 2.0, MapperConfig(mapping="height")).feature(hand) == \
        pytest.approx(1.0 - hand[[0, 5, 9, 13, 17], 1].mean(), abs=1e-9)


def test_a_wrist_at_the_centre_with_the_palm_aside_steers() -> None:
    """Through the mapper's output: the default calibration centres x = 0.5, where the wrist is."""
    hand = _tilted_hand()
    mapper = GestureMapper(-2.0, 2.0, MapperConfig(mapping="position", dead_zone=0.0))
    out = None
    for k in range(30):
        out = mapper.update(k / 30, hand)
    palm_side = np.sign(hand[[0, 5, 9, 13, 17], 0].mean() - 0.5)
    assert out is not None and np.sign(float(np.ravel(out.action)[0])) == palm_side
    assert abs(float(np.ravel(out.action)[0])) > 0.2


def test_soft_update_moves_the_target_a_tau_step_towards_the_source() -> None:
    target, source = MLP((2, 3, 1)), MLP((2, 3, 1))
    target.flat[:] = 0.0
    source.flat[:] = 1.0
    target.soft_update(source, 0.1)
    np.testing.assert_allclose(target.flat, 0.1, rtol=1e-6)  # reversed, it would be 0.9
    np.testing.assert_allclose(source.flat, 1.0)  # the source is left alone


def _batch(rng: np.random.Generator, n: int = 64) -> Batch:
    f = np.float32
    return Batch(rng.standard_normal((n, 3)).astype(f), rng.uniform(-2, 2, (n, 1)).astype(f),
                 rng.standard_normal((n, 1)).astype(f), rng.standard_normal((n, 3)).astype(f),
                 np.zeros((n, 1), f))


def test_an_update_leaves_targets_near_their_old_weights() -> None:
    """target' = (1 - tau) target + tau online', for the critic and the actor, after a real update."""
    agent = DDPG(3, np.array([-2.0]), np.array([2.0]), DDPGConfig(hidden=(16, 16), tau=0.01),
                 np.random.default_rng(0))
    before = {n: getattr(agent, n).flat.copy() for n in ("actor_target", "critic_target")}
    agent.updates = agent.config.critic_warmup  # the actor moves too
    agent.update(_batch(np.random.default_rng(1)))
    for online, target in (("actor", "actor_target"), ("critic", "critic_target")):
        expected = 0.99 * before[target] + 0.01 * getattr(agent, online).flat
        np.testing.assert_allclose(getattr(agent, target).flat, expected, rtol=1e-5, atol=1e-7)


def test_the_actor_step_raises_the_critics_value() -> None:
    """With the critic held still, one actor step makes mean Q(s, mu(s)) larger (a flipped sign lowers it)."""
    agent = DDPG(3, np.array([-2.0]), np.array([2.0]), DDPGConfig(hidden=(32, 32)), np.random.default_rng(4))
    agent.set_learning_rates(1e-3, 0.0)
    agent.updates = agent.config.critic_warmup
    batch = _batch(np.random.default_rng(5), 256)

    def value() -> float:
        x = np.concatenate([batch.obs, agent.act(batch.obs)], axis=1).astype(np.float32)
        return float(agent.critic(x).mean())

    before = value()
    agent.update(batch)
    assert value() > before + 1e-6
