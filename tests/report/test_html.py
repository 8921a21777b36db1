"""The lesson report tells a class the truth of the day: the game's colours, the typed names, one title
per game played (Tab and L change the game mid-window), each env family's own columns, one line for
what could not play, the full page width, a printed page per match, a CSV beside it. Real matches
played headless; the page read as text and looked at in headless Chromium."""

from __future__ import annotations

import csv
import json
import re
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

from gesture_gym.cli import main
from gesture_gym.report.games import games
from gesture_gym.report.svg import H
from gesture_gym.resources import policies_dir

ADA = "Ada Lovelace"


def _play(tmp: Path, name: str, *argv: str) -> dict:
    results = tmp / f"{name}.json"
    assert main(["play", "--headless", "--countdown", "0", "--results", str(results),
                 "--scoreboard", str(tmp / "board.sqlite3"), *argv]) == 0
    return json.loads(results.read_text())


@pytest.fixture(scope="module")
def lesson(tmp_path_factory: pytest.TempPathFactory) -> dict:
    """A versus match with a typed name; one where L then Tab change the game; HVAC; a league."""
    tmp = tmp_path_factory.mktemp("page")
    with pytest.MonkeyPatch.context() as mp:  # the day's report reads the data folder: this lesson's alone
        mp.setenv("GESTURE_GYM_DATA", str(tmp / "data"))
        return _lesson(tmp)


def _lesson(tmp: Path) -> dict:
    ada = _play(tmp, "ada", "--rounds", "2", "--round-seconds", "2", "--press", "right@0.3-1.5",
                "--press", f"type:{ADA}@13", "--press", "enter@13.5", "--seconds", "14")  # results at 10.4 s
    _play(tmp, "changes", "--rounds", "3", "--round-seconds", "2", "--press", "l@2.5", "--press", "tab@6.5",
          "--seconds", "10")
    _play(tmp, "hvac", "--env", "hvac", "--rounds", "1", "--round-seconds", "3", "--seconds", "4")
    assert main(["league", str(policies_dir()), "--episodes", "2", "--scoreboard",
                 str(tmp / "board.sqlite3")]) == 0
    out = tmp / "report.html"
    assert main(["report", "--scoreboard", str(tmp / "board.sqlite3"), "--out", str(out)]) == 0
    return {"html": out.read_text(encoding="utf-8"), "out": out, "ada": ada, "tmp": tmp}


def _sections(html: str) -> list[str]:
    return re.findall(r'<section class="match">(.*?)</section>', html, re.S)


def test_players_go_by_their_typed_names_in_the_games_colours(lesson: dict) -> None:
    (ada,) = [s for s in _sections(lesson["html"]) if ADA in s]
    assert ">p1<" not in ada and "Player 1" not in ada
    assert re.search(r'<polyline[^>]*stroke="#e69f00"[^>]*><title>' + ADA, ada)  # the game's orange
    assert re.search(r'<polyline[^>]*stroke="#56b4e9"[^>]*><title>Agent<', ada)  # the game's sky blue
    headline = lesson["ada"]["outcome"]["headline"]
    assert f"versus on pendulum against DDPG agent: {headline}</h3>" in ada


def test_each_game_has_its_own_title_when_l_and_tab_change_it(lesson: dict) -> None:
    data = json.loads((lesson["tmp"] / "changes.json").read_text())
    titles = [re.search(r"<h3>(.*?)</h3>", s).group(1) for s in _sections(lesson["html"])
              if "changes.json" in s]
    assert len(titles) == 3 and len(set(titles)) == 3, titles  # the shipped agent, level 1, then cartpole
    assert "against DDPG agent" in titles[0] and "against agent level 1" in titles[1]
    assert titles[2].startswith("versus on cartpole") and data["env"] == "cartpole"
    assert not any("No rounds played" in t for t in titles), titles
    rounds = sum(len(t["lanes"]) for t in data["turns"])
    assert sum(s.count("<tr>") - 1 for s in _sections(lesson["html"]) if "changes.json" in s) == rounds


