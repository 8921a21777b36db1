"""`gesture-gym train --init POLICY`: a run starts from a trained policy's actor and critic."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
import torch

from gesture_gym.agents.policy import policies_dir
from gesture_gym.cli import main

QUICK = ["--env", "pendulum", "--hidden", "16", "16", "--eval-episodes", "1"]
STILL = ["--actor-lr", "1e-12", "--critic-lr", "1e-12"]  # Adam moves a weight at most ~lr a step


def _weights(path: Path) -> dict[str, np.ndarray]:
    return {k: v.numpy() for k, v in torch.load(path, weights_only=True).items()}


@pytest.fixture(scope="module")
def source(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("src")
    assert main(["train", *QUICK, "--episodes", "2", "--seed", "5", "--with-critic",
                 "--out", str(out)]) == 0
    return out / "pendulum.pt"


def test_init_starts_from_the_given_actor_and_critic(source: Path, tmp_path: Path) -> None:
    warm, cold = tmp_path / "warm", tmp_path / "cold"
    args = [*QUICK, *STILL, "--episodes", "1", "--seed", "0", "--with-critic"]
    assert main(["train", *args, "--init", str(source), "--out", str(warm)]) == 0
    assert main(["train", *args, "--out", str(cold)]) == 0
    src, got, fresh = (_weights(p) for p in (source, warm / "pendulum.pt", cold / "pendulum.pt"))
    for k in src:
        np.testing.assert_allclose(got[k], src[k], atol=1e-6)
    assert any(not np.allclose(fresh[k], src[k], atol=1e-3) for k in src)  # the seed's own init
    src_critic = _weights(source.with_name("pendulum-critic.pt"))
    got_critic = _weights(warm / "pendulum-critic.pt")
    for k in src_critic:
        np.testing.assert_allclose(got_critic[k], src_critic[k], atol=1e-6)
    m = json.loads((warm / "pendulum.json").read_text())
    init = m["training"]["init"]
    assert init["policy"] == source.as_posix() and init["critic"] is not None
    assert init["weights_sha256"] == json.loads(source.with_suffix(".json").read_text())[
        "weights_sha256"]
    assert f"--init {source.as_posix()}" in m["command"]
    assert "init" not in json.loads((cold / "pendulum.json").read_text())["training"]


def test_init_without_a_critic_warms_the_actor_only(tmp_path: Path, capsys) -> None:
    src = tmp_path / "src"
    assert main(["train", *QUICK, "--episodes", "1", "--out", str(src)]) == 0
    out = tmp_path / "run"
    assert main(["train", *QUICK, *STILL, "--episodes", "1", "--seed", "9",
                 "--init", str(src / "pendulum.pt"), "--out", str(out)]) == 0
    assert "the critic starts fresh" in capsys.readouterr().err
    a, b = _weights(src / "pendulum.pt"), _weights(out / "pendulum.pt")
    assert all(np.allclose(a[k], b[k], atol=1e-6) for k in a)
    assert json.loads((out / "pendulum.json").read_text())["training"]["init"]["critic"] is None


@pytest.mark.parametrize(("extra", "says"), [
    (["--init", "nowhere.pt"], "not found"),
    (["--init", "SOURCE", "--hidden", "32", "32"], "add --hidden 16 16"),
    (["--init", "SOURCE", "--env", "cartpole"], "trained on pendulum"),
    (["--init", "FAIR", "--delay-steps", "2", "--hidden", "128", "128"], "give --delay-steps 1"),
    (["--init", "SOURCE", "--resume"], "drop --init"),
    (["--init", "SOURCE.json"], "give a policy .pt"),
    (["--init", "NOCRITIC"], "critic file"),
    (["--init", "LINEAR"], "is a linear policy"),  # a class clone may be one
])
def test_a_bad_init_is_refused_in_one_line_before_anything_moves(
        source: Path, tmp_path: Path, capsys, extra: list[str], says: str) -> None:
    out = tmp_path / "run"
    out.mkdir()
    (out / "pendulum.pt").write_bytes(b"an earlier run")  # --force would move it aside
    fair = policies_dir() / "pendulum-fair.pt"  # trained under --delay-steps 1
    if "NOCRITIC" in extra:  # a copy of the source whose critic file went missing
        for suffix in (".pt", ".json"):
            (tmp_path / f"lone{suffix}").write_bytes(source.with_suffix(suffix).read_bytes())
        extra = ["--init", str(tmp_path / "lone.pt")]
    if "LINEAR" in extra:  # the source's manifest over a linear actor's weights
        from gesture_gym.agents.networks import Actor
        from gesture_gym.agents.policy import save_policy

        m = json.loads(source.with_suffix(".json").read_text())
        m["network"]["hidden"] = []
        linear = Actor(3, 1, (), [-2.0], [2.0]).state_dict()
        extra = ["--init", str(save_policy(tmp_path / "linear.pt", linear, m))]
    extra = [str(source.with_suffix(e[6:] or ".pt")) if e.startswith("SOURCE") else
             str(fair) if e == "FAIR" else e for e in extra]
    argv = ["train", *QUICK, "--episodes", "1", "--force", "--out", str(out), *extra]
    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert says in err and len(err.splitlines()) == 1 and "Traceback" not in err, err
    assert (out / "pendulum.pt").read_bytes() == b"an earlier run"
    assert sorted(p.name for p in out.iterdir()) == ["pendulum.pt"]


def test_an_undelayed_policy_starts_a_delayed_run_blind_to_the_actions_in_flight(
        source: Path, tmp_path: Path) -> None:
    out = tmp_path / "fair"
    assert main(["train", *QUICK, *STILL, "--episodes", "1", "--delay-steps", "1", "--with-critic",
                 "--init", str(source), "--out", str(out)]) == 0
    src, got = _weights(source), _weights(out / "pendulum.pt")
    assert got["net.0.weight"].shape == (16, 4)
    np.testing.assert_allclose(got["net.0.weight"][:, :3], src["net.0.weight"], atol=1e-6)
    np.testing.assert_allclose(got["net.0.weight"][:, 3], 0.0, atol=1e-6)
    critic = _weights(out / "pendulum-critic.pt")["net.0.weight"]
    src_critic = _weights(source.with_name("pendulum-critic.pt"))["net.0.weight"]
    np.testing.assert_allclose(critic[:, [0, 1, 2, 4]], src_critic, atol=1e-6)  # obs, in flight, a
    np.testing.assert_allclose(critic[:, 3], 0.0, atol=1e-6)
    m = json.loads((out / "pendulum.json").read_text())
    assert m["training"]["init"]["in_flight_inputs_zeroed"] == 1


def test_critic_warmup_holds_the_actor_still_then_lets_it_learn() -> None:
    from gesture_gym.agents.ddpg import DDPG, DDPGConfig
    from tests.agents.test_td3 import _batch

    low, high = np.array([-2.0], np.float32), np.array([2.0], np.float32)
    agent = DDPG(3, low, high, DDPGConfig(hidden=(8, 8), critic_warmup=3), np.random.default_rng(0))
    actor, critic = agent.actor.flat.copy(), agent.critic.flat.copy()
    for _ in range(3):
        agent.update(_batch())
    assert np.array_equal(agent.actor.flat, actor) and np.array_equal(agent.actor_target.flat, actor)
    assert not np.array_equal(agent.critic.flat, critic)
    agent.update(_batch())
    assert not np.array_equal(agent.actor.flat, actor)
