"""The lesson report as one self-contained HTML page: styles inline, charts as SVG, pictures as data URIs."""

from __future__ import annotations

import base64
import time
from html import escape
from itertools import groupby
from pathlib import Path
from typing import Any

from gesture_gym.game.league import POINTS, WINS, refused_lines
from gesture_gym.report.games import UNITS, Game, games
from gesture_gym.report.lesson import Lesson, Match, TrainedAgent
from gesture_gym.report.svg import line_chart
from gesture_gym.ui.palette import hex_colour, owner_colour

STYLE = """
body{background:#161a22;color:#e8e8e8;font:16px/1.45 system-ui,sans-serif;margin:0;padding:24px 3vw}
h1{font-size:32px;margin:0 0 4px}h2{font-size:24px;border-bottom:2px solid #56b4e9;padding-bottom:4px;
margin-top:34px}h3{font-size:19px;margin:20px 0 6px}.muted{color:#a8acb6}
table{border-collapse:collapse;margin:8px 0 14px}th,td{padding:4px 14px;text-align:left}
th{background:#262c38;color:#c8ccd6;font-weight:600}tr:nth-child(even) td{background:#1c212b}
td.n,th.n{text-align:right;font-variant-numeric:tabular-nums}.won{color:#009e73}.lost{color:#d55e00}
.cards{display:flex;gap:14px;flex-wrap:wrap;margin:14px 0}.card{background:#1f2430;border-radius:8px;
padding:10px 16px;min-width:130px}.card b{font-size:28px;display:block}
.row{display:grid;grid-template-columns:repeat(auto-fill,minmax(540px,1fr));gap:14px;align-items:start;
margin:6px 0 10px}.row svg,.row img{width:100%;height:auto}img,svg{border-radius:6px;display:block}
.defs{font-size:14px;margin:0 0 10px}.swatch{display:inline-block;width:14px;height:14px;
border-radius:3px;margin-right:6px;vertical-align:-2px}
@media print{
  @page{size:A4 landscape;margin:12mm}
  body{background:#fff;color:#111;padding:0;font-size:12pt}
  .muted{color:#444}th{background:#e8e8e8;color:#111}tr:nth-child(even) td{background:#f4f4f4}
  .card{background:#f0f0f0}h2{border-color:#0072b2}
  section.match{break-before:page}section.match:first-of-type{break-before:auto}
  section.match,table,svg,img{break-inside:avoid}
  .row{grid-template-columns:repeat(2,1fr)}
}
"""


def _png(path: Path) -> str:
    data = base64.b64encode(path.read_bytes()).decode("ascii")
    return f'<img alt="{escape(path.name)}" src="data:image/png;base64,{data}">'


def _table(head: list[str], rows: list[list[Any]], numeric: set[int] = frozenset()) -> str:
    th = "".join(f'<th class="{"n" if i in numeric else ""}">{escape(h)}</th>' for i, h in enumerate(head))
    body = []
    for row in rows:
        cells = []
        for i, v in enumerate(row):
            cls = "n" if i in numeric else ("won" if v == "won" else "lost" if v == "lost" else "")
            cells.append(f'<td class="{cls}">{escape(_text(v))}</td>')
        body.append(f"<tr>{''.join(cells)}</tr>")
    return f"<table><tr>{th}</tr>{''.join(body)}</table>"


def _text(v: Any) -> str:
    if v is None:
        return "-"
    if isinstance(v, float):
        return f"{v:.1f}"
    return str(v)


def _clock(t: float) -> str:
    return time.strftime("%H:%M", time.localtime(t))


