"""Tests of gesture_gym/agents/policy.py (a test's marker says its campaign: mutant, hardening, property)."""

from __future__ import annotations

import hashlib
import io
import json
import shutil
import zipfile
from pathlib import Path

import numpy as np
import pytest
import torch

from gesture_gym.agents.bounded import NonFiniteAction
from gesture_gym.agents.ddpg import DDPGConfig
from gesture_gym.agents.policy import load_policy, save_policy
from gesture_gym.agents.train import Trainer
from gesture_gym.errors import UserError
from gesture_gym.game.league import Entrant, run_league

# Hardening: #30 classes 3-5: hostile agent files (a real SB3 TD3 zip,
# a real CleanRL save, our shipped .pt + .json, each altered as an attacker or a broken disk would): one-line
# refusals, never a traceback; actions that are not finite are refused, and a league goes on without the
# agent; every read is bounded.


REPO = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def sb3(tmp_path_factory: pytest.TempPathFactory) -> Path:
    from tests import zoo

    return zoo.sb3_zip("TD3", tmp_path_factory.mktemp("sb3") / "td3", steps=120)


def _members(path: Path) -> dict[str, bytes]:
    with zipfile.ZipFile(path) as zf:
        return {n: zf.read(n) for n in zf.namelist()}


def _write_zip(path: Path, members: dict[str, bytes], compress: bool = True) -> Path:
    with zipfile.ZipFile(path, "w", zipfile.ZIP_DEFLATED if compress else zipfile.ZIP_STORED) as zf:
        for name, data in members.items():
            zf.writestr(name, data)
    return path


def _torch_bytes(obj) -> bytes:
    buf = io.BytesIO()
    torch.save(obj, buf)
    return buf.getvalue()


def _with_data(sb3: Path, tmp_path: Path, change) -> Path:
    members = _members(sb3)
    data = json.loads(members["data"])
    change(data)
    members["data"] = json.dumps(data).encode()
    return _write_zip(tmp_path / "bad.zip", members)


def _with_state(sb3: Path, tmp_path: Path, change) -> Path:
    members = _members(sb3)
    state = torch.load(io.BytesIO(members["policy.pth"]), weights_only=True)
    change(state)
    members["policy.pth"] = _torch_bytes(state)
    return _write_zip(tmp_path / "bad.zip", members)


def _refused(path: Path, match: str) -> None:
    with pytest.raises(UserError, match=match) as info:
        load_policy(path, "pendulum")
    assert "\n" not in str(info.value)


def _scaled_state(state: dict, factor: float) -> dict:
    return {k: v * factor if k.endswith("weight") else v for k, v in state.items()}


def _our_pair(tmp_path: Path, change_manifest=None, change_state=None) -> Path:
    pt, js = tmp_path / "p.pt", tmp_path / "p.json"
    shutil.copy(REPO / "policies" / "pendulum.pt", pt)
    manifest = json.loads((REPO / "policies" / "pendulum.json").read_text())
    if change_state is not None:
        state = torch.load(pt, weights_only=True)
        change_state(state)
        pt.write_bytes(_torch_bytes(state))
        manifest["weights_sha256"] = hashlib.sha256(pt.read_bytes()).hexdigest()
    if change_manifest is not None:
        change_manifest(manifest)
    js.write_text(json.dumps(manifest))
    return pt


@pytest.mark.hardening
def test_the_real_zip_loads(sb3: Path) -> None:
    assert load_policy(sb3, "pendulum").act(np.zeros(3, np.float32)).shape == (1,)


@pytest.mark.hardening
def test_data_nested_deep_is_refused(sb3: Path, tmp_path: Path) -> None:
    members = _members(sb3)
    members["data"] = b"[" * 200_000 + b"]" * 200_000
    _refused(_write_zip(tmp_path / "deep.zip", members), "nested too deep")


@pytest.mark.hardening
@pytest.mark.parametrize("shape", [["3"], [None], [3.7], [True], [10**12], "3"])
def test_a_shape_that_is_not_a_whole_size_is_refused(sb3: Path, tmp_path: Path, shape) -> None:
    path = _with_data(sb3, tmp_path, lambda d: d["observation_space"].__setitem__("_shape", shape))
    _refused(path, "_shape|shape")


