"""Tests of gesture_gym/commands/league.py (a test's marker says its campaign: mutant, hardening, property)."""

from __future__ import annotations

import json
import os
import shutil
from pathlib import Path

import pytest
import torch

from gesture_gym.cli import main
from gesture_gym.game import journal
from tests.commands.kit import REPO, Cap, _one_line, _report, _results, _scaled_state

# Hardening: #30 classes 3-5: hostile agent files (a real SB3 TD3 zip,
# a real CleanRL save, our shipped .pt + .json, each altered as an attacker or a broken disk would): one-line
# refusals, never a traceback; actions that are not finite are refused, and a league goes on without the
# agent; every read is bounded.


@pytest.mark.hardening
def test_the_league_command_skips_a_bad_file_and_ranks_the_rest(cleanrl: Path, tmp_path: Path,
                                                                capsys: pytest.CaptureFixture[str]) -> None:
    actor, *rest = torch.load(cleanrl, weights_only=True)
    torch.save((_scaled_state(actor, 3e38), *rest), tmp_path / "huge.cleanrl_model")
    shutil.copy(cleanrl, tmp_path / "student.cleanrl_model")
    assert main(["league", str(tmp_path), "--episodes", "2", "--scoreboard", str(tmp_path / "s.sqlite3"),
                 "--json"]) == 0
    cap = capsys.readouterr()
    out = json.loads(cap.out)
    assert [s["name"] for s in out["standings"]] == ["student"] and "non-finite" in cap.err


# Hardening: #30 class 11: what reaches the terminal. OpenCV's
# warnings (a stream's "Stream timeout triggered") stay off it, a 100 kB URL is not echoed whole, folder
# entries that are not plain files are listed as skipped, and names with terminal escape codes are printed
# escaped.


@pytest.mark.hardening
def test_a_league_escapes_names_and_lists_entries_that_are_not_plain_files(cleanrl: Path, tmp_path: Path,
                                                                          capsys: Cap) -> None:
    folder = tmp_path / "agents"
    folder.mkdir()
    shutil.copy(cleanrl, folder / "\x1b]0;pwned\x07.cleanrl_model")
    os.mkfifo(folder / "stuck.zip")  # reading it would wait for ever
    (folder / "dir.pt").mkdir()
    assert main(["league", str(folder), "--episodes", "1", "--scoreboard", str(tmp_path / "s.sqlite3")]) == 0
    cap = capsys.readouterr()
    assert "\x1b" not in cap.out + cap.err and "\\x1b]0;pwned" in cap.out
    skipped = [ln for ln in cap.err.splitlines() if "skipped" in ln]
    assert any("stuck.zip" in ln and "not a plain file" in ln for ln in skipped)
    assert any("dir.pt" in ln and "a folder" in ln for ln in skipped)


# Hardening: #30 class 1: one output rule for every command. An
# output that is one of the command's inputs, or a target that exists and is not a regular file (a FIFO, a
# symlink, a device), is refused before any work, and the file there is left as it was.


@pytest.mark.hardening
def test_league_refuses_to_write_over_an_agent(tmp_path: Path, capsys: Cap) -> None:
    agent = tmp_path / "a.zip"
    agent.write_bytes(b"PK\x05\x06" + bytes(18))  # an empty zip: the check comes before any reading
    assert main(["league", str(agent), "--out", str(agent)]) == 2
    assert "input" in _one_line(capsys.readouterr().err)
    assert agent.read_bytes() == b"PK\x05\x06" + bytes(18)


@pytest.mark.hardening
def test_league_refuses_to_write_over_a_policy_manifest(tmp_path: Path,
                                                        capsys: Cap) -> None:
    """Our .pt reads the .json beside it: that is an input too."""
    for suffix in (".pt", ".json"):
        shutil.copy(REPO / "policies" / f"pendulum{suffix}", tmp_path / f"p{suffix}")
    before = (tmp_path / "p.json").read_bytes()
    assert main(["league", str(tmp_path / "p.pt"), "--out", str(tmp_path / "p.json")]) == 2
    assert "input" in _one_line(capsys.readouterr().err)
    assert (tmp_path / "p.json").read_bytes() == before


# Hardening: #30 class 6 (and 11's report escaping): report and `eval
# --list` on damaged JSON. Each file is checked once against its schema where it comes in
# (gesture_gym/schema.py): a --results file the user names is refused in one line (exit 2); a damaged session
# record or manifest is left out with one line; hostile names are escaped in the page; long series are
# thinned.


def _standing(**change) -> dict:
    return {"rank": 1, "name": "ada", "label": "DDPG", "points": 1.0, "wins": 1, "mean": -150.0, "std": 5.0,
            "min": -160.0, "max": -140.0, **change}


@pytest.mark.hardening
@pytest.mark.usefixtures("_data")
@pytest.mark.parametrize("league", [
    {"standings": [{k: v for k, v in _standing().items() if k != "rank"}]},  # KeyError 'rank'
    {"standings": [_standing(mean="abc")]},
    {"standings": [_standing()], "episodes": float("inf")},
    {"standings": [_standing()], "seeds": "1000"},
    {"standings": "all"},
])
def test_a_damaged_session_record_is_left_out_with_one_line(league: dict, tmp_path: Path, capsys: Cap) -> None:
    path = journal.record("league", league)
    (tmp_path / "res.json").write_text(json.dumps(_results()))
    assert _report(tmp_path, "--results", str(tmp_path / "res.json")) == 0
    err = capsys.readouterr().err
    left = [ln for ln in err.splitlines() if "left out" in ln]
    assert len(left) == 1 and path.name in left[0] and "Traceback" not in err
    assert "res.json" in (tmp_path / "r.html").read_text()


@pytest.mark.hardening
@pytest.mark.usefixtures("_data")
def test_hostile_names_and_fields_are_escaped_in_the_page(tmp_path: Path) -> None:
    """The planted bug: table cells written without escaping. A name that is markup stays text."""
    bad = '<script>alert("x")</script>'
    journal.record("league", {"standings": [_standing(name=bad, label="<b>x</b>")], "env": "<i>e</i>",
                              "episodes": 3, "seeds": [1000, 1002], "returns": {bad: [1.0, 2.0]}})
    assert _report(tmp_path) == 0
    html = (tmp_path / "r.html").read_text()
    assert "<script" not in html and "&lt;script&gt;" in html
    assert "<b>x</b>" not in html and "<i>e</i>" not in html
