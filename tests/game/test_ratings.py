"""One rating for hands and agents (#27): openskill's model, kept with the scoreboard, every mode."""

from __future__ import annotations

import json
import os
import signal
import sqlite3
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import pygame
import pytest

from gesture_gym.cli import main
from gesture_gym.game.ratings import (
    Competitor,
    RatedMatch,
    Rating,
    RatingTable,
    agent,
    each_alone,
    file_hash,
    nearest_even,
    player,
    ranks_by,
    read_table,
    replayed,
    updated,
    win_chance,
)
from gesture_gym.game.scoreboard import Entry, Scoreboard
from tests.game_kit import key, make_game, ticks

ANN, BEN = player("Ann"), player("Ben")
BOT = Competitor("agent:abc", "bot", "agent")


def duel(a: Competitor, b: Competitor, a_won: bool | None, env: str = "pendulum") -> RatedMatch:
    ranks = (0, 0) if a_won is None else (0, 1) if a_won else (1, 0)
    return RatedMatch(env, "versus", ((a,), (b,)), ranks)


def test_places_share_a_rank_when_equal() -> None:
    assert ranks_by([3.0, 5.0, 3.0, 1.0]) == (1, 0, 1, 3)
    assert ranks_by([(1, -50.0), (1, -20.0), (0, 0.0)]) == (1, 0, 2)


def test_the_winner_gains_and_the_loser_loses() -> None:
    ann, bot = updated(duel(ANN, BOT, True), {}, 1.0)
    assert ann.mu > 25 > bot.mu and ann.sigma < 25 / 3 and ann.matches == bot.matches == 1
    assert win_chance(ann, bot) > 0.5 > win_chance(bot, ann)
    assert abs(win_chance(ann, bot) + win_chance(bot, ann) - 1) < 1e-9
    tie = updated(duel(ANN, BOT, None), {ANN.id: ann, BOT.id: bot}, 2.0)
    assert tie[0].mu < ann.mu and tie[1].mu > bot.mu  # a draw with a weaker one costs the stronger


def test_a_name_in_two_places_is_not_rated_and_a_file_twice_counts_once() -> None:
    assert not duel(ANN, ANN, True).rateable
    assert not RatedMatch("pendulum", "versus", ((ANN,),), (0,)).rateable
    m = each_alone("pendulum", "league", [(BOT, 0), (ANN, 1), (BOT, 2)])
    assert m.teams == ((BOT,), (ANN,)) and m.ranks == (0, 1)


def test_nearest_even_picks_the_closest_to_half() -> None:
    me = Rating("pendulum", ANN.id, "Ann", "player", 25.0, 3.0)
    weak, even, strong = (Rating("pendulum", f"agent:{i}", str(i), "agent", mu, 3.0)
                          for i, mu in ((1, 10.0), (2, 26.0), (3, 40.0)))
    chosen, chance = nearest_even(me, [weak, strong, even])
    assert chosen is even and 0.5 < chance < 0.6
    assert nearest_even(me, []) is None


def test_agents_are_named_by_content(tmp_path: Path) -> None:
    a, b, c = tmp_path / "a.pt", tmp_path / "copy.pt", tmp_path / "c.pt"
    a.write_bytes(b"weights")
    b.write_bytes(b"weights")
    c.write_bytes(b"other")
    assert agent(a, "x").id == agent(b, "y").id != agent(c, "x").id
    assert agent(a, "x").id == f"agent:{file_hash(a)}" and len(file_hash(a)) == 16