@pytest.mark.hardening
def test_nan_bounds_are_not_skipped(sb3: Path, tmp_path: Path) -> None:
    path = _with_data(sb3, tmp_path, lambda d: d["action_space"].update(low="[nan]", high="[nan]"))
    _refused(path, "trained with actions in")


@pytest.mark.hardening
def test_one_dimensional_weights_are_refused(sb3: Path, tmp_path: Path) -> None:
    def flat(state):
        state["actor.mu.2.weight"] = state["actor.mu.2.weight"].reshape(-1)

    _refused(_with_state(sb3, tmp_path, flat), "incomplete")


@pytest.mark.hardening
@pytest.mark.parametrize("dtype", [torch.complex64, torch.bool, torch.int64])
def test_weights_that_are_not_real_floats_are_refused(sb3: Path, tmp_path: Path, dtype) -> None:
    def cast(state):
        state["actor.mu.0.weight"] = state["actor.mu.0.weight"].to(dtype)

    _refused(_with_state(sb3, tmp_path, cast), "not real floating point")


@pytest.mark.hardening
def test_a_strided_tensor_bigger_than_its_storage_is_refused(sb3: Path, tmp_path: Path) -> None:
    """25 KB on disk, 14 GB in nn.Linear: the shape must be backed by its storage."""
    def bomb(state):
        state["actor.mu.0.weight"] = torch.zeros(1, 3).expand(1_000_000, 3)

    _refused(_with_state(sb3, tmp_path, bomb), "storage")


@pytest.mark.hardening
def test_a_version_member_that_inflates_is_read_bounded(sb3: Path, tmp_path: Path) -> None:
    members = _members(sb3)
    members["_stable_baselines3_version"] = bytes(4 << 20)  # 4 MB of zeros deflate to 4 kB
    path = _write_zip(tmp_path / "bomb.zip", members)
    assert path.stat().st_size < sb3.stat().st_size + 20_000  # a few kB more on disk
    _refused(path, "unpacks to")


@pytest.mark.hardening
def test_policy_pth_inflating_past_its_bound_is_refused(sb3: Path, tmp_path: Path) -> None:
    members = _members(sb3)
    members["policy.pth"] = _torch_bytes({"actor.mu.0.weight": torch.zeros(17 << 20)})  # 68 MB
    _refused(_write_zip(tmp_path / "bomb.zip", members), "unpacks to")


