"""Tests of gesture_gym/envs/hvac_model.py (a test's marker says its campaign: mutant, hardening, property)."""

from __future__ import annotations

import numpy as np
import pytest

from gesture_gym.envs import hvac_model as m

# Mutants: Tests written for the mutation bench's survivors in
# gesture_gym/envs (the CSTR and the HVAC building model): a seed's round is the same round in every version,
# the coolant's action scale, the steady state with every gain, the renderer's life cycle.


@pytest.mark.mutant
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


@pytest.mark.mutant
def test_heat_pump_efficiencies_are_045_of_carnot_between_the_stated_temperatures():
    # heating: between the air + 15 K (309.15 K at 21 degC) and outdoors - 5 K (273.15 K at 5 degC)
    assert m.heating_cop(21.0, 5.0) == pytest.approx(0.45 * 309.15 / 36.0)
    assert m.heating_cop(18.0, -2.0) == pytest.approx(0.45 * 306.15 / 40.0)
    # cooling: between the air - 10 K (287.15 K at 24 degC) and outdoors + 10 K (323.15 K at 40 degC)
    assert m.cooling_eer(24.0, 40.0) == pytest.approx(0.45 * 287.15 / 36.0)
    assert m.cooling_eer(22.0, 45.0) == pytest.approx(0.45 * 285.15 / 43.0)
    # clipped to [1, 5]: a huge lift, and none at all
    assert m.heating_cop(20.0, -100.0) == 1.0 and m.cooling_eer(20.0, 200.0) == 1.0
    assert m.heating_cop(20.0, 40.0) == 5.0 and m.cooling_eer(24.0, 4.0) == 5.0
    assert m.heat_pump(-0.5, 24.0, 40.0) == pytest.approx((750.0, -750.0 * 0.45 * 287.15 / 36.0))
    assert m.heat_pump(0.5, 21.0, 5.0) == pytest.approx((750.0, 750.0 * 0.45 * 309.15 / 36.0))


@pytest.mark.mutant
def test_a_seeds_school_day_is_the_same_in_every_version():
    day = m.seeded_day(np.random.default_rng(0))
    assert [round(float(x), 6) for x in day.t_out[[0, 6, 12, 15, 24]]] == [
        8.771686, 9.871816, 12.887127, 13.659777, 9.317593]
    assert round(day.clearness, 9) == 0.997628445


@pytest.mark.mutant
def test_seeded_days_keep_their_stated_ranges_and_peak_at_three():
    days = [m.seeded_day(np.random.default_rng(s)) for s in range(300)]
    t = np.array([d.t_out for d in days])
    clear = np.array([d.clearness for d in days])
    assert clear.min() >= 0.15 and clear.max() <= 1.0 and clear.min() < 0.2 and clear.max() > 0.95
    assert np.argmax(t.mean(axis=0)) == 15 and np.argmin(t.mean(axis=0)) == 3  # cos peak at 15:00
    means = t.mean(axis=1)
    assert -2.0 < means.min() < 1.5 and 16.5 < means.max() < 20.0  # a mean of 0-18 degC, and noise
    swing = (t[:, 15] - t[:, 3]).mean() / 2
    assert 4.0 < swing < 5.0  # 3-6 K, 4.5 on average


@pytest.mark.mutant
def test_the_second_day_of_an_episode_reads_the_clock_modulo_24_hours():
    day = m.Day(t_out=np.arange(25.0), clearness=1.0)
    assert day.outdoor(24.5) == day.outdoor(0.5) == 0.5
    assert day.solar(36.0) == day.solar(12.0) > 0.0 and day.solar(24 + 18.0) == 0.0
    assert [m.price(24 + h) for h in (3, 8, 12, 18, 22.5)] == [0.12, 0.36, 0.24, 0.36, 0.12]
    assert m.occupied(24 + 8.0) and not m.occupied(24 + 16.5) and m.comfort_band(24 + 12) == m.COMFORT_OCCUPIED


@pytest.mark.mutant
def test_the_price_windows_start_on_the_hour():
    assert [m.price(h) for h in (0.0, 6.99, 7.0, 9.99, 10.0, 16.99, 17.0, 20.99, 21.0, 21.99, 22.0, 23.99)] == [
        0.12, 0.12, 0.36, 0.36, 0.24, 0.24, 0.36, 0.36, 0.24, 0.24, 0.12, 0.12]
