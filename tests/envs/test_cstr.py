"""The CSTR env: its steady states, runaway, integration, seeding, rendering, and the PI baseline."""

from __future__ import annotations

import itertools
import math
import re
import warnings

import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

from gesture_gym import envs
from gesture_gym.agents.baselines.cstr_pi import PIController, episode_return
from gesture_gym.envs.cstr import (
    CSTREnv,
    derivatives,
    setpoint_schedule,
    steady_state,
    tc_to_action,
    tracking_reward,
)
from tests.envs.kit import _draws_in_human_mode


def newton(guess: tuple[float, float], tc: float = 300.0) -> np.ndarray:
    """A root of the model's derivatives at coolant tc, by Newton with a central-difference Jacobian."""
    x = np.array(guess, dtype=np.float64)
    for _ in range(30):
        x = x - np.linalg.solve(jacobian(x, tc), np.array(derivatives(*x, tc)))
    return x


def jacobian(x: np.ndarray, tc: float = 300.0, h: float = 1e-6) -> np.ndarray:
    cols = [
        (np.array(derivatives(*(x + h * e), tc)) - np.array(derivatives(*(x - h * e), tc))) / (2 * h)
        for e in np.eye(2)
    ]
    return np.column_stack(cols)


def held(env: CSTREnv, action: float, steps: int) -> tuple[int, bool]:
    """Step env with a constant action; the steps taken and whether it terminated."""
    for k in range(steps):
        _, _, terminated, _, _ = env.step(np.array([action], dtype=np.float32))
        if terminated:
            return k + 1, True
    return steps, False


def test_settles_to_the_stable_steady_state_at_tc_300():
    env = CSTREnv()
    env.reset(options={"state": (0.80, 332.0), "setpoints": 325.0})
    held(env, tc_to_action(300.0), 1500)  # 15 min
    assert env.ca == pytest.approx(0.87725, abs=2e-5)
    assert env.t == pytest.approx(324.475, abs=1e-3)


def test_saddle_is_an_equilibrium_and_unstable():
    ca, t = newton((0.5, 350.0))
    assert (ca, t) == (pytest.approx(0.500, abs=1e-3), pytest.approx(350.0, abs=0.05))
    dca, dt = derivatives(ca, t, 300.0)
    assert abs(dca) < 1e-10 and abs(dt) < 1e-9
    eig = np.linalg.eigvals(jacobian(np.array([ca, t])))
    assert eig.real.max() > 2.0 > 0 > eig.real.min()  # a saddle: one mode grows at ~2.8 /min
    # Held exactly, it stays; nudged by 0.01 K it leaves: down to the stable state, up to runaway.
    env = CSTREnv(episode_steps=2000)
    env.reset(options={"state": (ca, t), "setpoints": 350.0})
    held(env, 0.0, 50)
    assert env.t == pytest.approx(t, abs=1e-4)
    env.reset(options={"state": (ca, t - 0.01), "setpoints": 350.0})
    held(env, 0.0, 1500)
    assert env.t == pytest.approx(324.475, abs=1e-2)
    env.reset(options={"state": (ca, t + 0.01), "setpoints": 350.0})
    _, ran_away = held(env, 0.0, 1500)
    assert ran_away and env.t >= 400.0


def test_third_steady_state_is_an_unstable_equilibrium():
    ca, t = newton((0.2, 370.0))
    assert (ca, t) == (pytest.approx(0.209, abs=1e-3), pytest.approx(369.7, abs=0.05))
    assert max(abs(v) for v in derivatives(ca, t, 300.0)) < 1e-9
    assert np.linalg.eigvals(jacobian(np.array([ca, t]))).real.min() > 0  # an unstable focus


def test_steady_state_helper_is_an_equilibrium_everywhere():
    for t in (310.0, 335.0, 350.0, 365.0, 390.0):
        ca, tc = steady_state(t)
        assert max(abs(v) for v in derivatives(ca, t, tc)) < 1e-9
    assert steady_state(324.475)[1] == pytest.approx(300.0, abs=0.01)


def test_full_heating_runs_away_and_terminates():
    env = CSTREnv()
    env.reset(seed=0)
    steps, ran_away = held(env, 1.0, 200)
    assert ran_away and steps < 100
    _, reward, terminated, truncated, info = env.step(np.ones(1, np.float32))
    assert terminated and not truncated and reward == 0.0 and info["T"] >= 400.0
    # The same start at the nominal coolant never runs away.
    env.reset(seed=0)
    assert held(env, 0.0, 800) == (800, False)