def test_columns_are_the_env_familys(lesson: dict) -> None:
    (hvac,) = [s for s in _sections(lesson["html"]) if "versus on hvac" in s]
    head = re.search(r"<tr>(<th.*?)</tr>", hvac).group(1)
    assert "Discomfort" in head and "Energy" in head and "Upright" not in head and "Score" not in head
    (ada,) = [s for s in _sections(lesson["html"]) if ADA in s]
    assert "Upright" in re.search(r"<tr>(<th.*?)</tr>", ada).group(1)


def test_legends_sit_under_the_plot_with_whole_names(lesson: dict) -> None:
    legends = re.findall(r'<g class="legend"><rect x="[\d.]+" y="([\d.]+)".*?<text[^>]*>(.*?)</text>',
                         lesson["html"])
    assert legends and all(float(y) >= H for y, _ in legends)
    assert ADA in [name for _, name in legends]  # whole, not cut to 20 characters


def test_what_could_not_play_is_one_line_with_the_definitions(lesson: dict) -> None:
    html = lesson["html"]
    assert "Could not play" not in html and html.count("Left out:") == 1
    (left,) = re.findall(r"Left out: (.*?)</p>", html)
    assert "12 files for other envs (" in left and left.count("was trained on") == 0
    assert "points: on each episode" in html and "wins: episodes where" in html


def test_the_csv_beside_it_has_the_jsons_figures(lesson: dict) -> None:
    rows = list(csv.DictReader(lesson["out"].with_suffix(".csv").open(encoding="utf-8")))
    mine = [r for r in rows if r["file"] == "ada.json"]
    turns = lesson["ada"]["turns"]
    assert len(mine) == sum(len(t["lanes"]) for t in turns)
    want = [(lane["score"]["return"], lane["score"]["score"]) for t in turns for lane in t["lanes"]]
    assert [(float(r["Return"]), float(r["Score"])) for r in mine] == want
    assert {r["player"] for r in mine} == {ADA, "Agent"}
    hvac = [r for r in rows if r["env"] == "hvac"]
    assert hvac and all(r["Discomfort"] and not r["Upright"] for r in hvac)


def test_a_print_stylesheet_puts_each_match_on_its_page(lesson: dict) -> None:
    style = re.search(r"@media print\{(.*?)\n\}", lesson["html"], re.S).group(1)
    assert "section.match{break-before:page}" in style and "background:#fff" in style


def test_a_game_cut_short_before_its_first_round_says_so() -> None:
    lanes = [{"owner": "p1", "score": {"return": -1.0}}]
    cut = "Cut short after 0 of 3 rounds: No rounds played"
    data = {"env": "pendulum", "mode": "solo", "outcome": {"headline": cut},
            "turns": [{"round": 1, "turn": 1, "finished": False, "lanes": lanes}]}
    (g,) = games(data)
    assert g.headline == "stopped in round 1"


def test_games_of_a_results_file_without_the_windows_context() -> None:
    """A --results file alone (no lesson context): one game, owners named 'Player 1' and 'Agent'."""
    data = {"env": "pendulum", "mode": "versus", "agent": {"name": "DDPG agent"}, "outcome": {"headline": "x"},
            "turns": [{"round": 1, "turn": 1, "lanes": [{"owner": "p1", "score": {"return": -1.0}},
                                                        {"owner": "agent", "score": {"return": -2.0}}]}]}
    (g,) = games(data)
    assert g.title == "versus on pendulum against DDPG agent: x"
    assert [row[1] for row in g.rows()] == ["Player 1", "Agent"]


CHROMIUM = next((c for c in ("chromium", "chromium-browser", "google-chrome") if shutil.which(c)), None)
needs_chromium = pytest.mark.skipif(CHROMIUM is None, reason="no headless Chromium installed "
                                    "(apt-get install -y chromium; .ci/run installs it)")


def _chromium(*args: str) -> None:
    subprocess.run([CHROMIUM, "--headless", "--no-sandbox", "--disable-gpu", "--hide-scrollbars", *args],
                   check=True, capture_output=True, timeout=120)


