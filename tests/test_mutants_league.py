"""Tests written for the mutation bench's survivors in gesture_gym/game's league, ladder and journal: what
league.json, a ladder's ENV.json and the day's session records hold, checked against values computed
by hand, the shipped ladders and envs stepped alone (the plot data's are in test_mutants_trajectory.py)."""

from __future__ import annotations

import json
import math
import os
import shutil
import subprocess
import sys
import time
from datetime import date, datetime
from pathlib import Path

import numpy as np
import pytest

from gesture_gym import envs
from gesture_gym.errors import UserError
from gesture_gym.game import journal
from gesture_gym.game.ladder import game_score, ladder_dir, ladder_row, load_ladder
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

REPO = Path(__file__).resolve().parents[1]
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


# --- league: which files, what names ---------------------------------------------------------------

def _policy_copy(folder: Path, stem: str = "ours") -> Path:
    folder.mkdir(parents=True, exist_ok=True)
    for suffix in (".pt", ".json"):
        shutil.copyfile(POLICIES / f"pendulum{suffix}", folder / f"{stem}{suffix}")
    return folder / f"{stem}.pt"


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


def test_agent_files_refusals_word_for_word(tmp_path: Path) -> None:
    with pytest.raises(UserError) as info:
        agent_files([tmp_path / "nowhere"])
    assert str(info.value) == (f"{tmp_path / 'nowhere'} is neither an agent file nor a folder of them: "
                               "check the path")
    with pytest.raises(UserError) as info:
        agent_files([tmp_path])
    assert str(info.value) == ("no agent files found (.pt + .json, .zip, .cleanrl_model, .pth): give files "
                               "or a folder that holds them")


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


# --- league: a race --------------------------------------------------------------------------------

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


def test_a_race_renders_in_the_mode_asked() -> None:
    race = Race("pendulum", [Entrant("a", None, "x", idle)], seed=1, render_mode="rgb_array")
    frame = race.envs_[0].render()
    race.close()
    assert isinstance(frame, np.ndarray) and frame.ndim == 3


# --- league: standings -----------------------------------------------------------------------------

def test_a_difference_of_exactly_the_tie_margin_is_a_tie_and_a_shared_win() -> None:
    table = standings(["a", "b"], ["x", "y"], np.array([[1e-6, 0.0]]))
    assert [(s.name, s.points, s.wins) for s in table] == [("a", 0.5, 1), ("b", 0.5, 1)]
    table = standings(["a", "b"], ["x", "y"], np.array([[3e-6, 0.0]]))
    assert [(s.name, s.points, s.wins) for s in table] == [("a", 1.0, 1), ("b", 0.0, 0)]


def test_ranks_are_shared_only_by_equal_points_and_mean() -> None:
    everyone = standings(["a", "b", "c"], ["x"] * 3, np.array([[-5.0, -5.0, -5.0]]))
    assert [s.rank for s in everyone] == [1, 1, 1] and [s.points for s in everyone] == [1.0] * 3
    # a beats both; b and c tie on points and mean: ranks 1, 2, 2 (not 3 for c)
    table = standings(["c", "b", "a"], ["x"] * 3, np.array([[1.0, 1.0, 3.0], [1.0, 1.0, 3.0]]))
    assert [(s.name, s.rank, s.points) for s in table] == [("a", 1, 4.0), ("b", 2, 1.0), ("c", 2, 1.0)]


def test_a_standing_holds_its_lanes_figures() -> None:
    returns = np.array([[-10.0, -1.0], [-30.0, -2.0], [-20.0, -3.0]])
    b, a = standings(["a", "b"], ["A", "B"], returns)
    assert (a.name, a.label, a.mean, a.min, a.max) == ("a", "A", -20.0, -30.0, -10.0)
    assert a.std == pytest.approx(math.sqrt(200.0 / 3.0))
    assert (b.name, b.label, b.mean, b.min, b.max, b.wins, b.points) == ("b", "B", -2.0, -3.0, -1.0, 3, 3.0)


def test_a_standing_as_json_rounds_floats_to_four_places() -> None:
    s = Standing(2, "ada", "DDPG", 1.5, 3, -123.456789, 1.000049, -200.123456, -50.000051)
    assert s.to_dict() == {"rank": 2, "name": "ada", "label": "DDPG", "points": 1.5, "wins": 3,
                           "mean": -123.4568, "std": 1.0, "min": -200.1235, "max": -50.0001}


