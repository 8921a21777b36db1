"""Tests written for the mutation bench's survivors in gesture_gym/envs (the CSTR and the HVAC building model):
a seed's round is the same round in every version, the coolant's action scale, the steady state
with every gain, the renderer's life cycle."""

from __future__ import annotations

import itertools
import re
import warnings

import numpy as np
import pytest

from gesture_gym.envs import hvac_model as m
from gesture_gym.envs.cstr import CSTREnv, setpoint_schedule, tc_to_action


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


def test_a_cstr_start_is_near_the_stable_steady_state():
    env = CSTREnv()
    starts = np.array([[i["Ca"], i["T"]] for i in (env.reset(seed=s)[1] for s in range(200))])
    assert starts[:, 0].min() >= 0.877 - 0.03 and starts[:, 0].max() <= 0.877 + 0.03
    assert starts[:, 1].min() >= 324.5 - 3.0 and starts[:, 1].max() <= 324.5 + 3.0
    assert np.ptp(starts[:, 0]) > 0.05 and np.ptp(starts[:, 1]) > 5.0  # spread over the whole range


def test_given_setpoints_one_value_or_one_per_step_and_the_last_one_holds():
    env = CSTREnv(episode_steps=5)
    _, info = env.reset(seed=0, options={"setpoints": 340.0})
    assert info["T_setpoint"] == 340.0 and list(env.setpoints) == [340.0] * 5
    env.reset(seed=0, options={"setpoints": [330.0, 335.0, 340.0]})
    seen = [env.step(np.zeros(1, np.float32))[4]["T_setpoint"] for _ in range(5)]
    assert seen == [335.0, 340.0, 340.0, 340.0, 340.0]  # after the schedule its last value holds
    env.reset(seed=0, options={"setpoints": 330.0})
    assert env.snapshot().steps == 0 and env.setpoint == 330.0  # a reset starts the count again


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


def test_a_runaway_step_stops_at_the_first_substep_past_400_k():
    from gesture_gym.envs.cstr import rk4_step

    env = CSTREnv()
    env.reset(options={"state": (0.5, 399.0), "setpoints": 350.0})
    ca0, t0 = env.ca, env.t
    _, reward, terminated, _, info = env.step(np.array([1.0], np.float32))
    first = rk4_step(ca0, t0, 350.0, env.step_minutes / env.substeps)
    assert first[1] >= 400.0 and terminated and reward == 0.0
    assert info["T"] == first[1]  # not integrated on past the runaway


def _draws_in_human_mode(env, size: tuple[int, int] | None = None) -> None:
    """`env` in human mode opens a window on reset, redraws it on every step, closes it on close."""
    import pygame

    env.reset(seed=2)
    screen = pygame.display.get_surface()
    assert screen is not None and (size is None or screen.get_size() == size)
    before = pygame.surfarray.array3d(screen).copy()
    for _ in range(3):  # each one shown at the env's own fps
        env.step(np.array([1.0], np.float32))
    assert not np.array_equal(pygame.surfarray.array3d(pygame.display.get_surface()), before)
    env.close()
    assert not pygame.display.get_init()


def test_human_mode_draws_on_reset_and_on_every_step():
    _draws_in_human_mode(CSTREnv(render_mode="human"), (960, 540))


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


def test_the_reward_fades_quadratically_from_385_k_to_the_runaway():
    from gesture_gym.envs.cstr import tracking_reward

    on_target = [tracking_reward(t, t) for t in (385.0, 392.5, 397.0, 400.0)]
    assert on_target == pytest.approx([1.0, 0.75, 0.36, 0.0])
    assert tracking_reward(410.0, 400.0) == 0.0  # past the runaway: nothing, never below


def test_the_cstr_spaces_and_its_refusal_of_a_render_mode():
    import gymnasium as gym

    env = CSTREnv()
    assert env.action_space == gym.spaces.Box(-1.0, 1.0, (1,), np.float32)
    obs_space = env.observation_space
    assert obs_space.dtype == np.float32 and obs_space.shape == (3,)
    assert list(obs_space.low) == [0.0, -2.0, -1.0] and list(obs_space.high) == [1.0, 2.0, 1.0]
    with pytest.raises(ValueError, match=r"^render_mode must be one of \['human', 'rgb_array'\]$"):
        CSTREnv(render_mode="ascii")


