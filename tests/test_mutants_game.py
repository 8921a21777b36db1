"""Tests written for the mutation bench's survivors in gesture_gym/game (match, scoring, outcome, plans): what
results.json and the lesson report read from a score, the totals over rounds, who won and how."""

from __future__ import annotations

import math

import numpy as np
import pytest

from gesture_gym.errors import UserError
from gesture_gym.game import modes
from gesture_gym.game.families.pendulum import (
    PENDULUM_ANCHORS,
    PENDULUM_BEST,
    PENDULUM_NOTHING,
    UPRIGHT_DEG,
    pendulum_score,
)
from gesture_gym.game.match import Match, MatchConfig, TurnResult
from gesture_gym.game.outcome import decide
from gesture_gym.game.plans import AGENT, LanePlan, TurnPlan
from gesture_gym.game.scoring import Score, is_upright, kind_of

UP, DOWN = np.array([1.0, 0.0, 0.0]), np.array([-1.0, 0.0, 0.0])
HVAC_INFO = {"discomfort_kh": 0.25, "energy_kwh": 0.5, "cost": 0.125}
FINE_INFO = {"discomfort_kh": 0.123456789, "energy_kwh": 0.987654321, "cost": 0.0123456789}


def pendulum(obs_seq, reward: float = -2.0, dt: float = 0.05, env: str = "pendulum") -> Score:
    s = Score.for_env(env, dt)
    for obs in obs_seq:
        s.add(obs, reward, False)
    return s


# --- scoring: what a round's score says ----------------------------------------------------------

def test_a_pendulum_score_as_results_json_and_the_report_read_it():
    s = pendulum([UP] * 3 + [DOWN] * 2, reward=-1.234567891)
    expected_score = round(pendulum_score(5 * -1.234567891, 5), 3)
    assert s.as_dict() == {"return": round(5 * -1.234567891, 6), "steps": 5, "falls": 0,
                           "upright_s": 0.15, "knockdowns": 1, "score": expected_score}
    assert s.board_score == pytest.approx(s.normalised) and s.points == pytest.approx(s.ret)


def test_a_cartpole_score_as_results_json_reads_it():
    s = Score.for_env("cartpole", 0.02)
    for k in range(12):
        s.add(np.zeros(4), 1.0, terminated=k == 4)
    assert s.as_dict() == {"return": 12.0, "steps": 12, "falls": 1, "upright_s": 0.14, "knockdowns": 0}
    assert s.board_score == pytest.approx(0.14) and s.normalised is None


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


def test_other_envs_score_by_their_return_and_have_no_board_figure():
    s = Score.for_env("cstr", 0.6)
    assert s.kind == "cstr" and kind_of("mountaincar") == "mountaincar"
    assert Score("nameless", 1.0).kind == "other"
    for _ in range(3):
        s.add(np.zeros(3), 0.5, False)
    assert s.points == 1.5 and s.board_score is None and s.normalised is None
    assert s.as_dict() == {"return": 1.5, "steps": 3, "falls": 0, "upright_s": pytest.approx(1.8),
                           "knockdowns": 0}


def test_the_gentle_pendulum_is_scored_against_its_own_anchors():
    assert Score.for_env("pendulum-gentle", 0.05).anchors == PENDULUM_ANCHORS["pendulum-gentle"]
    assert Score.for_env("pendulum", 0.05).anchors == (PENDULUM_NOTHING, PENDULUM_BEST)
    nothing, best = PENDULUM_ANCHORS["pendulum-gentle"]
    s = pendulum([UP] * 200, reward=best / 200, env="pendulum-gentle")
    assert s.normalised == pytest.approx(100.0)
    assert pendulum_score(nothing, 200, nothing, best) == pytest.approx(0.0)


def test_a_round_without_steps_scores_zero():
    assert pendulum_score(-500.0, 0) == 0.0 and pendulum_score(-500.0, -1) == 0.0
    assert Score.for_env("pendulum", 0.05).normalised == 0.0


