"""Tests of gesture_gym/game/plans.py (a test's marker says its campaign: mutant, hardening, property)."""

from __future__ import annotations

import pytest

from gesture_gym.game.plans import AGENT
from tests.game.rounds import match

# Mutants: Tests written for the mutation bench's survivors in
# gesture_gym/game (match, scoring, outcome, plans): what results.json and the lesson report read from a
# score, the totals over rounds, who won and how.


@pytest.mark.mutant
def test_more_rounds_won_beats_a_better_total():
    m = match("versus", 3, {"p1": -10.0, AGENT: -20.0}, {"p1": -10.0, AGENT: -20.0},
              {"p1": -500.0, AGENT: -20.0})
    out = m.outcome()
    assert (out.decided, out.winner, out.runner_up) == ("rounds", "p1", AGENT)
    assert out.rounds_won == {"p1": 2, AGENT: 1} and out.rounds_played == 3
    assert out.totals["p1"].ret == -520.0 and out.totals[AGENT].ret == -60.0


@pytest.mark.mutant
def test_equal_rounds_are_decided_by_the_total_margin():
    m = match("versus", 2, {"p1": -10.0, AGENT: -20.0}, {"p1": -40.0, AGENT: -25.0})
    out = m.outcome()
    assert (out.decided, out.winner, out.runner_up) == ("margin", AGENT, "p1")
    assert out.rounds_won == {"p1": 1, AGENT: 1}
    one = match("versus", 1, {"p1": -30.0, AGENT: -20.0}).outcome()
    assert (one.decided, one.winner, one.runner_up) == ("margin", AGENT, "p1")


@pytest.mark.mutant
def test_equal_rounds_and_totals_are_a_draw_and_a_tied_round_has_no_winner():
    m = match("versus", 2, {"p1": -10.0, AGENT: -10.0}, {"p1": -10.0, AGENT: -10.0})
    assert m.round_winner(1) is None
    out = m.outcome()
    assert (out.decided, out.winner, out.runner_up, out.rounds_won) == ("draw", None, None, {})
    assert out.rounds_played == 2 and set(out.totals) == {"p1", AGENT}


@pytest.mark.mutant
def test_watch_and_assist_rounds_have_no_winner():
    for mode in ("watch", "assist"):
        m = match(mode, 1, {"p1": -5.0, AGENT: -9.0})
        assert m.round_winner(1) is None
    team = match("assist", 1, {"team": -5.0})
    assert team.round_winner(1) is None and team.outcome().decided == "alone"


@pytest.mark.mutant
def test_rounds_with_no_winner_leave_the_match_to_the_totals():
    # three players; each round a tie at the top, so no one wins a round: the margin decides
    m = match("versus", 2, {"p1": -10.0, "p2": -10.0, AGENT: -20.0}, {"p1": -10.0, "p2": -20.0, AGENT: -10.0})
    assert [m.round_winner(r) for r in (1, 2)] == [None, None]
    out = m.outcome()
    assert (out.decided, out.winner, out.rounds_won) == ("margin", "p1", {})


@pytest.mark.mutant
def test_rounds_come_before_points_even_for_a_player_who_won_none():
    # p1 and p2 win a round each by a mile; the agent, never first, has the best total: a draw of rounds
    m = match("versus", 2, {"p1": -10.0, "p2": -100.0, AGENT: -11.0}, {"p1": -100.0, "p2": -10.0, AGENT: -11.0})
    out = m.outcome()
    assert out.rounds_won == {"p1": 1, "p2": 1} and (out.decided, out.winner) == ("draw", None)


@pytest.mark.mutant
def test_a_round_each_and_equal_totals_is_a_draw():
    m = match("versus", 2, {"p1": -10.0, AGENT: -20.0}, {"p1": -20.0, AGENT: -10.0})
    out = m.outcome()
    assert out.rounds_won == {"p1": 1, AGENT: 1} and (out.decided, out.winner) == ("draw", None)
