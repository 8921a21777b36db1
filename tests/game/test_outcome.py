"""Tests of gesture_gym/game/outcome.py (a test's marker says its campaign: mutant, hardening, property)."""

from __future__ import annotations

import pytest

from gesture_gym.game import modes
from gesture_gym.game.outcome import decide
from tests.game.rounds import match

# Mutants: Tests written for the mutation bench's survivors in
# gesture_gym/game (match, scoring, outcome, plans): what results.json and the lesson report read from a
# score, the totals over rounds, who won and how.


@pytest.mark.mutant
def test_nothing_played_and_a_player_alone():
    assert decide([], lambda r: None, modes.get("versus")).decided == "nothing"
    alone = match("solo", 1, {"p1": -10.0}).outcome()
    assert (alone.decided, alone.winner, set(alone.totals)) == ("alone", None, {"p1"})
