"""The agent ladder: built from snapshots of one run, levels picked by number, beat it to climb."""

from __future__ import annotations

import itertools
import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from gesture_gym.agents.policy import load_policy, policies_dir, shipped_policy
from gesture_gym.agents.snapshots import load_critic, q_values
from gesture_gym.cli import main
from gesture_gym.errors import UserError
from gesture_gym.game import journal, ladder
from gesture_gym.game.contest import (
    value_model,
    value_source,
)
from gesture_gym.game.ladder import (
    cycle_level,
    game_score,
    ladder_dir,
    ladder_row,
    load_ladder,
    next_level,
    pick_level,
)


@pytest.fixture(scope="module")
def built(tmp_path_factory) -> Path:
    root = tmp_path_factory.mktemp("ladder")
    run = root / "run"
    assert main(["train", "--env", "pendulum", "--episodes", "3", "--out", str(run), "--hidden",
                 "16", "16", "--snapshot-at", "1", "2", "--with-critic",
                 "--eval-episodes", "2"]) == 0
    assert main(["ladder", "--env", "pendulum", "--build", str(run), "--pick", "1", "2", "final",
                 "--out", str(root / "ladder")]) == 0
    return root / "ladder"


def test_build_copies_each_snapshot_with_its_figures(built: Path) -> None:
    from gesture_gym.agents.policy import load_policy
    from gesture_gym.agents.snapshots import load_critic

    levels = load_ladder("pendulum", built)
    assert [lv.level for lv in levels] == [1, 2, 3]
    assert [lv.episode for lv in levels] == [1, 2, 3]
    for lv in levels:
        policy = load_policy(lv.policy)
        assert policy.manifest["evaluation"]["mean"] == pytest.approx(lv.mean, abs=1e-3)
        assert lv.score == pytest.approx(game_score("pendulum", lv.mean), abs=0.01)
        load_critic(lv.policy, policy.manifest)  # the critic came along, checksum intact
    meta = json.loads((built / "pendulum.json").read_text())
    assert "--snapshot-at 1 2" in meta["run_command"]
    assert meta["build_command"].endswith("--pick 1 2 final")


def test_pick_level_and_its_errors(built: Path) -> None:
    assert pick_level("pendulum", 2, built).episode == 2
    assert pick_level("pendulum-gentle", 1, built).env == "pendulum"  # the family's ladder
    with pytest.raises(UserError, match="must be 1-3 for pendulum, not 7"):
        pick_level("pendulum", 7, built)
    with pytest.raises(UserError, match="no agent ladder for cstr"):
        pick_level("cstr", 1, built)


def test_a_missing_snapshot_is_refused_before_anything_is_written(built: Path, tmp_path: Path,
                                                                  capsys) -> None:
    run = built.parent / "run"
    code = main(["ladder", "--env", "pendulum", "--build", str(run), "--pick", "1", "99",
                 "--out", str(tmp_path / "l")])
    assert code == 2 and "pendulum-ep99.pt not found" in capsys.readouterr().err
    assert not (tmp_path / "l").exists()


def test_beat_it_to_climb() -> None:
    assert next_level(2, 5, human_won=True) == 3
    assert next_level(2, 5, human_won=False) is None
    assert next_level(5, 5, human_won=True) is None
    assert [cycle_level(v, 5) for v in (None, 1, 4, 5)] == [1, 2, 5, 1]


def test_game_scores() -> None:
    assert game_score("pendulum", -1210.0) == pytest.approx(0.0)
    assert game_score("pendulum", -150.0) == pytest.approx(100.0)
    assert game_score("cartpole", 250.0) == pytest.approx(50.0)


def test_shipped_ladders_span_beginner_to_master() -> None:
    assert (ladder_dir() / "pendulum.json").is_file()
    for env in ("pendulum", "cartpole"):
        levels = load_ladder(env)
        assert [lv.level for lv in levels] == [1, 2, 3, 4, 5]
        assert all(a.mean <= b.mean for a, b in itertools.pairwise(levels))
        assert levels[0].mean < levels[-1].mean
        assert all(lv.policy.is_file() for lv in levels)
    assert load_ladder("pendulum")[0].mean <= -900
    assert load_ladder("pendulum")[-1].mean >= -149.3  # the shipped agent or better
    assert load_ladder("cartpole")[-1].mean == 500.0


# Mutants: Tests written for the mutation bench's survivors in
# gesture_gym/game/contest.py: the shipped ladder's levels as the screen names them, a delay in ms and the
# fair policies trained under one, and the policy whose critic draws Pendulum's value map. The reference is
# the shipped files' own JSON.


