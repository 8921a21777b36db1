"""After-round pictures: the plot data matches the round's steps, the PNGs exist at their size."""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path

import numpy as np
import pygame
import pytest

from gesture_gym.envs import make
from gesture_gym.game.trajectory import PlayerTrack, family_of, physical, plot_data, write_plot_data
from gesture_gym.ui.round_plots import phase_surface, save_png, trajectory_surface


def play(env_name: str, player: str, steps: int, seed: int = 3) -> PlayerTrack:
    """A seeded random player's steps, as a round records them (episodes restart)."""
    env = make(env_name)
    rng = np.random.default_rng(seed)
    obs, _ = env.reset(seed=seed)
    track, episode = PlayerTrack(player), 0
    dt = 0.05 if env_name == "pendulum" else 0.02
    for k in range(steps):
        a = rng.uniform(env.action_space.low, env.action_space.high).astype(np.float32)
        track.add(k * dt, obs, a, episode)
        obs, _, term, trunc, _ = env.step(a)
        if term or trunc:
            obs, _ = env.reset()
            episode += 1
    env.close()
    return track


def test_pendulum_series_are_angle_from_upright_and_torque() -> None:
    obs = np.array([[1.0, 0.0, 0.5], [0.0, 1.0, 0.0], [-1.0, 1e-9, 0.0]])
    s = physical("pendulum", obs, np.array([[0.5], [-2.0], [2.0]]))
    assert s["angle"] == pytest.approx([0.0, 90.0, 180.0])
    assert s["torque"] == [0.5, -2.0, 2.0]


def test_cartpole_and_cstr_series_in_physical_units() -> None:
    s = physical("cartpole", np.array([[0.3, 0.0, math.radians(5), 0.0]]), np.array([[-0.5]]))
    assert s["angle"] == pytest.approx([5.0]) and s["position"] == [0.3] and s["force"] == [-5.0]
    assert physical("cartpole", np.zeros((1, 4)), np.array([[0]]), discrete=True)["force"] == [-10.0]
    c = physical("cstr", np.array([[0.8, -0.5, 0.2]]), np.array([[0.5]]))
    assert (c["T"], c["setpoint"], c["Tc"]) == ([325.0], [360.0], [325.0])
    assert family_of("cartpole-gentle") == "cartpole" and family_of("mountaincar") is None


@pytest.mark.parametrize("env_name", ["pendulum", "cartpole", "cstr"])
def test_plot_data_matches_the_rounds_steps(env_name: str, tmp_path: Path) -> None:
    human, agent = play(env_name, "p1", 120), play(env_name, "agent", 120, seed=4)
    data = plot_data(env_name, [human, agent], "round 1")
    write_plot_data(data, tmp_path / "r.json", tmp_path / "r.csv")
    back = json.loads((tmp_path / "r.json").read_text())
    for p, track in zip(back["players"], (human, agent), strict=True):
        assert p["steps"] == 120 and p["t"] == track.t and p["episode"] == track.episode
        again = physical(back["family"], np.array(track.obs), np.array(track.action))
        for name, values in again.items():
            assert p["series"][name] == values
    rows = list(csv.DictReader((tmp_path / "r.csv").open()))
    assert len(rows) == 240
    first = human.obs[5]
    if env_name == "pendulum":
        assert float(rows[5]["angle"]) == pytest.approx(math.degrees(math.atan2(first[1], first[0])),
                                                        abs=1e-4)
        assert float(rows[5]["torque"]) == pytest.approx(human.action[5][0], abs=1e-5)
    if env_name == "cartpole":
        assert max(human.episode) >= 1  # random pushes fall: the plot breaks at each restart


@pytest.mark.parametrize("env_name", ["pendulum", "cartpole", "cstr"])
def test_trajectory_png_has_its_size_and_shows_both_players(env_name: str, tmp_path: Path) -> None:
    data = plot_data(env_name, [play(env_name, "p1", 80), play(env_name, "agent", 80, 5)])
    path = save_png(tmp_path / "plot.png", trajectory_surface(data, (900, 600)))
    img = pygame.image.load(str(path))
    assert img.get_size() == (900, 600)
    px = pygame.surfarray.array3d(img).reshape(-1, 3)
    for colour in ((230, 159, 0), (86, 180, 233)):  # the human's orange, the agent's blue
        assert int(np.sum(np.all(px == colour, axis=1))) > 200


def test_phase_portrait_over_a_value_map(tmp_path: Path) -> None:
    from gesture_gym.agents.mlp import MLP
    from gesture_gym.agents.value_map import value_and_torque, value_map

    critic = MLP([4, 8, 1], np.random.default_rng(0))

    def act(obs):
        return -np.clip(obs[:, 1:2] * 2, -2, 2)

    vm = value_map(act, critic, 31, 21)
    assert vm.value.shape == vm.torque.shape == (21, 31)
    v, u = value_and_torque(act, critic, [vm.theta[7]], [vm.speed[4]])
    assert v[0] == pytest.approx(vm.value[4, 7], abs=1e-5) and u[0] == pytest.approx(vm.torque[4, 7])
    data = plot_data("pendulum", [play("pendulum", "p1", 60), play("pendulum", "agent", 60, 6)])
    path = save_png(tmp_path / "phase.png", phase_surface(vm, data, (1000, 560)))
    assert pygame.image.load(str(path)).get_size() == (1000, 560)


def test_value_overlay_marks_each_lane() -> None:
    from gesture_gym.ui.value_overlay import ValueDot, ValueOverlayView, draw_value_overlay

    theta, speed = np.linspace(-np.pi, np.pi, 9), np.linspace(-8, 8, 5)
    view = ValueOverlayView(theta, speed, np.outer(-np.abs(speed), np.abs(theta)), (
        ValueDot("p1", "YOU", 2.0, 1.0, -50.0, 1.5), ValueDot("agent", "AGENT", 0.0, 0.0, -1.0, 0.0)))
    surf = pygame.Surface((500, 400))
    draw_value_overlay(surf, surf.get_rect(), view)
    px = pygame.surfarray.array3d(surf)[:, :320]  # the map, above the text lines
    orange = np.argwhere(np.all(px == (230, 159, 0), axis=2))
    # the human's dot at 2 rad right of upright and 1 rad/s: about (401, 167) on this layout
    assert len(orange) > 50
    assert abs(orange[:, 0].mean() - 401) < 4 and abs(orange[:, 1].mean() - 167) < 4
    blue = np.argwhere(np.all(px == (86, 180, 233), axis=2))
    assert abs(blue[:, 0].mean() - 250) < 4  # the agent's, upright