# --- league: league.json ---------------------------------------------------------------------------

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


def test_run_league_starts_at_the_evaluation_seed_by_default() -> None:
    result = run_league([Entrant("full", None, "x", full)], "pendulum", 1)
    assert result.seed == 1000 and result.returns[0, 0] == alone("pendulum", full, 1000)[0]
    assert result.refused == []


def test_an_empty_league_names_the_first_three_refusals() -> None:
    refused = [("a", "r1"), ("b", "r2"), ("c", "r3"), ("d", "r4")]
    with pytest.raises(UserError) as info:
        run_league([], "pendulum", 1, refused=refused)
    assert str(info.value) == "no agent in the league could be loaded: r1; r2; r3"
    with pytest.raises(UserError) as info:
        run_league([], "pendulum", 1)
    assert str(info.value) == "no agent in the league could be loaded: "


# --- ladder ----------------------------------------------------------------------------------------

def test_game_scores_by_hand() -> None:
    # pendulum-gentle on its own anchors (-1089 doing nothing, -84 the best)
    assert game_score("pendulum-gentle", -84.0) == pytest.approx(100.0)
    assert game_score("pendulum-gentle", -586.5) == pytest.approx(50.0)
    # a pendulum variant without anchors of its own falls back on Pendulum's (-1210, -150)
    assert game_score("pendulum-long", -680.0) == pytest.approx(50.0)
    assert game_score("cartpole-gentle", 125.0) == pytest.approx(25.0)
    with pytest.raises(ValueError) as info:
        game_score("cstr", 1.0)
    assert str(info.value) == "no game score for cstr"


def test_a_missing_ladder_lists_the_envs_that_have_one(tmp_path: Path) -> None:
    for name in ("pendulum.json", "pendulum-1.json", "cartpole.json", "notes.txt"):
        (tmp_path / name).write_text("{}")
    with pytest.raises(UserError) as info:
        load_ladder("cstr", tmp_path)
    assert str(info.value) == ("no agent ladder for cstr: levels exist for cartpole, pendulum; "
                               "drop --agent-level")
    (tmp_path / "empty").mkdir()
    with pytest.raises(UserError) as info:
        load_ladder("cstr", tmp_path / "empty")
    assert str(info.value) == "no agent ladder for cstr: levels exist for no env; drop --agent-level"


def test_an_unreadable_ladder_is_named_with_what_to_do(tmp_path: Path) -> None:
    (tmp_path / "pendulum.json").write_text('{"levels": [{"level": 1}]}')
    with pytest.raises(UserError) as info:
        load_ladder("pendulum", tmp_path)
    assert str(info.value) == (f"{tmp_path / 'pendulum.json'} is not a readable ladder (KeyError): "
                               "restore it from the repository")


def _manifest(**selection) -> dict:
    return {"evaluation": {"mean": 250.123456, "std": 12.345678, "min": 3.14159265, "episodes": 100,
                           "seed": 1000, "max": 500.0},
            "training": {"episodes": 30}, **({"selection": selection} if selection else {})}


def test_a_ladder_row_by_hand() -> None:
    row = ladder_row(2, "cartpole-2.pt", _manifest(episode=7), "cartpole")
    assert row == {"level": 2, "policy": "cartpole-2.pt", "episode": 7, "mean": 250.123, "std": 12.346,
                   "min": 3.142, "episodes": 100, "seed": 1000, "score": 50.02}  # 100 * 250.12 / 500
    # the run's last episode where no snapshot was selected, or the selection names none
    assert ladder_row(2, "p.pt", _manifest(), "cartpole")["episode"] == 30
    assert ladder_row(2, "p.pt", _manifest(rule="the end of training"), "cartpole")["episode"] == 30


@pytest.mark.parametrize("env", ["pendulum", "cartpole"])
def test_each_shipped_ladder_row_is_its_policy_manifests_figures(env: str) -> None:
    meta = json.loads((ladder_dir() / f"{env}.json").read_text())
    for row in meta["levels"]:
        manifest = json.loads((ladder_dir() / row["policy"]).with_suffix(".json").read_text())
        rebuilt = ladder_row(row["level"], row["policy"], manifest, env)
        assert rebuilt == {k: v for k, v in row.items() if k != "command"}
        assert rebuilt["score"] == pytest.approx(game_score(env, manifest["evaluation"]["mean"]), abs=0.005)


