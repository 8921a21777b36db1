"""Sample and hold (step k uses the newest hand frame at or before k * dt) and same starts for
human and agent, each from more than one side: the clock alone, a turn fed uneven frames, and the
turns of a whole match."""

from __future__ import annotations

import numpy as np
import pytest

from gesture_gym.game.arena import Arena
from gesture_gym.game.classic import pendulum_controller
from gesture_gym.game.clock import StepClock
from gesture_gym.game.controllers import Decision
from gesture_gym.game.match import Match, MatchConfig, Turn
from gesture_gym.game.modes import plan_turns
from gesture_gym.game.plans import AGENT, ROUND_SEED_STRIDE


def hold(value: float) -> Decision:
    return Decision(np.array([2.0 * value], np.float32), value, "tracking", True)


def reference_actions(frame_times, values, step_times) -> list[float]:
    """For each step time, the value of the newest frame at or before it (0 before any frame)."""
    out = []
    for t in step_times:
        seen = [v for ft, v in zip(frame_times, values, strict=True) if ft <= t + 1e-9]
        out.append(seen[-1] if seen else 0.0)
    return out


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_a_turn_fed_uneven_frames_uses_the_newest_frame_at_or_before_each_step(seed):
    rng = np.random.default_rng(seed)
    # a camera's frames: uneven gaps (some longer than a step, some shorter), one exactly on a step
    gaps = rng.uniform(0.004, 0.13, 40)
    times = np.concatenate([[0.031], 0.031 + np.cumsum(gaps)])
    times[5] = round(times[5] / 0.05) * 0.05  # a frame at a step's own time is used by that step
    values = rng.uniform(-1, 1, len(times)).round(3)
    cfg = MatchConfig("pendulum", "solo", rounds=1, round_seconds=2.0)
    turn = Turn(plan_turns("solo", 1)[0], cfg, None, render_mode=None)
    for t, v in zip(times, values, strict=True):
        turn.observe(float(t), "p1", hold(float(v)))
    turn.advance(10.0)
    records = turn.lanes[0].records
    steps = [r.t for r in records]
    assert steps == pytest.approx([k * 0.05 for k in range(40)])
    got = [r.action[0] / 2.0 for r in records]
    assert got == pytest.approx(reference_actions(times, values, steps), abs=1e-6)
    turn.close()


def test_a_frame_after_a_step_is_not_used_by_it_even_by_a_hair():
    cfg = MatchConfig("cartpole", "solo", rounds=1, round_seconds=1.0)
    turn = Turn(plan_turns("solo", 1)[0], cfg, None, render_mode=None)
    turn.observe(0.0, "p1", Decision(np.array([0.2], np.float32), 0.2, "tracking", True))
    turn.observe(0.04 + 1e-6, "p1", Decision(np.array([-0.7], np.float32), -0.7, "tracking", True))
    turn.observe(0.08, "p1", Decision(np.array([0.9], np.float32), 0.9, "tracking", True))
    turn.advance(0.1)
    assert [r.action[0] for r in turn.lanes[0].records] == pytest.approx([0.2, 0.2, 0.2, -0.7, 0.9, 0.9])
    turn.close()


def test_the_clock_takes_each_step_once_however_the_frames_fall():
    rng = np.random.default_rng(4)
    c = StepClock(0.02, t0=10.0)
    t, taken = 10.0, []
    while t < 12.0:
        n = c.due(t)
        taken += [c.step_time(c.k + j) for j in range(n)]
        c.advance(n)
        assert c.step_time() > t  # nothing due is left behind
        t += float(rng.choice([0.0, 0.001, 0.02, 0.033, 0.07]))
    assert taken == pytest.approx([10.0 + 0.02 * k for k in range(len(taken))])
    assert len(taken) == c.k and taken[-1] <= 12.0 + 1e-9
    assert c.due(c.step_time() - 1e-6) == 0 and c.due(c.step_time()) == 1


def _round_starts(mode: str, rounds: int, seed: int) -> list[tuple[int, str, np.ndarray]]:
    """(round, player, first observation) of every lane of every turn of a real match."""
    m = Match(MatchConfig("pendulum", mode, rounds=rounds, seed=seed, round_seconds=0.5))
    out = []
    while not m.finished:
        turn = m.start(pendulum_controller(), render_mode=None)
        out += [(turn.plan.round, lane.plan.owner, lane.arena.obs.copy()) for lane in turn.lanes]
        turn.advance(1.0)
        m.finish(turn)
        turn.close()
    return out


@pytest.mark.parametrize("seed", [0, 11])
def test_in_turns_human_and_agent_start_each_round_from_the_same_state(seed):
    starts = _round_starts("turns", rounds=3, seed=seed)
    assert [(r, p) for r, p, _ in starts] == [(r, p) for r in (1, 2, 3) for p in ("p1", AGENT)]
    for r in (1, 2, 3):
        human, agent = (obs for rr, _, obs in starts if rr == r)
        np.testing.assert_array_equal(human, agent)
        # the state reset(seed=seed + 100 (r - 1)) gives: the README's rule, not just any shared start
        np.testing.assert_array_equal(human, Arena("pendulum", seed=seed + ROUND_SEED_STRIDE * (r - 1),
                                                   render_mode=None).obs)
    firsts = [obs for _, p, obs in starts if p == "p1"]
    assert not np.array_equal(firsts[0], firsts[1]) and not np.array_equal(firsts[1], firsts[2])


def test_the_agents_turn_starts_where_the_humans_did_even_after_the_human_moved_the_env():
    m = Match(MatchConfig("pendulum", "turns", rounds=1, seed=5, round_seconds=1.0))
    human_turn = m.start(pendulum_controller(), render_mode=None)
    start = human_turn.lanes[0].arena.obs.copy()
    human_turn.use("p1", hold(1.0))  # full torque for the whole turn: the pendulum moves
    human_turn.advance(2.0)
    assert not np.allclose(human_turn.lanes[0].arena.obs, start)
    m.finish(human_turn)
    human_turn.close()
    agent_turn = m.start(pendulum_controller(), render_mode=None)
    assert agent_turn.plan.players == (AGENT,)
    np.testing.assert_array_equal(agent_turn.lanes[0].arena.obs, start)
    agent_turn.close()


def test_every_mode_gives_all_its_lanes_the_rounds_seed():
    for mode in ("versus", "turns", "solo", "watch", "disturb", "assist"):
        plans = plan_turns(mode, rounds=2, seed=3, players=2 if mode in ("versus", "turns") else 1)
        assert sorted({p.seed for p in plans if p.round == 1}) == [3], mode
        assert sorted({p.seed for p in plans if p.round == 2}) == [3 + ROUND_SEED_STRIDE], mode
    assert ROUND_SEED_STRIDE == 100  # README: round r starts from reset(seed=seed + 100 (r - 1))


@pytest.mark.parametrize(("deg", "up"), [(0.0, True), (19.5, True), (-19.5, True), (20.5, False),
                                         (-20.5, False), (90.0, False), (180.0, False)])
def test_the_pendulum_counts_as_upright_within_20_degrees_of_the_top(deg, up):
    from gesture_gym.game.scoring import Score

    theta = np.radians(deg)
    s = Score("pendulum", 0.05)
    for _ in range(10):
        s.add(np.array([np.cos(theta), np.sin(theta), 0.0]), -1.0, False)
    assert s.upright_s == pytest.approx(0.5 if up else 0.0)
