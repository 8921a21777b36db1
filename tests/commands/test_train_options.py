"""Training options for the ladder: noise and learning-rate decay, snapshots, critics, a delay."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from gesture_gym.agents.ddpg import DDPGConfig
from gesture_gym.agents.policy import load_policy
from gesture_gym.agents.schedule import progress, scheduled
from gesture_gym.agents.snapshots import load_critic, q_values
from gesture_gym.agents.train import Trainer
from gesture_gym.cli import main
from gesture_gym.errors import UserError

TINY = {"hidden": (16, 16), "buffer_size": 2000}


def test_schedule_runs_linearly_from_start_to_final() -> None:
    cfg = DDPGConfig(episodes=5, noise=0.2, noise_final=0.0, lr_decay=0.1, actor_lr=1e-3)
    assert [progress(e, 5) for e in range(5)] == [0.0, 0.25, 0.5, 0.75, 1.0]
    first, mid, last = scheduled(cfg, 0), scheduled(cfg, 2), scheduled(cfg, 4)
    assert (first.noise, first.actor_lr) == pytest.approx((0.2, 1e-3))
    assert (mid.noise, mid.critic_lr) == pytest.approx((0.1, 0.55e-3))
    assert (last.noise, last.actor_lr) == pytest.approx((0.0, 1e-4))
    plain = scheduled(DDPGConfig(episodes=5), 4)
    assert (plain.noise, plain.actor_lr) == (0.1, 1e-3)


def test_trainer_applies_the_schedule_each_episode() -> None:
    t = Trainer("pendulum", DDPGConfig(episodes=3, noise_final=0.0, lr_decay=0.5, **TINY), seed=0)
    list(t.run(episodes=1))
    assert t.agent.noise_std == pytest.approx([0.2])  # 0.1 x max torque 2
    list(t.run())
    assert t.agent.noise_std == pytest.approx([0.0])
    assert t.agent.actor_opt.lr == pytest.approx(0.5e-3)


def test_bad_decay_is_refused() -> None:
    with pytest.raises(ValueError):
        DDPGConfig(lr_decay=0.0)
    with pytest.raises(ValueError):
        DDPGConfig(noise_final=-0.1)


def test_snapshots_and_critics_are_written_and_load(tmp_path: Path, capsys) -> None:
    out = tmp_path / "run"
    code = main(["train", "--env", "pendulum", "--episodes", "3", "--out", str(out),
                 "--hidden", "16", "16", "--snapshot-at", "1", "2", "--with-critic",
                 "--eval-episodes", "2"])
    assert code == 0
    for stem in ("pendulum-ep1", "pendulum-ep2", "pendulum"):
        policy = load_policy(out / f"{stem}.pt")
        m = json.loads((out / f"{stem}.json").read_text())
        assert m["evaluation"]["episodes"] == 2
        critic = load_critic(out / f"{stem}.pt", m)
        obs = np.array([[1.0, 0.0, 0.0], [-1.0, 0.0, 0.0]], np.float32)
        q = q_values(critic, obs, policy.act(obs))
        assert q.shape == (2,) and np.all(np.isfinite(q))
    m1 = json.loads((out / "pendulum-ep1.json").read_text())
    assert m1["selection"]["episode"] == 1 and m1["training"]["steps"] == 200
    assert "--snapshot-at 1 2 --with-critic" in m1["command"]
    # two snapshots of one run differ: the weights moved between them
    a = load_policy(out / "pendulum-ep1.pt").act(obs)
    b = load_policy(out / "pendulum-ep2.pt").act(obs)
    assert not np.allclose(a, b)


def test_a_policy_without_a_critic_says_how_to_get_one(tmp_path: Path) -> None:
    with pytest.raises(UserError, match="--with-critic"):
        load_critic(tmp_path / "p.pt", {})


def test_training_under_a_delay_sees_the_actions_in_flight(tmp_path: Path) -> None:
    out = tmp_path / "late"
    assert main(["train", "--env", "pendulum", "--episodes", "1", "--out", str(out),
                 "--hidden", "16", "16", "--delay-steps", "2", "--eval-episodes", "1"]) == 0
    policy = load_policy(out / "pendulum.pt")
    assert policy.obs_dim == 5
    env = policy.make_env()  # wrapped again from the manifest
    obs, _ = env.reset(seed=0)
    assert obs.shape == (5,)
    env.close()


def test_snapshot_episode_zero_is_refused(tmp_path: Path, capsys) -> None:
    assert main(["train", "--episodes", "2", "--out", str(tmp_path), "--snapshot-at", "0"]) == 2
    assert "--snapshot-at" in capsys.readouterr().err