def league_section(leagues: list[dict[str, Any]]) -> str:
    if not leagues:
        return '<p class="muted">No league today (`gesture-gym league DIR --env pendulum`).</p>'
    out = []
    for lg in leagues:
        st = lg.get("standings", [])
        seeds = lg.get("seeds") or ["?", "?"]
        out.append(f"<h3>{escape(str(lg.get('env')))}: {len(st)} agents, {escape(str(lg.get('episodes')))} "
                   f"episodes (seeds {escape(str(seeds[0]))}-{escape(str(seeds[-1]))}), "
                   f"{escape(str(lg.get('created', ''))[11:16])}</h3>")
        out.append(_table(["#", "agent", "kind", "points", "wins", "mean", "std", "min", "max"],
                          [[s["rank"], s["name"], s["label"], s["points"], s["wins"], s["mean"], s["std"],
                            s["min"], s["max"]] for s in st], {0, 3, 4, 5, 6, 7, 8}))
        out.append(f'<p class="muted defs">{escape(POINTS)}; {escape(WINS)}.</p>')
        best = [s["name"] for s in st[:8]]
        returns = lg.get("returns", {})
        out.append(line_chart({n: returns.get(n, []) for n in best}, "return per episode (same starts)",
                              "episode", "return"))
        if lg.get("refused"):
            lines = refused_lines([(r["file"], r["reason"]) for r in lg["refused"]])
            out.append(f'<p class="muted">Left out: {escape("; ".join(lines))}</p>')
    return "".join(out)


def _curve(steps: list[dict[str, Any]]) -> tuple[list[float], list[float]]:
    """A lane's return so far against its seconds."""
    t, total, ys = [], 0.0, []
    for st in steps:
        total += float(st.get("reward", 0.0))
        t.append(float(st.get("t", len(t))))
        ys.append(total)
    return t, ys


def _swatch(owner: str) -> str:
    return f'<span class="swatch" style="background:{hex_colour(owner_colour(owner))}"></span>'


def _game_table(g: Game) -> str:
    numeric = set(range(2, 2 + len(g.columns))) | {0}
    head = ["round", "player", *(f"{c} ({UNITS[c]})" if c in UNITS else c for c in g.columns)]
    th = "".join(f'<th class="{"n" if i in numeric else ""}">{escape(h)}</th>' for i, h in enumerate(head))
    body = []
    for lane, row in zip(g.lanes, g.rows(), strict=True):
        cells = [f'<td class="n">{row[0]}{"" if lane.finished else " (cut short)"}</td>',
                 f"<td>{_swatch(lane.owner)}{escape(lane.name)}</td>"]
        cells += [f'<td class="n">{escape(_text(v))}</td>' for v in row[2:]]
        body.append(f"<tr>{''.join(cells)}</tr>")
    owners = {lane.name: lane.owner for lane in g.lanes}
    for row in g.per_round():  # the match's figures, as the results screen showed them
        cells = [f'<td class="n"><b>{row[0]}</b></td>',
                 f"<td>{_swatch(owners[row[1]])}<b>{escape(row[1])}</b></td>"]
        cells += [f'<td class="n"><b>{escape(_text(v))}</b></td>' for v in row[2:]]
        body.append(f'<tr class="total">{"".join(cells)}</tr>')
    return f"<table><tr>{th}</tr>{''.join(body)}</table>"


def _game_charts(g: Game) -> list[str]:
    """One chart a round (a turns-mode round's turns together): each player's return so far."""
    charts = []
    for r in dict.fromkeys(lane.round for lane in g.lanes):
        lanes = [lane for lane in g.lanes if lane.round == r and lane.steps]
        if not lanes:
            continue
        curves = {lane.name: _curve(lane.steps) for lane in lanes}
        colours = {lane.name: hex_colour(owner_colour(lane.owner)) for lane in lanes}
        xs = max(curves.values(), key=lambda c: len(c[0]))[0]
        title = f"round {r}: return so far" if g.rounds > 1 else "return so far"
        charts.append(line_chart({k: ys for k, (_, ys) in curves.items()}, title, "seconds", "return", xs,
                                 colours=colours))
    return charts


def match_section(matches: list[Match]) -> str:
    if not matches:
        return ""
    out = ["<h2>Matches played, step by step</h2>"]
    for m in matches:
        played = games(m.data)
        for i, g in enumerate(played):
            out.append(f'<section class="match"><h3>{escape(g.title)}</h3>'
                       f"<p class='muted'>{escape(m.path.name)}</p>{_game_table(g)}")
            pictures = "".join(_png(p) for p in m.pictures) if i == len(played) - 1 else ""
            if pictures and len(played) > 1:  # named by round number only: whose they are is unknown
                out.append(f'<div class="row">{"".join(_game_charts(g))}</div>'
                           f"<p class='muted'>The round pictures saved beside {escape(m.path.name)} "
                           "(the last game of each round number):</p>")
                out.append(f'<div class="row">{pictures}</div></section>')
                continue
            out.append(f'<div class="row">{"".join(_game_charts(g))}{pictures}</div></section>')
    return "".join(out)


