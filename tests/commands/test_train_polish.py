"""`gesture-gym train --polish N`: refused in one line where it cannot run, before any training;
otherwise a polish log, a manifest entry and a command that remake the run."""

from __future__ import annotations

import csv
import json
import signal
import subprocess
import sys
from pathlib import Path

import pytest

from gesture_gym.agents.policy import load_policy
from gesture_gym.cli import main

ROOT = Path(__file__).resolve().parents[2]
QUICK = ["train", "--env", "pendulum", "--episodes", "2", "--seed", "0", "--hidden", "16",
         "--batch-size", "16", "--eval-episodes", "2"]
POLISH = ["--polish", "5", "--polish-pairs", "3", "--polish-starts", "8", "--polish-val-episodes",
          "10", "--polish-sigma", "0.05", "--polish-lr", "0.01"]


def _one_line(err: str) -> str:
    lines = [ln for ln in err.strip().splitlines() if ln.strip()]
    assert len(lines) == 1 and "Traceback" not in err, err
    return lines[0]


@pytest.mark.parametrize("argv,needle", [
    (["--env", "cartpole", "--polish", "3"], "--polish needs a batched model"),
    (["--env", "pendulum", "--polish-sigma", "0.1"], "--polish-sigma need --polish"),
    (["--env", "pendulum", "--polish", "3", "--until-competent"], "do not go together"),
    (["--env", "pendulum", "--polish", "-1"], "--polish"),
    (["--env", "pendulum", "--polish", "3", "--polish-lr", "0"], "--polish-lr"),
])
def test_a_polish_that_cannot_run_is_refused_before_training(
        tmp_path: Path, capsys: pytest.CaptureFixture[str], argv: list[str], needle: str) -> None:
    out = tmp_path / "run"
    assert main(["train", *argv, "--out", str(out)]) == 2
    assert needle in _one_line(capsys.readouterr().err)
    assert not out.exists()