def test_the_board_keeps_the_ratings_and_their_log(tmp_path: Path) -> None:
    path = tmp_path / "scores.sqlite3"
    board = Scoreboard(path)
    entry = Entry("Ann", "pendulum", "versus", 1, 0, 1.0, -300.0, 60.0, 3.0, "won")
    after = board.add_many([entry], duel(ANN, BOT, True))
    board.add_many([entry], duel(ANN, BOT, False))
    board.add_many([], duel(BEN, BOT, True, env="cartpole"))
    assert [r.label for r in after] == ["Ann", "bot"]
    board.close()
    board = Scoreboard(path)
    ann = board.rating("pendulum", ANN)
    assert ann.matches == 2 and board.rating("cartpole", BEN).matches == 1
    assert board.rating("pendulum", BEN).matches == 0  # a rating is per env
    stored = {(r.env, r.id): r for r in board.ratings()}
    assert stored == replayed(RatingTable(board._db).matches())
    assert [r.env for r in board.ratings()] == ["cartpole", "cartpole", "pendulum", "pendulum"]
    assert board.count() == 2


def test_a_board_from_before_the_ratings_gains_the_tables(tmp_path: Path) -> None:
    path = tmp_path / "old.sqlite3"
    db = sqlite3.connect(path)
    db.executescript("""CREATE TABLE scores (id INTEGER PRIMARY KEY AUTOINCREMENT, created REAL NOT NULL,
        name TEXT NOT NULL, env TEXT NOT NULL, mode TEXT NOT NULL, rounds INTEGER NOT NULL,
        seed INTEGER NOT NULL, slowmo REAL NOT NULL, ret REAL NOT NULL, score REAL,
        upright_s REAL NOT NULL, result TEXT NOT NULL);
        INSERT INTO scores VALUES (1, 1.0, 'Old', 'pendulum', 'versus', 3, 0, 1.0, -400, 75, 5, 'won');""")
    db.commit()
    db.close()
    assert read_table(path) == []  # read only: no table yet, nothing written
    board = Scoreboard(path)
    assert board.note == "" and board.count() == 1
    board.add_many([], duel(ANN, BOT, True))
    assert [r.label for r in board.ratings("pendulum")] == ["Ann", "bot"]


WRITER = textwrap.dedent("""
    import sys
    from gesture_gym.game.ratings import Competitor, RatedMatch
    from gesture_gym.game.scoreboard import Entry, Scoreboard
    board = Scoreboard(sys.argv[1])
    people = [Competitor(f"player:p{i}", f"p{i}", "player") for i in range(6)]
    for n in range(100000):
        a, b = people[n % 6], people[(n * 7 + 1) % 6]
        if a == b:
            b = people[(n + 1) % 6]
        e = Entry(a.label, "pendulum", "versus", 1, n, 1.0, -float(n % 97), None, 1.0, "won")
        board.add_many([e], RatedMatch("pendulum", "versus", ((a,), (b,)), (0, 1)))
        print(n + 1, flush=True)
""")


def test_ratings_survive_a_kill_mid_update(tmp_path: Path) -> None:
    """A real writer killed with SIGKILL while rating: every match it was told was stored is there,
    and the ratings are exactly those matches replayed."""
    path = tmp_path / "scores.sqlite3"
    env = {**os.environ, "PYTHONPATH": str(Path(__file__).resolve().parents[2])}
    proc = subprocess.Popen([sys.executable, "-c", WRITER, str(path)], stdout=subprocess.PIPE, text=True,
                            env=env)
    done = 0
    deadline = time.monotonic() + 120
    while done < 60 and time.monotonic() < deadline:
        line = proc.stdout.readline()
        if not line:
            break
        done = int(line)
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    assert done >= 60, "the writer stored too few matches before the kill"
    board = Scoreboard(path)
    assert board.note == ""
    log = RatingTable(board._db).matches()
    assert len(log) >= done and board.count() == len(log)  # the scores and the ratings together
    assert {(r.env, r.id): r for r in board.ratings()} == replayed(log)
    assert sum(r.matches for r in board.ratings()) == 2 * len(log)


def _board(tmp_path: Path) -> Path:
    path = tmp_path / "scores.sqlite3"
    board = Scoreboard(path)
    board.add_many([], duel(ANN, BOT, True))
    board.add_many([], duel(BEN, BOT, False))
    board.close()
    return path


