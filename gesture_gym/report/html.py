"""The lesson report as one self-contained HTML page: styles inline, charts as SVG, pictures as data URIs."""

from __future__ import annotations

import base64
import time
from html import escape
from itertools import groupby
from pathlib import Path
from typing import Any

from gesture_gym.report.lesson import Lesson, Match, TrainedAgent
from gesture_gym.report.svg import line_chart

STYLE = """
body{background:#161a22;color:#e8e8e8;font:15px/1.45 system-ui,sans-serif;margin:0 auto;max-width:1180px;
padding:24px}
h1{font-size:30px;margin:0 0 4px}h2{font-size:22px;border-bottom:2px solid #3fa7e0;padding-bottom:4px;
margin-top:34px}h3{font-size:17px;margin:20px 0 6px}.muted{color:#a8acb6}
table{border-collapse:collapse;margin:8px 0 14px}th,td{padding:4px 12px;text-align:left}
th{background:#262c38;color:#a8acb6;font-weight:600}tr:nth-child(even) td{background:#1c212b}
td.n,th.n{text-align:right;font-variant-numeric:tabular-nums}.won{color:#5cc46a}.lost{color:#e0507a}
.cards{display:flex;gap:14px;flex-wrap:wrap;margin:14px 0}.card{background:#1f2430;border-radius:8px;
padding:10px 16px;min-width:130px}.card b{font-size:26px;display:block}svg{max-width:100%}
img{max-width:min(100%,640px)}img,svg{border-radius:6px;margin:4px 8px 4px 0}
.row{display:flex;flex-wrap:wrap;align-items:flex-start}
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
        best = [s["name"] for s in st[:8]]
        returns = lg.get("returns", {})
        out.append(line_chart({n: returns.get(n, []) for n in best}, "return per episode (same starts)",
                              "episode", "return"))
        if lg.get("refused"):
            items = "".join(f"<li>{escape(Path(r['file']).name)}: {escape(r['reason'])}</li>"
                            for r in lg["refused"])
            out.append(f'<p class="muted">Could not play:</p><ul class="muted">{items}</ul>')
    return "".join(out)


def _lane_curves(turn: dict[str, Any]) -> dict[str, tuple[list[float], list[float]]]:
    curves = {}
    for lane in turn.get("lanes", []):
        t, total, ys = [], 0.0, []
        for s in lane.get("steps", []):
            total += float(s.get("reward", 0.0))
            t.append(float(s.get("t", len(t))))
            ys.append(total)
        curves[str(lane.get("owner", "?"))] = (t, ys)
    return curves


def match_section(matches: list[Match]) -> str:
    if not matches:
        return ""
    out = ["<h2>Matches played, step by step</h2>"]
    for m in matches:
        d = m.data
        head = (d.get("outcome") or {}).get("headline", "")
        names = {a.get("lane"): a.get("name") for a in d.get("league") or []}
        agent = f"{len(names)} agents" if names else (d.get("agent") or {}).get("name", "-")
        out.append(f"<h3>{escape(str(d.get('mode', '')))} on {escape(str(d.get('env', '')))}: "
                   f"{escape(str(head))}</h3><p class='muted'>{escape(m.path.name)}, "
                   f"{escape(str(agent))}</p>")
        rows = []
        for i, turn in enumerate(d.get("turns", [])):
            label = i + 1 if turn.get("finished", True) else f"{i + 1} (cut short)"
            for lane in turn.get("lanes", []):
                sc = lane.get("score") or {}
                who = names.get(lane.get("owner"), lane.get("owner"))
                rows.append([label, who, sc.get("return"), sc.get("score"), sc.get("upright_s")])
        out.append(_table(["round", "player", "return", "score", "upright s"], rows, {0, 2, 3, 4}))
        turns = [{names.get(k, k): v for k, v in _lane_curves(turn).items()} for turn in d.get("turns", [])[:6]]
        if turns and all(len(c) == 1 for c in turns):  # turn by turn from the same start: one chart
            turns = [{f"{k} (turn {i + 1})": v for i, c in enumerate(turns) for k, v in c.items()}]
        charts = []
        for i, curves in enumerate(turns):
            if curves and any(ys for _, ys in curves.values()):
                xs = max(curves.values(), key=lambda c: len(c[0]))[0]
                title = "return so far" if len(turns) == 1 else f"round {i + 1}: return so far"
                charts.append(line_chart({k: ys for k, (_, ys) in curves.items()}, title, "seconds",
                                         "return", xs))
        out.append(f'<div class="row">{"".join(charts)}{"".join(_png(p) for p in m.pictures)}</div>')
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
