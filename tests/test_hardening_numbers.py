"""#30 class 9: numbers refused in one line before any work: --press at nan, inf or 1e999 seconds, a
held key let go before it is pressed, ladder --pick levels that do not rise, a --budget too short to
train anything (and no 'best validation nan' when nothing was validated)."""

from __future__ import annotations

import time
from pathlib import Path

import pytest

from gesture_gym.agents.competence import Outcome, target_of
from gesture_gym.cli import main
from gesture_gym.errors import UserError
from gesture_gym.play.script import parse_press

Cap = pytest.CaptureFixture[str]


def _one_line(err: str) -> str:
    lines = [ln for ln in err.strip().splitlines() if ln.strip()]
    assert len(lines) == 1 and "Traceback" not in err, err
    return lines[0]


@pytest.mark.parametrize("item", ["h@nan", "h@inf", "h@1e999", "right@1-nan", "h@-1", "h@100000",
                                  "right@3-1", "type:Ada@inf"])
def test_a_press_at_a_time_that_is_no_time_is_refused(item: str) -> None:
    with pytest.raises(UserError, match="--press"):
        parse_press(item)


def test_good_presses_parse() -> None:
    assert parse_press("h@2.5") == ("h", 2.5, None)
    assert parse_press("right@1-3") == ("right", 1.0, 3.0)
    assert parse_press("type:Ada@9") == ("type:Ada", 9.0, None)


@pytest.mark.parametrize("item", ["h@nan", "right@3-1"])
def test_play_refuses_it_before_the_window_opens(item: str, tmp_path: Path, capsys: Cap) -> None:
    t0 = time.monotonic()
    assert main(["play", "--headless", "--seconds", "60", "--press", item,
                 "--scoreboard", str(tmp_path / "s.sqlite3")]) == 2
    assert "--press" in _one_line(capsys.readouterr().err)
    assert time.monotonic() - t0 < 30  # not the 60 s the game would run


@pytest.mark.parametrize("picks", [["2", "2"], ["3", "1"], ["final", "2"], ["0"], ["x"]])
def test_ladder_levels_must_rise(picks: list[str], tmp_path: Path, capsys: Cap) -> None:
    assert main(["ladder", "--env", "pendulum", "--build", str(tmp_path), "--pick", *picks,
                 "--out", str(tmp_path / "ladder")]) == 2
    assert "--pick" in _one_line(capsys.readouterr().err)
    assert not (tmp_path / "ladder").exists()


def test_a_budget_too_short_to_train_is_refused(capsys: Cap) -> None:
    assert main(["train", "--until-competent", "--env", "pendulum", "--budget", "0.001"]) == 2
    assert "--budget" in _one_line(capsys.readouterr().err)


def test_a_run_that_never_validated_says_so_not_nan() -> None:
    line = Outcome(reason="budget").line(target_of("pendulum"))
    assert "nan" not in line.lower() and "none yet" in line


@pytest.mark.parametrize("size", ["99999x99999", "7681x1080"])
def test_a_window_size_past_8k_is_refused_before_the_window(size: str, tmp_path: Path, capsys: Cap) -> None:
    """#30 item 8: --size 99999x99999 ran past --seconds at 1.6 GB."""
    t0 = time.monotonic()
    assert main(["play", "--headless", "--seconds", "60", "--size", size,
                 "--scoreboard", str(tmp_path / "s.sqlite3")]) == 2
    assert "too big" in _one_line(capsys.readouterr().err) and time.monotonic() - t0 < 30
