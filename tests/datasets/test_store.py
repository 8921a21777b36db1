"""Datasets of human play (#28): replays and games append Minari datasets that Minari itself reads, with
the replay's actions exactly; a damaged or foreign dataset is one line; a killed write loses nothing."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import numpy as np
import pytest

minari = pytest.importorskip("minari", reason="datasets need Minari: pip install -e '.[dev]'")

from gesture_gym import envs  # noqa: E402
from gesture_gym.cli import main  # noqa: E402
from gesture_gym.datasets import store  # noqa: E402
from gesture_gym.replay.run import ReplayOptions, run_replay  # noqa: E402

ASSETS = Path(__file__).resolve().parents[2] / "assets"
CLIPS = [ASSETS / "demo_open_close.mp4", ASSETS / "truth" / "roll_sweep.mp4",
         ASSETS / "truth" / "position_sweep.mp4"]


@pytest.fixture()
def data(tmp_path, monkeypatch) -> Path:
    """A data folder of this test's own, and Minari pointed at its datasets folder."""
    monkeypatch.setenv("GESTURE_GYM_DATA", str(tmp_path / "data"))
    monkeypatch.setenv("MINARI_DATASETS_PATH", str(tmp_path / "data" / "datasets"))
    return tmp_path / "data"


def _one_line_exit_2(argv: list[str], capsys, *words: str) -> str:
    assert main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1, err
    for w in words:
        assert w in err[0], err[0]
    return err[0]


def _episodes_of(results: dict) -> list[list[dict]]:
    steps = results["steps"]
    return [[s for s in steps if s["episode"] == j] for j in range(len(results["episodes"]))]


def test_replays_of_the_shipped_clips_make_a_dataset_minari_reads_with_their_actions(data, tmp_path):
    results = []
    for i, clip in enumerate(CLIPS):
        r = run_replay(ReplayOptions(video=str(clip), out=str(tmp_path / f"r{i}"), write_video=False,
                                     seed=10 * i, dataset="shipped", progress=False))
        assert json.loads((tmp_path / f"r{i}" / "results.json").read_text()) == r
        results.append(r)
    ds = minari.load_dataset("shipped-v0")  # Minari's own reader, from MINARI_DATASETS_PATH
    wanted = [(r, ep, steps) for r in results for ep, steps in zip(r["episodes"], _episodes_of(r), strict=True)]
    assert ds.total_episodes == len(wanted) and ds.total_steps == sum(len(r["steps"]) for r in results)
    assert ds.env_spec.id == "Pendulum-v1" and ds.env_spec.kwargs["g"] == 9.81
    metas = list(ds.storage.get_episode_metadata(range(ds.total_episodes)))
    env = envs.make("pendulum")
    for episode, meta, (r, ep, steps) in zip(ds.iterate_episodes(), metas, wanted, strict=True):
        assert meta["seed"] == ep["seed"] and meta["player"] == Path(r["video"]).stem
        assert (meta["mapping"], meta["source"], meta["clip"]) == ("roll", "replay", Path(r["video"]).name)
        assert [[round(float(a), 6) for a in act] for act in episode.actions] == [s["action"] for s in steps]
        assert [round(float(x), 6) for x in episode.rewards] == [s["reward"] for s in steps]
        assert len(episode.observations) == len(steps) + 1
        assert bool(episode.truncations[-1]) == (ep["truncated"] or not ep["terminated"])
        obs, _ = env.reset(seed=ep["seed"])  # the observations are the env's own, step by step
        assert np.array_equal(episode.observations[0], obs)
        for k, action in enumerate(episode.actions):
            obs, reward, *_ = env.step(action)
            assert np.array_equal(episode.observations[k + 1], obs) and reward == episode.rewards[k]
    env.close()


def test_a_lesson_appends_and_the_dataset_commands_list_show_merge_delete(data, tmp_path, capsys):
    marks = tmp_path / "demo.npz"
    run_replay(ReplayOptions(video=str(CLIPS[0]), out=str(tmp_path / "a"), write_video=False,
                             keep_landmarks=str(marks), dataset="monday", progress=False))
    argv = ["replay", str(marks), "--no-video", "--out", str(tmp_path / "b"), "--seed", "7"]
    assert main([*argv, "--dataset", "monday", "--player", "Ada"]) == 0
    assert "2 episodes added to dataset 'monday'" in capsys.readouterr().err
    assert main([*argv, "--dataset", "tuesday", "--player", "Bea"]) == 0
    capsys.readouterr()
    assert main(["dataset", "show", "monday", "--json"]) == 0
    shown = json.loads(capsys.readouterr().out)
    assert [r["player"] for r in shown["rows"]] == ["demo_open_close"] * 2 + ["Ada"] * 2
    assert [r["seed"] for r in shown["rows"]] == [0, 1, 7, 8] and shown["episodes"] == 4
    assert main(["dataset", "merge", "monday", "tuesday", "--into", "week"]) == 0
    assert "week: 6 episodes" in capsys.readouterr().out
    week = minari.load_dataset("week-v0")
    players = [m["player"] for m in week.storage.get_episode_metadata(range(6))]
    assert players == ["demo_open_close"] * 2 + ["Ada"] * 2 + ["Bea"] * 2
    assert [m["seed"] for m in week.storage.get_episode_metadata(range(6))] == [0, 1, 7, 8, 7, 8]
    assert np.array_equal(week[4].actions, minari.load_dataset("tuesday-v0")[0].actions)
    assert main(["dataset", "list"]) == 0
    listed = capsys.readouterr().out
    assert all(n in listed for n in ("monday", "tuesday", "week")) and "pendulum" in listed
    assert main(["dataset", "delete", "tuesday"]) == 0
    capsys.readouterr()
    assert store.names() == ["monday", "week"] and not (data / "datasets" / "tuesday-v0").exists()
    _one_line_exit_2(["dataset", "delete", "tuesday"], capsys, "no dataset 'tuesday'", "dataset list")
    _one_line_exit_2(["dataset", "merge", "monday", "--into", "monday"], capsys, "also a source")
    _one_line_exit_2(["dataset", "show", "a/b"], capsys, "dataset name")
    # another env's play is refused before any work, leaving the dataset as it was
    _one_line_exit_2([*argv[:-2], "--env", "cartpole", "--dataset", "monday"], capsys, "holds pendulum play")
    assert store.info("monday").episodes == 4


