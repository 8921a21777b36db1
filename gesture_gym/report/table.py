"""The lesson report's rounds as a CSV beside the page (report.csv): one row per player per round,
the figures under the results screen's names, for a spreadsheet or a mark book."""

from __future__ import annotations

import csv
import io

from gesture_gym.report.games import CELLS, games
from gesture_gym.report.lesson import Lesson

FIGURE_COLUMNS = ("Score", "Upright", "Longest balance", "Falls", "Discomfort", "Energy", "Cost", "Total",
                  "Return")
HEAD = ("file", "game", "env", "mode", "agent", "round", "turn", "player", "finished", *FIGURE_COLUMNS)


def rows(lesson: Lesson) -> list[list[object]]:
    """The rows under HEAD; a figure another family has not is left empty."""
    out: list[list[object]] = []
    for m in lesson.matches:
        for n, g in enumerate(games(m.data), start=1):
            for lane in g.lanes:
                figures = [CELLS[c](lane.score) if c in g.columns else None for c in FIGURE_COLUMNS]
                out.append([m.path.name, n, g.env, g.mode, g.agent or "", lane.round, lane.turn, lane.name,
                            "yes" if lane.finished else "no", *("" if v is None else v for v in figures)])
    return out


def to_csv(lesson: Lesson) -> str:
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(HEAD)
    w.writerows(rows(lesson))
    return buf.getvalue()
