"""What the command tests share: running a command, reading its one-line refusal (no tests here)."""

from __future__ import annotations

from pathlib import Path

import pytest

from gesture_gym.cli import main

Cap = pytest.CaptureFixture[str]


def _one_line(err: str) -> str:
    lines = [ln for ln in err.strip().splitlines() if ln.strip()]
    assert len(lines) == 1 and "Traceback" not in err, err
    return lines[0]


def _play(clip: Path, tmp_path: Path, *argv: str) -> int:
    return main(["play", "--headless", "--video", str(clip), "--results", str(tmp_path / "r.json"),
                 "--scoreboard", str(tmp_path / "s.sqlite3"), *argv])


def _results(turns=None, **extra) -> dict:
    lane = {"owner": "p1", "score": {"return": -10.0, "score": 50.0, "upright_s": 1.0},
            "steps": [{"t": 0.0, "reward": -1.0}, {"t": 0.05, "reward": -2.0}]}
    return {"env": "pendulum", "mode": "solo", "turns": [{"round": 1, "finished": True, "lanes": [lane]}]
            if turns is None else turns, **extra}


def _report(tmp_path: Path, *argv: str) -> int:
    return main(["report", "--out", str(tmp_path / "r.html"), "--scoreboard", str(tmp_path / "s.sqlite3"),
                 *argv])


def _scaled_state(state: dict, factor: float) -> dict:
    return {k: v * factor if k.endswith("weight") else v for k, v in state.items()}


REPO = Path(__file__).resolve().parents[2]
