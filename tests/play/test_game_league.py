"""`play --mode league`: agents from files (and a hand) race in lockstep from one start, in the window."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pygame
import pytest

from gesture_gym.cli import main
from gesture_gym.errors import UserError
from gesture_gym.game.classic import pendulum_controller
from gesture_gym.game.match import MatchConfig, Turn
from gesture_gym.game.modes import plan_turns
from gesture_gym.game.plans import league_agent
from gesture_gym.game.scoreboard import Scoreboard
from gesture_gym.ui.game_view import GameFrame, LaneView
from gesture_gym.ui.league_view import draw_league, grid
from tests import zoo


@pytest.fixture(scope="module")
def agents(tmp_path_factory: pytest.TempPathFactory) -> Path:
    d = tmp_path_factory.mktemp("league")
    zoo.sb3_zip("TD3", d / "ada", 250, policy_kwargs={"net_arch": [64, 64]})
    zoo.cleanrl_save(d / "grace.cleanrl_model", steps=150, seed=3)
    return d


def test_a_league_plans_one_lane_each_from_one_start() -> None:
    (plan,) = plan_turns("league", 1, seed=5, players=1, agents=3)
    assert [lane.drivers for lane in plan.lanes] == [("p1",), ("agent:1",), ("agent:2",), ("agent:3",)]
    assert plan.humans == ("p1",) and plan.seed == 5
    assert [p.seed for p in plan_turns("league", 2, 5, 0, 2)] == [5, 105]
    with pytest.raises(UserError, match="1 to 6 agents"):
        plan_turns("league", 1, 0, 1, 7)
    with pytest.raises(UserError, match="1 or 2 players"):
        plan_turns("versus", 1, 0, 0)


def test_each_lane_is_driven_by_its_own_agent() -> None:
    pump = pendulum_controller()
    acts = {league_agent(1): pump, league_agent(2): lambda obs: np.array([-2.0], np.float32)}
    config = MatchConfig("pendulum", "league", 1, seed=3, players=0, agents=2, round_seconds=1.0)
    turn = Turn(plan_turns("league", 1, 3, 0, 2)[0], config, acts, render_mode=None)
    first = [lane.arena.obs.copy() for lane in turn.lanes]
    np.testing.assert_array_equal(first[0], first[1])  # the same start
    turn.advance(1.0)
    assert turn.done
    env = zoo.pendulum()
    obs, _ = env.reset(seed=3)
    for record in turn.lanes[0].records:  # lane 1 is the energy pump, step for step
        assert record.action == pytest.approx(pump(obs).tolist(), abs=1e-6)
        obs = env.step(pump(obs))[0]
    assert all(r.action == [-2.0] for r in turn.lanes[1].records)


def test_seven_lanes_are_readable_at_1280x720() -> None:
    assert grid(7) == (4, 2) and grid(3) == (3, 1) and grid(4) == (2, 2)
    surf = pygame.Surface((1280, 720))
    colours = [(200, 10 * i, 100) for i in range(7)]
    lanes = [LaneView(f"AGENT {i}", colours[i], np.zeros((300, 300, 3), np.uint8), "-42", "score / 100",
                      badge=f"#{i}", note="SB3 TD3") for i in range(7)]
    frame = GameFrame("league", "Pendulum", "info", "Round 1/1", "3.0 s left", "race", [], None, (), [],
                      "tracking", "", False, [], lanes, standings=[(str(i), f"a{i}", (200, 0, 0), "1")
                                                                    for i in range(7)])
    from gesture_gym.ui.game_view import top_bar

    rects = [header.union(footer) for header, _, footer in draw_league(surf, frame, top_bar).lanes]
    assert all(r.w >= 220 and r.h >= 250 for r in rects)  # a 4 x 2 grid, each lane big enough to read
    assert all(surf.get_at((r.x + 4, r.y + 20))[:3] == c for r, c in zip(rects, colours, strict=True))
    assert not any(a.colliderect(b) for i, a in enumerate(rects) for b in rects[i + 1:])


@pytest.mark.parametrize("size", [(1280, 720), (1920, 1080)])
def test_banners_are_centred_on_the_league_grid_and_the_chip_on_its_camera(size) -> None:
    from gesture_gym.ui import screens, theme
    from gesture_gym.ui.game_view import GaugeView, draw_game

    surf = pygame.Surface(size)
    lanes = [LaneView(f"AGENT {i}", (200, 20 * i, 100), np.zeros((300, 300, 3), np.uint8), "-42", "score")
             for i in range(5)]
    gauge = GaugeView("torque", (80, 160, 255), 0.0, "0.0")
    frame = GameFrame("league", "Pendulum", "info", "Round 1/1", "3.0 s left", "race", [],
                      np.full((480, 640, 3), 90, np.uint8), (), [], "tracking", "", False, [gauge], lanes,
                      league=True, standings=[("1", "a", (200, 0, 0), "1")])
    lay = draw_game(surf, frame)
    pic_x, pic_y = np.nonzero(np.all(pygame.surfarray.pixels3d(surf) == 90, axis=-1))
    assert abs((pic_x.min() + pic_x.max()) / 2 - lay.camera.centerx) <= 2  # the camera the chips go on
    assert abs((pic_y.min() + pic_y.max()) / 2 - lay.camera.centery) <= 2
    grid_area = lay.lanes[0][0].unionall([r for lane in lay.lanes for r in lane])
    screens.banner(surf, lay, "CAMERA STOPPED", "round paused", theme.BAD)
    px = pygame.surfarray.pixels3d(surf)
    xs, ys = np.nonzero(np.all(px == np.array(theme.BAD, np.uint8), axis=-1))
    del px
    assert abs((xs.min() + xs.max()) / 2 - grid_area.centerx) <= 2  # centred on the lanes drawn
    assert abs((ys.min() + ys.max()) / 2 - grid_area.centery) <= 2
    assert xs.min() >= grid_area.x  # not over the camera and the standings beside the grid


def test_league_in_the_game_from_files(agents: Path, tmp_path: Path,
                                       capsys: pytest.CaptureFixture[str]) -> None:
    import stable_baselines3 as sb3

    results, board = tmp_path / "league.json", tmp_path / "board.sqlite3"
    assert main(["play", "--headless", "--mode", "league", "--policy", str(agents), "--players", "0",
                 "--rounds", "1", "--round-seconds", "2", "--countdown", "0", "--press", "return@3",
                 "--seconds", "4", "--results", str(results), "--scoreboard", str(board),
                 "--name", "Ada", "--screenshot", str(tmp_path / "shot.png")]) == 0
    err = capsys.readouterr().err
    assert "today's lesson report:" in err
    report = json.loads(results.read_text())
    assert [a["name"] for a in report["league"]] == ["Ada", "grace"]
    assert [a["agent"] for a in report["league"]] == ["SB3 TD3 agent", "CleanRL DDPG agent"]
    (turn,) = report["turns"]
    assert [lane["owner"] for lane in turn["lanes"]] == ["agent:1", "agent:2"]
    model, env = sb3.TD3.load(agents / "ada.zip", device="cpu"), zoo.pendulum()
    obs, _ = env.reset(seed=turn["lanes"][0]["episode_seeds"][0])
    for step in turn["lanes"][0]["steps"][:30]:  # SB3's own actions, from the league's start
        expected = model.predict(obs, deterministic=True)[0]
        assert step["action"][0] == pytest.approx(float(expected[0]), abs=1e-4)
        obs = env.step(expected)[0]
    (standings,) = Scoreboard(board).leagues()
    assert sorted(r["name"] for r in standings) == ["Ada", "grace"] and standings[0]["rank"] == 1
    kept = json.loads(Path(report["league_file"]).read_text())
    assert [s["name"] for s in kept["standings"]] == [r["name"] for r in standings]
    assert pygame.image.load(str(tmp_path / "shot.png")).get_size() == (1280, 720)


def test_league_refusals(agents: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    for i in range(7):
        (tmp_path / f"a{i}.zip").write_bytes((agents / "ada.zip").read_bytes())
    assert main(["play", "--headless", "--mode", "league", "--policy", str(tmp_path)]) == 2
    assert main(["play", "--headless", "--mode", "league", "--env", "hvac"]) == 2  # no ladder to race
    assert main(["play", "--headless", "--policy", str(agents / "ada.zip"), "--policy", "x.zip"]) == 2
    assert main(["play", "--headless", "--mode", "league", "--policy", str(agents), "--env", "cartpole"]) == 2
    out = capsys.readouterr().err
    err = [line for line in out.splitlines() if line.startswith("gesture-gym play: error: ")]
    assert len(err) == 4 and "Traceback" not in out
    assert "at most 6" in err[0] and "gesture-gym league" in err[0]
    assert "hvac has none (ladders: cartpole, pendulum)" in err[1]
    assert "--mode league" in err[2] and "cartpole has 4" in err[3]