def test_upright_is_within_20_degrees_of_the_top():
    def at(deg: float) -> np.ndarray:
        return np.array([math.cos(math.radians(deg)), math.sin(math.radians(deg)), 0.0])

    assert is_upright("pendulum", at(UPRIGHT_DEG - 0.01)) and is_upright("pendulum", at(-19.9))
    assert not is_upright("pendulum", at(UPRIGHT_DEG + 0.01)) and not is_upright("pendulum", at(180))
    assert is_upright("cartpole", np.zeros(4)) and is_upright("other", np.array([-1.0, 0, 0]))


def test_swing_ups_and_knockdowns_count_each_crossing_of_the_line():
    s = pendulum([DOWN, UP, UP, DOWN, UP, DOWN, DOWN])
    assert (s.swing_ups, s.knockdowns, s.upright_steps) == (2, 2, 3)
    first = pendulum([UP, DOWN])  # upright from the first step: a swing-up, then a knockdown
    assert (first.swing_ups, first.knockdowns) == (1, 1)
    c = Score.for_env("cartpole", 0.02)
    for term in (False, True, False):
        c.add(np.zeros(4), 1.0, term)
    assert (c.swing_ups, c.knockdowns, c.upright_steps) == (0, 0, 2)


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


# --- who won --------------------------------------------------------------------------------------

def scored(points: dict[str, float]) -> dict[str, Score]:
    out = {}
    for who, ret in points.items():
        s = Score.for_env("pendulum", 0.05)
        s.add(DOWN, ret, False)
        out[who] = s
    return out


def result(r: int, points: dict[str, float]) -> TurnResult:
    return TurnResult(TurnPlan(r, 1, 100 * (r - 1), tuple(LanePlan((p,)) for p in points)), scored(points))


def match(mode: str, rounds: int, *turns: dict[str, float]) -> Match:
    m = Match(MatchConfig("pendulum", mode, rounds=rounds))
    for i, points in enumerate(turns):
        m.results.append(result(i + 1, points))
        m.index += 1
    return m


def test_more_rounds_won_beats_a_better_total():
    m = match("versus", 3, {"p1": -10.0, AGENT: -20.0}, {"p1": -10.0, AGENT: -20.0},
              {"p1": -500.0, AGENT: -20.0})
    out = m.outcome()
    assert (out.decided, out.winner, out.runner_up) == ("rounds", "p1", AGENT)
    assert out.rounds_won == {"p1": 2, AGENT: 1} and out.rounds_played == 3
    assert out.totals["p1"].ret == -520.0 and out.totals[AGENT].ret == -60.0


def test_equal_rounds_are_decided_by_the_total_margin():
    m = match("versus", 2, {"p1": -10.0, AGENT: -20.0}, {"p1": -40.0, AGENT: -25.0})
    out = m.outcome()
    assert (out.decided, out.winner, out.runner_up) == ("margin", AGENT, "p1")
    assert out.rounds_won == {"p1": 1, AGENT: 1}
    one = match("versus", 1, {"p1": -30.0, AGENT: -20.0}).outcome()
    assert (one.decided, one.winner, one.runner_up) == ("margin", AGENT, "p1")


def test_equal_rounds_and_totals_are_a_draw_and_a_tied_round_has_no_winner():
    m = match("versus", 2, {"p1": -10.0, AGENT: -10.0}, {"p1": -10.0, AGENT: -10.0})
    assert m.round_winner(1) is None
    out = m.outcome()
    assert (out.decided, out.winner, out.runner_up, out.rounds_won) == ("draw", None, None, {})
    assert out.rounds_played == 2 and set(out.totals) == {"p1", AGENT}


def test_nothing_played_and_a_player_alone():
    assert decide([], lambda r: None, modes.get("versus")).decided == "nothing"
    alone = match("solo", 1, {"p1": -10.0}).outcome()
    assert (alone.decided, alone.winner, set(alone.totals)) == ("alone", None, {"p1"})


def test_a_turns_round_is_undecided_until_every_turn_is_played():
    m = Match(MatchConfig("pendulum", "turns", rounds=1, players=2))
    m.results.append(TurnResult(m.plans[0], scored({"p1": -5.0})))
    m.results.append(TurnResult(m.plans[1], scored({"p2": -7.0})))
    assert m.round_winner(1) is None  # two scores, but the agent has not played
    m.results.append(TurnResult(m.plans[2], scored({AGENT: -9.0})))
    assert m.round_winner(1) == "p1" and m.round_results(1).keys() == {"p1", "p2", AGENT}
    assert m.round_winner(2) is None  # no such round


