"""The HVAC env: physics against hand calculations, energy balance, heat pump limits, schedules."""

from __future__ import annotations

import math
import os
import re
import warnings

import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

from gesture_gym import envs
from gesture_gym.agents.baselines.hvac import PIThermostat, Thermostat, _state, run_day, set_points
from gesture_gym.envs import hvac_model as m
from gesture_gym.envs.hvac import W_COMFORT, HVACEnv
from tests.envs.kit import _draws_in_human_mode


def flat_day(t_out: float, clearness: float = 0.0) -> m.Day:
    return m.Day(t_out=np.full(25, t_out), clearness=clearness)


def test_registered_and_passes_check_env() -> None:
    spec = envs.get_spec("hvac")
    assert spec.env_id == "GestureGym/HVAC-v0" and spec.default_mapping == "roll"
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        check_env(envs.make("hvac").unwrapped)
    os.environ.setdefault("SDL_VIDEODRIVER", "dummy")
    check_env(envs.make("hvac", render_mode="rgb_array").unwrapped)
    env = envs.make("hvac")
    env.reset(seed=0)
    steps, truncated = 0, False
    while not truncated:
        *_, terminated, truncated, _ = env.step(env.action_space.sample())
        assert not terminated
        steps += 1
    assert steps == 288  # one day of 5-minute steps


def test_steady_state_matches_the_resistance_network_by_hand() -> None:
    # No gains but q into the air: the mass path (R_im + R_mo in series) in parallel with the window
    # and ventilation; the mass sits on the divider between air and outdoors.
    for occ in (False, True):
        h_ia = m.H_WINDOW + (m.H_VENT_OCCUPIED if occ else m.H_VENT_EMPTY)
        q, t_out = 1000.0, 5.0
        r_eq = 1.0 / (h_ia + 1.0 / (m.R_IM + m.R_MO))
        t_in, t_m = m.steady_state(t_out, q, 0.0, occ)
        assert t_in == pytest.approx(t_out + q * r_eq, abs=1e-9)
        assert t_m == pytest.approx(t_out + (t_in - t_out) * m.R_MO / (m.R_IM + m.R_MO), abs=1e-9)
        assert t_in - t_out == pytest.approx(1000.0 / (h_ia + 21.6 * 1456.0 / (21.6 + 1456.0)), rel=1e-9)


def test_the_env_holds_its_steady_state_and_the_integration_converges() -> None:
    env = HVACEnv()
    env.reset(seed=0)
    env.day = flat_day(4.0)
    a = 0.4  # the heat pump's heat depends on T_in through the COP: solve for that fixed point
    t_in = 20.0
    for _ in range(50):
        q = m.heat_pump(a, t_in, 4.0)[1]
        t_in, t_m = m.steady_state(4.0, q, 0.0, occ=False)
    env.t_in, env.t_m = t_in, t_m
    for _ in range(7 * 12):  # midnight to 07:00: empty, no sun
        env.step([a])
    assert env.t_in == pytest.approx(t_in, abs=2e-3) and env.t_m == pytest.approx(t_m, abs=2e-3)
    ends = []
    for substeps in (2, 4):
        env = HVACEnv(substeps=substeps)
        env.reset(seed=3)
        rng = np.random.default_rng(0)
        for _ in range(288):
            env.step([rng.uniform(-1, 1)])
        ends.append((env.t_in, env.t_m))
    assert np.allclose(ends[0], ends[1], atol=1e-3)  # halving the substep moves the day's end < 1 mK


def test_energy_balance_over_a_day() -> None:
    env = HVACEnv()
    env.reset(seed=5)
    start = (env.t_in, env.t_m)
    rng = np.random.default_rng(1)
    heat_j = electric_kwh = 0.0
    truncated = False
    while not truncated:
        _, _, _, truncated, info = env.step([rng.uniform(-1, 1)])
        heat_j += info["heat_kw"] * 1000.0 * 300.0
        electric_kwh += info["energy_kwh"]
        assert abs(info["heat_kw"]) <= m.COP_HIGH * m.P_MAX / 1000.0 + 1e-12
    stored = m.C_IN * (env.t_in - start[0]) + m.C_M * (env.t_m - start[1])
    ledger = env.ledger
    assert stored == pytest.approx(sum(ledger.values()), rel=1e-9, abs=1.0)
    assert ledger["hp"] == pytest.approx(heat_j, rel=1e-9)
    assert ledger["internal"] == pytest.approx(8 * 3600.0 * m.Q_OCCUPANTS, rel=1e-9)
    sun = m.WINDOW_AREA * m.G_VALUE * m.SOLAR_PEAK * env.day.clearness * 10 * 3600 * 2 / math.pi
    assert ledger["solar_air"] + ledger["solar_mass"] == pytest.approx(sun, rel=1e-4)
    assert 0.0 < electric_kwh <= 24 * m.P_MAX / 1000.0


