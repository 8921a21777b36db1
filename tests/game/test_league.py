"""The league: round-robin standings, lockstep races from the same starts, the headless command."""

from __future__ import annotations

import json
import math
import shutil
import time
from datetime import datetime
from pathlib import Path

import numpy as np
import pytest

from gesture_gym import envs
from gesture_gym.agents.evaluate import evaluate
from gesture_gym.agents.policy import load_policy
from gesture_gym.cli import main
from gesture_gym.errors import UserError
from gesture_gym.game import journal
from gesture_gym.game.league import (
    Entrant,
    LeagueResult,
    Race,
    Standing,
    agent_files,
    load_entrants,
    run_league,
    standings,
)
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

    board = tmp_path / "b.sqlite3"
    assert main(["league", str(folder), "--episodes", "1", "--scoreboard", str(board)]) == 0
    out = capsys.readouterr().out
    assert POINTS in out and WINS in out and "rating: mu - 3 sigma on pendulum" in out
    kept = {r.label: r.ordinal for r in Scoreboard(board).ratings("pendulum")}
    rows = {line.split()[1]: line.split()[-1] for line in out.splitlines()[2:] if line[:3].strip().isdigit()}
    assert rows and all(rows[name] == f"{kept[name]:.1f}" for name in rows), (rows, kept)


def test_play_league_without_policy_races_the_ladder() -> None:
    from gesture_gym.cli import build_parser
    from gesture_gym.commands.play import _agents

    args = build_parser().parse_args(["play", "--mode", "league"])
    _, files = _agents(args)
    assert [Path(f).name for f in files] == [f"pendulum-{i}.pt" for i in range(1, 6)]


# Mutants: Tests written for the mutation bench's survivors in
# gesture_gym/game's league, ladder and journal: what league.json, a ladder's ENV.json and the day's session
# records hold, checked against values computed by hand, the shipped ladders and envs stepped alone (the plot
# data's are in test_mutants_trajectory.py).


REPO = Path(__file__).resolve().parents[2]


POLICIES = REPO / "policies"


def idle(obs: np.ndarray) -> np.ndarray:
    return np.zeros(1, np.float32)


def full(obs: np.ndarray) -> np.ndarray:
    return np.ones(1, np.float32)


def alone(env_name: str, act, seed: int) -> tuple[float, int]:
    """One episode of `act` on its own env from `seed`: (return, steps)."""
    env = envs.make(env_name)
    obs, _ = env.reset(seed=seed)
    total, steps, done = 0.0, 0, False
    while not done:
        obs, r, term, trunc, _ = env.step(act(obs))
        total, steps, done = total + float(r), steps + 1, term or trunc
    env.close()
    return total, steps


def _policy_copy(folder: Path, stem: str = "ours") -> Path:
    folder.mkdir(parents=True, exist_ok=True)
    for suffix in (".pt", ".json"):
        shutil.copyfile(POLICIES / f"pendulum{suffix}", folder / f"{stem}{suffix}")
    return folder / f"{stem}.pt"


@pytest.mark.mutant
def test_agent_files_keeps_files_named_before_a_folder_and_its_upper_case_suffixes(tmp_path: Path) -> None:
    lone = tmp_path / "lone.zip"
    lone.write_bytes(b"x")
    folder = tmp_path / "class"
    folder.mkdir()
    for name in ("b.PT", "a.cleanrl_model", "c.pth", "notes.txt", "d.json"):
        (folder / name).write_bytes(b"x")
    (folder / "sub.zip").mkdir()  # a folder with an agent's suffix is not a file
    got = agent_files([lone, folder, lone])
    assert got == [lone, folder / "a.cleanrl_model", folder / "b.PT", folder / "c.pth"]


@pytest.mark.mutant
def test_agent_files_refusals_word_for_word(tmp_path: Path) -> None:
    with pytest.raises(UserError) as info:
        agent_files([tmp_path / "nowhere"])
    assert str(info.value) == (f"{tmp_path / 'nowhere'} is neither an agent file nor a folder of them: "
                               "check the path")
    with pytest.raises(UserError) as info:
        agent_files([tmp_path])
    assert str(info.value) == ("no agent files found (.pt + .json, .zip, .cleanrl_model, .pth): give files "
                               "or a folder that holds them")