def test_watch_and_assist_rounds_have_no_winner():
    for mode in ("watch", "assist"):
        m = match(mode, 1, {"p1": -5.0, AGENT: -9.0})
        assert m.round_winner(1) is None
    team = match("assist", 1, {"team": -5.0})
    assert team.round_winner(1) is None and team.outcome().decided == "alone"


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


# --- the match's turns, lanes and gauges -----------------------------------------------------------

def test_players_are_named_for_the_screen_and_a_given_name_wins():
    m = Match(MatchConfig("pendulum", "versus"), names={"p1": "Ada"})
    assert m.names == {"p1": "Ada", "p2": "Player 2", AGENT: "Agent", "team": "Team"}
    assert Match(MatchConfig()).names["p1"] == "Player 1"


def test_a_match_starts_each_turn_where_it_is_and_moves_on_when_it_finishes():
    m = Match(MatchConfig("pendulum", "turns", rounds=2, round_seconds=0.2))
    seen = []
    while not m.finished:
        t = m.start(lambda obs: np.zeros(1, np.float32), t0=4.0, render_mode=None)
        assert t.plan is m.plan and t.clock.t0 == 4.0 and t.lanes[0].arena.render_mode is None
        t.advance(4.0 + 0.2)
        assert t.done and len(t.lanes[0].records) == 4
        res = m.finish(t)
        assert m.results[-1] is res and res.plan is t.plan
        seen.append((res.plan.round, res.plan.turn, m.index))
        t.close()
    assert seen == [(1, 1, 1), (1, 2, 2), (2, 1, 3), (2, 2, 4)]
    assert m.plan is m.plans[-1]  # a finished match keeps showing its last turn
    last = m.start(lambda obs: np.zeros(1, np.float32))  # drawn by default, from time 0
    assert last.lanes[0].arena.render_mode == "rgb_array" and last.clock.t0 == 0.0
    last.close()
    with pytest.raises(UserError, match="mode turns needs an agent: give --policy FILE"):
        m.start(None)


def test_a_league_gives_each_agent_its_own_policy():
    from gesture_gym.game.match import Turn
    from gesture_gym.game.plans import league_agent

    cfg = MatchConfig("pendulum", "league", rounds=1, players=0, agents=2, round_seconds=0.1)
    seen: dict[str, list] = {league_agent(1): [], league_agent(2): []}

    def agent(name: str, action: float):
        return lambda obs: seen[name].append(np.array(obs)) or np.array([action], np.float32)

    agents = {league_agent(1): agent(league_agent(1), 1.5), league_agent(2): agent(league_agent(2), -0.5)}
    t = Turn(Match(cfg).plan, cfg, agents, render_mode=None)
    t.advance(0.1)
    assert [lane.records[-1].action for lane in t.lanes] == [[1.5], [-0.5]]
    assert [lane.value_of(lane.plan.drivers[0]) for lane in t.lanes] == [0.75, -0.25]
    for lane in t.lanes:  # each agent acted on its own lane's observations
        assert [list(o) for o in seen[lane.plan.drivers[0]]] == lane.observations
    t.close()


def test_gauges_read_a_box_action_over_its_own_range():
    import gymnasium as gym

    from gesture_gym.game.match import Limits

    pend = Limits(gym.spaces.Box(-2.0, 2.0, (1,), np.float32))
    assert [pend.value(np.array([a])) for a in (-2.0, -1.0, 0.0, 1.0, 2.0, 5.0)] == [-1, -0.5, 0, 0.5, 1, 1]
    lop = Limits(gym.spaces.Box(0.0, 4.0, (1,), np.float32))  # not centred on 0
    assert [lop.value(a) for a in (0.0, 1.0, 2.0, 4.0, -3.0)] == [-1.0, -0.5, 0.0, 1.0, -1.0]
    assert lop.centre() == pytest.approx([2.0]) and lop.centre().dtype == np.float32
    two = Limits(gym.spaces.Box(np.array([-1.0, 0.0], np.float32), np.array([1.0, 10.0], np.float32)))
    assert two.values(np.array([0.5, 7.5])) == (0.5, 0.5)
    assert two.values([3.0, -1.0]) == (1.0, -1.0)
    assert two.value(np.array([0.5, 7.5])) == 0.5  # the first component
    d = Limits(gym.spaces.Discrete(3))
    assert d.values(2) == (1.0,) and d.centre() == 0 and d.clip(2, 0, 1.0) == 2