def test_a_seeds_school_day_is_the_same_in_every_version():
    day = m.seeded_day(np.random.default_rng(0))
    assert [round(float(x), 6) for x in day.t_out[[0, 6, 12, 15, 24]]] == [
        8.771686, 9.871816, 12.887127, 13.659777, 9.317593]
    assert round(day.clearness, 9) == 0.997628445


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


def test_the_second_day_of_an_episode_reads_the_clock_modulo_24_hours():
    day = m.Day(t_out=np.arange(25.0), clearness=1.0)
    assert day.outdoor(24.5) == day.outdoor(0.5) == 0.5
    assert day.solar(36.0) == day.solar(12.0) > 0.0 and day.solar(24 + 18.0) == 0.0
    assert [m.price(24 + h) for h in (3, 8, 12, 18, 22.5)] == [0.12, 0.36, 0.24, 0.36, 0.12]
    assert m.occupied(24 + 8.0) and not m.occupied(24 + 16.5) and m.comfort_band(24 + 12) == m.COMFORT_OCCUPIED


def test_the_price_windows_start_on_the_hour():
    assert [m.price(h) for h in (0.0, 6.99, 7.0, 9.99, 10.0, 16.99, 17.0, 20.99, 21.0, 21.99, 22.0, 23.99)] == [
        0.12, 0.12, 0.36, 0.36, 0.24, 0.24, 0.36, 0.36, 0.24, 0.24, 0.12, 0.12]


# --- the HVAC env over the model ------------------------------------------------------------------

def test_an_hvac_step_is_its_substeps_each_at_its_own_time():
    from gesture_gym.envs.hvac import HVACEnv

    whole, halves = HVACEnv(step_minutes=5.0, substeps=2), HVACEnv(step_minutes=2.5, substeps=1)
    for env in (whole, halves):
        env.reset(seed=4, options={"state": (14.0, 13.5)})  # under the night band: discomfort
    for _ in range(3):  # heat pump off: the same RK4 stages at the same times either way
        _, r, _, _, info = whole.step(np.zeros(1, np.float32))
        parts = [halves.step(np.zeros(1, np.float32))[4] for _ in range(2)]
        assert (whole.t_in, whole.t_m) == pytest.approx((halves.t_in, halves.t_m), abs=1e-11)
        assert info["discomfort_kh"] == pytest.approx(sum(p["discomfort_kh"] for p in parts), abs=1e-12)
        assert info["discomfort_kh"] > 0.0 and r == pytest.approx(-info["discomfort_kh"])
        # each substep adds its K below the band times its hours: (16 - T_in) * 150 s / 3600
        assert parts[1]["discomfort_kh"] == pytest.approx((16.0 - parts[1]["T_in"]) * 150.0 / 3600.0, rel=1e-12)


def test_the_hvac_rk4_converges_to_a_fine_integration():
    from gesture_gym.envs.hvac import HVACEnv

    def run(substeps: int) -> np.ndarray:
        env = HVACEnv(substeps=substeps)
        env.reset(seed=6, options={"state": (14.0, 12.0)})
        for k in range(36):  # three hours, heating and cooling by turns
            env.step(np.array([0.6 if k % 7 else -0.4], np.float32))
        return np.array([env.t_in, env.t_m])

    assert np.abs(run(2) - run(32)).max() < 1e-5  # 1.4e-6 K: fourth order on a 150 s substep


def test_hvac_human_mode_draws_on_reset_and_on_every_step():
    from gesture_gym.envs.hvac import HVACEnv

    _draws_in_human_mode(HVACEnv(render_mode="human"))


