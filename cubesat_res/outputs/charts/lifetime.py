"""``lifetime --plot``: altitude against calendar date per solar-cycle level, and the critical curves along the
median decay against the spin band."""

from __future__ import annotations

from typing import Optional

import numpy as np

from cubesat_res.analysis.lifetime import LifetimeResult
from cubesat_res.analysis.timeline import TimelineResult
from cubesat_res.outputs.charts.figures import pyplot
from cubesat_res.outputs.charts.style import SOLID_STYLES, distinct_styles
from cubesat_res.units import rad_to_deg

_LEVEL_COLOURS = {"p05": "tab:blue", "p50": "black", "p95": "tab:red"}


def _dates(res: LifetimeResult, t_s: np.ndarray) -> np.ndarray:
    start = np.datetime64(res.epoch_utc.replace(tzinfo=None), "ms")
    return start + (np.asarray(t_s, dtype=float) * 1e3).astype("timedelta64[ms]")


def _short(c) -> str:
    """A curve's mark on the decay: ratio and precession initial; an atlas band's with "atlas"."""
    text = f"{c.ratio_label} {c.precession[:1]}".strip()
    return f"atlas {text}" if c.source == "atlas" else text


def _long(c) -> str:
    if c.source == "atlas":
        return f"atlas band {c.ratio_label} {c.precession}".strip()
    return f"λ/ω = {c.ratio_label} {c.precession}"


def lifetime_figure(res: LifetimeResult, tl: Optional[TimelineResult] = None):
    """Altitude [km] against the date (UTC) for each run, the floor dashed; with a timeline, the first entries of the
    gate level's curves marked on its decay, and a second panel of those curves' critical rates [°/s] against the
    date with the spin band and its margin shaded."""
    plt = pyplot()
    rows = 2 if tl is not None else 1
    fig, axes = plt.subplots(rows, 1, figsize=(11, 4.2 * rows), sharex=True, squeeze=False, layout="constrained")
    ax = axes[0, 0]
    for r in res.runs:
        life = "not reached" if r.lifetime_s is None else f"{r.lifetime_s / 86400.0:.0f} days"
        ax.plot(
            _dates(res, r.time_s),
            r.altitude_m / 1e3,
            color=_LEVEL_COLOURS.get(r.level, "black"),
            lw=1.8,
            label=f"{r.level}: {life}",
        )
    ax.axhline(
        res.floor_altitude_m / 1e3, color="grey", ls="--", lw=1.0, label=f"floor {res.floor_altitude_m / 1e3:g} km"
    )
    ax.set_ylabel("altitude H [km]")
    ax.set_title(
        f"{res.satellite}: orbit-only decay from {res.initial_altitude_m / 1e3:.0f} km "
        f"({res.epoch_utc.strftime('%Y-%m-%d')})"
    )
    ax.grid(alpha=0.3)
    if tl is not None:
        gate = res.gate_run
        firsts = tl.first_crossings(gate.level)
        for w, c in firsts:
            ax.plot(_dates(res, np.array([w.start_s])), [w.start_altitude_m / 1e3], "o", color="tab:orange", ms=5)
            ax.annotate(
                _short(c),
                (_dates(res, np.array([w.start_s]))[0], w.start_altitude_m / 1e3),
                textcoords="offset points",
                xytext=(4, 4),
                fontsize=7,
            )
        ax.plot([], [], "o", color="tab:orange", label=f"curve within the margin ({gate.level})")
        bx = axes[1, 0]
        lo, hi = (float(rad_to_deg(x)) for x in tl.spin_rad_s)
        m = tl.margin
        bx.axhspan(lo * (1.0 - m), hi * (1.0 + m), color="tab:red", alpha=0.12, label=f"spin band ± {m * 100:g} %")
        bx.axhspan(lo, hi, color="tab:red", alpha=0.35) if hi > lo else bx.axhline(lo, color="tab:red", lw=1.5)
        mine = [c for c in tl.for_level(gate.level) if c.excitable or tl.all_curves]
        styles = iter(distinct_styles(len(mine), SOLID_STYLES))
        dates = _dates(res, gate.time_s)
        for c in mine:
            style = next(styles)
            if c.band_rad_s is not None:  # an atlas's band: shaded between its edges
                lo_b, hi_b = (rad_to_deg(x) for x in c.band_rad_s)
                bx.fill_between(dates, lo_b, hi_b, color=style.get("color"), alpha=0.35, lw=0, label=_long(c))
                continue
            bx.plot(dates, rad_to_deg(c.rate_rad_s), lw=2.0 if c.excitable else 1.0, label=_long(c), **style)
        bx.set_ylim(0.0, max(3.0 * hi, 1.0))
        bx.set_ylabel("critical rate ω_x,kr [°/s] (eq. (29)" + ("; shaded: atlas bands)" if tl.atlas_source else ")"))
        bx.set_xlabel("date (UTC)")
        bx.set_title(f"critical curves along the {gate.level} decay against the spin band")
        bx.grid(alpha=0.3)
        bx.legend(fontsize=7, ncol=2, loc="upper left")
    else:
        ax.set_xlabel("date (UTC)")
    ax.legend(fontsize=8, loc="lower left")
    fig.autofmt_xdate()
    return fig