def test_the_ratings_command_lists_and_predicts(tmp_path: Path, capsys) -> None:
    path = _board(tmp_path)
    assert main(["ratings", "--scoreboard", str(path), "--env", "pendulum"]) == 0
    out = capsys.readouterr().out.splitlines()
    assert out[0].startswith("ratings on pendulum")
    assert [line.split()[1] for line in out[2:]] == ["Ann", "bot", "Ben"]
    assert main(["ratings", "--scoreboard", str(path), "--env", "pendulum", "--player", "Ann", "--json"]) == 0
    rows = json.loads(capsys.readouterr().out)
    bot = next(r for r in rows if r["name"] == "bot")
    assert 0 < bot["beats_player"] < 0.5 and "beats_player" not in rows[0]
    assert main(["ratings", "--scoreboard", str(path), "--env", "cartpole"]) == 0
    assert "no rated matches yet" in capsys.readouterr().out


@pytest.mark.parametrize(("args", "said"), [
    (["--env", "nope"], "unknown env"),
    (["--env", "pendulum", "--player", "Zed"], "no player called 'Zed'"),
    (["--player", "Ann"], "--player needs --env"),
    (["--scoreboard", "missing.sqlite3"], "no scoreboard at"),
    (["--scoreboard", "junk.sqlite3"], "is not a readable scoreboard"),
])
def test_bad_ratings_arguments_give_one_line(tmp_path: Path, capsys, monkeypatch, args, said) -> None:
    path = _board(tmp_path)
    (tmp_path / "junk.sqlite3").write_bytes(b"not a database at all" * 100)
    monkeypatch.chdir(tmp_path)
    if "--scoreboard" not in args:
        args = [*args, "--scoreboard", str(path)]
    assert main(["ratings", *args]) == 2
    err = capsys.readouterr().err.strip()
    assert said in err and "\n" not in err and "Traceback" not in err
    assert (tmp_path / "junk.sqlite3").read_bytes().startswith(b"not a database")  # never moved


def test_a_played_match_rates_the_player_and_the_agent(tmp_path: Path) -> None:
    game = make_game(tmp_path, camera=False, mode="versus", rounds=1, round_seconds=1.0, agent_level=2)
    typed = [pygame.event.Event(pygame.TEXTINPUT, text=c) for c in "Ann"]
    ticks(game, 3.0, script={1.6: typed, 1.9: [key(pygame.K_RETURN)]})
    s = game.session
    assert game.phase == "scoreboard"
    ann, level = s.scoreboard.rating("pendulum", ANN), s.scoreboard.rating("pendulum", s.opponent.who)
    assert ann.matches == level.matches == 1 and level.label == "level 2 (pendulum)"
    won = s.match.outcome().winner == "p1"
    assert (ann.mu > level.mu) == won
    assert s.opponent.who.id == agent(s.level.policy, "").id


def test_solo_is_not_rated(tmp_path: Path) -> None:
    game = make_game(tmp_path, camera=False, mode="solo", rounds=1, round_seconds=1.0)
    ticks(game, 3.0, script={1.9: [key(pygame.K_RETURN)]})
    assert game.phase == "scoreboard" and game.session.scoreboard.count() == 1
    assert game.session.scoreboard.ratings() == []