@pytest.mark.mutant
def test_entrants_take_given_names_and_number_clashing_stems(tmp_path: Path) -> None:
    files = [_policy_copy(tmp_path / d) for d in ("a", "b", "c", "d")]
    entrants, refused = load_entrants(files, "pendulum", names=["Ada", "", "ours"])
    assert refused == []
    # Ada given; b's name left empty and d's not given: their stems; c asked for "ours" too
    assert [e.name for e in entrants] == ["Ada", "ours", "ours-2", "ours-3"]
    assert [e.path for e in entrants] == files
    assert {e.label for e in entrants} == {"DDPG"}
    obs = np.array([1.0, 0.0, 0.0], np.float32)
    assert np.array_equal(entrants[0].act(obs), entrants[3].act(obs))


@pytest.mark.mutant
def test_a_lane_that_ends_first_leaves_the_others_running() -> None:
    # continuous CartPole: full push right falls within a few steps, no force much later
    pusher, still = Entrant("pusher", None, "x", full), Entrant("still", None, "x", idle)
    race = Race("cartpole", [pusher, still], seed=3)
    for _ in range(600):  # a bounded run: a lane never done fails here instead of hanging
        if not race.step():
            break
    else:
        pytest.fail("the race did not end within 600 steps")
    returns = race.returns.copy()
    race.close()
    (r0, n0), (r1, n1) = alone("cartpole", full, 3), alone("cartpole", idle, 3)
    assert n0 < n1 and race.steps == n1
    assert returns.tolist() == [r0, r1]


@pytest.mark.mutant
def test_a_lane_driven_from_outside_takes_that_action_and_the_others_their_own() -> None:
    race = Race("pendulum", [Entrant("a", None, "x", idle), Entrant("b", None, "x", idle)], seed=11)
    race.step([np.array([2.0], np.float32), None])
    env = envs.make("pendulum")
    env.reset(seed=11)
    pushed = env.step(np.array([2.0], np.float32))[0]
    env.reset(seed=11)
    left = env.step(np.zeros(1, np.float32))[0]
    env.close()
    assert np.array_equal(race.obs[0], pushed) and np.array_equal(race.obs[1], left)
    assert not np.array_equal(pushed, left)
    race.close()


@pytest.mark.mutant
def test_a_race_renders_in_the_mode_asked() -> None:
    race = Race("pendulum", [Entrant("a", None, "x", idle)], seed=1, render_mode="rgb_array")
    frame = race.envs_[0].render()
    race.close()
    assert isinstance(frame, np.ndarray) and frame.ndim == 3


@pytest.mark.mutant
def test_a_difference_of_exactly_the_tie_margin_is_a_tie_and_a_shared_win() -> None:
    table = standings(["a", "b"], ["x", "y"], np.array([[1e-6, 0.0]]))
    assert [(s.name, s.points, s.wins) for s in table] == [("a", 0.5, 1), ("b", 0.5, 1)]
    table = standings(["a", "b"], ["x", "y"], np.array([[3e-6, 0.0]]))
    assert [(s.name, s.points, s.wins) for s in table] == [("a", 1.0, 1), ("b", 0.0, 0)]


@pytest.mark.mutant
def test_ranks_are_shared_only_by_equal_points_and_mean() -> None:
    everyone = standings(["a", "b", "c"], ["x"] * 3, np.array([[-5.0, -5.0, -5.0]]))
    assert [s.rank for s in everyone] == [1, 1, 1] and [s.points for s in everyone] == [1.0] * 3
    # a beats both; b and c tie on points and mean: ranks 1, 2, 2 (not 3 for c)
    table = standings(["c", "b", "a"], ["x"] * 3, np.array([[1.0, 1.0, 3.0], [1.0, 1.0, 3.0]]))
    assert [(s.name, s.rank, s.points) for s in table] == [("a", 1, 4.0), ("b", 2, 1.0), ("c", 2, 1.0)]


@pytest.mark.mutant
def test_a_standing_holds_its_lanes_figures() -> None:
    returns = np.array([[-10.0, -1.0], [-30.0, -2.0], [-20.0, -3.0]])
    b, a = standings(["a", "b"], ["A", "B"], returns)
    assert (a.name, a.label, a.mean, a.min, a.max) == ("a", "A", -20.0, -30.0, -10.0)
    assert a.std == pytest.approx(math.sqrt(200.0 / 3.0))
    assert (b.name, b.label, b.mean, b.min, b.max, b.wins, b.points) == ("b", "B", -2.0, -3.0, -1.0, 3, 3.0)


