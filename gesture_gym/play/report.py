"""What a played match leaves behind: scoreboard entries and the report (`--results`)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from gesture_gym.game import families, journal, modes
from gesture_gym.game.figures import match_figures
from gesture_gym.game.league import Entrant, LeagueResult
from gesture_gym.game.plans import ROUND_SEED_STRIDE
from gesture_gym.game.scoreboard import Entry
from gesture_gym.play.rated import rated_match
from gesture_gym.play.round_record import turn_report
from gesture_gym.play.session import Session
from gesture_gym.ui import text


def board_modes(mode: str) -> tuple[str, ...]:
    """Modes whose scores compare on one board: a human alone (solo, turns, versus), or the same mode."""
    return modes.get(mode).board_group or (mode,)


def entries(s: Session) -> list[Entry]:
    """The scoreboard rows of this match: one per human, their return per round."""
    out = s.match.outcome()
    mode, rules = s.config.mode, s.config.game_mode
    figures = match_figures(s.match.results, s.spec.name, out.rounds_won)
    rows = []
    for hid in dict.fromkeys(p for res in s.match.results for p in res.plan.humans):
        f = figures.get(rules.board_owner or hid)
        if f is None:
            continue
        result = "-"
        if out.winner is not None:
            won = out.winner == hid or (rules.team_winner is not None and out.winner == rules.team_winner)
            result = "won" if won else "lost"
        elif len(out.rounds_won) or rules.draws_count:
            result = "draw"
        rows.append(Entry(s.match.names[hid], s.spec.name, mode, f.rounds, s.config.seed,
                          s.config.slowmo, f.ret, f.board_score, f.upright_s,
                          result, level=None if s.level is None else s.level.level))
    return rows


def save_results(s: Session, now: float) -> None:
    """Store this match's entries on the scoreboard (once)."""
    if s.results_saved or not s.match.results:
        return
    s.results_saved = True
    rows = entries(s)
    league = s.config.game_mode.from_files
    rated = rated_match(s)
    if s.scoreboard is not None and rows:
        s.ratings_after = s.scoreboard.add_many(rows, None if league else rated)
        top = s.scoreboard.top(s.spec.name, modes=board_modes(s.config.mode))
        s.board_highlight = {i for i, e in enumerate(top)
                             if any(e.name == r.name and abs(e.ret - r.ret) < 1e-9 for r in rows)}
    if league and s.scoreboard is not None:
        result = league_result(s)
        s.ratings_after = s.scoreboard.add_league(
            [{**row, "league": result.created, "env": s.spec.name, "episodes": result.episodes,
              "seed": s.config.seed, "agent": row["label"]} for row in result.to_dict()["standings"]], rated)
        s.league_file = str(journal.record("league", result.to_dict(), result.created))
    s.note(now, f"saved {len(rows)} scores")


def league_result(s: Session) -> LeagueResult:
    """A window league's rounds as a league: every lane's return per round, standings by points."""
    owners = [lane.owner for lane in s.match.plans[0].lanes]
    entrants = []
    for o in owners:
        agent = s.league.get(o)
        label = agent.name.removesuffix(" agent") if agent is not None else "hand"
        path = Path(s.opts.league[int(o.split(":")[1]) - 1]) if agent is not None else None
        entrants.append(Entrant(s.match.names.get(o, o), path, label, agent.act if agent else None))
    returns = np.array([[res.scores[o].ret for o in owners] for res in s.match.results])
    return LeagueResult(s.spec.name, len(returns), s.config.seed, entrants, returns, [], 0.0,
                        seed_stride=ROUND_SEED_STRIDE)


def lesson_context(s: Session, playing: bool) -> dict:
    """For the lesson report, beside the results JSON: each reported turn's env, mode, agent and the
    players' names (the names as typed by the end of the match)."""
    turns = list(s.turns_context)
    if s.turn is not None and playing and s.turn.clock.k:
        turns.append(s.turn_context())
    return {"names": dict(s.match.names), "turns": turns}


def match_section(s: Session, out, headline: str) -> dict:
    """The match's figures as the results screen shows them: its headline and lines, the table's
    columns and each player's per-round figures (those the scoreboard keeps, under the same names)."""
    figures = match_figures(s.match.results, s.spec.name, out.rounds_won)
    return {"headline": headline, "lines": text.outcome_lines(out, s.match.names),
            "rounds_played": out.rounds_played, "per": "round",
            "columns": list(families.of_env(s.spec.name).figures.columns),
            "board_column": families.of_env(s.spec.name).figures.board_column,
            "players": [f.as_dict(s.match.names.get(o, o)) for o, f in figures.items()]}


def report(s: Session, playing: bool) -> dict:
    """What happened: settings, each turn's lanes with their per-step records, and the outcome.

    `playing`: a turn is under way (its steps so far are reported, as not finished)."""
    turns = list(s.turns_played)
    if s.turn is not None and playing and s.turn.clock.k:
        turns.append(turn_report(s.turn, finished=False))
    out = s.match.outcome()
    headline = text.outcome_headline(out, s.match.names, s.config.players)
    played = [res.plan.round for res in s.match.results]
    finished = sum(1 for r in set(played) if played.count(r) == len(s.match.plans_of_round(r)))
    partial = None
    if turns and finished < s.config.rounds:  # cut short: say so, never a plain "X wins"
        partial = {"rounds": s.config.rounds, "rounds_finished": finished}
        headline = f"Cut short after {finished} of {s.config.rounds} rounds: {headline}"
    result = {
        "env": s.spec.name, "env_id": s.spec.env_id, "env_kwargs": s.spec.kwargs,
        "mode": s.config.mode, "rounds": s.config.rounds, "players": s.config.players,
        "seed": s.config.seed, "slowmo": s.config.slowmo,
        "agent": None if s.opponent is None else {"name": s.opponent.name, "note": s.opponent.note},
        "league": [{"lane": d, "name": s.match.names.get(d, d), "agent": o.name, "note": o.note,
                    "file": s.opts.league[i]} for i, (d, o) in enumerate(s.league.items())] or None,
        "league_file": s.league_file,
        "turns": turns,
        "outcome": {"headline": headline, "winner": out.winner, "rounds_won": out.rounds_won},
        "match": match_section(s, out, headline),
        "log": [list(e) for e in s.log],
    }
    if partial is not None:
        result["partial"] = partial
    return result