def test_the_next_level_is_the_one_nearest_an_even_match(tmp_path: Path, monkeypatch) -> None:
    from gesture_gym.game.ladder import load_ladder
    from gesture_gym.play import rated
    from gesture_gym.play.inputs import Command
    from gesture_gym.play.rated import matched_level

    monkeypatch.setattr(rated, "ladder_priors", lambda env: {})  # only what this board holds counts

    levels = {lv.level: agent(lv.policy, f"level {lv.level} (pendulum)") for lv in load_ladder("pendulum")}
    board = Scoreboard(tmp_path / "scores.sqlite3")
    for _ in range(6):  # Ann beats levels 1-2, draws with 3 and loses to 4-5: 3 should be near even
        for n, c in levels.items():
            board.add_many([], duel(ANN, c, None if n == 3 else n < 3))
    board.close()
    game = make_game(tmp_path, camera=False, mode="versus", rounds=1, round_seconds=1.0, agent_level=5,
                     names=["Ann"])
    ticks(game, 1.5)
    s = game.session
    assert game.phase == "results" and not s.results_saved
    matched = matched_level(s)
    assert matched is not None and matched.level == 3 and 0.3 < matched.chance < 0.7
    lines = game.presenter.results.results_view(["p1"], "").lines
    assert matched.line in lines and "predicted to beat Ann" in matched.line
    game.command(Command.CONFIRM, 1.6)  # the name as given: saved, then the scoreboard
    assert game.phase == "scoreboard" and s.scoreboard.rating("pendulum", ANN).matches == 6 * 5 + 1
    view = game.presenter.results.board_view()
    assert view.ratings[0].startswith("ratings (mu - 3 sigma):") and "Ann" in view.ratings[1]
    assert "predicted to beat Ann" in view.note
    game.command(Command.LEVEL, 1.7)
    assert s.level.level == 3 and s.match.results == []


def test_the_report_shows_the_days_ratings(tmp_path: Path) -> None:
    from gesture_gym.report.html import render
    from gesture_gym.report.lesson import gather

    path = _board(tmp_path)
    lesson = gather(None, path)
    assert [(r.label, r.matches) for r in lesson.ratings] == [("Ann", 1), ("bot", 2), ("Ben", 1)]
    page = render(lesson)
    assert "<h3>Ratings on pendulum</h3>" in page and "<td class=\"\">Ben</td>" in page
    assert gather("2001-01-01", path).ratings == []  # nothing rated that day


def test_no_level_is_matched_until_two_are_rated(tmp_path: Path, monkeypatch) -> None:
    from gesture_gym.game.ladder import load_ladder
    from gesture_gym.play import rated
    from gesture_gym.play.rated import matched_level

    monkeypatch.setattr(rated, "ladder_priors", lambda env: {})  # no bench figures: the board alone

    def results(folder: Path):
        game = make_game(folder, camera=False, mode="versus", rounds=1, round_seconds=1.0, agent_level=2,
                         names=["Ann"])
        ticks(game, 1.5)
        assert game.phase == "results"
        return game

    alone = results(tmp_path / "a")  # only level 2 has a rating (this match's)
    assert matched_level(alone.session) is None
    assert any("climb" in line for line in alone.presenter.results.results_view(["p1"], "").lines)
    (tmp_path / "b").mkdir()
    board = Scoreboard(tmp_path / "b" / "scores.sqlite3")
    four = agent(load_ladder("pendulum")[3].policy, "level 4 (pendulum)")
    board.add_many([], duel(BEN, four, False))
    board.close()
    matched = matched_level(results(tmp_path / "b").session)
    assert matched is not None and matched.level in (2, 4)


def test_the_bench_priors_match_a_newcomer_with_a_handicapped_level(tmp_path: Path) -> None:
    """policies/ladder/pendulum-ratings.json (bench/ratings.py --prior): a shipped agent starts from
    its measured rating, and a newcomer's next match is the level and handicap nearest 50 %."""
    from gesture_gym.game.contest import Contest, contest_opponent, delay_pool
    from gesture_gym.game.ladder import ladder_dir, ladder_priors
    from gesture_gym.game.ratings import delayed
    from gesture_gym.play.inputs import Command
    from gesture_gym.play.rated import HANDICAPS_MS, matched_level

    priors = ladder_priors("pendulum")
    data = json.loads((ladder_dir() / "pendulum-ratings.json").read_text())
    assert data["made_by"].startswith("bench/ratings.py") and len(priors) >= 5 * len(HANDICAPS_MS)
    trained = [delayed(agent(path, path.name), steps * 50.0).id for steps, path, _ in delay_pool("pendulum")]
    assert trained and all(i in priors for i in trained), "bench/ratings.py --prior: re-measure the pool"
    opp, _ = contest_opponent("pendulum", Contest(5, 100))
    assert opp.who.id.endswith("@100ms") and opp.who.prior == priors[opp.who.id]
    board = Scoreboard(tmp_path / "b.sqlite3")
    assert board.rating("pendulum", opp.who).mu == priors[opp.who.id][0]  # unplayed: its prior
    board.close()

    game = make_game(tmp_path, camera=False, mode="versus", rounds=1, round_seconds=1.0, names=["Cy"])
    ticks(game, 1.5)
    s = game.session
    matched = matched_level(s)
    assert matched is not None and matched.delay_ms in HANDICAPS_MS
    assert s.scoreboard.rating("pendulum", player("Cy")).matches == 0  # counted before it is saved
    game.command(Command.CONFIRM, 1.6)
    game.command(Command.LEVEL, 1.7)
    assert (s.level and s.level.level) == matched.level and s.opts.agent_delay_ms == matched.delay_ms
    assert s.opponent.who.id.endswith(f"@{matched.delay_ms:.0f}ms") or not matched.delay_ms


