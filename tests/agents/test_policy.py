"""Policy files: save/load round trip, refusal of broken or mismatched files, shipped policies."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from gesture_gym.agents import policy as policy_mod
from gesture_gym.agents.ddpg import DDPGConfig
from gesture_gym.agents.evaluate import evaluate
from gesture_gym.agents.policy import load_policy, save_policy, shipped_policy
from gesture_gym.agents.train import Trainer
from gesture_gym.errors import UserError


@pytest.fixture(scope="module")
def trained(tmp_path_factory: pytest.TempPathFactory) -> tuple[Trainer, Path]:
    trainer = Trainer("pendulum", DDPGConfig(hidden=(16, 16), episodes=1), seed=3)
    list(trainer.run())
    path = tmp_path_factory.mktemp("policy") / "pend.pt"
    save_policy(path, trainer.agent.actor_state_dict(), trainer.manifest())
    return trainer, path


def copy_pair(src: Path, dst_dir: Path) -> Path:
    dst_dir.mkdir(parents=True, exist_ok=True)
    dst = dst_dir / src.name
    dst.write_bytes(src.read_bytes())
    dst.with_suffix(".json").write_bytes(src.with_suffix(".json").read_bytes())
    return dst


def refused(path: Path, *words: str) -> str:
    with pytest.raises(UserError) as info:
        load_policy(path)
    msg = str(info.value)
    assert "\n" not in msg
    for w in words:
        assert w in msg
    return msg


def test_save_then_load_gives_identical_actions(trained: tuple[Trainer, Path]) -> None:
    trainer, path = trained
    loaded = load_policy(path)
    obs = np.random.default_rng(0).uniform(-1, 1, (50, 3)).astype(np.float32)
    live = trainer.policy()
    np.testing.assert_array_equal(loaded.act(obs), live.act(obs))
    for row in obs[:5]:
        a = loaded.act(row)
        assert a.shape == (1,) and a.dtype == np.float32 and -2.0 <= a[0] <= 2.0
        np.testing.assert_allclose(a, trainer.agent.act(row), atol=1e-5)
    assert loaded.env_name == "pendulum" and loaded.env_kwargs == {"g": 9.81}
    assert loaded.manifest["hyperparameters"]["hidden"] == [16, 16]
    assert load_policy(path.with_suffix(".json")).manifest == loaded.manifest
    with pytest.raises(ValueError):
        loaded.act(np.zeros(4, np.float32))


def test_truncated_and_corrupt_files_are_refused(trained: tuple[Trainer, Path],
                                                 tmp_path: Path) -> None:
    _, src = trained
    path = copy_pair(src, tmp_path)
    data = src.read_bytes()
    path.write_bytes(data[: len(data) // 2])
    refused(path, "truncated or corrupt", str(path))
    path.write_bytes(b"\x00garbage" * 100)
    refused(path, "truncated or corrupt")
    flipped = bytearray(data)
    flipped[len(data) // 2] ^= 0xFF
    path.write_bytes(bytes(flipped))
    msg = refused(path)
    assert "corrupt" in msg or "checksum" in msg


def test_mismatched_pairs_are_refused(trained: tuple[Trainer, Path], tmp_path: Path) -> None:
    _, src = trained
    path = copy_pair(src, tmp_path)
    other = tmp_path / "other" / "pend.pt"
    t2 = Trainer("pendulum", DDPGConfig(hidden=(16, 16), episodes=1), seed=4)
    save_policy(other, t2.agent.actor_state_dict(), t2.manifest())
    path.write_bytes(other.read_bytes())  # weights from another run beside this manifest
    refused(path, "does not match its manifest")

    path = copy_pair(src, tmp_path / "b")
    m = json.loads(path.with_suffix(".json").read_text())
    m["network"]["hidden"] = [32, 16]  # a manifest that describes another network
    path.with_suffix(".json").write_text(json.dumps(m))
    refused(path, "does not fit the network")

    m["network"]["hidden"] = [16, 16]
    m["observation_dim"] = 4
    path.with_suffix(".json").write_text(json.dumps(m))
    refused(path, "does not fit the network")


def test_missing_or_broken_manifest_is_refused(trained: tuple[Trainer, Path],
                                               tmp_path: Path) -> None:
    _, src = trained
    path = copy_pair(src, tmp_path)
    path.with_suffix(".json").write_text("{not json")
    refused(path, "not readable JSON")
    path.with_suffix(".json").write_text(json.dumps({"format": "something-else"}))
    refused(path, "not a gesture-gym policy manifest")
    m = json.loads(src.with_suffix(".json").read_text())
    del m["action_low"]
    path.with_suffix(".json").write_text(json.dumps(m))
    refused(path, "incomplete")
    path.with_suffix(".json").unlink()
    refused(path, "manifest", "missing")
    refused(tmp_path / "nope.pt", "not found")


def test_shipped_policy_paths(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    assert shipped_policy("pendulum") == policy_mod.policies_dir() / "pendulum.pt"
    assert shipped_policy("Pendulum-v1").name == "pendulum.pt"
    # the folder the package resolves (this checkout's, or the editable install's, or the wheel's):
    # each shipped .pt has its manifest beside it
    assert (policy_mod.policies_dir() / "pendulum.json").is_file()
    with pytest.raises(UserError, match="unknown env"):
        shipped_policy("no-such-env")
    monkeypatch.setattr(policy_mod, "policies_dir", lambda: tmp_path)
    with pytest.raises(UserError, match="gesture-gym train --env cartpole"):
        shipped_policy("cartpole")


@pytest.mark.parametrize("env", ["pendulum", "cartpole"])
def test_shipped_policies_pass_a_20_episode_evaluation(env: str) -> None:
    policy = load_policy(shipped_policy(env))
    assert policy.env_name == env
    result = evaluate(policy.act, policy.make_env, episodes=20, seed=1000)
    if env == "pendulum":
        assert result.mean >= -160 and result.min >= -400, result.line()
        assert policy.manifest["evaluation"]["mean"] >= -150
        assert policy.manifest["evaluation"]["min"] >= -400
    else:
        assert result.min == 500.0, result.line()
        assert policy.manifest["evaluation"]["min"] == 500.0
    assert policy.manifest["command"].startswith("gesture-gym train --env " + env)
