"""Tests of gesture_gym/agents/targets.py (a test's marker says its campaign: mutant, hardening, property)."""

from __future__ import annotations

import pytest

from gesture_gym.agents.competence import Outcome, target_of

# Hardening: #30 class 9: numbers refused in one line before any
# work: --press at nan, inf or 1e999 seconds, a held key let go before it is pressed, ladder --pick levels
# that do not rise, a --budget too short to train anything (and no 'best validation nan' when nothing was
# validated).


@pytest.mark.hardening
def test_a_run_that_never_validated_says_so_not_nan() -> None:
    line = Outcome(reason="budget").line(target_of("pendulum"))
    assert "nan" not in line.lower() and "none yet" in line