def test_only_solo_plays_without_an_agent():
    from gesture_gym.game.modes import MODES, needs_agent

    assert [m for m in MODES if not needs_agent(m)] == ["solo"]


def test_a_replays_solo_turn_starts_from_its_seed_and_runs_as_long_as_the_clip():
    from gesture_gym.game.arena import Arena
    from gesture_gym.game.match import solo_turn

    t = solo_turn("pendulum", seed=7)
    assert (t.plan.round, t.plan.seed, t.plan.players, t.config.mode) == (1, 7, ("p1",), "solo")
    assert t.total_steps > 10**9 and t.lanes[0].arena.render_mode == "rgb_array"
    assert np.array_equal(t.lanes[0].arena.obs, Arena("pendulum", seed=7, render_mode=None).obs)
    assert not np.array_equal(t.lanes[0].arena.obs, Arena("pendulum", seed=0, render_mode=None).obs)
    t.close()


def test_a_turn_before_any_hand_drives_from_the_centre_as_lost():
    from gesture_gym.game.match import Turn

    cfg = MatchConfig("pendulum", "versus", rounds=1, round_seconds=0.01)  # shorter than a step
    t = Turn(Match(cfg).plan, cfg, lambda o: np.array([1.0], np.float32), render_mode=None)
    assert t.total_steps == 1
    d = t.decisions["p1"]
    assert (d.value, d.state, d.hand) == (0.0, "lost", False) and list(d.action) == [0.0]
    t.advance(1.0)
    human = t.lanes[0].records
    assert t.done and len(human) == 1
    assert (human[0].state, human[0].hand, human[0].action) == ("lost", False, [0.0])
    t.close()


def test_a_frame_on_a_steps_own_time_takes_that_step_at_once():
    from gesture_gym.game.match import Turn

    def push(v: float):
        from gesture_gym.game.controllers import Decision

        return Decision(np.array([v], np.float32), v / 2, "tracking", True)

    cfg = MatchConfig("pendulum", "solo", rounds=1, round_seconds=0.15)  # steps at 0, 0.05, 0.1
    t = Turn(Match(cfg).plan, cfg, None, render_mode=None)
    t.observe(0.05, "p1", push(1.0))  # steps 0 and 0.05 are due: both taken now, 0.05 with this frame
    assert t.clock.k == 2 and [r.action for r in t.lanes[0].records] == [[0.0], [1.0]]
    t.observe(0.1, "p1", push(-1.0))  # the last step: the turn ends on this frame
    assert t.done and [r.action for r in t.lanes[0].records] == [[0.0], [1.0], [-1.0]]
    t.close()


def test_a_turns_result_as_results_json_keeps_it():
    res = result(2, {"p1": -4.0})
    assert res.as_dict() == {"round": 2, "turn": 1, "seed": 100,
                             "scores": {"p1": scored({"p1": -4.0})["p1"].as_dict()}}


# --- each step as results.json keeps it -----------------------------------------------------------

def test_each_step_is_recorded_from_the_turns_start_with_its_reward_state_and_episode():
    from gesture_gym.game.arena import Arena
    from gesture_gym.game.controllers import Decision
    from gesture_gym.game.match import Turn

    cfg = MatchConfig("cartpole", "solo", rounds=1, round_seconds=3.0)
    t = Turn(Match(cfg).plan, cfg, None, t0=3.0, render_mode=None)
    t.use("p1", Decision(np.array([1.0], np.float32), 1.0, "holding", False))
    t.advance(3.0 + 3.0)
    lane, ref = t.lanes[0], Arena("cartpole", seed=0, render_mode=None)
    episodes = []
    for k, rec in enumerate(lane.records):
        assert lane.observations[k] == [float(v) for v in ref.obs]
        episodes.append(len(ref.episodes) - 1)
        ref.step(np.array([1.0], np.float32))
        assert rec.t == round(k * 0.02, 6)
    assert [r.episode for r in lane.records] == episodes and episodes[-1] >= 2  # a full push falls
    assert {(r.state, r.hand) for r in lane.records} == {("holding", False)}
    assert lane.score.falls == sum(e.terminated for e in ref.episodes) >= 2
    assert lane.driver_actions == [] and list(lane.applied) == [1.0]
    t.close()


