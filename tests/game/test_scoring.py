"""Tests of gesture_gym/game/scoring.py (a test's marker says its campaign: mutant, hardening, property)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from gesture_gym.game.families.pendulum import (
    PENDULUM_ANCHORS,
    PENDULUM_BEST,
    PENDULUM_NOTHING,
    UPRIGHT_DEG,
    pendulum_score,
)
from gesture_gym.game.match import Match, MatchConfig, TurnResult
from gesture_gym.game.outcome import DECIDED, race
from gesture_gym.game.plans import AGENT
from gesture_gym.game.scoring import Score, is_upright, kind_of
from tests.game.rounds import DOWN, UP, pendulum

# Mutants: Tests written for the mutation bench's survivors in
# gesture_gym/game (match, scoring, outcome, plans): what results.json and the lesson report read from a
# score, the totals over rounds, who won and how.


HVAC_INFO = {"discomfort_kh": 0.25, "energy_kwh": 0.5, "cost": 0.125}


FINE_INFO = {"discomfort_kh": 0.123456789, "energy_kwh": 0.987654321, "cost": 0.0123456789}


@pytest.mark.mutant
def test_a_cartpole_score_as_results_json_reads_it():
    s = Score.for_env("cartpole", 0.02)
    for k in range(12):
        s.add(np.zeros(4), 1.0, terminated=k == 4)
    assert s.as_dict() == {"return": 12.0, "steps": 12, "falls": 1, "upright_s": 0.14, "knockdowns": 0}
    assert s.board_score == pytest.approx(0.14) and s.normalised is None


@pytest.mark.mutant
def test_an_hvac_score_adds_discomfort_energy_and_cost_from_each_steps_info():
    s = Score.for_env("hvac", 300.0)
    for _ in range(4):
        s.add(np.zeros(7), -0.375, False, HVAC_INFO)
    s.add(np.zeros(7), -0.0, False, None)  # a step without info adds nothing but the step
    assert s.as_dict() == {"return": -1.5, "steps": 5, "falls": 0, "upright_s": 1500.0, "knockdowns": 0,
                           "discomfort_kh": 1.0, "energy_kwh": 2.0, "cost": 0.5}
    assert s.board_score == -1.5 and s.points == -1.5
    other = Score.for_env("pendulum", 0.05)
    other.add(UP, -1.0, False, HVAC_INFO)  # another env's info is not HVAC's bill
    assert other.sums == {}


@pytest.mark.mutant
def test_other_envs_score_by_their_return_and_have_no_board_figure():
    s = Score.for_env("cstr", 0.6)
    assert s.kind == "cstr" and kind_of("mountaincar") == "mountaincar"
    assert Score("nameless", 1.0).kind == "other"
    for _ in range(3):
        s.add(np.zeros(3), 0.5, False)
    assert s.points == 1.5 and s.board_score is None and s.normalised is None
    assert s.as_dict() == {"return": 1.5, "steps": 3, "falls": 0, "upright_s": pytest.approx(1.8),
                           "knockdowns": 0}


@pytest.mark.mutant
def test_the_gentle_pendulum_is_scored_against_its_own_anchors():
    assert Score.for_env("pendulum-gentle", 0.05).anchors == PENDULUM_ANCHORS["pendulum-gentle"]
    assert Score.for_env("pendulum", 0.05).anchors == (PENDULUM_NOTHING, PENDULUM_BEST)
    nothing, best = PENDULUM_ANCHORS["pendulum-gentle"]
    s = pendulum([UP] * 200, reward=best / 200, env="pendulum-gentle")
    assert s.normalised == pytest.approx(100.0)
    assert pendulum_score(nothing, 200, nothing, best) == pytest.approx(0.0)


@pytest.mark.mutant
def test_upright_is_within_20_degrees_of_the_top():
    def at(deg: float) -> np.ndarray:
        return np.array([math.cos(math.radians(deg)), math.sin(math.radians(deg)), 0.0])

    assert is_upright("pendulum", at(UPRIGHT_DEG - 0.01)) and is_upright("pendulum", at(-19.9))
    assert not is_upright("pendulum", at(UPRIGHT_DEG + 0.01)) and not is_upright("pendulum", at(180))
    assert is_upright("cartpole", np.zeros(4)) and is_upright("other", np.array([-1.0, 0, 0]))


@pytest.mark.mutant
def test_swing_ups_and_knockdowns_count_each_crossing_of_the_line():
    s = pendulum([DOWN, UP, UP, DOWN, UP, DOWN, DOWN])
    assert (s.swing_ups, s.knockdowns, s.upright_steps) == (2, 2, 3)
    first = pendulum([UP, DOWN])  # upright from the first step: a swing-up, then a knockdown
    assert (first.swing_ups, first.knockdowns) == (1, 1)
    c = Score.for_env("cartpole", 0.02)
    for term in (False, True, False):
        c.add(np.zeros(4), 1.0, term)
    assert (c.swing_ups, c.knockdowns, c.upright_steps) == (0, 0, 2)


@pytest.mark.mutant
def test_totals_add_every_rounds_tally():
    a, b = Score.for_env("hvac", 300.0), Score.for_env("hvac", 300.0)
    a.add(np.zeros(7), -1.0, False, HVAC_INFO)
    for _ in range(2):
        b.add(np.zeros(7), -2.0, False, HVAC_INFO)
    t = Score.total([a, b])
    assert (t.kind, t.dt, t.ret, t.steps, t.upright_steps) == ("hvac", 300.0, -5.0, 3, 3)
    assert t.sums == {"discomfort_kh": 0.75, "energy_kwh": 1.5, "cost": 0.375}
    p = [pendulum([UP, DOWN, UP], env="pendulum-gentle"), pendulum([DOWN, UP, DOWN], env="pendulum-gentle")]
    tp = Score.total(p)
    assert tp.anchors == PENDULUM_ANCHORS["pendulum-gentle"] and tp.knockdowns == 2
    assert tp.upright_steps == 3 and tp.ret == -12.0
    c1, c2 = Score.for_env("cartpole", 0.02), Score.for_env("cartpole", 0.02)
    for k in range(5):
        c1.add(np.zeros(4), 1.0, k == 2)
    c2.add(np.zeros(4), 1.0, True)
    tc = Score.total([c1, c2])
    assert (tc.falls, tc.best_streak) == (2, 3 + 1)  # the sum of each round's longest balance


@pytest.mark.mutant
def test_disturb_rounds_go_to_whoever_held_most():
    def held(upright: int, of: int = 10, env: str = "pendulum") -> Score:
        s = Score.for_env(env, 0.05)
        for k in range(of):
            s.add(UP if k < upright else DOWN, -1.0, False)
        return s

    m = Match(MatchConfig("pendulum", "disturb", rounds=3))
    for r, up in ((1, 5), (2, 4), (3, 9)):
        m.results.append(TurnResult(m.plans[r - 1], {AGENT: held(up)}))
    assert [m.round_winner(r) for r in (1, 2, 3)] == [AGENT, "humans", AGENT]  # half the round holds
    out = m.outcome()
    assert (out.decided, out.winner, out.rounds_won) == ("disturb", AGENT, {AGENT: 2, "humans": 1})
    m2 = Match(MatchConfig("pendulum", "disturb", rounds=2))
    for r, up in ((1, 1), (2, 9)):
        m2.results.append(TurnResult(m2.plans[r - 1], {AGENT: held(up)}))
    assert m2.outcome().winner == AGENT  # one round each: the agent keeps it
    m2.results[1] = TurnResult(m2.plans[1], {AGENT: held(2)})
    assert m2.outcome().winner == "humans"
    assert Match(MatchConfig("pendulum", "disturb")).round_winner(1) is None  # nothing played yet
    c = Match(MatchConfig("cartpole", "disturb", rounds=1))
    fell = Score.for_env("cartpole", 0.02)
    fell.add(np.zeros(4), 1.0, True)
    c.results.append(TurnResult(c.plans[0], {AGENT: fell}))
    assert c.round_winner(1) == "humans"
    c.results[0] = TurnResult(c.plans[0], {AGENT: held(0, env="cartpole")})
    assert c.round_winner(1) == AGENT


@pytest.mark.mutant
def test_results_json_keeps_six_decimals_of_every_figure():
    s = Score.for_env("hvac", 1.0 / 30.0)
    for _ in range(2):
        s.add(np.zeros(7), -0.1234567891, False, FINE_INFO)
    assert s.as_dict() == {"return": -0.246914, "steps": 2, "falls": 0, "upright_s": 0.066667,
                           "knockdowns": 0, "discomfort_kh": 0.246914, "energy_kwh": 1.975309,
                           "cost": 0.024691}
    assert all(type(v) is float for k, v in s.as_dict().items() if k not in ("steps", "falls", "knockdowns"))


# Properties: #30: property-based tests (Hypothesis) over the pure parts:
# the mapper, the One Euro filter, calibration, scoring and who won, the custom envs' step contract, the
# results and session schemas. No exception but the documented ones; outputs finite and inside their spaces;
# round trips exact.


FAST = settings(max_examples=60, deadline=None, database=None,  # no .hypothesis/ folder in the checkout
                suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])


steps = st.lists(st.tuples(st.floats(-20, 0), st.booleans()), min_size=1, max_size=50)


def _score(env: str, rows) -> Score:
    s = Score.for_env(env, 0.05)
    for r, term in rows:
        s.add(np.array([1.0, 0.0, 0.0, 0.0]) if env == "cartpole" else np.array([1.0, 0.0, 0.0]), r, term)
    return s


@pytest.mark.property
@FAST
@given(env=st.sampled_from(["pendulum", "cartpole"]), a=steps, b=steps,
       wins=st.tuples(st.integers(0, 3), st.integers(0, 3)))
def test_scores_add_up_and_the_outcome_is_symmetric(env, a, b, wins) -> None:
    sa, sb = _score(env, a), _score(env, b)
    assert sa.ret == pytest.approx(sum(r for r, _ in a)) and sa.steps == len(a)
    assert sa.falls == sum(t for _, t in a) and 0 <= sa.upright_steps <= sa.steps
    total = Score.total([sa, sb])
    assert total.ret == pytest.approx(sa.ret + sb.ret) and total.steps == sa.steps + sb.steps
    played = max(1, sum(wins))
    one = race({"p1": sa, "agent": sb}, {"p1": wins[0], "agent": wins[1]}, played)
    other = race({"p1": sb, "agent": sa}, {"p1": wins[1], "agent": wins[0]}, played)
    assert one.decided in DECIDED and one.decided == other.decided
    swap = {"p1": "agent", "agent": "p1", None: None}
    assert other.winner == swap[one.winner]
    if one.winner is not None:
        loser = swap[one.winner]
        assert one.rounds_won.get(one.winner, 0) >= one.rounds_won.get(loser, 0)