def test_an_agent_trained_under_a_delay_can_be_the_match(tmp_path: Path, monkeypatch) -> None:
    """The delay-trained agents are candidates too: L then plays the one trained for that delay."""
    from gesture_gym.game.contest import delay_trained
    from gesture_gym.game.ladder import load_ladder
    from gesture_gym.game.ratings import delayed
    from gesture_gym.play import rated
    from gesture_gym.play.inputs import Command
    from gesture_gym.play.rated import matched_level

    monkeypatch.setattr(rated, "ladder_priors", lambda env: {})  # only what this board holds counts
    path = delay_trained("pendulum")[2]  # policies/pendulum-delay100.pt
    trained = delayed(agent(path, f"fair {path.name}"), 100.0)
    board = Scoreboard(tmp_path / "scores.sqlite3")
    for _ in range(6):  # Ann beats the levels at once, draws with the 100 ms agent
        board.add_many([], duel(ANN, trained, None))
        for lv in load_ladder("pendulum"):
            board.add_many([], duel(ANN, agent(lv.policy, f"level {lv.level} (pendulum)"), True))
    board.close()
    game = make_game(tmp_path, camera=False, mode="versus", rounds=1, round_seconds=1.0, names=["Ann"])
    ticks(game, 1.5)
    s = game.session
    matched = matched_level(s)
    assert matched is not None and matched.level is None and matched.delay_ms == 100.0
    assert matched.policy == str(path) and "pendulum-delay100 (trained to see 100 ms late)" in matched.line
    game.command(Command.CONFIRM, 1.6)
    game.command(Command.LEVEL, 1.7)
    assert s.level is None and s.opponent.who.id == trained.id and s.match.results == []


def test_without_a_level_the_results_name_one_thing_for_l(tmp_path: Path, monkeypatch) -> None:
    """The shipped agent played: L plays the matched level, so no 'ladder from level 1' line beside it."""
    from gesture_gym.game.ladder import load_ladder
    from gesture_gym.play import rated
    from gesture_gym.play.inputs import Command
    from gesture_gym.play.rated import matched_level

    monkeypatch.setattr(rated, "ladder_priors", lambda env: {})
    levels = {lv.level: agent(lv.policy, f"level {lv.level} (pendulum)") for lv in load_ladder("pendulum")}
    board = Scoreboard(tmp_path / "scores.sqlite3")
    for _ in range(6):
        for n, c in levels.items():
            board.add_many([], duel(ANN, c, None if n == 3 else n < 3))
    board.close()
    game = make_game(tmp_path, camera=False, mode="versus", rounds=1, round_seconds=1.0, names=["Ann"])
    ticks(game, 1.5)
    s = game.session
    assert game.phase == "results" and s.level is None
    matched = matched_level(s)
    assert matched is not None
    lines = game.presenter.results.results_view(["p1"], "").lines
    assert matched.line in lines
    assert not any(line.startswith("L: play the agent ladder") for line in lines), lines
    game.command(Command.CONFIRM, 1.6)
    game.command(Command.LEVEL, 1.7)
    assert s.level is not None and s.level.level == matched.level
