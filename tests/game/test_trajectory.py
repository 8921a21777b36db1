"""Tests of gesture_gym/game/trajectory.py (a test's marker says its campaign: mutant, hardening, property)."""

from __future__ import annotations

import csv
import io
import json
import math
from pathlib import Path

import numpy as np
import pytest

from gesture_gym import envs
from gesture_gym.game.trajectory import (
    PlayerTrack,
    family_of,
    physical,
    plot_data,
    tracks_from_turn,
    write_plot_data,
)

# Mutants: Tests written for the mutation bench's survivors in
# gesture_gym/game/trajectory.py: a round's plot data, its CSV and a turn's tracks, checked against values
# computed by hand.


def _track(player: str, rows: list[tuple[float, list[float], list[float], int]]) -> PlayerTrack:
    track = PlayerTrack(player)
    for t, o, a, ep in rows:
        track.add(t, np.array(o), np.array(a), ep)
    return track


@pytest.mark.mutant
def test_every_env_has_its_plot_family_or_none() -> None:
    expected = {"pendulum": "pendulum", "pendulum-gentle": "pendulum", "cartpole": "cartpole",
                "cartpole-gentle": "cartpole", "cartpole-discrete": "cartpole", "cstr": "cstr"}
    assert {name: family_of(name) for name in envs.ENVS} == {name: expected.get(name) for name in envs.ENVS}


@pytest.mark.mutant
def test_float32_rows_give_the_exact_physical_values() -> None:
    obs = np.array([[0.1, 0.123456789, -0.3]], np.float32)  # a CSTR observation as the env gives it
    act = np.array([[0.31415927]], np.float32)
    s = physical("cstr", obs, act)
    T, sp = 350.0 + 50.0 * float(obs[0, 1]), 350.0 + 50.0 * float(obs[0, 2])
    tc = 300.0 + 50.0 * float(act[0, 0])
    assert s == {"T": [round(T, 5)], "setpoint": [round(sp, 5)], "Tc": [round(tc, 5)]}
    # float32 sums would be off in the fifth place: 356.17285 and 315.70798
    assert (s["T"], s["Tc"]) == ([356.17284], [315.70796])


@pytest.mark.mutant
def test_physical_rounds_to_five_places_and_pushes_right_at_ten_newtons() -> None:
    s = physical("cartpole", np.array([[0.1234564, 0.0, 0.0, 0.0], [0.0, 0.0, 0.0, 0.0]]),
                 np.array([[1], [0]]), discrete=True)
    assert s["force"] == [10.0, -10.0] and s["position"] == [0.12346, 0.0]
    with pytest.raises(ValueError) as info:
        physical("acrobot", np.zeros((1, 6)), np.zeros((1, 1)))
    assert str(info.value) == "no plot for env family 'acrobot'"


@pytest.mark.mutant
def test_a_track_step_is_rounded_time_flat_floats_and_episode_zero() -> None:
    track = PlayerTrack("p1")
    track.add(0.123456789, np.array([[1.0, 2.0]], np.float32), np.float32(0.5))
    track.add(2, np.array([3, 4]), [1], episode=2)
    assert track.t == [0.123457, 2.0] and track.episode == [0, 2]
    assert track.obs == [[1.0, 2.0], [3.0, 4.0]] and track.action == [[0.5], [1.0]]
    assert all(type(v) is float for row in track.obs + track.action for v in row)


@pytest.mark.mutant
def test_pendulum_plot_data_whole() -> None:
    tr = _track("p1", [(0.0, [1.0, 0.0, 0.1234567], [0.5], 0), (0.05, [0.0, 1.0, -2.0], [-1.0], 0)])
    data = plot_data("pendulum", [tr, PlayerTrack("agent")])
    assert data == {
        "env": "pendulum", "family": "pendulum", "title": "",
        "axes": [{"label": "angle from upright", "unit": "deg", "series": ["angle"], "range": [-180.0, 180.0],
                  "wraps": True},
                 {"label": "torque", "unit": "N·m", "series": ["torque"], "range": [-2.0, 2.0]}],
        "players": [
            {"player": "p1", "steps": 2, "t": [0.0, 0.05], "episode": [0, 0],
             "series": {"angle": [0.0, 90.0], "torque": [0.5, -1.0], "speed": [0.12346, -2.0]},
             "obs": [[1.0, 0.0, 0.1234567], [0.0, 1.0, -2.0]]},
            {"player": "agent", "steps": 0, "t": [], "episode": [], "series": {"angle": [], "torque": []},
             "obs": []}],
    }
    assert plot_data("pendulum", [tr], "round 2")["title"] == "round 2"


