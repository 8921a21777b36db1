"""Tests of gesture_gym/commands/report.py (a test's marker says its campaign: mutant, hardening, property)."""

from __future__ import annotations

import json
import os
from pathlib import Path

import pytest

from gesture_gym import schema
from gesture_gym.cli import main
from gesture_gym.game import journal
from gesture_gym.outputs import special_kind
from tests.commands.kit import Cap, _one_line, _play, _report, _results

# Hardening: #30 class 1: one output rule for every command. An
# output that is one of the command's inputs, or a target that exists and is not a regular file (a FIFO, a
# symlink, a device), is refused before any work, and the file there is left as it was.


@pytest.mark.hardening
def test_report_refuses_to_write_over_its_results(tmp_path: Path, capsys: Cap) -> None:
    results = tmp_path / "r.json"
    results.write_text('{"turns": []}')
    assert main(["report", "--results", str(results), "--out", str(results)]) == 2
    assert "input" in _one_line(capsys.readouterr().err)
    assert results.read_text() == '{"turns": []}'


@pytest.mark.hardening
def test_report_refuses_a_fifo(tmp_path: Path, capsys: Cap) -> None:
    fifo = tmp_path / "pipe.html"
    os.mkfifo(fifo)
    assert main(["report", "--out", str(fifo)]) == 2
    assert "FIFO" in _one_line(capsys.readouterr().err)
    assert special_kind(fifo) == "a FIFO (named pipe)"  # not replaced by a plain file


@pytest.mark.hardening
def test_report_refuses_a_symlink_and_leaves_its_target(tmp_path: Path, capsys: Cap) -> None:
    target = tmp_path / "mine.txt"
    target.write_text("mine")
    link = tmp_path / "report.html"
    link.symlink_to(target)
    assert main(["report", "--out", str(link)]) == 2
    assert "symbolic link" in _one_line(capsys.readouterr().err)
    assert link.is_symlink() and target.read_text() == "mine"


# Hardening: #30 class 2: a match the clip cuts short is said before
# it starts, marked partial in the results JSON and the lesson report, and exits 2 unless --allow-partial;
# with no --rounds a clip plays the rounds it fills. Real MediaPipe on the shipped demo clip (cut short here).


@pytest.mark.hardening
@pytest.mark.usefixtures("_model")
def test_a_clip_shorter_than_one_round_is_not_a_finished_match(short_clip: Path, tmp_path: Path,
                                                               capsys: pytest.CaptureFixture[str]) -> None:
    """It printed 'No rounds played' with rc 0: now the cut round is in the results, marked."""
    assert _play(short_clip, tmp_path) == 2
    assert "round 1 will be cut short" in capsys.readouterr().err
    report = json.loads((tmp_path / "r.json").read_text())
    assert [t["finished"] for t in report["turns"]] == [False] and report["partial"]["rounds_finished"] == 0
    assert main(["report", "--results", str(tmp_path / "r.json"), "--out", str(tmp_path / "l.html"),
                 "--scoreboard", str(tmp_path / "s.sqlite3")]) == 0
    assert "1 (cut short)" in (tmp_path / "l.html").read_text()


# Hardening: #30 class 6 (and 11's report escaping): report and `eval
# --list` on damaged JSON. Each file is checked once against its schema where it comes in
# (gesture_gym/schema.py): a --results file the user names is refused in one line (exit 2); a damaged session
# record or manifest is left out with one line; hostile names are escaped in the page; long series are
# thinned.


def _reward(value):
    r = _results()
    r["turns"][0]["lanes"][0]["steps"][0]["reward"] = value
    return r


DAMAGED = {
    "a list": b"[1, 2]",
    "bad UTF-8": b'{"turns": [], "env": "\xff\xfe"}',
    "no turns": json.dumps({"env": "pendulum", "steps": []}).encode(),
    "reward abc": json.dumps(_reward("abc")).encode(),
    "reward 1e308": json.dumps(_reward(1e308)).encode(),
    "a 400-digit time": json.dumps(_reward(0)).replace('"t": 0.0', '"t": ' + "9" * 400).encode(),
    "Infinity": json.dumps(_reward(float("inf"))).encode(),
    "turns not a list": json.dumps(_results(turns={"a": 1})).encode(),
    "lanes of strings": json.dumps(_results(turns=[{"lanes": ["x"]}])).encode(),
    "nested deep": b'{"turns": [], "x": ' + b"[" * 100_000 + b"]" * 100_000 + b"}",
}


@pytest.mark.hardening
@pytest.mark.usefixtures("_data")
@pytest.mark.parametrize("case", DAMAGED)
def test_a_damaged_results_file_is_refused_in_one_line(case: str, tmp_path: Path, capsys: Cap) -> None:
    path = tmp_path / "res.json"
    path.write_bytes(DAMAGED[case])
    assert _report(tmp_path, "--results", str(path)) == 2
    line = _one_line(capsys.readouterr().err)
    assert str(path) in line and "not a results JSON" in line
    assert not (tmp_path / "r.html").exists()


@pytest.mark.hardening
@pytest.mark.usefixtures("_data")
def test_a_good_results_file_is_in_the_page(tmp_path: Path) -> None:
    (tmp_path / "res.json").write_text(json.dumps(_results()))
    assert _report(tmp_path, "--results", str(tmp_path / "res.json")) == 0
    assert "res.json" in (tmp_path / "r.html").read_text()


@pytest.mark.hardening
@pytest.mark.usefixtures("_data")
def test_an_unreadable_session_record_is_named(tmp_path: Path, capsys: Cap) -> None:
    folder = journal.day_dir()
    folder.mkdir(parents=True)
    (folder / "120000-league.json").write_bytes(b"\xff not json")
    assert _report(tmp_path) == 0
    assert "120000-league.json" in capsys.readouterr().err


@pytest.mark.hardening
@pytest.mark.usefixtures("_data")
def test_long_series_are_thinned(tmp_path: Path) -> None:
    r = _results()
    r["turns"][0]["lanes"][0]["steps"] = [{"t": i * 0.05, "reward": -1.0} for i in range(200_000)]
    (tmp_path / "big.json").write_text(json.dumps(r))
    assert (tmp_path / "big.json").stat().st_size > 5_000_000
    assert _report(tmp_path, "--results", str(tmp_path / "big.json")) == 0
    assert (tmp_path / "r.html").stat().st_size < 200_000


@pytest.mark.hardening
@pytest.mark.usefixtures("_data")
def test_a_results_file_past_the_read_bound_is_refused(tmp_path: Path, capsys: Cap) -> None:
    path = tmp_path / "huge.json"
    with path.open("wb") as f:
        f.write(b'{"turns": [], "pad": "')
        f.truncate(schema.READ_LIMIT + 10)
    assert _report(tmp_path, "--results", str(path)) == 2
    assert "MB" in _one_line(capsys.readouterr().err)
