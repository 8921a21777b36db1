"""SB3 zips and CleanRL saves, made for real, play as SB3/CleanRL would; anything else is refused unrun."""

from __future__ import annotations

import base64
import io
import json
import pickle
import zipfile
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest
import torch
from torch import nn

from gesture_gym.agents.evaluate import evaluate
from gesture_gym.agents.policy import load_policy
from gesture_gym.cli import main
from gesture_gym.errors import UserError
from tests import zoo

OBS = np.random.default_rng(0).uniform([-1, -1, -8], [1, 1, 8], (500, 3)).astype(np.float32)


@pytest.fixture(scope="module")
def agents(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    d = tmp_path_factory.mktemp("zoo")
    out = {"TD3": zoo.sb3_zip("TD3", d / "td3")}  # SB3's own default network (400, 300)
    for algo in ("DDPG", "SAC", "A2C"):  # (SB3 writes into policy_kwargs: a fresh dict each)
        out[algo] = zoo.sb3_zip(algo, d / algo.lower(), policy_kwargs={"net_arch": [64, 64]})
    out["PPO"] = zoo.sb3_zip("PPO", d / "ppo", 256, policy_kwargs={"net_arch": [32, 32],
                                                                   "activation_fn": nn.ReLU})
    out["cleanrl"], _ = zoo.cleanrl_save(d / "ddpg.cleanrl_model")
    out["cleanrl-td3"], _ = zoo.cleanrl_save(d / "td3.pt", td3=True, seed=1)
    return out


def refused(path: Path, env: str | None, *words: str) -> str:
    with pytest.raises(UserError) as info:
        load_policy(path, env)
    msg = str(info.value)
    assert "\n" not in msg
    for w in words:
        assert w in msg, msg
    return msg


@pytest.mark.parametrize("algo", ["TD3", "DDPG", "SAC", "PPO", "A2C"])
def test_sb3_actions_equal_sb3_predict(agents: dict[str, Path], algo: str) -> None:
    import stable_baselines3 as sb3

    policy = load_policy(agents[algo], "pendulum")
    model = getattr(sb3, algo).load(agents[algo], device="cpu")
    expected, _ = model.predict(OBS, deterministic=True)
    np.testing.assert_allclose(policy.act(OBS), expected, atol=1e-5)
    assert np.ptp(expected) > 1e-3  # the agents do not all answer the same: the check can fail
    for row in OBS[:5]:
        np.testing.assert_allclose(policy.act(row), model.predict(row, deterministic=True)[0], atol=1e-5)
    assert policy.manifest["label"] == f"SB3 {algo}" and policy.env_name == "pendulum"
    if algo == "PPO":  # the activation named in the zip's JSON (ReLU, not PPO's default Tanh)
        assert policy.manifest["network"] == {"hidden": [32, 32], "activation": "ReLU", "squash": False}


def test_sb3_episode_returns_equal_sb3s_own(agents: dict[str, Path]) -> None:
    import stable_baselines3 as sb3

    policy = load_policy(agents["TD3"], "pendulum")
    model = sb3.TD3.load(agents["TD3"], device="cpu")
    ours = evaluate(policy.act, zoo.pendulum, episodes=3, seed=1000)
    theirs = evaluate(lambda o: model.predict(o, deterministic=True)[0], zoo.pendulum, 3, 1000)
    np.testing.assert_allclose(ours.returns, theirs.returns, atol=1e-2)


@pytest.mark.parametrize("name", ["cleanrl", "cleanrl-td3"])
def test_cleanrl_actions_equal_its_actor(agents: dict[str, Path], name: str) -> None:
    states = torch.load(agents[name], weights_only=True)
    actor = zoo.CleanRLActor(zoo.pendulum(), hidden=64)
    actor.load_state_dict(states[0])
    with torch.no_grad():
        expected = actor(torch.from_numpy(OBS)).numpy()
    policy = load_policy(agents[name], "pendulum")
    np.testing.assert_allclose(policy.act(OBS), expected, atol=1e-5)
    assert policy.manifest["label"] == ("CleanRL TD3" if name == "cleanrl-td3" else "CleanRL DDPG")


def test_cleanrl_on_cartpole_and_bound_mismatch(tmp_path: Path) -> None:
    import gesture_gym.envs as envs

    path, actor = zoo.cleanrl_save(tmp_path / "cp.cleanrl_model", envs.make("cartpole"), steps=120)
    obs = np.random.default_rng(1).normal(size=(50, 4)).astype(np.float32)
    with torch.no_grad():
        np.testing.assert_allclose(load_policy(path, "cartpole").act(obs), actor(torch.from_numpy(obs)),
                                   atol=1e-5)
    # a CleanRL actor for actions in [-1, 1] cannot play Pendulum's [-2, 2], though the sizes fit
    env = gym.make("Pendulum-v1")
    env.action_space = gym.spaces.Box(-1.0, 1.0, (1,), np.float32)
    small, _ = zoo.cleanrl_save(tmp_path / "unit.pt", env, steps=60)
    refused(small, "pendulum", "acts in [-1, 1]", "takes [-2, 2]", "--env")


def test_mismatched_env_and_missing_env_refused(agents: dict[str, Path]) -> None:
    refused(agents["TD3"], "cartpole", "3 observations", "cartpole has 4", "--env")
    refused(agents["SAC"], None, "does not say which env", "--env", "pendulum")
    refused(agents["cleanrl"], "mountaincar", "mountaincar has 2")
    refused(agents["PPO"], "acrobot-discrete", "no continuous action")
    refused(agents["TD3"], "no-such-env", "unknown env")


def _rewrite(src: Path, dst: Path, **members: bytes) -> Path:
    with zipfile.ZipFile(src) as zin, zipfile.ZipFile(dst, "w") as zout:
        for name in zin.namelist():
            zout.writestr(name, members.get(name.replace(".", "_"), zin.read(name)))
    return dst


def test_sb3_bounds_from_json_must_match_the_env(agents: dict[str, Path], tmp_path: Path) -> None:
    data = json.loads(zipfile.ZipFile(agents["TD3"]).read("data"))
    data["action_space"]["low"], data["action_space"]["high"] = "[-1.]", "[1.]"
    bad = _rewrite(agents["TD3"], tmp_path / "bounds.zip", data=json.dumps(data).encode())
    refused(bad, "pendulum", "[-1.], [1.]", "pendulum takes")


def test_other_agents_refused_saying_what_is_supported(tmp_path: Path) -> None:
    dqn = zoo.sb3_zip("DQN", tmp_path / "dqn", 150, env=gym.make("CartPole-v1"))
    refused(dqn, "cartpole", "DQN", "TD3, DDPG, SAC, PPO")

    class Pixels(gym.Env):
        observation_space = gym.spaces.Box(0, 255, (40, 40, 3), np.uint8)
        action_space = gym.spaces.Box(-2.0, 2.0, (1,), np.float32)

        def reset(self, *, seed=None, options=None):
            super().reset(seed=seed)
            return self.observation_space.sample(), {}

        def step(self, action):
            return self.observation_space.sample(), 0.0, False, False, {}

    image = zoo.sb3_zip("SAC", tmp_path / "cnn", 0, env=Pixels(), policy="CnnPolicy", buffer_size=10)
    refused(image, "pendulum", "image", "TD3, DDPG, SAC, PPO")
    junk = tmp_path / "junk.zip"
    junk.write_bytes(b"PK\x03\x04 not really a zip")
    refused(junk, "pendulum", "not a readable zip")
    other = tmp_path / "other.zip"
    with zipfile.ZipFile(other, "w") as z:
        z.writestr("notes.txt", "hello")
    refused(other, "pendulum", "not a Stable-Baselines3 save", "CleanRL")
    stray = tmp_path / "weights.pth"
    torch.save({"layer.weight": torch.zeros(2, 2)}, stray)
    refused(stray, "pendulum", "not a policy this game reads", "CleanRL DDPG/TD3")


def test_hostile_files_are_refused_and_never_run(agents: dict[str, Path], tmp_path: Path) -> None:
    # the payload is real: unpickled the ordinary way it creates its file
    proof = tmp_path / "proof"
    pickle.loads(pickle.dumps(zoo.Payload(proof)))
    assert proof.exists()
    marker = tmp_path / "pwned"
    evil = pickle.dumps(zoo.Payload(marker))
    data = json.loads(zipfile.ZipFile(agents["TD3"]).read("data"))
    data["observation_space"][":serialized:"] = base64.b64encode(evil).decode()
    data["policy_class"][":serialized:"] = base64.b64encode(evil).decode()
    buf = io.BytesIO()
    torch.save(zoo.Payload(marker), buf)
    in_pth = _rewrite(agents["TD3"], tmp_path / "evil.zip", policy_pth=buf.getvalue())
    refused(in_pth, "pendulum", "names code", "refused")
    # a zip whose data entries carry the payload still loads (they are never decoded) and runs nothing
    in_data = _rewrite(agents["TD3"], tmp_path / "evil-data.zip", data=json.dumps(data).encode())
    np.testing.assert_allclose(load_policy(in_data, "pendulum").act(OBS),
                               load_policy(agents["TD3"], "pendulum").act(OBS))
    raw = tmp_path / "evil.cleanrl_model"
    raw.write_bytes(evil)
    refused(raw, "pendulum", "names code")
    torch_pickled = tmp_path / "evil.pt"
    torch.save((zoo.Payload(marker), {}), torch_pickled)
    refused(torch_pickled, "pendulum", "names code")
    assert main(["eval", "--policy", str(in_pth), "--env", "pendulum", "--episodes", "1"]) == 2
    assert not marker.exists()


def test_eval_scores_an_sb3_zip_on_our_seeds(agents: dict[str, Path],
                                            capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["eval", "--policy", str(agents["SAC"]), "--env", "pendulum", "--episodes", "2",
                 "--seed", "1000", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    policy = load_policy(agents["SAC"], "pendulum")
    assert out["returns"] == [round(r, 4) for r in evaluate(policy.act, policy.make_env, 2, 1000).returns]
    assert out["env"]["name"] == "pendulum" and out["agent"] == "SB3 SAC"
    assert main(["eval", "--policy", str(agents["SAC"]), "--episodes", "1"]) == 2
    assert "--env" in capsys.readouterr().err


def test_an_sb3_td3_plays_in_the_game(agents: dict[str, Path], tmp_path: Path) -> None:
    import stable_baselines3 as sb3

    results = tmp_path / "watch.json"
    assert main(["play", "--headless", "--mode", "watch", "--policy", str(agents["TD3"]), "--seconds", "3",
                 "--countdown", "0", "--results", str(results), "--scoreboard", str(tmp_path / "s.db")]) == 0
    report = json.loads(results.read_text())
    assert report["agent"]["name"] == "SB3 TD3 agent"
    lane = report["turns"][0]["lanes"][0]
    played = [s["action"][0] for s in lane["steps"] if s["state"] == "agent"]
    assert len(played) > 10
    model, env = sb3.TD3.load(agents["TD3"], device="cpu"), zoo.pendulum()
    obs, _ = env.reset(seed=lane["episode_seeds"][0])
    for a in played[:40]:  # the game's actions are SB3's own, step for step from the same start
        expected = model.predict(obs, deterministic=True)[0]
        assert a == pytest.approx(float(expected[0]), abs=1e-4)
        obs = env.step(expected)[0]


def test_a_students_sb3_run_leaves_nothing_in_the_temp_dir(tmp_path: Path,
                                                          monkeypatch: pytest.MonkeyPatch) -> None:
    import tempfile

    scratch = tmp_path / "tmp"
    scratch.mkdir()
    monkeypatch.setattr(tempfile, "tempdir", str(scratch))
    monkeypatch.delenv("SB3_LOGDIR", raising=False)
    zoo.sb3_zip("PPO", tmp_path / "ppo", 64, policy_kwargs={"net_arch": [8]}, n_steps=64)
    assert [p.name for p in scratch.iterdir() if p.name.startswith("SB3-")] == []  # torch may cache there
