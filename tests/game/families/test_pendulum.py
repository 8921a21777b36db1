"""Tests of gesture_gym/game/families/pendulum.py (a test's marker says its campaign)."""

from __future__ import annotations

import pytest

from gesture_gym.game.families.pendulum import (
    pendulum_score,
)
from gesture_gym.game.scoring import Score
from tests.game.rounds import DOWN, UP, pendulum

# Mutants: Tests written for the mutation bench's survivors in
# gesture_gym/game (match, scoring, outcome, plans): what results.json and the lesson report read from a
# score, the totals over rounds, who won and how.


@pytest.mark.mutant
def test_a_pendulum_score_as_results_json_and_the_report_read_it():
    s = pendulum([UP] * 3 + [DOWN] * 2, reward=-1.234567891)
    expected_score = round(pendulum_score(5 * -1.234567891, 5), 3)
    assert s.as_dict() == {"return": round(5 * -1.234567891, 6), "steps": 5, "falls": 0,
                           "upright_s": 0.15, "knockdowns": 1, "score": expected_score}
    assert s.board_score == pytest.approx(s.normalised) and s.points == pytest.approx(s.ret)


@pytest.mark.mutant
def test_a_round_without_steps_scores_zero():
    assert pendulum_score(-500.0, 0) == 0.0 and pendulum_score(-500.0, -1) == 0.0
    assert Score.for_env("pendulum", 0.05).normalised == 0.0


@pytest.mark.mutant
def test_a_one_step_round_is_scored_at_the_episodes_rate():
    assert pendulum_score(-1.0, 1) == pytest.approx(100.0 * (-200.0 + 1210.0) / (1210.0 - 150.0))
