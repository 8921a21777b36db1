"""Tests of gesture_gym/commands/train.py (a test's marker says its campaign: mutant, hardening, property)."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from gesture_gym.cli import main
from tests.commands.kit import REPO, Cap, _one_line

# Hardening: #30 class 9: numbers refused in one line before any
# work: --press at nan, inf or 1e999 seconds, a held key let go before it is pressed, ladder --pick levels
# that do not rise, a --budget too short to train anything (and no 'best validation nan' when nothing was
# validated).


@pytest.mark.hardening
def test_a_budget_too_short_to_train_is_refused(capsys: Cap) -> None:
    assert main(["train", "--until-competent", "--env", "pendulum", "--budget", "0.001"]) == 2
    assert "--budget" in _one_line(capsys.readouterr().err)


# Hardening: #30 class 1: one output rule for every command. An
# output that is one of the command's inputs, or a target that exists and is not a regular file (a FIFO, a
# symlink, a device), is refused before any work, and the file there is left as it was.


@pytest.mark.hardening
def test_train_refuses_to_write_over_its_init_policy(tmp_path: Path, capsys: Cap) -> None:
    for suffix in (".pt", ".json"):
        shutil.copy(REPO / "policies" / f"pendulum{suffix}", tmp_path / f"p{suffix}")
    before = (tmp_path / "p.pt").read_bytes()
    assert main(["train", "--env", "pendulum", "--init", str(tmp_path / "p.pt"), "--out", str(tmp_path),
                 "--name", "p", "--episodes", "1", "--force"]) == 2
    assert "input" in _one_line(capsys.readouterr().err)
    assert (tmp_path / "p.pt").read_bytes() == before