def board_section(lesson: Lesson) -> str:
    out = []
    if lesson.board:
        rows = []
        for created, group in groupby(lesson.board, key=lambda e: e.created):
            for e in group:
                rows.append([_clock(created), e.name, e.env, e.mode, e.rounds, e.ret, e.score, e.result])
        out.append(_table(["time", "player", "env", "mode", "rounds", "return/round", "score", "result"],
                          rows, {4, 5, 6}))
    else:
        out.append('<p class="muted">No match on the scoreboard today.</p>')
    for env, top in lesson.top.items():
        out.append(f"<h3>Best on {escape(env)}, all time</h3>")
        out.append(_table(["#", "player", "mode", "return/round", "score", "day"],
                          [[i + 1, e.name, e.mode, e.ret, e.score,
                            time.strftime("%d %b", time.localtime(e.created))] for i, e in enumerate(top)],
                          {0, 3, 4}))
    return "".join(out)


def ratings_section(lesson: Lesson) -> str:
    """The ratings of the envs rated that day: players and agents on one scale, best first."""
    if not lesson.ratings:
        return '<p class="muted">No rated match today (turns, versus, disturb or a league).</p>'
    out = ['<p class="muted">openskill (Plackett-Luce); the rating is mu - 3 sigma, '
           "<code>gesture-gym ratings</code> lists them.</p>"]
    for env in dict.fromkeys(r.env for r in lesson.ratings):
        mine = [r for r in lesson.ratings if r.env == env]
        out.append(f"<h3>Ratings on {escape(env)}</h3>")
        out.append(_table(["#", "name", "kind", "rating", "mu", "sigma", "matches"],
                          [[i + 1, r.label, r.kind, round(r.ordinal, 2), round(r.mu, 2), round(r.sigma, 2),
                            r.matches] for i, r in enumerate(mine)], {0, 3, 4, 5, 6}))
    return "".join(out)


def agent_section(agents: list[TrainedAgent]) -> str:
    if not agents:
        return '<p class="muted">No agent trained today (T in the game, or `gesture-gym train`).</p>'
    out = []
    for a in agents:
        ev = f", evaluation {a.evaluation:.1f}" if a.evaluation is not None else ""
        out.append(f"<h3>{escape(a.name)}</h3><p class='muted'>{escape(a.env)}, {a.episodes} episodes in "
                   f"{a.seconds:.0f} s{ev}</p>")
        series = {"return": a.returns, **({"moving average": a.moving_avg} if a.moving_avg else {})}
        chart = line_chart(series, f"{a.name}: learning curve", "episode", "return")
        out.append(f'<div class="row">{chart}{_png(a.picture) if a.picture else ""}</div>')
    return "".join(out)


def render(lesson: Lesson) -> str:
    """The whole page."""
    day = time.strftime("%A %d %B %Y", time.strptime(lesson.day, "%Y-%m-%d"))
    cards = [("matches on the scoreboard", len({e.created for e in lesson.board})),
             ("leagues", len(lesson.leagues)), ("agents trained", len(lesson.agents)),
             ("matches step by step", len(lesson.matches))]
    card_html = "".join(f'<div class="card"><b>{n}</b>{escape(label)}</div>' for label, n in cards)
    return (
        f"<!DOCTYPE html><html lang='en'><head><meta charset='utf-8'><title>gesture-gym lesson "
        f"{escape(lesson.day)}</title><style>{STYLE}</style></head><body>"
        f"<h1>gesture-gym lesson, {escape(day)}</h1><p class='muted'>Written {_clock(lesson.created)} by "
        f"<code>gesture-gym report</code>: hands and agents on Gymnasium envs.</p>"
        f"<div class='cards'>{card_html}</div>"
        f"<h2>League standings</h2>{league_section(lesson.leagues)}"
        f"<h2>Scoreboard</h2>{board_section(lesson)}"
        f"<h2>Ratings</h2>{ratings_section(lesson)}"
        f"{match_section(lesson.matches)}"
        f"<h2>Agents trained in class</h2>{agent_section(lesson.agents)}"
        "</body></html>"
    )
