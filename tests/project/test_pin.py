"""Pins the game's `report()` and replay's results.json to bytes recorded before the scenes refactor
(#8): a clip, a seed and a few scripted keys must give byte-identical JSON after any reorganisation.

Regenerate (only when a change of behaviour is meant): GESTURE_GYM_WRITE_PINS=1 pytest tests/project/test_pin.py

Bytes are equal on the CPU that recorded them. On another CPU family the agent's MLP rounds in its last
float bits (torch's MKL kernels: AVX2 here, AVX-512 where the pins were made; -228.704252 against
-228.704251): there every key, string, integer and list length must still be equal and each float within
FLOAT_TOL of the pin.
"""

from __future__ import annotations

import json
import math
import os
from pathlib import Path

import pytest

from gesture_gym.cli import main

CLIP = "one_hand_open_close.mp4"
GOLDEN = Path(__file__).resolve().parents[1] / "golden"
PLAY = ["--env", "pendulum", "--mode", "versus", "--rounds", "2", "--round-seconds", "3", "--seed", "3",
        "--press", "s@1", "--press", "space@4", "--press", "space@5", "--press", "space@5.5",
        "--press", "h@6", "--press", "h@6.5", "--press", "f3@7", "--press", "type:Ada@12.5",
        "--press", "enter@12.7", "--seconds", "13.5"]


FLOAT_TOL = {"rel_tol": 1e-5, "abs_tol": 5e-5}


def _differences(got: object, want: object, where: str = "") -> list[str]:
    """Where got and want differ: anything but a float exactly, a float beyond FLOAT_TOL."""
    if isinstance(want, float) or isinstance(got, float):
        ok = isinstance(got, float) and isinstance(want, float) and math.isclose(got, want, **FLOAT_TOL)
        return [] if ok else [f"{where}: {got!r} != {want!r}"]
    if isinstance(want, dict) and isinstance(got, dict):
        if got.keys() != want.keys():
            return [f"{where}: keys {sorted(got)} != {sorted(want)}"]
        return [d for k in want for d in _differences(got[k], want[k], f"{where}/{k}")]
    if isinstance(want, list) and isinstance(got, list):
        if len(got) != len(want):
            return [f"{where}: {len(got)} items != {len(want)}"]
        pairs = enumerate(zip(got, want, strict=True))
        return [d for i, (g, w) in pairs for d in _differences(g, w, f"{where}[{i}]")]
    return [] if type(got) is type(want) and got == want else [f"{where}: {got!r} != {want!r}"]


def _check(name: str, data: bytes) -> None:
    path = GOLDEN / name
    if os.environ.get("GESTURE_GYM_WRITE_PINS"):
        path.write_bytes(data)
    if data == path.read_bytes():
        return
    diffs = _differences(json.loads(data), json.loads(path.read_bytes()))
    assert not diffs, f"{name} changed: diff it against tests/golden/{name}: {diffs[:5]}"


def test_the_pin_comparison_tolerates_rounding_only():
    pin = {"a": [1.345544, -228.704252], "n": 60, "s": "agent", "f": None}
    assert _differences({"a": [1.345536, -228.704251], "n": 60, "s": "agent", "f": None}, pin) == []
    assert _differences({"a": [1.3456, -228.704251], "n": 60, "s": "agent", "f": None}, pin)
    assert _differences({"a": [1.345544, -228.704252], "n": 61, "s": "agent", "f": None}, pin)
    assert _differences({"a": [1.345544, -228.704252], "n": 60, "s": "human", "f": None}, pin)
    assert _differences({"a": [1.345544], "n": 60, "s": "agent", "f": None}, pin)
    assert _differences({"a": [1.345544, -228.704252], "n": 60, "s": "agent", "f": 0.0}, pin)
    assert _differences({"a": [1.345544, -228.704252], "n": 60.0, "s": "agent", "f": None}, pin)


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
