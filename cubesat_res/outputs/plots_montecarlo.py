"""PNG charts of a ``montecarlo`` run (matplotlib, Agg backend imported lazily).

- ``<name>-alpha-max.png``: histogram of α_max and its empirical CDF, the limit marked;
- ``<name>-omega-x.png``: initial ω_x against α_max coloured by violation, with the critical rates
  of the excitable ratios at the start altitude as vertical lines (Barinova et al. 2021, eq. (29));
- ``<name>-convergence.png``: P(violation) against the number of samples with its 95 % Wilson band;
- ``<name>-sensitivity.png``: Spearman ρ of each dispersed field with α_max.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from cubesat_res.analysis.statistics import running_proportion

_DEG = 180.0 / math.pi


def _figure(figsize=(8.0, 4.5)):
    from cubesat_res.outputs.figures import pyplot

    fig = pyplot().figure(figsize=figsize, dpi=100)
    fig.subplots_adjust(left=0.10, right=0.88, bottom=0.13, top=0.90)
    return fig


def _save(fig, path: Path) -> Path:
    from cubesat_res.outputs.figures import save_figure

    path.parent.mkdir(parents=True, exist_ok=True)
    return save_figure(fig, path, dpi=100)


def alpha_max_figure(outcomes, summary):
    """Histogram and CDF of α_max [deg] with the violation limit."""
    a = np.array([o.alpha_max_rad for o in outcomes if o.valid]) * _DEG
    fig = _figure()
    ax = fig.add_subplot(1, 1, 1)
    ax.hist(a, bins=min(60, max(10, int(math.sqrt(max(a.size, 1))))), color="tab:blue", alpha=0.7)
    ax.set_xlabel("α max over the run [deg]")
    ax.set_ylabel("samples")
    ax2 = ax.twinx()
    xs = np.sort(a)
    ax2.step(xs, np.arange(1, xs.size + 1) / max(xs.size, 1), where="post", color="black", lw=1.2, label="CDF")
    ax2.set_ylabel("cumulative fraction [-]")
    ax2.set_ylim(0.0, 1.02)
    lim = summary.alpha_limit_rad * _DEG
    ax.axvline(lim, color="tab:red", ls="--", lw=1.5, label=f"limit {lim:g}°")
    ax.legend(loc="upper left", fontsize=8)
    ax.set_title(f"{summary.name}: α max of {a.size} valid samples")
    return fig


def omega_x_figure(outcomes, summary, omega_x_deg_s, critical):
    """Initial ω_x [°/s] vs α_max [deg], coloured by violation, eq. (29) critical rates as vertical lines.

    ``omega_x_deg_s``: the initial ω_x per outcome; ``critical``: (label, precession, rate [rad/s]).
    """
    valid = np.array([o.valid for o in outcomes], dtype=bool)
    wx = np.asarray(omega_x_deg_s, dtype=float)[valid]
    a = np.array([o.alpha_max_rad for o in outcomes])[valid] * _DEG
    v = np.array([o.violated for o in outcomes], dtype=bool)[valid]
    fig = _figure()
    ax = fig.add_subplot(1, 1, 1)
    ax.scatter(wx[~v], a[~v], s=8, color="tab:blue", label="no violation")
    ax.scatter(wx[v], a[v], s=8, color="tab:red", label="violated")
    lo, hi = (float(wx.min()), float(wx.max())) if wx.size else (0.0, 1.0)
    pad = 0.05 * (hi - lo) if hi > lo else 0.05
    lines: dict = {}  # coincident curves (e.g. 3/4 reverse and -1/4 direct, P eq. (29)) share one line
    for label, prec, rate in critical:
        r = rate * _DEG
        if lo - pad <= r <= hi + pad:
            key = round(r, 6)
            lines.setdefault(key, []).append((label, prec))
    for r, names in lines.items():
        reverse = any(p == "reverse" for _, p in names)
        ax.axvline(r, color="tab:green" if reverse else "0.3", ls="--" if reverse else ":", lw=1)
        ax.annotate(", ".join(f"{lab} {p}" for lab, p in names), (r, 0.02), xycoords=("data", "axes fraction"),
                    rotation=90, fontsize=7, va="bottom", ha="right")
    ax.axhline(summary.alpha_limit_rad * _DEG, color="tab:red", lw=0.8, ls="--")
    ax.set_xlim(lo - pad, hi + pad)
    ax.set_xlabel("initial ω_x [°/s]")
    ax.set_ylabel("α max [deg]")
    ax.set_title(f"α max against the initial spin; lines: critical rates of the excitable ratios at "
                 f"{summary.start_altitude_m / 1e3:g} km (P eq. (29))", fontsize=9)
    ax.legend(loc="upper right", fontsize=8, framealpha=0.9)
    return fig


def convergence_figure(outcomes, summary):
    """P(violation) after each valid sample (in sample order) with its 95 % Wilson band."""
    v = np.array([o.violated for o in outcomes if o.valid], dtype=bool)
    n, p, lo, hi = running_proportion(v)
    fig = _figure()
    ax = fig.add_subplot(1, 1, 1)
    ax.fill_between(n, lo, hi, color="tab:blue", alpha=0.25, label="95 % Wilson interval")
    ax.plot(n, p, color="tab:blue", lw=1.2, label="P(violation)")
    ax.set_xscale("log")
    ax.set_xlabel("valid samples [-]")
    ax.set_ylabel("P(violation) [-]")
    ax.set_ylim(0.0, min(1.0, max(0.05, float(hi[min(len(hi) - 1, 9):].max()) * 1.1 if hi.size else 1.0)))
    ax.legend(loc="upper right", fontsize=8)
    ax.set_title(f"{summary.name}: P(violation) = {summary.p_violation:.4f} "
                 f"[{summary.p_violation_ci95[0]:.4f}, {summary.p_violation_ci95[1]:.4f}]")
    return fig


def sensitivity_figure(summary):
    """Horizontal bars of Spearman ρ(field, α_max)."""
    rows = [s for s in summary.sensitivity]
    fig = _figure((8.0, 1.2 + 0.45 * max(1, len(rows))))
    fig.subplots_adjust(left=0.38, right=0.95, bottom=0.2 if len(rows) > 2 else 0.3, top=0.85)
    ax = fig.add_subplot(1, 1, 1)
    rho = np.array([s.spearman_alpha_max for s in rows], dtype=float)
    y = np.arange(len(rows))
    ax.barh(y, np.nan_to_num(rho), color=["tab:red" if r > 0 else "tab:blue" for r in np.nan_to_num(rho)])
    ax.set_yticks(y, [s.path for s in rows], fontsize=8)
    ax.invert_yaxis()
    ax.axvline(0.0, color="black", lw=0.8)
    ax.set_xlim(-1.0, 1.0)
    ax.set_xlabel("Spearman rank correlation with α max [-]")
    ax.set_title("sensitivity of α max to each dispersed field", fontsize=10)
    return fig


def write_montecarlo_plots(outcomes, summary, folder: Path, name: str, omega_x_deg_s, critical) -> list[Path]:
    """Draw the four charts into ``folder``; returns their paths."""
    folder = Path(folder)
    if not any(o.valid for o in outcomes):
        return []
    return [_save(alpha_max_figure(outcomes, summary), folder / f"{name}-alpha-max.png"),
            _save(omega_x_figure(outcomes, summary, omega_x_deg_s, critical), folder / f"{name}-omega-x.png"),
            _save(convergence_figure(outcomes, summary), folder / f"{name}-convergence.png"),
            _save(sensitivity_figure(summary), folder / f"{name}-sensitivity.png")]