def _lesson(data: Path, name: str, lessons: int = 1) -> None:
    """Append `lessons` two-episode lessons of CartPole played by a fixed hand-like action sequence."""
    from gesture_gym.datasets import Played, save_lane
    from gesture_gym.game.controllers import Decision
    from gesture_gym.game.match import solo_turn

    for i in range(lessons):
        turn = solo_turn("cartpole", seed=i)
        turn.use("p1", Decision(np.array([0.3], np.float32), 0.3, "tracking", True))
        while len(turn.lanes[0].arena.episodes) < 3:
            turn.advance(turn.elapsed)  # one step: the one due now
        save_lane(name, "cartpole", turn.lanes[0], Played(f"p{i}", "position", "replay"))
        turn.close()


def test_a_damaged_or_foreign_dataset_is_one_line(data, capsys):
    _lesson(data, "good")
    _lesson(data, "cut")
    part = next((data / "datasets" / "cut-v0" / "data" / "1").glob("*.arrow"))
    part.write_bytes(part.read_bytes()[:40])
    _lesson(data, "nometa")
    (data / "datasets" / "nometa-v0" / "data" / "metadata.json").write_text("{not json")
    with pytest.warns(UserWarning):  # Minari's own dataset, not ours
        minari.create_dataset_from_buffers("theirs-v0", [], env="CartPole-v1", data_format="arrow")
    assert main(["dataset", "show", "good"]) == 0
    capsys.readouterr()
    _one_line_exit_2(["dataset", "show", "cut"], capsys, "damaged", "dataset delete cut")
    _one_line_exit_2(["dataset", "show", "nometa"], capsys, "damaged")
    _one_line_exit_2(["dataset", "show", "theirs"], capsys, "not written by gesture-gym")
    _one_line_exit_2(["replay", str(CLIPS[0]), "--env", "cartpole", "--dataset", "theirs", "--out",
                      str(data / "o")], capsys, "not written by gesture-gym")
    assert not (data / "o" / "results.json").exists()  # refused before the replay ran


def test_a_swap_killed_between_its_renames_is_put_right(data):
    _lesson(data, "class", lessons=2)
    base = data / "datasets"
    os.rename(base / "class-v0", base / ".old-class-v0.1234")  # the state a kill leaves there
    (base / ".staging-x1").mkdir()
    assert store.info("class").episodes == 4  # the next command finds it whole
    assert sorted(p.name for p in base.iterdir()) == [".lock", "class-v0"]


WRITER = textwrap.dedent("""
    import sys
    sys.path.insert(0, sys.argv[1])
    from tests.datasets.test_store import _lesson
    from pathlib import Path
    import os
    print("ready", flush=True)
    for i in range(1000):
        _lesson(Path(os.environ["GESTURE_GYM_DATA"]), "killed")
        print(i, flush=True)
""")


def test_a_write_killed_at_any_moment_leaves_whole_lessons(data):
    repo = Path(__file__).resolve().parents[2]
    for wait in (0.0, 0.35, 0.8):
        proc = subprocess.Popen([sys.executable, "-c", WRITER, str(repo)], stdout=subprocess.PIPE, text=True,
                                env=os.environ.copy())
        lines = [proc.stdout.readline()]
        while len(lines) < 3:  # two lessons written by this writer, then kill it mid-way through more
            lines.append(proc.stdout.readline())
        time.sleep(wait)
        proc.send_signal(signal.SIGKILL)
        proc.wait()
        proc.stdout.close()
        with store.locked():
            pass  # what the next command does first: a half-swapped dataset is put back
        ds = store.open_dataset("killed")
        assert ds.total_episodes % 2 == 0 and ds.total_episodes >= 4
        metas = store.episode_metadata(ds)
        assert [m["id"] for m in metas] == list(range(ds.total_episodes))
        eps = zip(ds.iterate_episodes(), metas, strict=True)
        assert all(len(e.actions) == m["total_steps"] for e, m in eps)
    assert minari.load_dataset("killed-v0").total_episodes == ds.total_episodes


def test_play_dataset_keeps_the_hands_lane_of_a_headless_game(data, tmp_path, capsys):
    out = tmp_path / "play.json"
    assert main(["play", "--headless", "--video", "demo", "--mode", "versus", "--dataset", "game",
                 "--name", "Ada", "--results", str(out)]) == 0
    assert "1 episode added to dataset 'game'" in capsys.readouterr().err
    result = json.loads(out.read_text())
    lanes = [lane for t in result["turns"] for lane in t["lanes"] if lane["owner"] == "p1"]
    ds = minari.load_dataset("game-v0")
    assert ds.total_episodes == len(lanes) == 1  # the agent's lane is not human play
    [meta] = ds.storage.get_episode_metadata([0])
    assert (meta["player"], meta["source"], meta["mapping"]) == ("Ada", "play", "roll")
    got = [[round(float(a), 6) for a in act] for act in ds[0].actions]
    assert got == [s["action"] for s in lanes[0]["steps"]]