def test_reward_tracks_the_setpoint_and_vanishes_at_runaway():
    assert tracking_reward(350.0, 350.0) == 1.0
    assert tracking_reward(340.0, 350.0) == pytest.approx(math.exp(-1.0))
    assert tracking_reward(360.0, 350.0) == tracking_reward(340.0, 350.0)
    assert tracking_reward(390.0, 390.0) < 1.0
    assert tracking_reward(399.9, 399.9) < 0.02
    assert tracking_reward(400.0, 370.0) == 0.0


def test_passes_the_gymnasium_checker():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        check_env(envs.make("cstr").unwrapped)
        check_env(envs.make("cstr", render_mode="rgb_array").unwrapped)


def test_registered_and_listed():
    env = envs.make("cstr")
    assert env.spec.id == "GestureGym/CSTR-v0" and env.spec.max_episode_steps == 800
    assert envs.get_spec("cstr").default_mapping == "roll"
    assert envs.make("mountaincar").action_space.shape == (1,)
    # The time limit truncates at 800 steps (8 min) under the PI controller.
    obs, _ = env.reset(seed=4)
    pi, steps, truncated = PIController(), 0, False
    while not truncated:
        obs, _, terminated, truncated, _ = env.step(pi.act(obs))
        assert not terminated
        steps += 1
    assert steps == 800


def test_seeded_reset_and_schedule_are_reproducible():
    a, b = CSTREnv(), CSTREnv()
    oa, _ = a.reset(seed=7)
    ob, _ = b.reset(seed=7)
    np.testing.assert_array_equal(oa, ob)
    np.testing.assert_array_equal(a.setpoints, b.setpoints)
    rng = np.random.default_rng(0)
    for u in rng.uniform(-1, 1, 100):
        np.testing.assert_array_equal(a.step([u])[0], b.step([u])[0])
    b.reset(seed=8)
    assert not np.array_equal(a.setpoints, b.setpoints)


def test_setpoint_schedules_ramp_through_the_unstable_band():
    for seed in range(30):
        sp = setpoint_schedule(np.random.default_rng(seed), 800, 0.01)
        assert sp.shape == (800,)
        assert sp.min() >= 320.0 and sp.max() <= 370.0 and sp[0] <= 330.0
        assert np.abs(np.diff(sp)).max() <= 30.0 * 0.01 + 1e-9  # ramps of 30 K/min at most
        # Some plateau (20 steady steps) sits in the unstable band 345-365 K.
        flat = np.convolve(np.abs(np.diff(sp)) < 1e-12, np.ones(20), "valid") == 20
        band = (sp[:-1] >= 345.0) & (sp[:-1] <= 365.0)
        assert np.any(flat & band[: len(flat)])


def _trajectory(substeps: int, actions: np.ndarray, seed: int) -> np.ndarray:
    env = CSTREnv(substeps=substeps)
    env.reset(seed=seed)
    temps = []
    for u in actions:
        _, _, terminated, _, _ = env.step([u])
        if terminated:  # the last step stops at the first substep past 400 K: not comparable
            break
        temps.append(env.t)
    return np.array(temps)


def test_rk4_converges_when_the_substep_halves():
    # Normal play: a PI-like excursion into the unstable band, open loop from random actions.
    acts = np.random.default_rng(1).uniform(-1, 1, 800)
    coarse, fine, finest = (_trajectory(n, acts, 0) for n in (1, 2, 4))
    assert np.abs(fine - finest).max() < 1e-7
    assert np.abs(coarse - fine).max() > 8 * np.abs(fine - finest).max()  # about 2^4: 4th order
    # The steepest case: heating hard until the runaway.
    coarse, fine, finest = (_trajectory(n, np.full(400, 0.1), 0) for n in (1, 2, 4))
    assert len(coarse) == len(fine) == len(finest) and fine.max() > 390.0
    assert np.abs(fine - finest).max() < 1e-4


@pytest.mark.parametrize(("beyond", "edge", "tc"), [(5.0, 1.0, 350.0), (-5.0, -1.0, 250.0)])
def test_actions_are_clipped_to_the_coolant_range(beyond, edge, tc):
    a, b = CSTREnv(), CSTREnv()
    a.reset(seed=1)
    b.reset(seed=1)
    *_, ia = a.step(np.array([beyond], np.float32))
    *_, ib = b.step(np.array([edge], np.float32))
    assert ia["Tc"] == ib["Tc"] == tc and ia["T"] == ib["T"]  # full heating 350 K, full cooling 250 K