def _pdf_pages(pdf: Path) -> list[str]:
    """Each printed page's text, spaces folded, ligatures undone."""
    from pypdf import PdfReader

    return [" ".join(p.extract_text().replace("\ufb01", "fi").replace("\ufb02", "fl").split())
            for p in PdfReader(pdf).pages]


@needs_chromium
def test_chromium_shows_the_page_full_width_in_the_games_colours(lesson: dict, tmp_path: Path) -> None:
    from PIL import Image

    shot = tmp_path / "page.png"
    _chromium("--window-size=1600,4000", f"--screenshot={shot}", lesson["out"].as_uri())
    img = np.asarray(Image.open(shot).convert("RGB")).astype(int)
    background = np.array([0x16, 0x1a, 0x22])
    used = np.abs(img - background).sum(axis=2) > 30
    cols = np.flatnonzero(used.any(axis=0))
    assert cols.max() - cols.min() > 0.85 * img.shape[1]  # not a third of the width
    for colour in ((230, 159, 0), (86, 180, 233)):  # the human's orange and the agent's blue lines
        assert (np.abs(img - np.array(colour)).sum(axis=2) < 30).sum() > 200, colour


@needs_chromium
def test_chromium_prints_a_page_per_match(lesson: dict, tmp_path: Path) -> None:
    pdf = tmp_path / "page.pdf"
    _chromium("--no-pdf-header-footer", f"--print-to-pdf={pdf}", lesson["out"].as_uri())
    titles = [re.search(r"<h3>(.*?)</h3>", s).group(1) for s in _sections(lesson["html"])]
    pages = _pdf_pages(pdf)
    starts = [next(i for i, text in enumerate(pages) if text.startswith(t[:40])) for t in titles]
    assert starts == sorted(set(starts)) and starts[0] > 0  # each match opens a page of its own
    for i, text in enumerate(pages):
        assert sum(t[:40] in text for t in titles) <= 1, f"page {i + 1} holds two matches"


@needs_chromium
def test_even_small_matches_print_a_page_each(tmp_path: Path) -> None:
    """Three matches of one short round each would share a printed page but for the print stylesheet."""
    from gesture_gym.report.html import render
    from gesture_gym.report.lesson import Lesson, Match

    def small(name: str) -> Match:
        score = {"return": -1.0, "score": 50.0, "upright_s": 1.0}
        lanes = [{"owner": o, "score": score} for o in ("p1", "agent")]
        data = {"env": "pendulum", "mode": "versus", "outcome": {"headline": name},
                "turns": [{"round": 1, "turn": 1, "lanes": lanes}]}
        return Match(tmp_path / f"{name}.json", data)

    page = tmp_path / "small.html"
    page.write_text(render(Lesson("2026-12-18", [], {}, [], [small(n) for n in ("first", "second", "third")],
                                  [])), encoding="utf-8")
    pdf = tmp_path / "small.pdf"
    _chromium("--no-pdf-header-footer", f"--print-to-pdf={pdf}", page.as_uri())
    pages = _pdf_pages(pdf)
    for name in ("first", "second", "third"):
        (where,) = [i for i, text in enumerate(pages) if f"versus on pendulum: {name}" in text]
        assert pages[where].startswith(f"versus on pendulum: {name}")


def test_the_match_row_per_round_is_the_scoreboards(lesson: dict) -> None:
    from gesture_gym.game.scoreboard import Scoreboard

    (ada,) = [s for s in _sections(lesson["html"]) if ADA in s]
    (row,) = re.findall(r'<tr class="total"><td class="n"><b>per round</b></td><td>.*?<b>' + ADA +
                        r'</b></td>(.*?)</tr>', ada)
    score, _upright, ret = (float(v) for v in re.findall(r"<b>(-?[\d.]+)</b>", row))
    board = Scoreboard(lesson["tmp"] / "board.sqlite3")
    try:
        (entry,) = [e for e in board.since(0) if e.name == ADA]
    finally:
        board.close()
    assert ret == pytest.approx(entry.ret, abs=0.05) and score == pytest.approx(entry.score, abs=0.05)
