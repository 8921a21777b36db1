"""Match rules on real envs, without a window: turn plans, lockstep stepping, disturb, assist,
shared limits, scores and who won."""

from __future__ import annotations

import math

import numpy as np
import pytest

from gesture_gym.errors import UserError
from gesture_gym.game.arena import Arena
from gesture_gym.game.classic import cartpole_controller, pendulum_controller
from gesture_gym.game.controllers import Decision
from gesture_gym.game.families.pendulum import PENDULUM_BEST, PENDULUM_NOTHING, pendulum_score
from gesture_gym.game.match import Match, MatchConfig, Turn
from gesture_gym.game.modes import plan_turns
from gesture_gym.game.opponents import classic_opponent, load_opponent
from gesture_gym.game.plans import AGENT, ROUND_SEED_STRIDE
from gesture_gym.game.scoring import Score
from gesture_gym.ui.text import outcome_headline, outcome_lines


def push(value: float, scale: float = 2.0) -> Decision:
    """A human decision holding `value` of the action range (Pendulum: +/-2 N·m)."""
    return Decision(np.array([value * scale], np.float32), value, "tracking", True)


def play(turn: Turn, seconds: float, decision: Decision | None = None, t0: float = 0.0) -> None:
    for p in turn.plan.humans:
        if decision is not None:
            turn.use(p, decision)
    turn.advance(t0 + seconds)


class Recorder:
    """An agent that remembers what it saw and did."""

    def __init__(self, act) -> None:
        self.act, self.seen = act, []

    def __call__(self, obs):
        a = self.act(obs)
        self.seen.append((np.array(obs), np.array(a)))
        return a


def test_turns_alternate_human_and_agent_from_the_same_seed():
    plans = plan_turns("turns", rounds=3, seed=7)
    assert [p.players for p in plans] == [("p1",), (AGENT,)] * 3
    assert [p.seed for p in plans] == [7, 7, 7 + ROUND_SEED_STRIDE, 7 + ROUND_SEED_STRIDE,
                                       7 + 2 * ROUND_SEED_STRIDE, 7 + 2 * ROUND_SEED_STRIDE]
    assert [(p.round, p.turn) for p in plans] == [(1, 1), (1, 2), (2, 1), (2, 2), (3, 1), (3, 2)]
    two = plan_turns("turns", rounds=1, players=2)
    assert [p.players for p in two] == [("p1",), ("p2",), (AGENT,)]


def test_every_mode_plans_its_lanes():
    lanes = {m: [(lp.drivers, lp.combine) for lp in plan_turns(m, 1)[0].lanes]
             for m in ("solo", "watch", "versus", "disturb", "assist")}
    assert lanes == {
        "solo": [(("p1",), "single")], "watch": [((AGENT,), "single")],
        "versus": [(("p1",), "single"), ((AGENT,), "single")],
        "disturb": [((AGENT, "p1"), "add")], "assist": [(("p1", AGENT), "blend")],
    }
    assert len(plan_turns("versus", 1, players=2)[0].lanes) == 3
    with pytest.raises(UserError, match="unknown mode"):
        plan_turns("tag", 1)
    with pytest.raises(UserError, match="at least one round"):
        plan_turns("solo", 0)


def test_versus_lanes_start_from_the_same_state_and_step_in_lockstep():
    cfg = MatchConfig("pendulum", "versus", rounds=1, seed=3, round_seconds=2.0)
    turn = Turn(plan_turns("versus", 1, 3)[0], cfg, pendulum_controller(), render_mode=None)
    human, agent = turn.lanes
    np.testing.assert_array_equal(human.arena.obs, agent.arena.obs)
    np.testing.assert_array_equal(human.arena.obs, Arena("pendulum", seed=3, render_mode=None).obs)
    turn.use("p1", push(0.0))
    assert turn.advance(0.999) == 20  # steps at 0, 0.05, ..., 0.95
    assert len(human.records) == len(agent.records) == 20
    assert turn.advance(5.0) == 20  # the round is 2 s: 40 steps and no more
    assert turn.done and turn.time_left == 0
    assert [r.t for r in human.records] == [r.t for r in agent.records]
    turn.close()