def test_render_draws_the_reactor():
    env = CSTREnv(render_mode="rgb_array")
    env.reset(seed=2)
    cold = env.render()
    assert cold.shape == (640, 640, 3) and cold.dtype == np.uint8
    assert len(np.unique(cold.reshape(-1, 3), axis=0)) > 50  # not blank
    held(env, 1.0, 20)  # heat towards runaway
    hot = env.render()
    liquid = (225, 125)  # (row, col) in the liquid, clear of stirrer and readouts
    assert int(hot[liquid][0]) - int(hot[liquid][2]) > int(cold[liquid][0]) - int(cold[liquid][2])
    assert not np.array_equal(cold[330:], hot[330:])  # the trends moved
    env.close()


def test_pi_controller_beats_holding_the_coolant_constant():
    seeds = range(5)
    pi = [episode_return(PIController().act, s) for s in seeds]
    const = [episode_return(lambda obs: np.zeros(1, np.float32), s) for s in seeds]
    assert not any(ran for _, ran in pi)
    pi_mean, const_mean = np.mean([r for r, _ in pi]), np.mean([r for r, _ in const])
    assert pi_mean > 700.0  # of 800: mean tracking error of a few kelvin
    assert pi_mean > 2.0 * const_mean


def test_the_arena_paces_it_at_render_fps():
    from gesture_gym.envs import step_period

    assert step_period(envs.make("cstr")) == pytest.approx(1.0 / 20.0)


# Mutants: Tests written for the mutation bench's survivors in
# gesture_gym/envs (the CSTR and the HVAC building model): a seed's round is the same round in every version,
# the coolant's action scale, the steady state with every gain, the renderer's life cycle.


def plateaus(sp: np.ndarray, hold: int = 20) -> list[float]:
    """The setpoint values held for `hold` steps or more, in order."""
    out: list[float] = []
    run = 1
    for k in range(1, len(sp)):
        run = run + 1 if sp[k] == sp[k - 1] else 1
        if run == hold and (not out or out[-1] != sp[k]):
            out.append(float(sp[k]))
    return out


@pytest.mark.mutant
def test_a_seeds_setpoints_are_the_same_in_every_version():
    # the scoreboard ranks scores by env and seed: a seed must stay the same round
    sp = setpoint_schedule(np.random.default_rng(0), 800, 0.01)
    assert [round(float(sp[k]), 6) for k in (0, 150, 300, 450, 799)] == [
        326.369617, 326.369617, 360.663512, 345.05477, 362.870214]
    obs, info = CSTREnv().reset(seed=0)
    assert (round(info["Ca"], 9), round(info["T"], 9)) == (0.885217701, 323.118720283)
    assert obs == pytest.approx([0.8852177, -0.5376256, -0.5918053])


@pytest.mark.mutant
def test_schedules_hold_plateaus_one_in_the_unstable_band():
    lengths = set()
    for seed in range(300):
        values = plateaus(setpoint_schedule(np.random.default_rng(seed), 800, 0.01))
        lengths.add(len(values))  # four, or three when the 8 minutes end before the fourth
        assert 320.0 <= values[0] <= 330.0, seed
        assert any(345.0 <= v <= 365.0 for v in values[1:]), seed
        assert all(10.0 - 1e-9 <= abs(b - a) <= 35.0 + 1e-9 for a, b in itertools.pairwise(values)), seed
    assert lengths == {3, 4}


@pytest.mark.mutant
def test_the_coolant_maps_onto_the_action_box_and_is_clipped_to_it():
    assert [tc_to_action(tc) for tc in (250.0, 275.0, 300.0, 312.5, 350.0)] == [-1.0, -0.5, 0.0, 0.25, 1.0]
    assert tc_to_action(100.0) == -1.0 and tc_to_action(500.0) == 1.0


@pytest.mark.mutant
def test_render_without_a_mode_warns_and_a_closed_env_draws_again():
    with warnings.catch_warnings(record=True) as seen:
        warnings.simplefilter("always")
        assert CSTREnv().render() is None
    said = 'WARN: render() without a render_mode: make the env with render_mode="rgb_array"'
    assert any(re.search(re.escape(said) + r"(\x1b\[0m)?$", str(w.message)) for w in seen)
    env = CSTREnv(render_mode="rgb_array", trend_steps=50)
    env.reset(seed=1)
    for _ in range(3):
        env.step(np.zeros(1, np.float32))
    snap = env.snapshot()
    assert snap.capacity == 50 and snap.history.shape == (4, 4) and snap.steps == 3
    first = env.render()
    env.close()
    again = env.render()  # closing frees the window; drawing again makes a new one
    assert again.shape == first.shape and np.array_equal(again, first)
    env.close()


