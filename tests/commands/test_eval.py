"""`gesture-gym eval`: seeded episodes, JSON output, one-line refusals."""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
import torch

from gesture_gym.agents.ddpg import DDPGConfig
from gesture_gym.agents.evaluate import EvalResult, evaluate
from gesture_gym.agents.policy import load_policy, save_policy
from gesture_gym.agents.train import Trainer
from gesture_gym.cli import main
from tests.commands.kit import REPO, Cap, _scaled_state


@pytest.fixture(scope="module")
def policy_path(tmp_path_factory: pytest.TempPathFactory) -> Path:
    trainer = Trainer("pendulum", DDPGConfig(hidden=(16,), episodes=1), seed=0)
    list(trainer.run())
    path = tmp_path_factory.mktemp("eval") / "p.pt"
    save_policy(path, trainer.agent.actor_state_dict(), trainer.manifest())
    return path


def test_evaluate_uses_seeds_seed_to_seed_plus_n(policy_path: Path) -> None:
    policy = load_policy(policy_path)
    both = evaluate(policy.act, policy.make_env, episodes=3, seed=10)
    second = evaluate(policy.act, policy.make_env, episodes=1, seed=11)
    assert both.returns[1] == second.returns[0]
    assert both.returns[0] != both.returns[1]
    assert both.mean == pytest.approx(sum(both.returns) / 3)
    assert both.min == min(both.returns) and both.max == max(both.returns)


def test_eval_json_matches_evaluate(policy_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["eval", "--policy", str(policy_path), "--episodes", "4", "--seed", "7",
                 "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    policy = load_policy(policy_path)
    ref = evaluate(policy.act, policy.make_env, episodes=4, seed=7)
    assert out["episodes"] == 4 and out["seed"] == 7
    for key in ("mean", "std", "min", "max"):
        assert out[key] == pytest.approx(getattr(ref, key))
    assert out["env"]["id"] == "Pendulum-v1"


def test_eval_text_output(policy_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["eval", "--policy", str(policy_path), "--episodes", "2"]) == 0
    out = capsys.readouterr().out
    assert "over 2 episodes (seeds 1000-1001)" in out


def test_eval_refuses_bad_files_in_one_line(tmp_path: Path,
                                            capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["eval", "--policy", str(tmp_path / "missing.pt")]) == 2
    bad = tmp_path / "bad.pt"
    bad.write_bytes(b"xx")
    bad.with_suffix(".json").write_text("[]")
    assert main(["eval", "--policy", str(bad)]) == 2
    assert main(["eval", "--shipped", "nope"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 3
    assert "not found" in err[0] and "manifest" in err[1] and "unknown env" in err[2]


def test_eval_result_summary() -> None:
    r = EvalResult(2, 5, (-1.0, -3.0))
    assert r.to_dict(with_returns=False) == {"episodes": 2, "seed": 5, "mean": -2.0, "std": 1.0,
                                             "min": -3.0, "max": -1.0}
    assert "seeds 5-6" in r.line()


# Hardening: #30 classes 3-5: hostile agent files (a real SB3 TD3 zip,
# a real CleanRL save, our shipped .pt + .json, each altered as an attacker or a broken disk would): one-line
# refusals, never a traceback; actions that are not finite are refused, and a league goes on without the
# agent; every read is bounded.


@pytest.mark.hardening
def test_eval_of_non_finite_agent_is_one_line_not_mean_nan(cleanrl: Path, tmp_path: Path,
                                                          capsys: pytest.CaptureFixture[str]) -> None:
    actor, *rest = torch.load(cleanrl, weights_only=True)
    torch.save((_scaled_state(actor, 3e38), *rest), tmp_path / "huge.cleanrl_model")
    assert main(["eval", "--policy", str(tmp_path / "huge.cleanrl_model"), "--env", "pendulum",
                 "--episodes", "2"]) == 2
    cap = capsys.readouterr()
    assert "non-finite action" in cap.err and "nan" not in cap.out.lower()


# Hardening: #10 class 3: a policy manifest names an env only from
# the app's list; nothing read from it reaches `gym.make` unchecked (Gymnasium imports the `module:` part of
# an env id).


EVIL = "from pathlib import Path\nPath(__file__).with_name('IMPORTED').write_text('ran')\n"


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
def test_an_env_id_naming_a_module_is_refused_and_never_imported(policy_file: Path,
                                                                  tmp_path: Path) -> None:
    """`python -m gesture_gym eval` from a folder holding evilmod.py: refused, one line, exit 2, not run."""
    (tmp_path / "evilmod.py").write_text(EVIL)
    path = _tampered(policy_file, tmp_path, id="evilmod:Pendulum-v1")
    r = subprocess.run([sys.executable, "-m", "gesture_gym", "eval", "--policy", path.name, "--episodes", "1"],
                       cwd=tmp_path, text=True, capture_output=True, timeout=120)
    assert r.returncode == 2 and "Traceback" not in r.stderr
    assert len(r.stderr.strip().splitlines()) == 1 and "does not offer" in r.stderr
    assert not (tmp_path / "IMPORTED").exists()


# Hardening: #30 class 6 (and 11's report escaping): report and `eval
# --list` on damaged JSON. Each file is checked once against its schema where it comes in
# (gesture_gym/schema.py): a --results file the user names is refused in one line (exit 2); a damaged session
# record or manifest is left out with one line; hostile names are escaped in the page; long series are
# thinned.


def _kept(data: Path, name: str, manifest: dict | bytes) -> None:
    folder = data / "agents"
    folder.mkdir(parents=True, exist_ok=True)
    shutil.copy(REPO / "policies" / "pendulum.pt", folder / f"{name}.pt")
    raw = manifest if isinstance(manifest, bytes) else json.dumps(manifest).encode()
    (folder / f"{name}.json").write_bytes(raw)


@pytest.mark.hardening
@pytest.mark.usefixtures("_data")
def test_eval_list_leaves_out_damaged_manifests_with_one_line_each(_data: Path, capsys: Cap) -> None:
    good = json.loads((REPO / "policies" / "pendulum.json").read_text())
    _kept(_data, "good", good)
    _kept(_data, "deep", b'{"format": "gesture-gym-policy", "x": ' + b"[" * 100_000 + b"]" * 100_000 + b"}")
    _kept(_data, "inf", {**good, "training": {"episodes": float("inf")}})
    _kept(_data, "nan", {**good, "evaluation": {"mean": float("nan")}})
    _kept(_data, "envless", {**good, "env": ["pendulum"]})
    assert main(["eval", "--list"]) == 0
    cap = capsys.readouterr()
    assert "good" in cap.out and "nan" not in cap.out.lower() and "Traceback" not in cap.err
    left = [ln for ln in cap.err.splitlines() if "left out" in ln]
    assert sorted(Path(ln.split("left out ")[1].split(":")[0]).stem for ln in left) == \
        ["deep", "envless", "inf", "nan"]