@pytest.mark.hardening
def test_a_truncated_zip_is_called_truncated(sb3: Path, tmp_path: Path) -> None:
    data = sb3.read_bytes()
    for cut in (len(data) // 3, len(data) - 30):
        (tmp_path / "cut.zip").write_bytes(data[:cut])
        _refused(tmp_path / "cut.zip", "truncated")


@pytest.mark.hardening
def test_an_sb3_agent_with_non_finite_actions_is_refused(sb3: Path, tmp_path: Path) -> None:
    path = _with_state(sb3, tmp_path, lambda s: s.update(_scaled_state(s, 3e38)))
    _refused(path, "non-finite action")


@pytest.mark.hardening
def test_a_league_keeps_the_good_agents_when_one_gives_nan(tmp_path: Path,
                                                           capsys: pytest.CaptureFixture[str]) -> None:
    good = load_policy(REPO / "policies" / "pendulum.pt", "pendulum")
    calls = {"n": 0}

    def goes_bad(obs):  # a fault no file can be made to show on cue: NaN from the 30th step on
        calls["n"] += 1
        if calls["n"] >= 30:
            raise NonFiniteAction("bad.pt gives a non-finite action")
        return good.act(obs)

    entrants = [Entrant("good", None, "DDPG", good.act), Entrant("bad", Path("bad.pt"), "x", goes_bad)]
    result = run_league(entrants, "pendulum", episodes=3, seed=1000)
    d = result.to_dict()
    assert [s["name"] for s in d["standings"]] == ["good"] and len(d["returns"]["good"]) == 3
    assert all(np.isfinite(d["returns"]["good"]))
    assert d["refused"][0]["file"] == "bad.pt" and "episode 1" in d["refused"][0]["reason"]


@pytest.mark.hardening
@pytest.mark.parametrize("field,value", [("observation_dim", 3.7), ("observation_dim", "3"),
                                         ("action_low", ["nan"]), ("action_low", [float("nan")]),
                                         ("action_high", [True]), ("action_high", [10**400]),
                                         ("action_low", [float("inf")])])
def test_our_manifest_with_bad_numbers_is_refused(tmp_path: Path, field: str, value) -> None:
    pt = _our_pair(tmp_path, lambda m: m.__setitem__(field, value))
    _refused(pt, "incomplete")


@pytest.mark.hardening
def test_our_manifest_asking_for_a_huge_network_is_refused_before_it_is_built(tmp_path: Path) -> None:
    pt = _our_pair(tmp_path, lambda m: m["network"].__setitem__("hidden", [10**9, 10**9]))
    _refused(pt, "network sizes")


@pytest.mark.hardening
def test_our_weights_complex_are_refused(tmp_path: Path) -> None:
    def cast(state):
        state["net.0.weight"] = state["net.0.weight"].to(torch.complex64)

    _refused(_our_pair(tmp_path, change_state=cast), "not real floating point")


@pytest.mark.hardening
def test_our_weights_that_overflow_are_refused(tmp_path: Path) -> None:
    """Finite weights (x 1e30) whose actions overflow: refused at load, not a NaN figure later."""
    _refused(_our_pair(tmp_path, change_state=lambda s: s.update(_scaled_state(s, 1e30))),
             "non-finite action")


# Hardening: #10 class 3: a policy manifest names an env only from
# the app's list; nothing read from it reaches `gym.make` unchecked (Gymnasium imports the `module:` part of
# an env id).


@pytest.fixture(scope="module")
def policy_file(tmp_path_factory: pytest.TempPathFactory) -> Path:
    trainer = Trainer("pendulum", DDPGConfig(hidden=(8,), batch_size=8, episodes=1), seed=0)
    list(trainer.run())
    path = tmp_path_factory.mktemp("policy") / "pendulum.pt"
    save_policy(path, trainer.agent.actor_state_dict(), trainer.manifest())
    return path


def _tampered(src: Path, folder: Path, **env: object) -> Path:
    dst = folder / src.name
    dst.write_bytes(src.read_bytes())
    manifest = json.loads(src.with_suffix(".json").read_text())
    manifest["env"].update(env)
    dst.with_suffix(".json").write_text(json.dumps(manifest))
    return dst


@pytest.mark.hardening
@pytest.mark.parametrize("env, words", [
    ({"kwargs": {"g": "9.81"}}, ("g", "'9.81'")),
    ({"kwargs": {"g": True}}, ("g",)),
    ({"kwargs": {"g": [1, 2]}}, ("g",)),
    ({"kwargs": {"gravity_of_mars": 3.7}}, ("no parameter", "gravity_of_mars")),
    ({"kwargs": "g=1"}, ("object",)),
    ({"name": "pendulum-evil"}, ("pendulum-evil",)),
    ({"name": "cartpole"}, ("id",)),  # a known name with another env's id
])
def test_manifest_env_kwargs_are_checked_against_the_env(policy_file: Path, tmp_path: Path,
                                                         env: dict, words: tuple[str, ...]) -> None:
    """Kwargs of the wrong type or not in the env's signature, or an env not ours: one line."""
    path = _tampered(policy_file, tmp_path, **env)
    with pytest.raises(UserError) as info:
        load_policy(path)
    msg = str(info.value)
    assert "\n" not in msg and all(w in msg for w in words), msg


@pytest.mark.hardening
def test_a_manifest_with_right_kwargs_still_loads(policy_file: Path, tmp_path: Path) -> None:
    """The check is not a wall: the env's own kwargs (and an int for a float) pass."""
    policy = load_policy(_tampered(policy_file, tmp_path, kwargs={"g": 10}))
    env = policy.make_env()
    assert env.unwrapped.g == 10
    env.close()