def test_times_and_rewards_are_kept_to_six_decimals():
    from gesture_gym.game.arena import Arena
    from gesture_gym.game.match import Turn

    cfg = MatchConfig("mountaincar", "solo", rounds=1, round_seconds=0.2)  # dt = 1/30 s
    t = Turn(Match(cfg).plan, cfg, None, render_mode=None)
    t.advance(0.2)
    recs = t.lanes[0].records
    assert [r.t for r in recs] == [round(k / 30, 6) for k in range(len(recs))] and recs[1].t == 0.033333
    cfg = MatchConfig("pendulum", "solo", rounds=1, round_seconds=0.2)
    t = Turn(Match(cfg).plan, cfg, None, render_mode=None)
    t.advance(0.2)
    ref = Arena("pendulum", seed=0, render_mode=None)
    rewards = [round(ref.step(np.zeros(1, np.float32))[0], 6) for _ in range(4)]
    assert [r.reward for r in t.lanes[0].records] == rewards and rewards[0] != round(rewards[0], 5)


def test_a_versus_turn_records_the_humans_state_and_the_agents_lane_as_agent():
    from gesture_gym.game.controllers import Decision
    from gesture_gym.game.match import Turn

    cfg = MatchConfig("pendulum", "versus", rounds=1, round_seconds=0.1)
    t = Turn(Match(cfg).plan, cfg, lambda o: np.array([0.5], np.float32), render_mode=None)
    t.use("p1", Decision(np.array([-1.0], np.float32), -0.5, "tracking", True))
    t.advance(0.1)
    human, agent = t.lanes
    assert [(r.state, r.hand, r.action) for r in human.records] == [("tracking", True, [-1.0])] * 2
    assert [(r.state, r.hand, r.action) for r in agent.records] == [(AGENT, False, [0.5])] * 2
    cfg = MatchConfig("pendulum", "disturb", rounds=1, round_seconds=0.1)
    t = Turn(Match(cfg).plan, cfg, lambda o: np.array([0.5], np.float32), render_mode=None)
    t.use("p1", Decision(np.array([-1.0], np.float32), -0.5, "tracking", True))
    t.advance(0.1)
    lane = t.lanes[0]
    assert lane.driver_actions == [{AGENT: [0.5], "p1": [-1.0]}] * 2 and list(lane.applied) == [-0.5]
    assert [(r.state, r.action) for r in lane.records] == [("tracking", [-0.5])] * 2


def test_assist_blends_each_component_of_a_many_valued_action():
    import gymnasium as gym

    from gesture_gym.game.match import Limits, _combine

    box = Limits(gym.spaces.Box(-1.0, 1.0, (2,), np.float32))
    human, agent = np.array([1.0, -1.0], np.float32), np.array([0.0, 0.5], np.float32)
    blended = _combine("blend", [("p1", human), (AGENT, agent)], 0.25, box)
    assert blended == pytest.approx([0.25, -0.25 + 0.375]) and blended.dtype == np.float32
    two = _combine("blend", [("p1", human), ("p2", -human), (AGENT, agent)], 0.5, box)
    assert two == pytest.approx([0.0, 0.25])
    added = _combine("add", [(AGENT, agent), ("p1", human)], 0.5, box)
    assert added == pytest.approx([1.0, -0.5]) and added.dtype == np.float32


