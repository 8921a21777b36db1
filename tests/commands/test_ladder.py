"""`gesture-gym ladder --top POLICY`: a policy from another run becomes a ladder's top level."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
import torch

from gesture_gym.agents.policy import policies_dir
from gesture_gym.cli import main
from gesture_gym.game.ladder import load_ladder
from tests.commands.kit import Cap, _one_line

QUICK = ["--env", "pendulum", "--hidden", "16", "16", "--eval-episodes", "2", "--with-critic"]


@pytest.fixture(scope="module")
def runs(tmp_path_factory) -> Path:
    root = tmp_path_factory.mktemp("top")
    assert main(["train", *QUICK, "--episodes", "2", "--snapshot-at", "1", "--out",
                 str(root / "run")]) == 0
    assert main(["train", *QUICK, "--episodes", "2", "--seed", "7", "--out",
                 str(root / "master")]) == 0
    return root


def _ladder(runs: Path, tmp_path: Path) -> Path:
    out = tmp_path / "ladder"
    assert main(["ladder", "--env", "pendulum", "--build", str(runs / "run"), "--pick", "1",
                 "final", "--out", str(out)]) == 0
    return out


def test_top_replaces_the_top_level_with_its_critic_figures_and_command(
        runs: Path, tmp_path: Path, capsys) -> None:
    out = _ladder(runs, tmp_path)
    before = json.loads((out / "pendulum.json").read_text())
    master = runs / "master" / "pendulum.pt"
    assert main(["ladder", "--env", "pendulum", "--top", str(master), "--out", str(out)]) == 0
    a, b = (torch.load(p, weights_only=True) for p in (master, out / "pendulum-2.pt"))
    assert all(torch.equal(a[k], b[k]) for k in a)
    assert (out / "pendulum-2-critic.pt").read_bytes() == \
        (runs / "master" / "pendulum-critic.pt").read_bytes()
    m = json.loads(master.with_suffix(".json").read_text())
    after = json.loads((out / "pendulum.json").read_text())
    assert after["levels"][0] == before["levels"][0]  # level 1 untouched
    top = after["levels"][1]
    assert top["mean"] == round(m["evaluation"]["mean"], 3) and top["command"] == m["command"]
    assert after["run_command"] == before["run_command"]
    assert "--top" in after["top_command"]
    levels = load_ladder("pendulum", out)
    assert [lv.level for lv in levels] == [1, 2] and levels[1].mean == top["mean"]
    assert f"its own run: {m['command']}" in capsys.readouterr().out


@pytest.mark.parametrize(("top", "says"), [
    ("nowhere.pt", "give a policy .pt"),
    ("CARTPOLE", "trained on cartpole, not pendulum"),
])
def test_a_bad_top_is_refused_in_one_line_and_the_ladder_kept(
        runs: Path, tmp_path: Path, capsys, top: str, says: str) -> None:
    out = _ladder(runs, tmp_path)
    before = {p.name: p.read_bytes() for p in out.iterdir()}
    top = str(policies_dir() / "cartpole.pt") if top == "CARTPOLE" else str(tmp_path / top)
    capsys.readouterr()
    assert main(["ladder", "--env", "pendulum", "--top", top, "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip()
    assert says in err and len(err.splitlines()) == 1, err
    assert {p.name: p.read_bytes() for p in out.iterdir()} == before


# Hardening: #30 class 9: numbers refused in one line before any
# work: --press at nan, inf or 1e999 seconds, a held key let go before it is pressed, ladder --pick levels
# that do not rise, a --budget too short to train anything (and no 'best validation nan' when nothing was
# validated).


@pytest.mark.hardening
@pytest.mark.parametrize("picks", [["2", "2"], ["3", "1"], ["final", "2"], ["0"], ["x"]])
def test_ladder_levels_must_rise(picks: list[str], tmp_path: Path, capsys: Cap) -> None:
    assert main(["ladder", "--env", "pendulum", "--build", str(tmp_path), "--pick", *picks,
                 "--out", str(tmp_path / "ladder")]) == 2
    assert "--pick" in _one_line(capsys.readouterr().err)
    assert not (tmp_path / "ladder").exists()
