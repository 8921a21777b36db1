"""Tests of gesture_gym/game/modes/__init__.py (a test's marker says its campaign)."""

from __future__ import annotations

import pytest

# Mutants: Tests written for the mutation bench's survivors in
# gesture_gym/game (match, scoring, outcome, plans): what results.json and the lesson report read from a
# score, the totals over rounds, who won and how.


@pytest.mark.mutant
def test_only_solo_plays_without_an_agent():
    from gesture_gym.game.modes import MODES, needs_agent

    assert [m for m in MODES if not needs_agent(m)] == ["solo"]


@pytest.mark.mutant
def test_every_mode_but_turns_plays_one_turn_a_round_from_the_rounds_seed():
    from gesture_gym.game.modes import MODES, plan_turns

    for mode in MODES:
        plans = plan_turns(mode, 2, seed=5, players=1, agents=2)
        if mode == "turns":
            assert [(p.round, p.turn) for p in plans] == [(1, 1), (1, 2), (2, 1), (2, 2)]
            continue
        assert [(p.round, p.turn, p.seed) for p in plans] == [(1, 1, 5), (2, 1, 105)], mode
    league = plan_turns("league", 1, players=0, agents=2)[0]
    assert [(lane.drivers, lane.combine) for lane in league.lanes] == [(("agent:1",), "single"),
                                                                       (("agent:2",), "single")]
    assert plan_turns("solo", 1)[0].seed == 0
