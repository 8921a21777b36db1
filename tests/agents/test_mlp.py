"""Tests of gesture_gym/agents/mlp.py (a test's marker says its campaign: mutant, hardening, property)."""

from __future__ import annotations

import numpy as np
import pytest

from gesture_gym.agents.mlp import MLP

# Hardening: #30's planted bugs the suite missed or caught only by
# accident, each pinned here by a test that fails on it: the in-class budget in wall time (not CPU time), the
# position mapping on the palm centre (not the wrist), the DDPG soft update's direction and the actor's sign
# (each by a second assertion, independent of the autograd comparison in test_ddpg_update). The report's
# escaping: test_hardening_records.


@pytest.mark.hardening
def test_soft_update_moves_the_target_a_tau_step_towards_the_source() -> None:
    target, source = MLP((2, 3, 1)), MLP((2, 3, 1))
    target.flat[:] = 0.0
    source.flat[:] = 1.0
    target.soft_update(source, 0.1)
    np.testing.assert_allclose(target.flat, 0.1, rtol=1e-6)  # reversed, it would be 0.9
    np.testing.assert_allclose(source.flat, 1.0)  # the source is left alone
