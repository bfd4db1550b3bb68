"""A small inline SVG line plot for the notebook views (no plotting library needed)."""

from __future__ import annotations

import html
import math

from railhunt.display.tables import fmt

__all__ = ["svg_plot"]


def svg_plot(x, y, xlabel: str = "", ylabel: str = "", width: int = 360, height: int = 190) -> str:
    """A small inline SVG line plot of y against x; NaN values break the line.

    Parameters
    ----------
    x, y : sequence of float
        The points, in any unit.
    xlabel, ylabel : str, optional
        Axis labels (units included by the caller).
    width, height : int, optional
        Size of the picture, px.

    Returns
    -------
    str
        An ``<svg>`` element; empty when no point is finite.
    """
    pts = [(float(a), float(b)) for a, b in zip(x, y)]
    good = [(a, b) for a, b in pts if math.isfinite(a) and math.isfinite(b)]
    if not good:
        return ""
    left, right, top, bottom = 58, 12, 10, 34
    x0, x1 = min(a for a, _ in good), max(a for a, _ in good)
    y0, y1 = min(b for _, b in good), max(b for _, b in good)
    x1, y1 = (x1 if x1 > x0 else x0 + 1), (y1 if y1 > y0 else y0 + 1)
    w, h = width - left - right, height - top - bottom

    def px(a, b) -> str:
        return f"{left + (a - x0) / (x1 - x0) * w:.1f},{top + (1 - (b - y0) / (y1 - y0)) * h:.1f}"

    runs, run = [], []
    for a, b in pts:
        if math.isfinite(a) and math.isfinite(b):
            run.append(px(a, b))
        elif run:
            runs, run = runs + [run], []
    runs += [run] if run else []
    lines = "".join(f'<polyline points="{" ".join(r)}" fill="none" stroke="#1f77b4" stroke-width="1.6"/>' for r in runs)
    circles = [px(a, b).split(",") for a, b in good] if len(good) <= 40 else []
    dots = "".join(f'<circle cx="{cx}" cy="{cy}" r="2.2" fill="#1f77b4"/>' for cx, cy in circles)
    e = html.escape
    labels = (
        f'<text x="{left}" y="{height - 18}" font-size="10">{e(fmt(x0))}</text>'
        f'<text x="{width - right}" y="{height - 18}" font-size="10" text-anchor="end">{e(fmt(x1))}</text>'
        f'<text x="{left + w / 2:.0f}" y="{height - 4}" font-size="11" text-anchor="middle">{e(xlabel)}</text>'
        f'<text x="{left - 4}" y="{top + 9}" font-size="10" text-anchor="end">{e(fmt(y1))}</text>'
        f'<text x="{left - 4}" y="{top + h}" font-size="10" text-anchor="end">{e(fmt(y0))}</text>'
        f'<text x="12" y="{top + h / 2:.0f}" font-size="11" text-anchor="middle" '
        f'transform="rotate(-90 12 {top + h / 2:.0f})">{e(ylabel)}</text>'
    )
    frame = f'<rect x="{left}" y="{top}" width="{w}" height="{h}" fill="none" stroke="#888" stroke-width="0.8"/>'
    return (
        f'<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" '
        f'viewBox="0 0 {width} {height}" font-family="sans-serif">{frame}{lines}{dots}{labels}</svg>'
    )
