"""Tests written for the mutation bench's survivors in app/envs (the CSTR and the HVAC building model):
a seed's round is the same round in every version, the coolant's action scale, the steady state
with every gain, the renderer's life cycle."""

from __future__ import annotations

import itertools
import warnings

import numpy as np
import pytest

from app.envs import hvac_model as m
from app.envs.cstr import CSTREnv, setpoint_schedule, tc_to_action


def plateaus(sp: np.ndarray, hold: int = 20) -> list[float]:
    """The setpoint values held for `hold` steps or more, in order."""
    out: list[float] = []
    run = 1
    for k in range(1, len(sp)):
        run = run + 1 if sp[k] == sp[k - 1] else 1
        if run == hold and (not out or out[-1] != sp[k]):
            out.append(float(sp[k]))
    return out


def test_a_seeds_setpoints_are_the_same_in_every_version():
    # the scoreboard ranks scores by env and seed: a seed must stay the same round
    sp = setpoint_schedule(np.random.default_rng(0), 800, 0.01)
    assert [round(float(sp[k]), 6) for k in (0, 150, 300, 450, 799)] == [
        326.369617, 326.369617, 360.663512, 345.05477, 362.870214]
    obs, info = CSTREnv().reset(seed=0)
    assert (round(info["Ca"], 9), round(info["T"], 9)) == (0.885217701, 323.118720283)
    assert obs == pytest.approx([0.8852177, -0.5376256, -0.5918053])


def test_schedules_hold_plateaus_one_in_the_unstable_band():
    lengths = set()
    for seed in range(300):
        values = plateaus(setpoint_schedule(np.random.default_rng(seed), 800, 0.01))
        lengths.add(len(values))  # four, or three when the 8 minutes end before the fourth
        assert 320.0 <= values[0] <= 330.0, seed
        assert any(345.0 <= v <= 365.0 for v in values[1:]), seed
        assert all(10.0 - 1e-9 <= abs(b - a) <= 35.0 + 1e-9 for a, b in itertools.pairwise(values)), seed
    assert lengths == {3, 4}


def test_the_coolant_maps_onto_the_action_box_and_is_clipped_to_it():
    assert [tc_to_action(tc) for tc in (250.0, 275.0, 300.0, 312.5, 350.0)] == [-1.0, -0.5, 0.0, 0.25, 1.0]
    assert tc_to_action(100.0) == -1.0 and tc_to_action(500.0) == 1.0


def test_render_without_a_mode_warns_and_a_closed_env_draws_again():
    with warnings.catch_warnings(record=True) as seen:
        warnings.simplefilter("always")
        assert CSTREnv().render() is None
    assert any('render() without a render_mode: make the env with render_mode="rgb_array"' in str(w.message)
               for w in seen)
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


@pytest.mark.parametrize("occ", [False, True])
def test_the_building_steady_state_holds_still_with_every_gain(occ):
    t_out, q_hp, q_sol = 6.0, 900.0, 1200.0
    internal = m.Q_OCCUPANTS if occ else 0.0
    q_air = q_hp + internal + m.SOLAR_TO_AIR * q_sol
    q_mass = (1.0 - m.SOLAR_TO_AIR) * q_sol
    t_in, t_m = m.steady_state(t_out, q_air, q_mass, occ)
    d_in, d_m = m.flows(t_in, t_m, t_out, q_hp, q_sol, occ).derivatives()
    assert abs(d_in) < 1e-12 and abs(d_m) < 1e-12
    assert t_m > t_out and t_in > t_m  # heated from inside: warmest inside, the mass between
