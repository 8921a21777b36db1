"""The agent ladder: built from snapshots of one run, levels picked by number, beat it to climb."""

from __future__ import annotations

import itertools
import json
from pathlib import Path

import pytest

from gesture_gym.cli import main
from gesture_gym.errors import UserError
from gesture_gym.game.ladder import cycle_level, game_score, ladder_dir, load_ladder, next_level, pick_level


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
