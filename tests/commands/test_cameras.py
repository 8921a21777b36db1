"""Tests of gesture_gym/commands/cameras.py (a test's marker says its campaign: mutant, hardening, property)."""

from __future__ import annotations

import pytest

from gesture_gym.cli import main

# Hardening: #10's faults in `train`, `eval` and `cameras`: each
# refused with one line and exit 2, before work.




@pytest.mark.hardening
def test_cameras_says_which_indices_it_tried(capsys: pytest.CaptureFixture[str]) -> None:
    """Class 11: `cameras --max-index 2` tried 0-1 (no camera on this machine)."""
    assert main(["cameras", "--max-index", "2"]) == 0
    assert "tried indices 0-1" in capsys.readouterr().out
