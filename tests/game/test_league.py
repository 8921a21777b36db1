"""The league: round-robin standings, lockstep races from the same starts, the headless command."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from gesture_gym.agents.evaluate import evaluate
from gesture_gym.agents.policy import load_policy
from gesture_gym.cli import main
from gesture_gym.game import journal
from gesture_gym.game.league import Race, agent_files, load_entrants, standings
from gesture_gym.game.scoreboard import Scoreboard
from gesture_gym.paths import data_dir
from tests import zoo


@pytest.fixture(scope="module")
def folder(tmp_path_factory: pytest.TempPathFactory) -> Path:
    d = tmp_path_factory.mktemp("class")
    zoo.sb3_zip("TD3", d / "ada_td3", 250, policy_kwargs={"net_arch": [64, 64]})
    zoo.cleanrl_save(d / "grace.cleanrl_model", steps=150, seed=2)
    policies = Path(__file__).resolve().parents[2] / "policies"
    for suffix in (".pt", ".json"):
        (d / f"ours{suffix}").write_bytes((policies / f"pendulum{suffix}").read_bytes())
    (d / "broken.zip").write_bytes(b"not a zip at all")
    (d / "notes.txt").write_text("not an agent")
    return d


def test_standings_points_ties_and_ranks() -> None:
    returns = np.array([[-100.0, -200.0, -100.0], [-300.0, -150.0, -300.0]])
    table = standings(["a", "b", "c"], ["x"] * 3, returns)
    by = {s.name: s for s in table}
    # episode 0: a and c tie (1/2 each) and both beat b; episode 1: b beats both, a and c tie again
    assert by["a"].points == by["c"].points == 2.0 and by["b"].points == 2.0
    assert by["b"].wins == 1 and by["a"].wins == by["c"].wins == 1
    # equal points: the better mean goes first (b -175 against a and c -200), a and c share a rank
    assert [s.name for s in table] == ["b", "a", "c"] and [s.rank for s in table] == [1, 2, 2]
    assert sum(s.points for s in table) == returns.shape[0] * 3  # 3 pairs an episode, 1 point each


def test_a_race_steps_every_lane_from_the_same_start(folder: Path) -> None:
    entrants, refused = load_entrants(agent_files([folder]), "pendulum")
    assert {e.name for e in entrants} == {"ada_td3", "grace", "ours"}
    assert [Path(f).name for f, _ in refused] == ["broken.zip"] and "not a zip" in refused[0][1]
    race = Race("pendulum", entrants, seed=7)
    assert all(np.array_equal(race.obs[0], o) for o in race.obs)
    race.step([np.array([2.0], np.float32), None, None])  # a lane can be driven from outside (a hand)
    assert race.steps == 1 and not np.array_equal(race.obs[0], race.obs[1])
    returns = race.run()
    race.close()
    assert race.steps == 200 and race.done.all()
    solo = evaluate(entrants[1].act, zoo.pendulum, 1, 7).returns[0]
    assert returns[1] == pytest.approx(solo)


def test_league_command_ranks_scores_and_keeps(folder: Path, tmp_path: Path,
                                               capsys: pytest.CaptureFixture[str]) -> None:
    board = tmp_path / "board.sqlite3"
    assert main(["league", str(folder), "--env", "pendulum", "--episodes", "3", "--json",
                 "--scoreboard", str(board), "--out", str(tmp_path / "league.json")]) == 0
    captured = capsys.readouterr()
    out = json.loads(captured.out)
    assert "skipped" in captured.err and "broken.zip" in captured.err
    assert out == {**json.loads((tmp_path / "league.json").read_text()), "session_file": out["session_file"]}
    names = [s["name"] for s in out["standings"]]
    assert sorted(names) == ["ada_td3", "grace", "ours"] and names[0] == "ours"  # the shipped one wins
    for name, file in [("ada_td3", "ada_td3.zip"), ("grace", "grace.cleanrl_model"), ("ours", "ours.pt")]:
        policy = load_policy(folder / file, "pendulum")
        expected = evaluate(policy.act, policy.make_env, 3, 1000).returns
        np.testing.assert_allclose(out["returns"][name], expected, atol=1e-3)
    assert {s["label"] for s in out["standings"]} == {"SB3 TD3", "CleanRL DDPG", "DDPG"}
    kept = Scoreboard(board).leagues()
    assert [r["name"] for r in kept[-1]] == names and kept[-1][0]["episodes"] == 3
    session = Path(out["session_file"])
    assert session.parent == journal.day_dir() and session.is_relative_to(data_dir())
    assert json.loads(session.read_text())["standings"] == out["standings"]


def test_league_refusals_are_one_line(folder: Path, tmp_path: Path,
                                      capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["league", str(tmp_path / "nowhere"), "--episodes", "2"]) == 2
    assert main(["league", str(folder), "--episodes", "0"]) == 2
    (tmp_path / "empty").mkdir()
    assert main(["league", str(tmp_path / "empty")]) == 2
    assert main(["league", str(folder / "broken.zip"), "--episodes", "1"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert all(line.startswith("gesture-gym league: ") for line in err)
    assert "no agent in the league could be loaded" in err[-1]


def test_points_and_wins_agree_in_a_league_of_one() -> None:
    (alone,) = standings(["solo"], ["DDPG"], np.array([[-100.0], [-120.0], [-90.0]]))
    assert (alone.points, alone.wins) == (0.0, 0)  # nobody beaten, so no wins either


def test_a_folder_gives_its_ladder_and_leaves_critics_out() -> None:
    from gesture_gym.resources import policies_dir

    files = agent_files([policies_dir()])
    names = {f"{f.parent.name}/{f.name}" for f in files}
    assert {f"ladder/pendulum-{i}.pt" for i in range(1, 6)} <= names
    assert not any(f.stem.endswith("-critic") for f in files)


def test_files_for_other_envs_fold_into_one_line_and_a_delayed_agent_is_told_its_delay() -> None:
    from gesture_gym.game.contest import Contest, contest_opponent
    from gesture_gym.game.league import refused_lines
    from gesture_gym.resources import policies_dir

    entrants, refused = load_entrants(agent_files([policies_dir()]), "pendulum")
    assert {"pendulum", "pendulum-5", "pendulum-1"} <= {e.name for e in entrants}
    lines = refused_lines(refused)
    (other,) = [line for line in lines if "other envs" in line]
    assert other.startswith("12 files for other envs (") and "cartpole" in other and "hvac" in other
    (delay,) = [line for line in lines if line.startswith("pendulum-delay100.pt")]
    assert "another env" not in delay and "--agent-delay 100" in delay
    contest_opponent("pendulum", Contest(delay_ms=100), str(policies_dir() / "pendulum-delay100.pt"))  # as said


def test_the_league_table_says_what_points_and_wins_are(folder: Path, tmp_path: Path,
                                                        capsys: pytest.CaptureFixture[str]) -> None:
    from gesture_gym.game.league import POINTS, WINS

    assert main(["league", str(folder), "--episodes", "1", "--scoreboard", str(tmp_path / "b.sqlite3")]) == 0
    out = capsys.readouterr().out
    assert POINTS in out and WINS in out


def test_play_league_without_policy_races_the_ladder() -> None:
    from gesture_gym.cli import build_parser
    from gesture_gym.commands.play import _agents

    args = build_parser().parse_args(["play", "--mode", "league"])
    _, files = _agents(args)
    assert [Path(f).name for f in files] == [f"pendulum-{i}.pt" for i in range(1, 6)]
