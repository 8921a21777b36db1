"""`play --dataset NAME` (#28): each finished turn's human lanes are in the dataset as the turn ends, so a
game killed with SIGKILL loses at most the turn in progress; a turn played again (R) is taken back."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

minari = pytest.importorskip("minari", reason="datasets need Minari: pip install -e '.[dev]'")

from gesture_gym.datasets import store  # noqa: E402
from gesture_gym.play.keep_play import PlayKept  # noqa: E402

REPO = Path(__file__).resolve().parents[2]


@pytest.fixture()
def data(tmp_path, monkeypatch) -> Path:
    """A data folder of this test's own, and Minari pointed at its datasets folder."""
    monkeypatch.setenv("GESTURE_GYM_DATA", str(tmp_path / "data"))
    monkeypatch.setenv("MINARI_DATASETS_PATH", str(tmp_path / "data" / "datasets"))
    return tmp_path / "data"


def _turn(seed: int):
    """A finished solo CartPole turn of two episodes, played by a fixed hand-like action."""
    from gesture_gym.game.controllers import Decision
    from gesture_gym.game.match import solo_turn

    turn = solo_turn("cartpole", seed=seed)
    turn.use("p1", Decision(np.array([0.3], np.float32), 0.3, "tracking", True))
    while len(turn.lanes[0].arena.episodes) < 3:
        turn.advance(turn.elapsed)
    return turn


def _episodes(name: str) -> list[dict]:
    return store.episode_metadata(store.open_dataset(name))


def test_each_turn_is_in_the_dataset_as_it_ends_and_a_turn_played_again_leaves_it(data):
    other, game = PlayKept("lesson", "cartpole"), PlayKept("lesson", "cartpole")
    first = _turn(0)
    assert other.add_turn(2, first, {"p1": "Bea"}, {"p1": "position"}) == 2  # another game's turn 2
    assert game.add_turn(1, _turn(1), {"p1": "Ada"}, {"p1": "position"}) == 2
    assert [m["turn"] for m in _episodes("lesson")] == [2, 2, 1, 1]  # written at once, not on quitting
    assert game.add_turn(2, _turn(2), {"p1": "Ada"}, {"p1": "position"}) == 2
    assert store.info("lesson").episodes == 6
    game.undo(2)  # R on turn 2's banner: it is played again
    metas = _episodes("lesson")
    assert [(m["player"], m["turn"]) for m in metas] == [("Bea", 2)] * 2 + [("Ada", 1)] * 2
    assert [m["id"] for m in metas] == [0, 1, 2, 3]
    ds = minari.load_dataset("lesson-v0")
    kept = first.lanes[0].transitions.episodes
    assert np.array_equal(ds[0].actions.ravel(), np.ravel(kept[0].actions))  # the other game's, untouched
    assert game.add_turn(2, _turn(3), {"p1": "Ada"}, {"p1": "position"}) == 2
    assert game.write() == 6 - 2  # turns 1 and 2 (the second playing), two episodes each
    game.undo(1), other.undo(2)
    assert not (data / "datasets" / "lesson-v0").exists() or store.info("lesson").episodes == 2
    assert [(m["player"], m["turn"]) for m in _episodes("lesson")] == [("Ada", 2)] * 2


def test_a_game_killed_mid_match_keeps_the_turns_it_finished(data, tmp_path):
    argv = [sys.executable, "-m", "gesture_gym", "play", "--headless", "--video", "demo", "--mode", "solo",
            "--rounds", "6", "--round-seconds", "2", "--countdown", "0", "--dataset", "killed", "--name", "Ada",
            "--results", str(tmp_path / "never.json")]
    proc = subprocess.Popen(argv, cwd=REPO, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                            env=os.environ.copy())
    try:
        deadline = time.monotonic() + 240
        while proc.poll() is None and time.monotonic() < deadline:
            if (data / "datasets" / "killed-v0").exists() and store.info("killed").episodes >= 1:
                break
            time.sleep(0.2)
        assert proc.poll() is None, f"the game ended before a turn was kept: {proc.stderr.read()[-600:]}"
        proc.send_signal(signal.SIGKILL)  # mid-match: no quitting, no finally
        proc.wait()
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
        proc.stderr.close()
    assert proc.returncode == -signal.SIGKILL and not (tmp_path / "never.json").exists()
    with store.locked():
        pass  # what the next command does first: a half-swapped dataset is put back
    ds = minari.load_dataset("killed-v0")
    metas = store.episode_metadata(store.open_dataset("killed"))
    assert 1 <= ds.total_episodes < 6  # the finished turns, not the one the kill cut
    assert [m["turn"] for m in metas] == list(range(1, ds.total_episodes + 1))  # one episode a turn
    assert all(m["player"] == "Ada" and m["source"] == "play" for m in metas)
    assert all(len(ds[i].actions) == m["total_steps"] == 40 for i, m in enumerate(metas))  # 2 s, dt 0.05
    assert sorted(p.name for p in (data / "datasets").iterdir()) == [".lock", "killed-v0"]
