"""Tests of gesture_gym/game/journal.py (a test's marker says its campaign: mutant, hardening, property)."""

from __future__ import annotations

import json
import time
from datetime import date, datetime
from pathlib import Path

import pytest

from gesture_gym.game import journal

# Mutants: Tests written for the mutation bench's survivors in
# gesture_gym/game's league, ladder and journal: what league.json, a ladder's ENV.json and the day's session
# records hold, checked against values computed by hand, the shipped ladders and envs stepped alone (the plot
# data's are in test_mutants_trajectory.py).


@pytest.fixture
def data(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    monkeypatch.setenv("GESTURE_GYM_DATA", str(tmp_path))
    return tmp_path


@pytest.mark.mutant
def test_day_start_is_local_midnight() -> None:
    assert journal.day_start("2026-03-09") == datetime(2026, 3, 9).timestamp()
    assert journal.day_start() == datetime.combine(date.today(), datetime.min.time()).timestamp()


@pytest.mark.mutant
def test_a_record_is_named_by_its_local_time_and_numbered_on_a_clash(data: Path) -> None:
    when = datetime(2026, 3, 9, 14, 5, 7).timestamp()
    paths = [journal.record("league", {"n": i}, when) for i in range(3)]
    folder = data / "sessions" / "2026-03-09"
    assert paths == [folder / "140507-league.json", folder / "140507-league-2.json",
                     folder / "140507-league-3.json"]
    assert [json.loads(p.read_text()) for p in paths] == [{"kind": "league", "n": i} for i in range(3)]


@pytest.mark.mutant
def test_a_record_without_a_time_is_todays_now(data: Path) -> None:
    before = time.time()
    path = journal.record("match", {"score": 1})
    after = time.time()
    assert path.parent == data / "sessions" / date.today().isoformat()
    stamp = datetime.combine(date.today(), datetime.strptime(path.name[:6], "%H%M%S").time()).timestamp()
    assert int(before) - 1 <= stamp <= after and path.name.endswith("-match.json")


@pytest.mark.mutant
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
