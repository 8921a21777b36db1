"""`gesture-gym eval`: seeded episodes, JSON output, one-line refusals."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from gesture_gym.agents.ddpg import DDPGConfig
from gesture_gym.agents.evaluate import EvalResult, evaluate
from gesture_gym.agents.policy import load_policy, save_policy
from gesture_gym.agents.train import Trainer
from gesture_gym.cli import main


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