def test_the_settings_a_match_refuses():
    for kwargs, message in (({"players": 3}, "1 or 2 players can play, not 3"),
                            ({"mode": "versus", "players": 0}, "1 or 2 players can play, not 0"),
                            ({"mode": "league", "agents": 7},
                             "^a league in the window has 1 to 6 agents, not 7: rank more with "
                             "`gesture-gym league DIR`$"),
                            ({"mode": "league", "players": 3},
                             "^1 or 2 players can play, not 3: use --players 1 or 2$"),
                            ({"mode": "league", "agents": 0}, "a league in the window has 1 to 6 agents"),
                            ({"round_seconds": 0.0}, "a round must last more than 0 s, not 0.0"),
                            ({"slowmo": 0.04}, "slow motion must be between 0.05 and 1"),
                            ({"mode": "party"}, "unknown mode 'party': choose one of solo, watch, turns")):
        with pytest.raises(UserError, match=message):
            MatchConfig(**kwargs)
    assert MatchConfig(slowmo=0.05).slowmo == 0.05 and MatchConfig(slowmo=1.0).slowmo == 1.0
    assert MatchConfig(assist_share=-2.0).assist_share == 0.0
    league = Match(MatchConfig("pendulum", "league", players=0, agents=3))
    assert league.plan.players == ("agent:1", "agent:2", "agent:3")
    two = Match(MatchConfig("pendulum", "league", players=1, agents=2))
    assert two.plan.players == ("p1", "agent:1", "agent:2")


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


def test_results_json_keeps_six_decimals_of_every_figure():
    s = Score.for_env("hvac", 1.0 / 30.0)
    for _ in range(2):
        s.add(np.zeros(7), -0.1234567891, False, FINE_INFO)
    assert s.as_dict() == {"return": -0.246914, "steps": 2, "falls": 0, "upright_s": 0.066667,
                           "knockdowns": 0, "discomfort_kh": 0.246914, "energy_kwh": 1.975309,
                           "cost": 0.024691}
    assert all(type(v) is float for k, v in s.as_dict().items() if k not in ("steps", "falls", "knockdowns"))


def test_a_one_step_round_is_scored_at_the_episodes_rate():
    assert pendulum_score(-1.0, 1) == pytest.approx(100.0 * (-200.0 + 1210.0) / (1210.0 - 150.0))


def test_rounds_with_no_winner_leave_the_match_to_the_totals():
    # three players; each round a tie at the top, so no one wins a round: the margin decides
    m = match("versus", 2, {"p1": -10.0, "p2": -10.0, AGENT: -20.0}, {"p1": -10.0, "p2": -20.0, AGENT: -10.0})
    assert [m.round_winner(r) for r in (1, 2)] == [None, None]
    out = m.outcome()
    assert (out.decided, out.winner, out.rounds_won) == ("margin", "p1", {})


def test_rounds_come_before_points_even_for_a_player_who_won_none():
    # p1 and p2 win a round each by a mile; the agent, never first, has the best total: a draw of rounds
    m = match("versus", 2, {"p1": -10.0, "p2": -100.0, AGENT: -11.0}, {"p1": -100.0, "p2": -10.0, AGENT: -11.0})
    out = m.outcome()
    assert out.rounds_won == {"p1": 1, "p2": 1} and (out.decided, out.winner) == ("draw", None)


def test_a_round_each_and_equal_totals_is_a_draw():
    m = match("versus", 2, {"p1": -10.0, AGENT: -20.0}, {"p1": -20.0, AGENT: -10.0})
    out = m.outcome()
    assert out.rounds_won == {"p1": 1, AGENT: 1} and (out.decided, out.winner) == ("draw", None)


def test_a_league_races_one_to_six_agents_and_a_two_way_env_has_no_agent():
    from gesture_gym.game.match import Turn
    from gesture_gym.game.modes import plan_turns

    assert plan_turns("league", 1)[0].players == ("p1", "agent:1")
    assert len(plan_turns("league", 1, players=0, agents=1)[0].lanes) == 1
    assert len(plan_turns("league", 1, players=1, agents=6)[0].lanes) == 7
    cfg = MatchConfig("cartpole-discrete", "versus", rounds=1)
    with pytest.raises(UserError, match=r"^cartpole-discrete has no agent \(a two-way env\): use --mode solo, "
                                        r"or --env cartpole$"):
        Turn(Match(cfg).plan, cfg, lambda o: 0, render_mode=None)
    solo = MatchConfig("cartpole-discrete", "solo", rounds=1)
    Turn(Match(solo).plan, solo, None, render_mode=None).close()  # alone, a two-way env plays
