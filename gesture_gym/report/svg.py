"""Small inline SVG charts for the lesson report: a page that needs no plotting library and no files."""

from __future__ import annotations

import math
from collections.abc import Sequence
from html import escape

COLOURS = ("#3fa7e0", "#f0a030", "#5cc46a", "#e0507a", "#a77fe0", "#d0d060", "#60d0c8", "#c08060")
W, H, PAD_L, PAD_R, PAD_T, PAD_B = 640, 260, 62, 16, 30, 38
MAX_POINTS = 640  # a point per pixel of the chart's width


def _ticks(lo: float, hi: float, n: int = 5) -> list[float]:
    if hi <= lo:
        hi = lo + 1.0
    raw = (hi - lo) / n
    mag = 10 ** math.floor(math.log10(raw))
    step = next(m * mag for m in (1, 2, 2.5, 5, 10) if m * mag >= raw)
    start = math.ceil(lo / step) * step
    return [start + i * step for i in range(int((hi - start) / step) + 1)]


def _fmt(v: float) -> str:
    return f"{v:.0f}" if abs(v) >= 100 or float(v).is_integer() else f"{v:.2g}"


LEGEND_ROW = 20


def _legend_rows(names: Sequence[str], width: int) -> list[list[int]]:
    """The series' indices in legend rows under the plot, as many to a row as fit `width`."""
    rows: list[list[int]] = [[]]
    used = 0
    for i, name in enumerate(names):
        need = 34 + 9 * len(name)
        if rows[-1] and used + need > width:
            rows.append([])
            used = 0
        rows[-1].append(i)
        used += need
    return rows


def line_chart(series: dict[str, Sequence[float]], title: str, xlabel: str, ylabel: str,
               xs: Sequence[float] | None = None, dashed: Sequence[str] = (),
               colours: dict[str, str] | None = None) -> str:
    """Lines of `series` (name -> values; x = 1..n or `xs`), with axes, ticks and a legend under the
    plot (never over the lines); `colours` gives a series its colour (the game's, by player)."""
    n = max((len(v) for v in series.values()), default=0)
    xs = list(xs) if xs is not None else list(range(1, n + 1))
    if n > MAX_POINTS:  # a long series drawn as MAX_POINTS points: a page of kB, not of MB
        keep = sorted({round(i * (n - 1) / (MAX_POINTS - 1)) for i in range(MAX_POINTS)})
        series = {k: [v[i] for i in keep if i < len(v)] for k, v in series.items()}
        xs = [xs[i] for i in keep if i < len(xs)]
    finite = [float(v) for vals in series.values() for v in vals if math.isfinite(float(v))]
    if not finite or n == 0:
        return f'<p class="muted">{escape(title)}: no data</p>'

    x0, x1 = min(xs), max(xs) if max(xs) > min(xs) else min(xs) + 1
    y0, y1 = min(finite), max(finite)
    if y1 - y0 < 1e-9:
        y0, y1 = y0 - 1, y1 + 1
    y0, y1 = y0 - 0.05 * (y1 - y0), y1 + 0.05 * (y1 - y0)

    def px(x: float) -> float:
        return PAD_L + (x - x0) / (x1 - x0) * (W - PAD_L - PAD_R)

    def py(y: float) -> float:
        return PAD_T + (y1 - y) / (y1 - y0) * (H - PAD_T - PAD_B)

    legend = _legend_rows(list(series), W - PAD_L - PAD_R)
    full_h = H + LEGEND_ROW * len(legend) + 6
    out = [f'<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 {W} {full_h}" width="{W}" '
           f'height="{full_h}" role="img" aria-label="{escape(title)}">',
           f'<rect width="{W}" height="{full_h}" fill="#1f2430"/>',
           f'<text x="{PAD_L}" y="19" fill="#e8e8e8" font-size="14" font-weight="bold">{escape(title)}</text>']
    for t in _ticks(y0, y1):
        out.append(f'<line x1="{PAD_L}" x2="{W - PAD_R}" y1="{py(t):.1f}" y2="{py(t):.1f}" stroke="#3a4150"/>')
        out.append(f'<text x="{PAD_L - 6}" y="{py(t) + 4:.1f}" fill="#a8acb6" font-size="11" '
                   f'text-anchor="end">{_fmt(t)}</text>')
    for t in _ticks(x0, x1, 6):
        out.append(f'<text x="{px(t):.1f}" y="{H - PAD_B + 15}" fill="#a8acb6" font-size="11" '
                   f'text-anchor="middle">{_fmt(t)}</text>')
    out.append(f'<text x="{(PAD_L + W - PAD_R) / 2}" y="{H - 6}" fill="#a8acb6" font-size="12" '
               f'text-anchor="middle">{escape(xlabel)}</text>')
    mid = (PAD_T + H - PAD_B) / 2
    out.append(f'<text x="14" y="{mid}" fill="#a8acb6" font-size="12" text-anchor="middle" '
               f'transform="rotate(-90 14 {mid})">{escape(ylabel)}</text>')
    picked = [(colours or {}).get(name) or COLOURS[i % len(COLOURS)] for i, name in enumerate(series)]
    for i, (name, vals) in enumerate(series.items()):
        pts = " ".join(f"{px(x):.1f},{py(float(v)):.1f}" for x, v in zip(xs, vals, strict=False)
                       if math.isfinite(float(v)))
        dash = ' stroke-dasharray="5 4"' if name in dashed else ""
        out.append(f'<polyline points="{pts}" fill="none" stroke="{picked[i]}" stroke-width="2.5"{dash}>'
                   f'<title>{escape(name)}</title></polyline>')
    names = list(series)
    for row, members in enumerate(legend):
        lx, ly = PAD_L, H + 4 + LEGEND_ROW * row
        for i in members:
            out.append(f'<g class="legend"><rect x="{lx}" y="{ly + 6}" width="18" height="5" '
                       f'fill="{picked[i]}"/><text x="{lx + 24}" y="{ly + 13}" fill="#e8e8e8" '
                       f'font-size="14">{escape(names[i])}</text></g>')
            lx += 34 + 9 * len(names[i])
    out.append("</svg>")
    return "".join(out)