def test_heat_pump_limits_and_sign() -> None:
    for a in (-5.0, -1.0, -0.3, 0.0, 0.3, 1.0, 5.0):
        for t_in, t_out in ((20.0, -10.0), (22.0, 5.0), (24.0, 30.0), (18.0, 18.0)):
            electric, heat = m.heat_pump(a, t_in, t_out)
            assert 0.0 <= electric <= m.P_MAX
            assert electric == pytest.approx(min(abs(a), 1.0) * m.P_MAX)
            assert np.sign(heat) == np.sign(a) or a == 0.0
            assert m.COP_LOW * electric <= abs(heat) <= m.COP_HIGH * electric + 1e-9
    # colder outdoors, lower heating COP
    assert m.heating_cop(21.0, -10.0) < m.heating_cop(21.0, 10.0)
    env = HVACEnv()
    env.reset(seed=0)
    _, _, _, _, info = env.step([7.0])  # out of the box: clipped to full power
    assert info["power_kw"] == pytest.approx(1.5) and info["energy_kwh"] == pytest.approx(1.5 / 12)


def test_schedules_and_reward() -> None:
    assert m.comfort_band(7.99) == m.COMFORT_EMPTY and m.comfort_band(8.0) == m.COMFORT_OCCUPIED
    assert m.comfort_band(15.99) == m.COMFORT_OCCUPIED and m.comfort_band(16.0) == m.COMFORT_EMPTY
    assert [m.price(h) for h in (3, 7, 10, 16, 17, 21, 22.5)] == [0.12, 0.36, 0.24, 0.24, 0.36, 0.24, 0.12]
    env = HVACEnv()
    env.reset(seed=2, options={"state": (12.0, 12.0)})
    for _ in range(8 * 12):
        obs, reward, _, _, info = env.step([0.0])
    assert info["occupied"] and info["discomfort_kh"] > 0.0  # a cold room at 08:00, heat pump off
    assert reward == pytest.approx(-(W_COMFORT * info["discomfort_kh"] + info["cost"]))
    assert obs[5] == 1.0 and obs[6] == pytest.approx(0.36 / 0.36)
    t_in, hour = _state(obs)
    assert t_in == pytest.approx(info["T_in"], abs=1e-5) and hour == pytest.approx(8.0, abs=1e-4)


def test_thermostat_hysteresis_and_pi_direction() -> None:
    def obs(t_in: float, hour: float) -> np.ndarray:
        a = 2 * math.pi * hour / 24
        return np.array([(t_in - 22) / 10, 0, 0, math.sin(a), math.cos(a), 1, 1], dtype=np.float32)

    heat_to, cool_to = set_points(12.0)
    assert (heat_to, cool_to) == (21.0, 23.5) and set_points(7.5) == (21.0, 23.5)
    assert set_points(3.0) == (17.0, 27.5)
    th = Thermostat()
    assert th.act(obs(20.0, 12.0))[0] == 1.0  # below 21 - 0.5: heat
    assert th.act(obs(21.3, 12.0))[0] == 1.0  # inside the hysteresis: keeps heating
    assert th.act(obs(21.6, 12.0))[0] == 0.0  # above 21 + 0.5: off
    assert th.act(obs(21.3, 12.0))[0] == 0.0  # inside: stays off
    assert th.act(obs(24.1, 12.0))[0] == -1.0  # above 23.5 + 0.5: cool
    pi = PIThermostat()
    assert pi.act(obs(19.0, 12.0))[0] > 0 > pi.act(obs(26.0, 12.0))[0]
    assert pi.act(obs(22.0, 12.0))[0] == pytest.approx(0.0, abs=0.2)


def test_baselines_keep_a_day_mostly_comfortable() -> None:
    for ctl in (Thermostat(), PIThermostat()):
        day = run_day(ctl.act, seed=1000)
        assert day.discomfort_kh < 2.0 and 0.5 < day.energy_kwh < 20.0
    off = run_day(lambda obs: np.zeros(1, dtype=np.float32), seed=1000)
    assert off.energy_kwh == 0.0 and off.cost == 0.0


def test_render_colours_the_room_by_its_air() -> None:
    os.environ.setdefault("SDL_VIDEODRIVER", "dummy")
    from gesture_gym.envs.hvac_render import HEIGHT, ROOM, WIDTH, air_colour

    env = envs.make("hvac", render_mode="rgb_array")
    frames = []
    for t_in in (14.0, 30.0):
        env.reset(seed=0, options={"state": (t_in, t_in)})
        frame = env.render()
        assert frame.shape == (HEIGHT, WIDTH, 3)
        frames.append(frame[ROOM.top + 10, ROOM.left + 10])
    assert tuple(frames[0]) == air_colour(14.0) and tuple(frames[1]) == air_colour(30.0)
    assert frames[0][2] > frames[0][0] and frames[1][0] > frames[1][2]  # blue when cold, red when hot


def test_shipped_policy_beats_both_baselines_on_the_same_days() -> None:
    from gesture_gym.agents.baselines.hvac import evaluate, summary
    from gesture_gym.agents.policy import load_policy, shipped_policy

    policy = load_policy(shipped_policy("hvac"))
    assert policy.env_name == "hvac"
    seeds = range(1000, 1010)
    agent = summary([run_day(policy.act, s) for s in seeds])
    for make in (Thermostat, PIThermostat):
        base = summary(evaluate(make, seeds))
        assert agent["combined"] < 0.8 * base["combined"]
        assert agent["discomfort_kh"] <= base["discomfort_kh"] and agent["cost"] < base["cost"]


