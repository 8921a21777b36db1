"""Pins the game's `report()` and replay's results.json to bytes recorded before the scenes refactor
(#8): a clip, a seed and a few scripted keys must give byte-identical JSON after any reorganisation.

Regenerate (only when a change of behaviour is meant): GESTURE_GYM_WRITE_PINS=1 pytest tests/test_pin.py
"""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from gesture_gym.cli import main

CLIP = "one_hand_open_close.mp4"
GOLDEN = Path(__file__).parent / "golden"
PLAY = ["--env", "pendulum", "--mode", "versus", "--rounds", "2", "--round-seconds", "3", "--seed", "3",
        "--press", "s@1", "--press", "space@4", "--press", "space@5", "--press", "space@5.5",
        "--press", "h@6", "--press", "h@6.5", "--press", "f3@7", "--press", "type:Ada@12.5",
        "--press", "enter@12.7", "--seconds", "13.5"]


def _check(name: str, data: bytes) -> None:
    path = GOLDEN / name
    if os.environ.get("GESTURE_GYM_WRITE_PINS"):
        path.write_bytes(data)
    assert data == path.read_bytes(), f"{name} changed: diff it against tests/golden/{name}"


def test_play_report_is_pinned(demo_clip, model_path, tmp_path):
    out = tmp_path / "play.json"
    argv = ["play", "--headless", "--video", str(demo_clip), *PLAY, "--results", str(out),
            "--scoreboard", str(tmp_path / "s.sqlite3"), "--model", str(model_path)]
    assert main(argv) == 0
    # the shipped copy (assets/demo_open_close.mp4) is the same clip under another name
    _check("play_versus_open_close.json", out.read_bytes().replace(demo_clip.name.encode(), CLIP.encode()))


@pytest.mark.parametrize("env", ["pendulum", "cartpole"])
def test_replay_results_are_pinned(demo_clip, model_path, tmp_path, env):
    argv = ["replay", str(demo_clip), "--env", env, "--seed", "7", "--out", str(tmp_path),
            "--model", str(model_path), "--no-video"]
    assert main(argv) == 0
    data = (tmp_path / "results.json").read_bytes().replace(str(demo_clip).encode(), CLIP.encode())
    _check(f"replay_{env}_open_close.json", data)
