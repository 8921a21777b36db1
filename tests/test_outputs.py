"""Tests of gesture_gym/outputs.py (a test's marker says its campaign: mutant, hardening, property)."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from gesture_gym.errors import UserError
from gesture_gym.outputs import check_output, special_kind

# Hardening: #30 class 1: one output rule for every command. An
# output that is one of the command's inputs, or a target that exists and is not a regular file (a FIFO, a
# symlink, a device), is refused before any work, and the file there is left as it was.


@pytest.mark.hardening
def test_a_device_is_never_an_output() -> None:
    """`report --out /dev/full` as root replaced the device; the check refuses it (and writes nothing)."""
    assert special_kind("/dev/full") == "a device"
    with pytest.raises(UserError, match="device"):
        check_output("/dev/full", "--out")


@pytest.mark.hardening
def test_a_hard_link_to_an_input_is_the_input(tmp_path: Path) -> None:
    (tmp_path / "a.json").write_text("{}")
    os.link(tmp_path / "a.json", tmp_path / "b.json")
    with pytest.raises(UserError, match="input"):
        check_output(tmp_path / "b.json", "--out", [tmp_path / "a.json"])
    assert check_output(tmp_path / "c.json", "--out", [tmp_path / "a.json"]) == tmp_path / "c.json"