@pytest.mark.mutant
def test_a_standing_as_json_rounds_floats_to_four_places() -> None:
    s = Standing(2, "ada", "DDPG", 1.5, 3, -123.456789, 1.000049, -200.123456, -50.000051)
    assert s.to_dict() == {"rank": 2, "name": "ada", "label": "DDPG", "points": 1.5, "wins": 3,
                           "mean": -123.4568, "std": 1.0, "min": -200.1235, "max": -50.0001}


@pytest.mark.mutant
def test_league_json_field_by_field() -> None:
    created = 1_700_000_000.0
    ada = Entrant("ada", Path("agents") / "ada.pt", "DDPG", idle)
    pump = Entrant("pump", None, "classic", idle)
    result = LeagueResult("Pendulum-v1", 3, 500, [ada, pump],
                          np.array([[-100.123456, -200.0], [-300.0, -150.0], [-120.0, -130.000051]]),
                          [("bad.zip", "not a zip")], 12.3456789, created=created, seed_stride=100)
    out = result.to_dict()  # std: the population one (statistics.pstdev)
    assert datetime.strptime(out.pop("created"), "%Y-%m-%dT%H:%M:%S%z").timestamp() == created
    assert out == {
        "kind": "league", "env": "pendulum", "env_id": "Pendulum-v1", "env_kwargs": {"g": 9.81},
        "episodes": 3, "seeds": [500, 700], "seconds": 12.346,
        "standings": [
            {"rank": 1, "name": "ada", "label": "DDPG", "points": 2.0, "wins": 2, "mean": -173.3745,
             "std": 89.9047, "min": -300.0, "max": -100.1235, "file": str(Path("agents") / "ada.pt")},
            {"rank": 2, "name": "pump", "label": "classic", "points": 1.0, "wins": 1,
             "mean": -160.0, "std": 29.4392, "min": -200.0, "max": -130.0001, "file": None}],
        "returns": {"ada": [-100.1235, -300.0, -120.0], "pump": [-200.0, -150.0, -130.0001]},
        "refused": [{"file": "bad.zip", "reason": "not a zip"}],
    }
    one = LeagueResult("pendulum", 1, 7, [pump], np.array([[-1.0]]), [], 0.0)
    assert one.to_dict()["seeds"] == [7, 7]


@pytest.mark.mutant
def test_run_league_plays_episode_k_from_seed_plus_k_and_reports_progress() -> None:
    seen: list[int] = []
    entrants = [Entrant("full", None, "x", full), Entrant("idle", None, "x", idle)]
    t0 = time.perf_counter()
    result = run_league(entrants, "pendulum", 2, 40, refused=[("x.zip", "broken")], progress=seen.append)
    wall = time.perf_counter() - t0
    assert seen == [1, 2]
    expected = [[alone("pendulum", act, 40 + k)[0] for act in (full, idle)] for k in range(2)]
    assert result.returns.tolist() == expected
    assert (result.env, result.episodes, result.seed) == ("pendulum", 2, 40)
    assert result.refused == [("x.zip", "broken")]
    assert 0.0 < result.seconds <= wall


@pytest.mark.mutant
def test_run_league_starts_at_the_evaluation_seed_by_default() -> None:
    result = run_league([Entrant("full", None, "x", full)], "pendulum", 1)
    assert result.seed == 1000 and result.returns[0, 0] == alone("pendulum", full, 1000)[0]
    assert result.refused == []


@pytest.mark.mutant
def test_an_empty_league_names_the_first_three_refusals() -> None:
    refused = [("a", "r1"), ("b", "r2"), ("c", "r3"), ("d", "r4")]
    with pytest.raises(UserError) as info:
        run_league([], "pendulum", 1, refused=refused)
    assert str(info.value) == "no agent in the league could be loaded: r1; r2; r3"
    with pytest.raises(UserError) as info:
        run_league([], "pendulum", 1)
    assert str(info.value) == "no agent in the league could be loaded: "