OBS = np.array([0.3, 0.95, 0.1], np.float32)


FAIR = policies_dir() / "pendulum-fair.pt"  # trained under 1 step (50 ms) of delay


def ladder_json(env: str) -> dict:
    return json.loads((ladder.ladder_dir() / f"{env}.json").read_text())


@pytest.mark.mutant
def test_the_value_maps_policy_is_the_levels_the_agents_or_the_master():
    levels = load_ladder("pendulum")
    master = ladder.ladder_dir() / ladder_json("pendulum")["levels"][-1]["policy"]
    shipped = shipped_policy("pendulum")
    assert master == levels[-1].policy != shipped
    assert value_source("pendulum", None) == shipped  # the agent a game plays by default
    assert value_source("pendulum-gentle", None) == shipped  # Pendulum's presets play it too
    assert value_source("pendulum", levels[1]) == levels[1].policy
    assert value_source("pendulum", levels[1], str(levels[2].policy)) == levels[1].policy
    assert value_source("pendulum", None, str(levels[2].policy)) == levels[2].policy
    assert value_source("pendulum", None, str(FAIR)) == master  # it has no critic
    assert value_source("cartpole", levels[1]) is None and value_source("cstr", None) is None


@pytest.mark.mutant
def test_the_value_model_is_that_policys_actor_and_critic():
    levels = load_ladder("pendulum")
    act, critic = value_model(levels[2].policy)
    policy = load_policy(levels[2].policy)
    obs = np.stack([OBS, -OBS])
    np.testing.assert_array_equal(act(obs), policy.act(obs))
    own = load_critic(levels[2].policy, policy.manifest)
    other = load_critic(levels[0].policy, load_policy(levels[0].policy).manifest)
    q = q_values(critic, obs, act(obs))
    np.testing.assert_array_equal(q, q_values(own, obs, act(obs)))
    assert not np.allclose(q, q_values(other, obs, act(obs)))


# Mutants: Tests written for the mutation bench's survivors in
# gesture_gym/game's league, ladder and journal: what league.json, a ladder's ENV.json and the day's session
# records hold, checked against values computed by hand, the shipped ladders and envs stepped alone (the plot
# data's are in test_mutants_trajectory.py).


REPO = Path(__file__).resolve().parents[2]


def _manifest(**selection) -> dict:
    return {"evaluation": {"mean": 250.123456, "std": 12.345678, "min": 3.14159265, "episodes": 100,
                           "seed": 1000, "max": 500.0},
            "training": {"episodes": 30}, **({"selection": selection} if selection else {})}


@pytest.fixture
def data(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    monkeypatch.setenv("GESTURE_GYM_DATA", str(tmp_path))
    return tmp_path


@pytest.mark.mutant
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


@pytest.mark.mutant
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


@pytest.mark.mutant
def test_an_unreadable_ladder_is_named_with_what_to_do(tmp_path: Path) -> None:
    (tmp_path / "pendulum.json").write_text('{"levels": [{"level": 1}]}')
    with pytest.raises(UserError) as info:
        load_ladder("pendulum", tmp_path)
    assert str(info.value) == (f"{tmp_path / 'pendulum.json'} is not a readable ladder (KeyError): "
                               "restore it from the repository")


@pytest.mark.mutant
def test_a_ladder_row_by_hand() -> None:
    row = ladder_row(2, "cartpole-2.pt", _manifest(episode=7), "cartpole")
    assert row == {"level": 2, "policy": "cartpole-2.pt", "episode": 7, "mean": 250.123, "std": 12.346,
                   "min": 3.142, "episodes": 100, "seed": 1000, "score": 50.02}  # 100 * 250.12 / 500
    # the run's last episode where no snapshot was selected, or the selection names none
    assert ladder_row(2, "p.pt", _manifest(), "cartpole")["episode"] == 30
    assert ladder_row(2, "p.pt", _manifest(rule="the end of training"), "cartpole")["episode"] == 30


@pytest.mark.mutant
@pytest.mark.parametrize("env", ["pendulum", "cartpole"])
def test_each_shipped_ladder_row_is_its_policy_manifests_figures(env: str) -> None:
    meta = json.loads((ladder_dir() / f"{env}.json").read_text())
    for row in meta["levels"]:
        manifest = json.loads((ladder_dir() / row["policy"]).with_suffix(".json").read_text())
        rebuilt = ladder_row(row["level"], row["policy"], manifest, env)
        assert rebuilt == {k: v for k, v in row.items() if k != "command"}
        assert rebuilt["score"] == pytest.approx(game_score(env, manifest["evaluation"]["mean"]), abs=0.005)


@pytest.mark.mutant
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
