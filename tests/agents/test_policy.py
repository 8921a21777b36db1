"""Policy files: save/load round trip, refusal of broken or mismatched files, shipped policies."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
import torch

from gesture_gym.agents import policy as policy_mod
from gesture_gym.agents.ddpg import DDPGConfig
from gesture_gym.agents.delay import DelayedActor
from gesture_gym.agents.evaluate import evaluate
from gesture_gym.agents.networks import Actor
from gesture_gym.agents.policy import load_policy, policies_dir, save_policy, shipped_policy
from gesture_gym.agents.train import Trainer
from gesture_gym.errors import UserError
from gesture_gym.game import ladder
from gesture_gym.game.classic import pendulum_controller
from gesture_gym.game.contest import (
    Contest,
    contest_opponent,
    fair_opponent,
    policy_delay,
    value_model,
    value_source,
)
from gesture_gym.game.ladder import load_ladder
from gesture_gym.game.opponents import load_opponent, policy_opponent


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


# Mutants: Tests written for the mutation bench's survivors in
# gesture_gym/game/contest.py: the shipped ladder's levels as the screen names them, a delay in ms and the
# fair policies trained under one, and the policy whose critic draws Pendulum's value map. The reference is
# the shipped files' own JSON.


OBS = np.array([0.3, 0.95, 0.1], np.float32)


FAIR = policies_dir() / "pendulum-fair.pt"  # trained under 1 step (50 ms) of delay


LATE = policies_dir() / "pendulum-delay100.pt"  # under 2 steps


def message(call, *args, **kwargs) -> str:
    with pytest.raises(UserError) as info:
        call(*args, **kwargs)
    return str(info.value)


@pytest.mark.mutant
def test_the_fair_policies_as_opponents():
    for path, steps in ((FAIR, 1), (LATE, 2)):
        opp = fair_opponent("pendulum", str(path))
        assert (opp.name, opp.note, opp.trained_env) == (
            "fair agent", f"trained under a delay of {steps} env steps", "pendulum")
        x = np.concatenate([OBS, np.zeros(steps, np.float32)])
        np.testing.assert_array_equal(opp.act(x), load_policy(path).act(x))
        assert policy_delay(str(path)) == steps == policy_delay(str(path), "pendulum")
    assert fair_opponent("pendulum-gentle", str(FAIR)).name == "fair agent"  # same Gymnasium env
    assert message(fair_opponent, "cartpole", str(FAIR)) == \
        f"{FAIR} was trained on pendulum: play it with --env pendulum"
    assert policy_delay(str(shipped_policy("pendulum"))) == 0


@pytest.mark.mutant
def test_the_contests_agent_by_policy_and_delay():
    shipped = load_policy(shipped_policy("pendulum"))
    opp, level = contest_opponent("pendulum", Contest())
    assert level is None and (opp.name, opp.note) == ("DDPG agent", "trained on pendulum")
    np.testing.assert_array_equal(opp.act(OBS), shipped.act(OBS))
    late, _ = contest_opponent("pendulum", Contest(delay_ms=100.0))
    assert late.note == "trained under a delay of 2 env steps; sees 100 ms late"  # the agent trained nearest it
    assert isinstance(late.act, DelayedActor) and late.act.steps == 2 and late.act.augmented
    plain, _ = contest_opponent("pendulum", Contest(delay_ms=100.0), str(shipped_policy("pendulum")))
    assert plain.note == "trained on pendulum; sees 100 ms late"
    assert isinstance(plain.act, DelayedActor) and plain.act.steps == 2 and not plain.act.augmented
    given, _ = contest_opponent("pendulum-gentle", Contest(), str(shipped_policy("pendulum")))
    assert given.name == "DDPG agent" and given.note.endswith("off its training conditions on pendulum-gentle")
    fair, _ = contest_opponent("pendulum", Contest(delay_ms=50.0), str(FAIR))
    assert (fair.name, fair.note) == ("fair agent", "trained under a delay of 1 env steps; sees 50 ms late")
    assert fair.act.augmented and fair.act.steps == 1
    np.testing.assert_array_equal(fair.act(OBS), load_policy(FAIR).act(np.append(OBS, 0.0)))
    assert message(contest_opponent, "pendulum", Contest(), str(LATE)) == \
        "this policy was trained under 100 ms of delay: play it with --agent-delay 100"


@pytest.mark.mutant
def test_the_shipped_pendulum_critic_is_its_runs():
    # the ladder's run is the shipped command remade with --with-critic, the same to the bit; the
    # master is that run polished (the actor only), so the two critics are one
    shipped = load_policy(shipped_policy("pendulum"))
    act, critic = value_model(shipped_policy("pendulum"))
    top_act, top_critic = value_model(load_ladder("pendulum")[-1].policy)
    obs = np.array([[1.0, 0.0, 0.0], [0.0, 1.0, 2.0], [-1.0, 0.0, -3.0]], np.float32)
    np.testing.assert_array_equal(act(obs), shipped.act(obs))
    assert not np.array_equal(top_act(obs), act(obs))
    x = np.concatenate([obs, act(obs)], axis=1)
    np.testing.assert_array_equal(critic(x), top_critic(x))


@pytest.mark.mutant
def test_without_a_ladder_an_agent_without_a_critic_has_no_value_map(tmp_path, monkeypatch):
    monkeypatch.setattr(ladder, "ladder_dir", lambda: tmp_path)
    assert value_source("pendulum", None, str(FAIR)) is None
    assert value_source("pendulum", None) == shipped_policy("pendulum")


# Mutants: Tests written for the mutation bench's survivors in
# gesture_gym/game/opponents.py and controllers.py: the classic controllers against hand-computed torques and
# the LQR gain of the env's own linearisation, what the screen says about a policy and where it was trained,
# which policies are refused, the fallbacks; the hand's and the keys' controllers.


PEND = {"name": "pendulum", "id": "Pendulum-v1", "kwargs": {"g": 9.81}}


def policy_file(folder: Path, name: str, env: dict, obs_dim: int, low: list[float], high: list[float]) -> Path:
    """A policy written by the app's own save_policy (a small untrained actor)."""
    torch.manual_seed(0)
    actor = Actor(obs_dim, len(low), [8], low, high)
    manifest = {"algorithm": "DDPG", "env": env, "action_low": low, "action_high": high,
                "observation_dim": obs_dim, "network": {"hidden": [8]}}
    return save_policy(folder / f"{name}.pt", actor.state_dict(), manifest)


