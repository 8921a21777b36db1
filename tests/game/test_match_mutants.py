"""Tests of gesture_gym/game/match.py (a test's marker says its campaign: mutant, hardening, property)."""

from __future__ import annotations

import numpy as np
import pytest

from gesture_gym.errors import UserError
from gesture_gym.game.match import Match, MatchConfig, TurnResult
from gesture_gym.game.plans import AGENT
from tests.game.rounds import result, scored

# Mutants: Tests written for the mutation bench's survivors in
# gesture_gym/game (match, scoring, outcome, plans): what results.json and the lesson report read from a
# score, the totals over rounds, who won and how.


@pytest.mark.mutant
def test_a_turns_round_is_undecided_until_every_turn_is_played():
    m = Match(MatchConfig("pendulum", "turns", rounds=1, players=2))
    m.results.append(TurnResult(m.plans[0], scored({"p1": -5.0})))
    m.results.append(TurnResult(m.plans[1], scored({"p2": -7.0})))
    assert m.round_winner(1) is None  # two scores, but the agent has not played
    m.results.append(TurnResult(m.plans[2], scored({AGENT: -9.0})))
    assert m.round_winner(1) == "p1" and m.round_results(1).keys() == {"p1", "p2", AGENT}
    assert m.round_winner(2) is None  # no such round


@pytest.mark.mutant
def test_players_are_named_for_the_screen_and_a_given_name_wins():
    m = Match(MatchConfig("pendulum", "versus"), names={"p1": "Ada"})
    assert m.names == {"p1": "Ada", "p2": "Player 2", AGENT: "Agent", "team": "Team"}
    assert Match(MatchConfig()).names["p1"] == "Player 1"


@pytest.mark.mutant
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


@pytest.mark.mutant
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


@pytest.mark.mutant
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


@pytest.mark.mutant
def test_a_replays_solo_turn_starts_from_its_seed_and_runs_as_long_as_the_clip():
    from gesture_gym.game.arena import Arena
    from gesture_gym.game.match import solo_turn

    t = solo_turn("pendulum", seed=7)
    assert (t.plan.round, t.plan.seed, t.plan.players, t.config.mode) == (1, 7, ("p1",), "solo")
    assert t.total_steps > 10**9 and t.lanes[0].arena.render_mode == "rgb_array"
    assert np.array_equal(t.lanes[0].arena.obs, Arena("pendulum", seed=7, render_mode=None).obs)
    assert not np.array_equal(t.lanes[0].arena.obs, Arena("pendulum", seed=0, render_mode=None).obs)
    t.close()


@pytest.mark.mutant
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


@pytest.mark.mutant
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


@pytest.mark.mutant
def test_a_turns_result_as_results_json_keeps_it():
    res = result(2, {"p1": -4.0})
    assert res.as_dict() == {"round": 2, "turn": 1, "seed": 100,
                             "scores": {"p1": scored({"p1": -4.0})["p1"].as_dict()}}


@pytest.mark.mutant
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


@pytest.mark.mutant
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


@pytest.mark.mutant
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


@pytest.mark.mutant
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


@pytest.mark.mutant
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


@pytest.mark.mutant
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