def test_two_days_run_to_their_own_end() -> None:
    env = envs.make("hvac", days=2)
    env.reset(seed=0)
    steps, truncated = 0, False
    while not truncated:
        *_, truncated, _ = env.step([0.0])
        steps += 1
    assert steps == 576


def test_the_game_scores_comfort_energy_and_cost(tmp_path) -> None:
    from gesture_gym.game.match import MatchConfig, Turn
    from gesture_gym.game.modes import plan_turns
    from gesture_gym.game.scoring import kind_of
    from gesture_gym.ui import text

    assert kind_of("hvac") == "hvac" and MatchConfig(env="hvac").seconds == pytest.approx(28.8)
    config = MatchConfig(env="hvac", mode="watch", rounds=1, seed=1000)
    policy_days = run_day(Thermostat().act, seed=1000)
    turn = Turn(plan_turns("watch", 1, 1000, 1)[0], config, Thermostat().act, render_mode=None)
    turn.advance(1e6)
    assert turn.done
    score = turn.lanes[0].score
    assert score.kind == "hvac" and score.steps == 288
    assert score.sums["discomfort_kh"] == pytest.approx(policy_days.discomfort_kh, rel=1e-9)
    assert score.sums["energy_kwh"] == pytest.approx(policy_days.energy_kwh, rel=1e-9)
    assert score.ret == pytest.approx(-policy_days.combined, rel=1e-9)
    assert text.headline(score) == (f"{policy_days.combined:.2f}", "cost + K·h (low wins)")
    rows = dict(text.score_rows(score))
    assert rows["Energy"] == f"{policy_days.energy_kwh:.1f} kWh"
    assert rows["Total"] == f"{policy_days.combined:.2f}"


def test_results_table_and_board_read_in_kwh_and_kh() -> None:
    from gesture_gym.game import families
    from gesture_gym.game.scoring import Score

    s = Score("hvac", 0.1, ret=-1.5, sums={"discomfort_kh": 0.5, "energy_kwh": 4.0, "cost": 1.0})
    fig = families.get("hvac").figures
    assert fig.cells([s]) == ["0.50 K·h", "4.00 kWh", "1.00", "1.50"]
    assert s.board_score == -1.5 and fig.board(s.board_score) == "1.50"
    assert s.as_dict()["energy_kwh"] == 4.0


def test_a_recorded_hand_replays_on_hvac(tmp_path, demo_clip, model_path) -> None:
    import json

    from gesture_gym.replay.run import ReplayOptions, run_replay

    results = run_replay(ReplayOptions(str(demo_clip), env="hvac", out=str(tmp_path), model=str(model_path),
                                       write_video=False, progress=False))
    saved = json.loads((tmp_path / "results.json").read_text())
    assert saved["env"] == "hvac" and saved == json.loads(json.dumps(results))
    steps = saved["steps"]
    assert len(steps) > 20 and all(-1.0 <= s["action"][0] <= 1.0 for s in steps)
    assert any(s["hand"] for s in steps) and len({round(s["action"][0], 3) for s in steps}) > 3


# Mutants: Tests written for the mutation bench's survivors in
# gesture_gym/envs (the CSTR and the HVAC building model): a seed's round is the same round in every version,
# the coolant's action scale, the steady state with every gain, the renderer's life cycle.


@pytest.mark.mutant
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


@pytest.mark.mutant
def test_the_hvac_rk4_converges_to_a_fine_integration():
    from gesture_gym.envs.hvac import HVACEnv

    def run(substeps: int) -> np.ndarray:
        env = HVACEnv(substeps=substeps)
        env.reset(seed=6, options={"state": (14.0, 12.0)})
        for k in range(36):  # three hours, heating and cooling by turns
            env.step(np.array([0.6 if k % 7 else -0.4], np.float32))
        return np.array([env.t_in, env.t_m])

    assert np.abs(run(2) - run(32)).max() < 1e-5  # 1.4e-6 K: fourth order on a 150 s substep


@pytest.mark.mutant
def test_hvac_human_mode_draws_on_reset_and_on_every_step():
    from gesture_gym.envs.hvac import HVACEnv

    _draws_in_human_mode(HVACEnv(render_mode="human"))


@pytest.mark.mutant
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


@pytest.mark.mutant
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


@pytest.mark.mutant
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


@pytest.mark.mutant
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


@pytest.mark.mutant
def test_the_hvac_observation_is_clipped_to_its_box():
    from gesture_gym.envs.hvac import HVACEnv

    hot, _ = HVACEnv().reset(seed=0, options={"state": (60.0, 60.0)})
    cold, _ = HVACEnv().reset(seed=0, options={"state": (-20.0, -20.0)})
    assert list(hot[:2]) == [3.0, 3.0] and list(cold[:2]) == [-3.0, -3.0]