def test_the_hvac_picture_gets_the_days_length_and_trend_span_and_a_closed_env_draws_again():
    from gesture_gym.envs.hvac import HVACEnv

    for days in (1, 2):
        env = HVACEnv(days=days)
        env.reset(seed=0)
        snap = env.snapshot()
        assert snap["hours"] == 24.0 * days and snap["trend_capacity"] == 288
    with warnings.catch_warnings(record=True) as seen:
        warnings.simplefilter("always")
        assert HVACEnv().render() is None
    said = 'WARN: render() without a render_mode: make the env with render_mode="rgb_array"'
    assert any(re.search(re.escape(said) + r"(\x1b\[0m)?$", str(w.message)) for w in seen)
    env = HVACEnv(render_mode="rgb_array")
    env.reset(seed=1)
    first = env.render()
    env.close()
    assert np.array_equal(env.render(), first)
    env.close()


def test_the_hvac_settings_and_spaces():
    import gymnasium as gym

    from gesture_gym.envs.hvac import HVACEnv

    for kwargs in ({"days": 1, "step_minutes": 0.5, "substeps": 1}, {"days": 2, "step_minutes": 30.0}):
        HVACEnv(**kwargs)
    HVACEnv(substeps=100)
    refusal = r"^days must be 1 or 2, step_minutes 0\.5-30, substeps 1-100$"
    for kwargs in ({"days": 3}, {"days": 0}, {"step_minutes": 0.49}, {"step_minutes": 30.5}, {"substeps": 0},
                   {"substeps": 101}):
        with pytest.raises(ValueError, match=refusal):
            HVACEnv(**kwargs)
    with pytest.raises(ValueError, match=r"^render_mode must be one of \['human', 'rgb_array'\]$"):
        HVACEnv(render_mode="ascii")
    env = HVACEnv()
    assert env.action_space == gym.spaces.Box(-1.0, 1.0, (1,), np.float32)
    assert list(env.observation_space.high) == [3.0, 3.0, 3.0, 1.0, 1.0, 1.0, 1.0]
    assert list(env.observation_space.low) == [-3.0, -3.0, -3.0, -1.0, -1.0, 0.0, 0.0]


def test_an_hvac_day_starts_seeded_with_the_heat_pump_idle():
    from gesture_gym.envs.hvac import HVACEnv

    env = HVACEnv()
    _, info = env.reset(seed=0)
    assert (round(info["T_in"], 9), round(info["T_m"], 9)) == (18.923341355, 18.237799371)
    for key in ("power_kw", "heat_kw", "energy_kwh", "cost", "discomfort_kh"):
        assert info[key] == 0.0, key
    first = env.snapshot()["history"]
    assert first == [(0.0, info["T_in"], info["T_out"], 16.0, 28.0, 0.12, 0.0)]
    starts = np.array([[i["T_in"], i["T_in"] - i["T_m"]] for i in (env.reset(seed=s)[1] for s in range(200))])
    assert starts[:, 0].min() >= 15.0 and starts[:, 0].max() <= 19.0 and np.ptp(starts[:, 0]) > 3.5
    assert starts[:, 1].min() >= 0.0 and starts[:, 1].max() <= 1.0 and np.ptp(starts[:, 1]) > 0.9


def test_the_hvac_observation_on_the_second_day_is_as_the_manual_states():
    import math

    from gesture_gym.envs.hvac import HVACEnv

    env = HVACEnv(days=2)
    env.reset(seed=3)
    for _ in range(30 * 12):  # to 06:00 on the second day
        obs, _, _, _, info = env.step(np.array([0.2], np.float32))
    h = info["hour"]
    assert h == pytest.approx(30.0)
    expected = [(info["T_in"] - 22) / 10, (info["T_m"] - 22) / 10, (info["T_out"] - 10) / 20,
                math.sin(2 * math.pi * h / 24), math.cos(2 * math.pi * h / 24), 0.0, 0.12 / 0.36]
    assert obs == pytest.approx(expected, abs=1e-6)


def test_the_hvac_observation_is_clipped_to_its_box():
    from gesture_gym.envs.hvac import HVACEnv

    hot, _ = HVACEnv().reset(seed=0, options={"state": (60.0, 60.0)})
    cold, _ = HVACEnv().reset(seed=0, options={"state": (-20.0, -20.0)})
    assert list(hot[:2]) == [3.0, 3.0] and list(cold[:2]) == [-3.0, -3.0]