def refusal(env: str, path: Path) -> str:
    with pytest.raises(UserError) as info:
        policy_opponent(env, path)
    return str(info.value)


@pytest.mark.mutant
def test_the_shipped_policy_as_the_opponent_says_where_it_was_trained():
    path = shipped_policy("pendulum")
    opp = policy_opponent("pendulum", path)
    assert (opp.name, opp.note, opp.trained_env) == ("DDPG agent", "trained on pendulum", "pendulum")
    np.testing.assert_array_equal(opp.act(OBS), load_policy(path).act(OBS))
    off = policy_opponent("pendulum-gentle", path)
    assert (off.name, off.trained_env) == ("DDPG agent", "pendulum")
    assert off.note == "trained on pendulum: off its training conditions on pendulum-gentle"
    given = load_opponent("pendulum", path)
    assert (given.note, given.trained_env) == ("trained on pendulum", "pendulum")
    given = load_opponent("pendulum-gentle", str(path))
    assert given.note == "trained on pendulum: off its training conditions on pendulum-gentle"


@pytest.mark.mutant
def test_a_policy_for_another_env_is_refused_saying_which_to_play(tmp_path):
    cart, pend = shipped_policy("cartpole"), shipped_policy("pendulum")
    # CSTR: 3 observations like Pendulum, 1 action in [-1, 1] like CartPole
    assert refusal("cstr", cart) == f"{cart} was trained on cartpole, not cstr: play it with --env cartpole"
    assert refusal("cstr", pend).endswith("not cstr: play it with --env pendulum")
    # one end of the action range differs: refused too, without sending the user to the env they chose
    for low, high in (([-2.0], [1.0]), ([-1.0], [2.0])):
        path = policy_file(tmp_path, f"p{high[0]:.0f}", PEND, 3, low, high)
        assert refusal("pendulum", path) == (f"{path} does not fit pendulum (another observation size or "
                                             "action range): give a policy trained on pendulum")
    two = policy_file(tmp_path, "two", PEND, 3, [-2.0, -2.0], [2.0, 2.0])
    said = refusal("pendulum", two)
    assert "--env pendulum" not in said and "does not fit pendulum" in said


@pytest.mark.mutant
def test_without_shipped_policies_a_classic_controller_or_a_one_line_refusal(tmp_path, monkeypatch):
    monkeypatch.setattr(policy_mod, "policies_dir", lambda: tmp_path)
    opp = load_opponent("pendulum-gentle")
    assert opp.name == "classic controller"
    obs = np.array([0.5, math.sqrt(0.75), 1.0])
    assert opp.act(obs)[0] == pendulum_controller(g=4.0)(obs)[0]
    with pytest.raises(UserError) as info:
        load_opponent("cstr")
    assert str(info.value) == ("no agent can play cstr: train one with `gesture-gym train --env cstr`, "
                               "or use --mode solo")
