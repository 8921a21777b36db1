"""The contest in the game: ladder levels (flag and L key), the delayed agent, each round's
pictures and their data beside the results, the V overlay."""

from __future__ import annotations

import csv
import json

import numpy as np
import pygame
import pytest

from gesture_gym.agents.snapshots import q_values
from gesture_gym.cli import main
from gesture_gym.game.ladder import load_ladder
from gesture_gym.play.inputs import Command
from gesture_gym.play.pictures import save_round
from tests.game_kit import make_game, screen


def run(app, t0: float, t1: float, fps: float = 20.0) -> float:
    for k in range(round((t1 - t0) * fps)):
        app.tick(round(t0 + k / fps, 6))
    return t1


def test_agent_level_plays_that_level_and_l_climbs(tmp_path):
    app = make_game(tmp_path, camera=False, mode="versus", rounds=1, round_seconds=1.0, agent_level=2)
    s = app.session
    assert s.level.level == 2 and s.opponent.name == "agent level 2"
    assert f"score {load_ladder('pendulum')[1].score:.0f}/100" in s.opponent.note
    app.start(0.0)
    app.command(Command.LEVEL, 0.1)
    assert s.level.level == 3 and s.match.results == []  # a new match against the next level
    assert "level 3" in app.toast[0]


def test_a_round_leaves_plot_data_matching_its_steps_and_pictures(tmp_path):
    results = tmp_path / "out.json"
    app = make_game(tmp_path, camera=False, mode="versus", rounds=1, round_seconds=2.0,
                    results=str(results), agent_level=1)
    app.start(0.0)
    run(app, 0.0, 3.0)
    assert app.phase == "results"
    turn = app.session.turns_played[0]
    data = json.loads((tmp_path / "out-round1.json").read_text())
    assert [p["player"] for p in data["players"]] == ["p1", "agent"]
    for lane, player in zip(turn["lanes"], data["players"], strict=True):
        steps = lane["steps"]
        assert player["steps"] == len(steps) == 40  # 2 s at Pendulum's 20 steps a second
        assert player["t"] == [st["t"] for st in steps]
        assert player["series"]["torque"] == pytest.approx([st["action"][0] for st in steps], abs=1e-5)
    # the angle is the observation each action was chosen on: step 0 is the round's start
    from gesture_gym.envs import make

    obs0, _ = make("pendulum").reset(seed=turn["seed"])
    assert data["players"][1]["obs"][0] == pytest.approx(obs0.tolist(), abs=1e-6)
    rows = list(csv.DictReader((tmp_path / "out-round1.csv").open()))
    assert len(rows) == 80
    for name, size in (("out-round1.png", (1200, 800)), ("out-round1-phase.png", (1200, 640))):
        assert pygame.image.load(str(tmp_path / name)).get_size() == size
    shown = app.presenter.pictures.of(app.session)
    assert len(shown) == 2  # the results screen shows both


def test_cartpole_round_plots_without_a_phase_portrait(tmp_path):
    app = make_game(tmp_path, camera=False, mode="turns", env="cartpole", rounds=1,
                    round_seconds=0.4, agent_level=3)
    app.start(0.0)
    run(app, 0.0, 3.0)
    paths = save_round(app.session, 1, tmp_path / "r.json")
    assert set(paths) == {"plot"}
    data = json.loads((tmp_path / "r-round1.json").read_text())
    assert [p["player"] for p in data["players"]] == ["p1", "agent"]  # both turns of the round
    assert all(p["steps"] == 20 for p in data["players"])
    assert [a["label"] for a in data["axes"]] == ["pole angle", "cart position", "force"]


def test_value_overlay_reads_each_lanes_state(tmp_path):
    surf = screen()
    app = make_game(tmp_path, camera=False, mode="versus", rounds=1, round_seconds=5.0)
    app.start(0.0)
    run(app, 0.0, 1.0)
    app.command(Command.VALUE, 1.0)
    assert app.has("value")
    view = app.presenter.value_view()
    act, critic, _ = app.session.value_map()
    for dot, lane in zip(view.dots, app.session.turn.lanes, strict=True):
        obs = lane.arena.obs
        assert dot.theta == pytest.approx(float(np.arctan2(obs[1], obs[0])))
        assert dot.torque == pytest.approx(float(act(obs[None])[0, 0]), abs=1e-5)
        q = q_values(critic, obs[None].astype(np.float32), act(obs[None]))
        assert dot.value == pytest.approx(float(q[0]), abs=1e-3)
    app.draw(surf, 1.0)


def test_agent_delay_and_level_flags_are_checked_first(tmp_path, capsys):
    assert main(["play", "--headless", "--agent-delay", "soon", "--seconds", "1"]) == 2
    assert "--agent-delay takes milliseconds, 'fair' or 'me'" in capsys.readouterr().err
    assert main(["play", "--headless", "--agent-level", "9", "--seconds", "1"]) == 2
    assert "--agent-level must be 1-5 for pendulum" in capsys.readouterr().err


def test_a_delayed_agent_starts_each_turn_afresh(tmp_path):
    app = make_game(tmp_path, camera=False, mode="turns", rounds=1, round_seconds=0.5,
                    agent_delay_ms=100.0)
    assert "sees 100 ms late" in app.session.opponent.note
    app.start(0.0)
    run(app, 0.0, 3.0)
    assert app.phase == "results"


def test_the_fair_policy_plays_at_its_own_delay(tmp_path):
    from gesture_gym.errors import UserError
    from gesture_gym.game.fair import FAIR_MS
    from gesture_gym.resources import policies_dir

    fair = str(policies_dir() / "pendulum-fair.pt")
    app = make_game(tmp_path, camera=False, mode="versus", rounds=1, round_seconds=1.0, policy=fair,
                    agent_delay_ms=FAIR_MS)
    opp = app.session.opponent
    assert opp.name == "fair agent" and "sees 50 ms late" in opp.note
    app.start(0.0)
    run(app, 0.0, 2.0)
    assert app.phase == "results"
    with pytest.raises(UserError, match="--agent-delay 50"):
        make_game(tmp_path, camera=False, mode="versus", policy=fair)
    slow = str(policies_dir() / "pendulum-delay100.pt")  # trained under 100 ms: 2 steps
    app = make_game(tmp_path, camera=False, mode="versus", rounds=1, round_seconds=1.0, policy=slow,
                    agent_delay_ms=100.0)
    assert "sees 100 ms late" in app.session.opponent.note