def test_sample_and_hold_uses_the_decision_at_or_before_each_step():
    cfg = MatchConfig("pendulum", "solo", rounds=1, round_seconds=1.0)
    turn = Turn(plan_turns("solo", 1)[0], cfg, None, render_mode=None)
    turn.observe(0.0, "p1", push(0.5))
    turn.observe(0.12, "p1", push(-0.25))  # steps at 0.05 and 0.10 keep +0.5; 0.15 on take -0.25
    turn.advance(0.2)
    assert [r.action[0] for r in turn.lanes[0].records] == [1.0, 1.0, 1.0, -0.5, -0.5]
    turn.close()


def test_disturb_adds_the_humans_torque_to_the_agents():
    cfg = MatchConfig("pendulum", "disturb", rounds=1, round_seconds=3.0)
    agent = Recorder(pendulum_controller())
    turn = Turn(plan_turns("disturb", 1)[0], cfg, agent, render_mode=None)
    turn.use("p1", push(0.4))  # +0.8 N·m
    turn.advance(3.0)
    lane = turn.lanes[0]
    applied = np.array([r.action[0] for r in lane.records])
    own = np.array([float(a[0]) for _, a in agent.seen])
    np.testing.assert_allclose(applied, np.clip(own + 0.8, -2, 2), atol=1e-6)
    assert [d["p1"] for d in lane.driver_actions] == [[0.8]] * len(applied)
    assert np.any(np.abs(own + 0.8) > 2)  # the sum is clipped to the one action range
    turn.close()


def test_assist_blends_the_human_and_the_agent_by_the_share():
    cfg = MatchConfig("pendulum", "assist", rounds=1, round_seconds=2.0, assist_share=0.25)
    agent = Recorder(pendulum_controller())
    turn = Turn(plan_turns("assist", 1)[0], cfg, agent, render_mode=None)
    turn.use("p1", push(-1.0))  # -2 N·m
    turn.advance(1.0)
    turn.assist_share = 0.75  # a runtime knob of the turn: Up / Down change it while playing
    turn.advance(2.0)
    applied = np.array([r.action[0] for r in turn.lanes[0].records])
    own = np.array([float(a[0]) for _, a in agent.seen])
    share = np.where(np.arange(len(applied)) < 21, 0.25, 0.75)
    np.testing.assert_allclose(applied, share * -2.0 + (1 - share) * own, atol=1e-5)
    turn.close()


def test_human_and_agent_share_one_rate_limit():
    cfg = MatchConfig("pendulum", "versus", rounds=1, round_seconds=2.0, max_rate=1.0)
    bang = lambda obs: np.array([2.0], np.float32) * np.sign(obs[1] + 1e-9)  # noqa: E731
    turn = Turn(plan_turns("versus", 1)[0], cfg, bang, render_mode=None)
    turn.use("p1", push(1.0))
    turn.advance(2.0)
    step = 1.0 * 0.05 * 2.0  # 1 range-half a second: 0.1 N·m a 0.05 s step
    for lane in turn.lanes:
        a = np.array([r.action[0] for r in lane.records])
        assert np.max(np.abs(np.diff(a))) <= step + 1e-6
        assert np.all(np.abs(a) <= 2.0)
    human = [r.action[0] for r in turn.lanes[0].records]
    assert human[:3] == pytest.approx([0.1, 0.2, 0.3], abs=1e-6)  # from 0 towards +2
    turn.close()


def test_pendulum_score_is_zero_for_nothing_and_100_near_the_best():
    assert pendulum_score(PENDULUM_NOTHING, 200) == pytest.approx(0.0)
    assert pendulum_score(PENDULUM_BEST, 200) == pytest.approx(100.0)
    assert pendulum_score(PENDULUM_BEST / 2, 100) == pytest.approx(100.0)  # half a round, same rate
    # measured: zero torque over 20 seeded episodes scores near 0, the classic controller near 100
    nothing, good = [], []
    for seed in range(20):
        for act, out in ((lambda o: np.zeros(1, np.float32), nothing), (pendulum_controller(), good)):
            arena, s = Arena("pendulum", seed=seed, render_mode=None), Score("pendulum", 0.05)
            for _ in range(200):
                obs = arena.obs
                r, _ = arena.step(act(obs))
                s.add(obs, r, False)
            out.append(s.normalised)
    assert abs(np.mean(nothing)) < 25 and np.mean(good) > 85


