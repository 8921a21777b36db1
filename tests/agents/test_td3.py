"""`gesture-gym train --td3`: twin critics with the smaller target, target policy smoothing, and
the actor and targets moving every second update."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
import torch

from gesture_gym.agents.buffer import Batch
from gesture_gym.agents.ddpg import DDPGConfig
from gesture_gym.agents.td3 import NOISE_CLIP, TD3
from gesture_gym.cli import main

LOW, HIGH = np.array([-2.0], np.float32), np.array([2.0], np.float32)


def _agent(seed: int = 0) -> TD3:
    return TD3(3, LOW, HIGH, DDPGConfig(hidden=(8, 8), td3=True), np.random.default_rng(seed))


def _batch(n: int = 32, seed: int = 1) -> Batch:
    r = np.random.default_rng(seed)
    f = lambda *s: r.uniform(-1, 1, s).astype(np.float32)  # noqa: E731
    return Batch(f(n, 3), 2 * f(n, 1), f(n, 1), f(n, 3), (r.uniform(size=(n, 1)) < 0.2).astype(np.float32))


def test_the_target_is_the_smaller_of_the_two_target_critics() -> None:
    agent, b = _agent(), _batch()
    a2 = np.tanh(agent.actor_target(b.next_obs)) * 2.0
    x = np.concatenate([b.next_obs, a2], axis=1)
    agent.critic2_target.biases[-1] += np.median(agent.critic_target(x) - agent.critic2_target(x))
    q1, q2 = agent.critic_target(x), agent.critic2_target(x)
    assert (q1 < q2).sum() > 5 and (q2 < q1).sum() > 5  # each critic the smaller on some rows
    want = b.reward + 0.99 * (1 - b.terminal) * np.minimum(q1, q2)
    np.testing.assert_allclose(agent.td_target(b), want, rtol=1e-5, atol=1e-6)


def test_target_actions_are_smoothed_within_the_clip_and_the_bounds() -> None:
    agent, b = _agent(), _batch(256)
    plain = agent.target_action(b.next_obs, None).copy()
    smooth = agent.target_action(b.next_obs, np.random.default_rng(3))
    diff = np.abs(smooth - plain)
    assert diff.max() <= NOISE_CLIP * 2.0 + 1e-6 and diff.mean() > 0.1
    assert (smooth >= -2.0).all() and (smooth <= 2.0).all()


def test_the_actor_and_targets_move_every_second_update_the_critics_every_one() -> None:
    agent, b, rng = _agent(), _batch(), np.random.default_rng(0)
    nets = ("actor", "actor_target", "critic", "critic2", "critic_target", "critic2_target")
    before = {n: getattr(agent, n).flat.copy() for n in nets}
    agent.update(b, rng)
    moved = {n for n in nets if not np.array_equal(getattr(agent, n).flat, before[n])}
    assert moved == {"critic", "critic2"}
    agent.update(b, rng)
    assert all(not np.array_equal(getattr(agent, n).flat, before[n]) for n in nets)


def test_train_td3_writes_a_td3_policy_and_resumes_exactly(tmp_path: Path, capsys) -> None:
    quick = ["--env", "pendulum", "--td3", "--hidden", "16", "16", "--eval-episodes", "1",
             "--checkpoint-every", "1"]
    whole, half = tmp_path / "whole", tmp_path / "half"
    assert main(["train", *quick, "--episodes", "2", "--out", str(whole)]) == 0
    assert main(["train", *quick, "--episodes", "1", "--out", str(half)]) == 0
    assert main(["train", "--out", str(half), "--episodes", "2", "--resume"]) == 0
    m = json.loads((whole / "pendulum.json").read_text())
    assert m["algorithm"] == "TD3" and m["hyperparameters"]["td3"] is True
    assert "--td3" in m["command"]
    capsys.readouterr()
    assert main(["eval", "--policy", str(whole / "pendulum.pt"), "--episodes", "1"]) == 0
    assert "TD3 on pendulum" in capsys.readouterr().out
    a, b = (torch.load(p / "pendulum.pt", weights_only=True) for p in (whole, half))
    for k in a:
        assert torch.equal(a[k], b[k]), k


def test_td3_differs_from_ddpg_on_the_same_seed(tmp_path: Path) -> None:
    runs = {}
    for name, extra in (("ddpg", []), ("td3", ["--td3"])):
        out = tmp_path / name
        assert main(["train", "--env", "pendulum", "--hidden", "16", "16", "--episodes", "1",
                     "--eval-episodes", "1", "--out", str(out), *extra]) == 0
        runs[name] = torch.load(out / "pendulum.pt", weights_only=True)
    assert any(not torch.equal(runs["ddpg"][k], runs["td3"][k]) for k in runs["ddpg"])
    assert json.loads((tmp_path / "ddpg" / "pendulum.json").read_text())["algorithm"] == "DDPG"


@pytest.mark.parametrize("flag", ["--td3"])
def test_resume_keeps_the_algorithm(tmp_path: Path, flag: str, capsys) -> None:
    out = tmp_path / "run"
    assert main(["train", "--env", "pendulum", "--hidden", "16", "16", "--episodes", "1",
                 "--eval-episodes", "1", "--out", str(out)]) == 0
    assert main(["train", "--out", str(out), "--episodes", "2", "--resume", flag]) == 2
    assert "drop --td3" in capsys.readouterr().err