# --- journal: the day's session records ------------------------------------------------------------

@pytest.fixture
def data(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    monkeypatch.setenv("GESTURE_GYM_DATA", str(tmp_path))
    return tmp_path


def test_day_start_is_local_midnight() -> None:
    assert journal.day_start("2026-03-09") == datetime(2026, 3, 9).timestamp()
    assert journal.day_start() == datetime.combine(date.today(), datetime.min.time()).timestamp()


def test_a_record_is_named_by_its_local_time_and_numbered_on_a_clash(data: Path) -> None:
    when = datetime(2026, 3, 9, 14, 5, 7).timestamp()
    paths = [journal.record("league", {"n": i}, when) for i in range(3)]
    folder = data / "sessions" / "2026-03-09"
    assert paths == [folder / "140507-league.json", folder / "140507-league-2.json",
                     folder / "140507-league-3.json"]
    assert [json.loads(p.read_text()) for p in paths] == [{"kind": "league", "n": i} for i in range(3)]


def test_a_record_without_a_time_is_todays_now(data: Path) -> None:
    before = time.time()
    path = journal.record("match", {"score": 1})
    after = time.time()
    assert path.parent == data / "sessions" / date.today().isoformat()
    stamp = datetime.combine(date.today(), datetime.strptime(path.name[:6], "%H%M%S").time()).timestamp()
    assert int(before) - 1 <= stamp <= after and path.name.endswith("-match.json")


def test_records_of_a_day_oldest_first_by_kind_skipping_unreadable_ones(data: Path) -> None:
    day = "2026-03-09"
    at = [datetime(2026, 3, 9, 9, m).timestamp() for m in (0, 10, 20, 30)]
    first = journal.record("league", {"n": 1}, at[0])
    match = journal.record("match", {"n": 2}, at[1])
    folder = first.parent
    (folder / "091500-broken.json").write_text("{not json")
    (folder / "091600-list.json").write_text("[1, 2]")
    (folder / "notes.txt").write_text('{"kind": "league"}')
    last = journal.record("league", {"n": 3}, at[3])
    assert journal.records(day) == [(first, {"kind": "league", "n": 1}), (match, {"kind": "match", "n": 2}),
                                    (last, {"kind": "league", "n": 3})]
    assert journal.records(day, "league") == [(first, {"kind": "league", "n": 1}),
                                              (last, {"kind": "league", "n": 3})]
    assert journal.records(day, "eval") == []
    assert journal.records("2001-01-01") == []
    assert journal.records() == []  # today: nothing yet
    today = journal.record("match", {"n": 4})
    assert journal.records() == [(today, {"kind": "match", "n": 4})]


def test_records_and_ladders_are_read_as_utf8_whatever_the_locale(data: Path) -> None:
    """A record or ladder holding non-ASCII text (a student's name) reads the same under a C locale."""
    tmp_path = data
    day = tmp_path / "sessions" / "2026-03-09"
    day.mkdir(parents=True)
    (day / "090000-match.json").write_bytes('{"kind": "match", "player": "Zoë"}'.encode())
    ladder = tmp_path / "ladder"
    ladder.mkdir()
    (ladder / "pendulum.json").write_bytes(json.dumps({"note": "Zoë", "levels": [
        {"level": 1, "policy": "p.pt", "episode": 3, "mean": -1.0, "std": 0.0, "score": 1.0}]},
        ensure_ascii=False).encode())
    assert journal.records("2026-03-09")[0][1]["player"] == "Zoë"  # here, and in a C locale:
    assert load_ladder("pendulum", ladder)[0].episode == 3
    code = ("from pathlib import Path; from gesture_gym.game import journal; "
            "from gesture_gym.game.ladder import load_ladder;"
            "print(journal.records('2026-03-09')[0][1]['player'].encode()); "
            f"print(load_ladder('pendulum', Path({str(ladder)!r}))[0].episode)")
    env = {**os.environ, "GESTURE_GYM_DATA": str(tmp_path), "LC_ALL": "C", "LANG": "C",
           "PYTHONUTF8": "0", "PYTHONCOERCECLOCALE": "0", "PYTHONIOENCODING": "ascii"}
    run = subprocess.run([sys.executable, "-c", code], cwd=REPO,
                         env=env, capture_output=True, text=True, timeout=60)
    assert run.returncode == 0, run.stderr
    assert run.stdout.split() == ["b'Zo\\xc3\\xab'", "3"]
