"""The presenter's end-of-turn and end-of-match views: the round banner, the results table (with
the ladder's lines) and the scoreboard."""

from __future__ import annotations

import time

from gesture_gym.game import families
from gesture_gym.game.figures import match_figures
from gesture_gym.game.plans import AGENT, HUMANS, is_agent
from gesture_gym.game.scoring import Score
from gesture_gym.play.rated import matched_level, rating_lines
from gesture_gym.play.report import board_modes
from gesture_gym.play.session import Session
from gesture_gym.ui import screens, text, theme
from gesture_gym.ui.day_view import DayColumn, NextStudentView
from gesture_gym.ui.game_view import PLAYER2, TEAM
from gesture_gym.ui.league_view import LEAGUE_COLOURS

COLOURS = {"p1": theme.HUMAN, "p2": PLAYER2, AGENT: theme.AGENT, "team": TEAM}
COLOURS.update({f"{AGENT}:{i + 1}": c for i, c in enumerate(LEAGUE_COLOURS)})


class ResultsPresenter:
    """The round banner, the results table and the scoreboard, from the session (the presenter's part
    for the ends of turns and matches)."""

    def __init__(self, session: Session) -> None:
        self.s = session

    def round_banner(self) -> tuple[str, str, tuple[int, int, int]]:
        """The banner after a turn: its title, the line under it, its colour."""
        s = self.s
        res = s.match.results[-1]
        r = res.plan.round
        done = len([x for x in s.match.results if x.plan.round == r]) == len(s.match.plans_of_round(r))
        if not done:
            nxt = s.match.plan.players[0]
            return (f"Turn over: {text.headline_text(res.scores)}",
                    f"next: {s.name_of(nxt)} from the same start", theme.WARN)
        w = s.match.round_winner(r)
        if w is None:
            title = f"Round {r} over"
        elif w == "humans":
            title = f"Round {r}: you knocked it over!"
        else:
            title = f"Round {r}: {s.name_of(w).title()} wins" if w != "p1" or s.config.players > 1 \
                else f"Round {r}: you win!"
        scores = s.match.round_results(r)
        sub = "   ".join(f"{s.name_of(o, short=True).title()} {text.headline(sc)[0]}"
                         for o, sc in scores.items())
        return title, sub, COLOURS.get(w, theme.WARN) if w else theme.WARN

    def results_view(self, naming: list[str], typed: str) -> screens.ResultsView:
        s = self.s
        out = s.match.outcome()
        fig = families.of_env(s.spec.name).figures
        columns = ["", *fig.columns, "Rounds won"]
        rows = []
        for owner, f in match_figures(s.match.results, s.spec.name, out.rounds_won).items():
            name = s.match.names[owner] if is_agent(owner) else s.name_of(owner, short=True).title()
            rows.append(screens.ResultRow(name, COLOURS.get(owner, theme.TEXT),
                                          [*f.cells.values(), str(f.rounds_won)], f.points))
        if s.config.game_mode.from_files:  # the standings: best first
            rows.sort(key=lambda row: (-int(row.cells[-1]), -row.points))
        prompt = f"Name for {s.match.names[naming[0]]} (type, then Enter):" if naming else ""
        said = text.outcome_lines(out, s.match.names)
        lines = said[:1] if out.decided == "rounds" else []
        lines.append(f"figures per round; every player started from the same states (seed {s.config.seed})")
        lines.extend(self.ladder_lines(out.winner))
        if (matched := matched_level(s)) is not None:
            lines.append(matched.line)
        headline = text.outcome_headline(out, s.match.names, s.config.players)
        view = screens.ResultsView(headline, COLOURS.get(out.winner, theme.WARN), columns, rows,
                                   lines, prompt, typed)
        if naming:
            view.footer = "Enter: save the name   Backspace: correct   Esc: quit"
        elif s.rounds.plots:
            view.footer = "Enter: the scoreboard   P: pictures   R: again   N: next student   Esc: quit"
        return view

    def ladder_lines(self, winner: str | None) -> list[str]:
        """Beat it to climb: what the results say about the agent ladder."""
        from gesture_gym.game.ladder import next_level

        s = self.s
        if s.level is None:  # with a matched level, its own line says what L plays
            if s.ladder_top is None or matched_level(s) is not None:
                return []
            return ["L: play the agent ladder from level 1"]
        nxt = next_level(s.level.level, s.ladder_top or s.level.level, winner in HUMANS)
        if nxt is not None and matched_level(s) is not None:  # L plays the matched level
            return [f"You beat agent level {s.level.level}!"]
        if nxt is not None:
            return [f"You beat agent level {s.level.level}! L: climb to level {nxt}"]
        if winner in HUMANS:
            return [f"You beat the top level ({s.level.level}): the master"]
        return [f"agent {s.level.label}: beat it to climb (R: again)"]

    def next_student_view(self, hid: str, typed: str) -> NextStudentView:
        """The next-student screen: the settings kept, the name asked for, today's leaderboard."""
        from gesture_gym.game.day_board import day_board, midnight

        s = self.s
        level = f", agent {s.level.label}" if s.level is not None else ""
        settings = f"{s.spec.name}, {s.config.mode}{level}: the same settings for the next student"
        who = "Next student" if s.config.players == 1 else f"Next {s.match.names.get(hid, hid)} (P{hid[1:]})"
        last = s.match.names[hid]
        entries = s.scoreboard.since(midnight()) if s.scoreboard is not None else []
        boards = [DayColumn(b.env, b.figure, b.rows) for b in day_board(entries, top=8)]
        return NextStudentView(settings, f"{who}: type your name, then Enter", f"Enter alone keeps: {last}",
                               typed, boards, mark=last)

    def board_view(self) -> screens.BoardView:
        s = self.s
        fig = families.of_env(s.spec.name).figures
        modes = board_modes(s.config.mode)
        top = s.scoreboard.top(s.spec.name, modes=modes) if s.scoreboard is not None else []
        rows = []
        for i, e in enumerate(top):
            score = "-" if e.score is None else fig.board(e.score)
            rows.append([f"{i + 1}. {e.name}", f"{e.ret:.0f}", score,
                         e.mode, f"{e.slowmo:g}x", "-" if e.beaten is None else f"level {e.beaten}",
                         time.strftime("%d %b", time.localtime(e.created))])
        title = f"SCOREBOARD  {s.spec.name}  {s.config.game_mode.board_title}"
        note = s.scoreboard.note if s.scoreboard is not None else "no scoreboard"
        agent = [res.scores[AGENT] for res in s.match.results if AGENT in res.scores]
        if agent and not note and s.config.game_mode.compares_agent:
            a, n = Score.total(agent), len(agent)
            note = f"for comparison, the agent this match: {fig.agent(a, n)}"
        if s.level is not None and (nxt := self.ladder_lines(s.match.outcome().winner)):
            note = f"{nxt[0]}   |   {note}" if note else nxt[0]
        if (matched := matched_level(s)) is not None:
            note = f"{matched.line}   |   {note}" if note else matched.line
        view = screens.BoardView(title, ["", "Return", fig.board_column, "Mode", "Speed", "Beat", "Date"],
                                 rows, s.board_highlight, note=note, ratings=rating_lines(s))
        if s.rounds.plots:
            view.footer = "Enter or R: play again   N: next student   P: pictures   Tab: switch env   Esc: quit"
        return view
