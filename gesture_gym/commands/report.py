"""`gesture-gym report`: the day's lesson on one self-contained HTML page."""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

from gesture_gym.errors import printable


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "report", help="the day's lesson as one HTML page: leagues, scoreboard, matches, agents trained",
        description="Gather the day's scoreboard entries, leagues and matches (the session folder in the "
                    "data folder), results JSON files with their round pictures and the agents trained "
                    "in class (with their learning curves) into one HTML file with everything embedded, "
                    "and the matches' rounds into a CSV beside it (report.csv). It prints one match "
                    "a page.")
    p.add_argument("--day", default=None, metavar="YYYY-MM-DD", help="the day (default today)")
    p.add_argument("--out", type=Path, default=None,
                   help="the HTML file (default: report.html in the day's session folder)")
    p.add_argument("--results", type=Path, action="append", default=[], metavar="JSON",
                   help="a results JSON of play or replay to include, with its round pictures (repeat)")
    p.add_argument("--runs", type=Path, action="append", default=[], metavar="DIR",
                   help="a folder of `gesture-gym train` runs to look in for today's agents (repeat; "
                        "the kept agents in the data folder are always included)")
    p.add_argument("--scoreboard", default=None, metavar="FILE",
                   help="the scoreboard database (default: scoreboard.sqlite3 in the data folder)")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from gesture_gym.errors import UserError
    from gesture_gym.game import journal
    from gesture_gym.outputs import check_output

    if args.day is not None:
        try:
            time.strptime(args.day, "%Y-%m-%d")
        except ValueError:
            raise UserError(f"--day {args.day!r}: write the date as YYYY-MM-DD, e.g. 2026-12-15") from None
    for f in args.results:
        if not f.is_file():
            raise UserError(f"--results {f} not found: give a results JSON written by play or replay")
    for d in args.runs:
        if not d.is_dir():
            raise UserError(f"--runs {d} is not a folder: give the --out folder of `gesture-gym train`")
    out = args.out if args.out is not None else journal.day_dir(args.day) / "report.html"
    if out.suffix.lower() == ".csv":
        raise UserError(f"--out {out}: give the page's name, ending in .html (the CSV goes beside it)")
    check_output(out, "--out", [*args.results, args.scoreboard], folder_made=args.out is None)
    check_output(csv_path(out), "--out (its CSV)", [*args.results, args.scoreboard],
                 folder_made=args.out is None)
    lesson = write_report(out, args.day, args.scoreboard, args.results, args.runs)
    for path, why in lesson.skipped:
        sys.stderr.write(f"gesture-gym report: left out {printable(path)}: damaged ({printable(why, 200)})\n")
    note = " (nothing recorded that day yet)" if lesson.empty else ""
    print(f"lesson report: {out}{note}, its rounds as a table: {csv_path(out)}")
    return 0


def write_report(out: Path, day: str | None = None, scoreboard: str | None = None,
                 results: list[Path] = (), runs: list[Path] = ()):
    """Gather the day and write its page to `out` (atomically); returns what it gathered."""
    from gesture_gym.atomic import write_bytes
    from gesture_gym.report.html import render
    from gesture_gym.report.lesson import gather
    from gesture_gym.report.table import to_csv

    lesson = gather(day, scoreboard, list(results), list(runs))
    out.parent.mkdir(parents=True, exist_ok=True)
    write_bytes(out, render(lesson).encode("utf-8"))
    write_bytes(csv_path(out), to_csv(lesson).encode("utf-8"))
    return lesson


def csv_path(out: Path) -> Path:
    """The CSV beside the page: report.html -> report.csv."""
    return out.with_suffix(".csv")


def keep_match(report: dict, scoreboard: str | None = None, results: str | None = None) -> Path:
    """A played match into the day's session (with where its --results file is, for the pictures
    beside it), and the day's report rewritten: returns the report's path."""
    from gesture_gym.game import journal

    journal.record("match", {**report, "results_file": str(Path(results).resolve()) if results else None})
    out = journal.day_dir() / "report.html"
    write_report(out, scoreboard=scoreboard)
    return out
