"""Tests of gesture_gym/agents/bounded.py (a test's marker says its campaign: mutant, hardening, property)."""

from __future__ import annotations

from pathlib import Path

import pytest
import torch

from gesture_gym.agents.bounded import MAX_ELEMENTS
from gesture_gym.agents.policy import load_policy
from gesture_gym.errors import UserError

# Hardening: #30 classes 3-5: hostile agent files (a real SB3 TD3 zip,
# a real CleanRL save, our shipped .pt + .json, each altered as an attacker or a broken disk would): one-line
# refusals, never a traceback; actions that are not finite are refused, and a league goes on without the
# agent; every read is bounded.


def _refused(path: Path, match: str) -> None:
    with pytest.raises(UserError, match=match) as info:
        load_policy(path, "pendulum")
    assert "\n" not in str(info.value)


@pytest.mark.hardening
def test_a_tensor_beyond_the_size_bound_is_refused(tmp_path: Path) -> None:
    big = torch.zeros(1).expand(MAX_ELEMENTS + 1)
    path = tmp_path / "big.cleanrl_model"
    torch.save(({"fc1.weight": big, "fc_mu.weight": torch.zeros(1, 1)}, {}), path)
    _refused(path, "far bigger")