@pytest.mark.mutant
def test_cartpole_and_cstr_plot_data_carry_no_speed_and_the_cstr_scale_is_open() -> None:
    tr = _track("p1", [(0.0, [0.5, 0.0, 0.0, 0.0], [1], 0), (0.02, [0.5, 0.0, 0.0, 0.0], [0], 0)])
    disc = plot_data("cartpole-discrete", [tr])  # push right, push left: +/-10 N
    assert disc["players"][0]["series"] == {"angle": [0.0, 0.0], "position": [0.5, 0.5], "force": [10.0, -10.0]}
    cont = plot_data("cartpole", [_track("p1", [(0.0, [0.5, 0.0, 0.0, 0.0], [0.25], 0)])])
    assert cont["players"][0]["series"]["force"] == [2.5]
    cstr = plot_data("cstr", [_track("p1", [(0.0, [0.0, 0.2, 0.4], [0.0], 0)])])
    assert [a["range"] for a in cstr["axes"]] == [None, [250.0, 350.0]]
    assert cstr["players"][0]["series"] == {"T": [360.0], "setpoint": [370.0], "Tc": [300.0]}
    with pytest.raises(ValueError) as info:
        plot_data("mountaincar", [tr])
    assert str(info.value) == "no trajectory plot for mountaincar"


@pytest.mark.mutant
def test_plot_csv_by_hand_with_a_missing_series_as_nan(tmp_path: Path) -> None:
    data = {"players": [
        {"player": "p1", "steps": 2, "t": [0.0, 0.05], "episode": [0, 1],
         "series": {"angle": [1.5, 2.5], "speed": [0.1, 0.2]}},
        {"player": "agent", "steps": 1, "t": [0.0], "episode": [0], "series": {"angle": [3.0]}}]}
    write_plot_data(data, tmp_path / "r.json", tmp_path / "r.csv")
    assert (tmp_path / "r.csv").read_bytes() == (b"player,step,t,episode,angle,speed\n"
                                                 b"p1,0,0.0,0,1.5,0.1\np1,1,0.05,1,2.5,0.2\n"
                                                 b"agent,0,0.0,0,3.0,nan\n")
    assert json.loads((tmp_path / "r.json").read_text()) == data
    rows = list(csv.DictReader(io.StringIO((tmp_path / "r.csv").read_text())))
    assert math.isnan(float(rows[2]["speed"]))


@pytest.mark.mutant
def test_tracks_from_a_turns_report() -> None:
    turn = {"lanes": [
        {"owner": "p1", "steps": [{"t": 0.0, "obs": [1.0, 0.0, 0.5], "action": [0.25], "episode": 0},
                                  {"t": 0.05, "obs": [0.0, 1.0, 0.0], "action": [-2.0], "episode": 1}]},
        {"owner": "agent", "steps": []}]}
    p1, agent = tracks_from_turn(turn)
    assert (p1.player, p1.t, p1.obs, p1.action, p1.episode) == (
        "p1", [0.0, 0.05], [[1.0, 0.0, 0.5], [0.0, 1.0, 0.0]], [[0.25], [-2.0]], [0, 1])
    assert agent.player == "agent" and len(agent) == 0
    old = {"lanes": [{"owner": "p1", "steps": [{"t": 0.0, "action": [0.0], "episode": 0}]}]}
    with pytest.raises(ValueError) as info:
        tracks_from_turn(old)
    assert str(info.value) == "this report's steps carry no observations: plot a newer one"