def test_cartpole_scores_the_longest_balance_and_counts_falls():
    s = Score("cartpole", 0.02)
    obs = np.zeros(4)
    for k in range(30):
        s.add(obs, 1.0, terminated=k in (9, 24))
    assert s.falls == 2
    assert s.best_streak == 15 and s.upright_s == pytest.approx(0.3)
    assert s.points == pytest.approx(0.3)
    assert s.ret == 30  # the return alone cannot tell a fall


def test_pendulum_upright_time_and_knockdowns():
    s = Score("pendulum", 0.05)
    up, down = np.array([1.0, 0.0, 0.0]), np.array([-1.0, 0.0, 0.0])
    for obs in [up] * 4 + [down] * 2 + [up] * 3 + [down]:
        s.add(obs, -1.0, False)
    assert s.upright_s == pytest.approx(7 * 0.05)
    assert s.knockdowns == 2


def _turns_match(human_value: float, rounds: int = 2) -> Match:
    cfg = MatchConfig("pendulum", "turns", rounds=rounds, round_seconds=3.0)
    m = Match(cfg)
    while not m.finished:
        t = m.start(pendulum_controller(), render_mode=None)
        play(t, 3.0, push(human_value))
        m.finish(t)
        t.close()
    return m


def test_the_agent_beats_a_human_who_does_nothing_and_the_results_say_by_how_much():
    m = _turns_match(0.0)
    assert m.round_winner(1) == AGENT and m.round_winner(2) == AGENT
    out = m.outcome()
    assert out.winner == AGENT and out.rounds_won == {AGENT: 2}
    assert outcome_headline(out, m.names).startswith("Agent wins 2-0 in rounds")
    assert "points" in outcome_lines(out, m.names)[0]
    assert [r.plan.seed for r in m.results] == [0, 0, 100, 100]


def test_one_round_headline_gives_the_margin_in_points():
    m = _turns_match(0.0, rounds=1)
    s_h, s_a = m.round_results(1)["p1"], m.round_results(1)[AGENT]
    gap = round(abs(s_a.normalised - s_h.normalised))
    said = outcome_headline(m.outcome(), m.names)
    assert said == f"Agent wins by {gap} points ({s_a.ret:.0f} vs {s_h.ret:.0f})"


def test_disturb_outcome_says_whether_the_agent_held():
    cfg = MatchConfig("pendulum", "disturb", rounds=1, round_seconds=6.0, seed=1)
    m = Match(cfg)
    t = m.start(pendulum_controller(), render_mode=None)
    play(t, 6.0, push(0.0))
    m.finish(t)
    assert m.outcome().winner == AGENT
    assert outcome_headline(m.outcome(), m.names).startswith("Agent wins: upright")
    m2 = Match(cfg)
    t = m2.start(pendulum_controller(), render_mode=None)
    play(t, 6.0, push(-1.0))  # a full opposing torque cancels the agent's
    m2.finish(t)
    assert m2.outcome().winner == "humans"


def test_classic_opponents_balance_and_swing_up():
    from gesture_gym.envs import make

    assert load_opponent("pendulum").name == "DDPG agent"  # the shipped policy; test_shipped.py: the fallback
    for name in ("cartpole", "cartpole-gentle"):
        env, act = make(name), classic_opponent(name).act
        for seed in range(5):
            obs, _ = env.reset(seed=seed)
            for _ in range(500):
                obs, _, term, _, _ = env.step(act(obs))
                assert not term
        env.close()
    assert cartpole_controller()(np.zeros(4)).shape == (1,)
    with pytest.raises(UserError, match="no agent can play"):
        load_opponent("cartpole-discrete")


def test_config_checks_its_settings():
    with pytest.raises(UserError, match="slow motion"):
        MatchConfig(slowmo=2.0)
    with pytest.raises(UserError, match="unknown env"):
        MatchConfig(env="tetris")
    assert MatchConfig(env="cartpole").seconds == 15.0 and MatchConfig().seconds == 10.0
    assert math.isclose(MatchConfig(assist_share=3).assist_share, 1.0)


def test_gauge_value_of_discrete_choices_spreads_them_over_the_range():
    import gymnasium as gym

    from gesture_gym.game.match import Limits

    two, three = Limits(gym.spaces.Discrete(2)), Limits(gym.spaces.Discrete(3))
    assert [two.value(a) for a in (0, 1)] == [-1.0, 1.0]
    assert [three.value(a) for a in (0, 1, 2)] == [-1.0, 0.0, 1.0]
