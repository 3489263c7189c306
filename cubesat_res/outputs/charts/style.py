"""Chart conventions shared by the plots: distinct line styles, labels that never overlap, time in readable units.

- :func:`distinct_styles`: ``n`` (colour, line style) pairs, no two colours alike up to 20 (then line styles);
- :func:`spread`: label positions moved apart so that none overlaps; :func:`label_gap` the gap one line of text
  needs in axes fraction;
- :func:`time_unit`: seconds, hours or days for a time axis, by the span of the run;
- :func:`legend_outside`: a legend right of the axes, off the data;
- :func:`format_probability`: a probability that reads "3e-4" rather than "0.000" when it is small.
"""

from __future__ import annotations

import math

import numpy as np

#: A qualitative map of 20 colours, strong ones first: matplotlib's tab10 without its grey (kept for bands and
#: tracks), five dark tones of tab20b, six light tones of tab20. A panel takes its curves' colours in this order.
QUALITATIVE = (
    "#1f77b4",
    "#ff7f0e",
    "#2ca02c",
    "#d62728",
    "#9467bd",
    "#8c564b",
    "#e377c2",
    "#bcbd22",
    "#17becf",
    "#393b79",
    "#637939",
    "#8c6d31",
    "#843c39",
    "#7b4173",
    "#aec7e8",
    "#98df8a",
    "#ff9896",
    "#c5b0d5",
    "#f7b6d2",
    "#dbdb8d",
)
#: Line styles taken in turn when a panel has more curves than colours.
SOLID_STYLES = ("-", (0, (6, 1.5, 1, 1.5)))
DASHED_STYLES = ("--", ":")


def distinct_styles(n: int, linestyles=SOLID_STYLES, offset: int = 0) -> list[dict]:
    """``n`` keyword sets ``{color, ls}``, pairwise different: the colours of :data:`QUALITATIVE` from index
    ``offset`` on, each once, with the first line style, then all colours again with the next style.

    Two groups of one panel (e.g. excitable curves with :data:`SOLID_STYLES`, the others with
    :data:`DASHED_STYLES`) keep apart in colour too when the second starts at the first's count as ``offset``.
    """
    k = len(QUALITATIVE)
    if n + offset > k * len(linestyles):
        raise ValueError(f"{n + offset} distinct styles asked for, {k * len(linestyles)} available")
    return [dict(color=QUALITATIVE[(i + offset) % k], ls=linestyles[(i + offset) // k]) for i in range(n)]


def spread(positions, min_gap: float, lo: float = -math.inf, hi: float = math.inf) -> np.ndarray:
    """Label positions moved apart to at least ``min_gap`` (same units), order kept, as little as possible.

    A pass up then down (labels sorted by position); when the labels cannot all fit between ``lo`` and ``hi``
    the gap is kept and the column overruns ``hi``.
    """
    p = np.asarray(positions, dtype=float)
    order = np.argsort(p, kind="stable")
    q = p[order].copy()
    for i in range(1, q.size):
        q[i] = max(q[i], q[i - 1] + min_gap)
    if q.size and q[-1] > hi:
        q[-1] = hi
        for i in range(q.size - 2, -1, -1):
            q[i] = min(q[i], q[i + 1] - min_gap)
    if q.size and q[0] < lo:
        q += lo - q[0]
    out = np.empty_like(q)
    out[order] = q
    return out


def label_gap(ax, fontsize_pt: float, lines: int = 1, factor: float = 1.35) -> float:
    """The height of ``lines`` lines of ``fontsize_pt`` text (times ``factor``) as a fraction of the axes height
    (the axes' current position: call after the layout is fixed)."""
    fig = ax.figure
    height_in = ax.get_position().height * fig.get_figheight()
    return factor * lines * fontsize_pt / 72.0 / max(height_in, 1e-6)


#: (name, seconds) of the time units of a time axis, longest first.
TIME_UNITS = (("days", 86400.0), ("h", 3600.0), ("s", 1.0))


def time_unit(span_s: float) -> tuple[str, float]:
    """(unit label, seconds per unit) for a time axis spanning ``span_s`` [s]: days from 3 days, hours from 3 h."""
    for name, scale in TIME_UNITS:
        if span_s >= 3.0 * scale:
            return name, scale
    return "s", 1.0


def legend_outside(ax, **kw):
    """A legend right of ``ax``, top-aligned, off the data (the figure must leave room for it)."""
    kw.setdefault("fontsize", 8)
    kw.setdefault("frameon", False)
    return ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0.0, **kw)


def format_probability(p: float, digits: int = 3) -> str:
    """``p`` with ``digits`` decimals when p ≥ 0.01 (or p = 0), else one significant digit as ``3e-4``; "n/a" for NaN."""
    if not math.isfinite(p):
        return "n/a"
    if p == 0.0 or p >= 0.01:
        return f"{p:.{digits}f}"
    mantissa, exponent = f"{p:.0e}".split("e")
    return f"{mantissa}e{int(exponent)}"


def end_labels(ax, ends, x_frac: float, fontsize: float = 7, ha: str = "left", max_leader: float = 0.2) -> list:
    """Label curves in a column at ``x_frac`` (axes fraction), each joined to its curve's end by a thin line,
    the labels spread vertically so that none overlaps (call once the axes' limits and layout are fixed).

    ``ends``: (text, colour, x, y, bold) per curve, ``x, y`` the curve's end in data coordinates; a curve
    whose end is more than ``max_leader`` (axes fraction) left of the column gets no leader line.
    Returns the annotations.
    """
    if not ends:
        return []
    to_frac = ax.transAxes.inverted()
    xy_frac = [to_frac.transform(ax.transData.transform((x, y))) for _, _, x, y, _ in ends]
    placed = spread([f[1] for f in xy_frac], label_gap(ax, fontsize), 0.0, 1.0)
    out = []
    for (text, colour, _x, _y, bold), f_xy, f_lab in zip(ends, xy_frac, placed):
        # a leader to the curve's end when it is near the column; a curve that leaves the view far from it
        # is named at the height where it leaves, in its colour, without a line across the chart
        near = abs(x_frac - f_xy[0]) < max_leader
        out.append(
            ax.annotate(
                text,
                xy=tuple(f_xy),
                xytext=(x_frac, f_lab),
                xycoords="axes fraction",
                textcoords="axes fraction",
                fontsize=fontsize,
                color=colour,
                va="center",
                ha=ha,
                fontweight="bold" if bold else "normal",
                annotation_clip=False,
                arrowprops=dict(arrowstyle="-", lw=0.4, color=colour, shrinkA=0, shrinkB=0) if near else None,
            )
        )
    return out