@pytest.mark.mutant
def test_a_cstr_start_is_near_the_stable_steady_state():
    env = CSTREnv()
    starts = np.array([[i["Ca"], i["T"]] for i in (env.reset(seed=s)[1] for s in range(200))])
    assert starts[:, 0].min() >= 0.877 - 0.03 and starts[:, 0].max() <= 0.877 + 0.03
    assert starts[:, 1].min() >= 324.5 - 3.0 and starts[:, 1].max() <= 324.5 + 3.0
    assert np.ptp(starts[:, 0]) > 0.05 and np.ptp(starts[:, 1]) > 5.0  # spread over the whole range


@pytest.mark.mutant
def test_given_setpoints_one_value_or_one_per_step_and_the_last_one_holds():
    env = CSTREnv(episode_steps=5)
    _, info = env.reset(seed=0, options={"setpoints": 340.0})
    assert info["T_setpoint"] == 340.0 and list(env.setpoints) == [340.0] * 5
    env.reset(seed=0, options={"setpoints": [330.0, 335.0, 340.0]})
    seen = [env.step(np.zeros(1, np.float32))[4]["T_setpoint"] for _ in range(5)]
    assert seen == [335.0, 340.0, 340.0, 340.0, 340.0]  # after the schedule its last value holds
    env.reset(seed=0, options={"setpoints": 330.0})
    assert env.snapshot().steps == 0 and env.setpoint == 330.0  # a reset starts the count again


@pytest.mark.mutant
def test_each_step_reports_the_reactor_in_info_and_the_observation():
    env = CSTREnv()
    env.reset(seed=3, options={"state": (0.6, 340.0), "setpoints": 355.0})
    obs, _, _, _, info = env.step(np.array([-0.5], np.float32))
    assert set(info) == {"Ca", "T", "Tc", "T_setpoint"} and info["Tc"] == 275.0
    assert info["T_setpoint"] == 355.0
    assert obs == pytest.approx([info["Ca"], (info["T"] - 350.0) / 50.0, 0.1], rel=1e-6)
    hot, _ = env.reset(options={"state": (0.1, 460.0), "setpoints": 350.0})
    cold, _ = env.reset(options={"state": (0.9, 200.0), "setpoints": 350.0})
    assert hot[1] == 2.0 and cold[1] == -2.0  # clipped to the observation box


@pytest.mark.mutant
def test_a_runaway_step_stops_at_the_first_substep_past_400_k():
    from gesture_gym.envs.cstr import rk4_step

    env = CSTREnv()
    env.reset(options={"state": (0.5, 399.0), "setpoints": 350.0})
    ca0, t0 = env.ca, env.t
    _, reward, terminated, _, info = env.step(np.array([1.0], np.float32))
    first = rk4_step(ca0, t0, 350.0, env.step_minutes / env.substeps)
    assert first[1] >= 400.0 and terminated and reward == 0.0
    assert info["T"] == first[1]  # not integrated on past the runaway


@pytest.mark.mutant
def test_human_mode_draws_on_reset_and_on_every_step():
    _draws_in_human_mode(CSTREnv(render_mode="human"), (640, 640))


@pytest.mark.mutant
def test_the_reward_fades_quadratically_from_385_k_to_the_runaway():
    from gesture_gym.envs.cstr import tracking_reward

    on_target = [tracking_reward(t, t) for t in (385.0, 392.5, 397.0, 400.0)]
    assert on_target == pytest.approx([1.0, 0.75, 0.36, 0.0])
    assert tracking_reward(410.0, 400.0) == 0.0  # past the runaway: nothing, never below


@pytest.mark.mutant
def test_the_cstr_spaces_and_its_refusal_of_a_render_mode():
    import gymnasium as gym

    env = CSTREnv()
    assert env.action_space == gym.spaces.Box(-1.0, 1.0, (1,), np.float32)
    obs_space = env.observation_space
    assert obs_space.dtype == np.float32 and obs_space.shape == (3,)
    assert list(obs_space.low) == [0.0, -2.0, -1.0] and list(obs_space.high) == [1.0, 2.0, 1.0]
    with pytest.raises(ValueError, match=r"^render_mode must be one of \['human', 'rgb_array'\]$"):
        CSTREnv(render_mode="ascii")