def test_a_polished_run_keeps_its_best_validation_and_says_how_it_was_made(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "run"
    assert main([*QUICK, *POLISH, "--out", str(out)]) == 0
    printed = capsys.readouterr().out
    manifest = json.loads((out / "pendulum.json").read_text())
    entry = manifest["polish"]
    assert entry["wall_s"] > 0 and not entry["stopped"]
    assert entry["generations_run"] == 5 and entry["log"] == "pendulum-polish-log.csv"
    assert entry["config"]["pairs"] == 3 and entry["config"]["sigma"] == 0.05
    assert entry["config"]["val_seed"] == 100_000  # --val-seed's default
    with open(out / "pendulum-polish-log.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    assert [int(r["generation"]) for r in rows] == [1, 2, 3, 4, 5]
    assert [r["validation_mean"] != "" for r in rows] == [False] * 4 + [True]  # every 25, the end
    assert float(rows[-1]["best_validation_mean"]) == pytest.approx(entry["validation_after"])
    assert entry["validation_after"] >= entry["validation_before"]
    assert f"validation mean {entry['validation_after']:.1f}" in printed
    for flag in POLISH:
        assert flag in manifest["command"].split()
    policy = load_policy(out / "pendulum.pt")
    assert policy.manifest["evaluation"]["episodes"] == 2
    # the command remakes the run to the bit
    again = tmp_path / "again"
    argv = manifest["command"].split()[1:]
    argv[argv.index("--out") + 1] = str(again)
    assert main(argv) == 0
    assert json.loads((again / "pendulum.json").read_text())["weights_sha256"] == \
        manifest["weights_sha256"]


def test_without_polish_a_run_has_no_polish_entry_and_force_clears_an_old_polish_log(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "run"
    assert main([*QUICK, *POLISH, "--out", str(out)]) == 0
    assert main([*QUICK, "--out", str(out), "--force"]) == 0
    assert "polish" not in json.loads((out / "pendulum.json").read_text())
    assert not (out / "pendulum-polish-log.csv").exists()  # moved aside with the old run
    assert len(list(out.glob("pendulum.old-*/pendulum-polish-log.csv"))) == 1


def test_ctrl_c_in_a_polish_keeps_its_best_so_far_and_exits_130(tmp_path: Path) -> None:
    out = tmp_path / "run"
    # generations of about a second each (many starts), a progress line after every one
    argv = [*QUICK, "--polish", "10", "--polish-pairs", "20", "--polish-starts", "2000",
            "--polish-val-episodes", "10", "--out", str(out)]
    p = subprocess.Popen([sys.executable, "-m", "gesture_gym", *argv], stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, text=True, cwd=ROOT,
                         preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    try:
        assert p.stderr is not None
        for line in p.stderr:  # Ctrl-C once the polish is under way
            if line.startswith("polish generation 1/10"):
                p.send_signal(signal.SIGINT)
                break
        _, err = p.communicate(timeout=120)
    finally:
        p.kill()
    assert p.returncode == 130, err
    assert "Traceback" not in err
    entry = json.loads((out / "pendulum.json").read_text())["polish"]
    assert entry["stopped"] and 1 <= entry["generations_run"] < 10
    load_policy(out / "pendulum.pt")


@pytest.mark.parametrize("extra", [[], ["--polish", "2"], ["--init", str(ROOT / "policies" / "pendulum.pt")]])
def test_no_episodes_is_refused_unless_it_polishes_a_given_policy(
        tmp_path: Path, capsys: pytest.CaptureFixture[str], extra: list[str]) -> None:
    out = tmp_path / "run"
    assert main(["train", "--env", "pendulum", "--episodes", "0", *extra, "--out", str(out)]) == 2
    assert "--episodes 0 polishes a policy" in _one_line(capsys.readouterr().err)
    assert not out.exists()


def test_no_episodes_polishes_the_init_policy_itself(tmp_path: Path,
                                                     capsys: pytest.CaptureFixture[str]) -> None:
    from gesture_gym.agents.pendulum_model import PendulumModel, flat_parameters, population, seeded_starts
    from gesture_gym.envs import make

    shipped = ROOT / "policies" / "ladder" / "pendulum-2.pt"
    out = tmp_path / "run"
    assert main(["train", "--env", "pendulum", "--episodes", "0", "--init", str(shipped),
                 "--eval-episodes", "2", "--polish", "6", "--polish-pairs", "6", "--polish-starts",
                 "24", "--polish-sigma", "0.02", "--polish-lr", "0.01", "--polish-val-episodes",
                 "10", "--out", str(out)]) == 0
    printed = capsys.readouterr().out
    manifest = json.loads((out / "pendulum.json").read_text())
    assert manifest["training"]["episodes"] == 0 and manifest["training"]["init"]["policy"] == \
        shipped.as_posix()
    env = make("pendulum")
    actor = load_policy(shipped).actor
    start = PendulumModel.of_env(env).returns(population(actor, flat_parameters(actor)[None]),
                                              seeded_starts(env, range(100_000, 100_010)))
    assert manifest["polish"]["validation_before"] == pytest.approx(float(start.mean()), abs=1e-3)
    assert manifest["polish"]["validation_after"] > manifest["polish"]["validation_before"]
    assert not (out / "pendulum-curve.png").exists() and "curve" not in printed


def test_the_flags_defaults_in_the_help_are_the_configs() -> None:
    import argparse
    import re
    from dataclasses import fields

    from gesture_gym.agents.polish import PolishConfig
    from gesture_gym.cli import build_parser

    sub = next(a for a in build_parser()._actions if isinstance(a, argparse._SubParsersAction))
    train = sub.choices["train"]
    by_flag = {s: a for a in train._actions for s in a.option_strings}
    defaults = {f.name: f.default for f in fields(PolishConfig)}
    for flag, field in (("--polish-sigma", "sigma"), ("--polish-lr", "lr"),
                        ("--polish-pairs", "pairs"), ("--polish-starts", "starts"),
                        ("--polish-val-episodes", "val_episodes")):
        shown = re.search(r"\(default ([0-9.]+)\)", by_flag[flag].help).group(1)
        assert float(shown) == defaults[field], field
