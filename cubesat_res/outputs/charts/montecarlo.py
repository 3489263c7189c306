"""PNG charts of a ``montecarlo`` run (matplotlib's object API, imported lazily; pyplot's backend untouched).

- ``<name>-alpha-max.png``: histogram of α_max and its empirical CDF, the limit marked;
- ``<name>-omega-x.png``: initial ω_x against α_max coloured by violation, with the critical rates
  of the excitable ratios at the start altitude as vertical lines (Barinova et al. 2021, eq. (29));
- ``<name>-convergence.png``: P(violation) against the number of samples with its 95 % Wilson band;
- ``<name>-sensitivity.png``: Spearman ρ of each dispersed field with α_max, strongest first, with its
  p-value (bars not significant at 5 % hollow).
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from cubesat_res.ensemble.statistics import running_proportion
from cubesat_res.outputs.charts.style import distinct_styles, format_probability
from cubesat_res.units import DEG_PER_RAD


def _figure(figsize=(8.0, 4.5)):
    """A figure of its own (matplotlib's object API: no pyplot, the caller's backend is left alone)."""
    from cubesat_res.outputs.charts.figures import pyplot

    fig = pyplot().figure(figsize=figsize, dpi=100)
    fig.subplots_adjust(left=0.10, right=0.88, bottom=0.13, top=0.90)
    return fig


def _save(fig, path: Path) -> Path:
    from cubesat_res.outputs.charts.figures import save_figure

    path.parent.mkdir(parents=True, exist_ok=True)
    return save_figure(fig, path, dpi=100)


def _outcome_columns(outcomes) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(valid, α max [rad], violated) per outcome: the columns themselves of the columns a table is read into
    (:class:`~cubesat_res.analysis.montecarlo.columns.SampleColumns`; no object per sample made), else gathered."""
    if isinstance(getattr(outcomes, "alpha_max_rad", None), np.ndarray):
        return outcomes.valid, outcomes.alpha_max_rad, outcomes.violated
    obs = list(outcomes)
    return (
        np.array([o.valid for o in obs], dtype=bool),
        np.array([o.alpha_max_rad for o in obs], dtype=float),
        np.array([o.violated for o in obs], dtype=bool),
    )


def alpha_max_figure(outcomes, summary):
    """Histogram and CDF of α_max [deg] with the violation limit."""
    valid, amax, _ = _outcome_columns(outcomes)
    a = amax[valid] * DEG_PER_RAD
    fig = _figure((9.5, 4.5))
    fig.subplots_adjust(right=0.74)
    ax = fig.add_subplot(1, 1, 1)
    ax.hist(a, bins=min(60, max(10, int(math.sqrt(max(a.size, 1))))), color="tab:blue", alpha=0.7)
    ax.set_xlabel("α max over the run [deg]")
    ax.set_ylabel("samples")
    ax2 = ax.twinx()
    xs = np.sort(a)
    ax2.step(xs, np.arange(1, xs.size + 1) / max(xs.size, 1), where="post", color="black", lw=1.2, label="CDF")
    ax2.set_ylabel("cumulative fraction [-]")
    ax2.set_ylim(0.0, 1.02)
    lim = summary.alpha_limit_rad * DEG_PER_RAD
    ax.axvline(lim, color="tab:red", ls="--", lw=1.5, label=f"limit {lim:g}°")
    handles = ax.get_legend_handles_labels()[0] + ax2.get_legend_handles_labels()[0]
    ax.legend(
        handles=handles, loc="upper left", bbox_to_anchor=(1.12, 1.0), borderaxespad=0.0, fontsize=8, frameon=False
    )
    ax.set_title(f"{summary.name}: α max of {a.size} valid samples")
    return fig


def omega_x_figure(outcomes, summary, omega_x_deg_s, critical):
    """Initial ω_x [°/s] vs α_max [deg], coloured by violation, eq. (29) critical rates as vertical lines.

    ``omega_x_deg_s``: the initial ω_x per outcome; ``critical``: (label, precession, rate [rad/s]).
    """
    valid, amax, violated = _outcome_columns(outcomes)
    wx = np.asarray(omega_x_deg_s, dtype=float)[valid]
    a = amax[valid] * DEG_PER_RAD
    v = violated[valid]
    fig = _figure((11.0, 4.8))
    fig.subplots_adjust(left=0.08, right=0.62)
    ax = fig.add_subplot(1, 1, 1)
    ax.scatter(wx[~v], a[~v], s=8, color="tab:blue", label="no violation")
    ax.scatter(wx[v], a[v], s=8, color="tab:red", label="violated")
    lo, hi = (float(wx.min()), float(wx.max())) if wx.size else (0.0, 1.0)
    pad = 0.05 * (hi - lo) if hi > lo else 0.05
    lines: dict = {}  # coincident curves (e.g. 3/4 reverse and -1/4 direct, P eq. (29)) share one line
    for label, prec, rate in critical:
        r = rate * DEG_PER_RAD
        if lo - pad <= r <= hi + pad:
            key = round(r, 6)
            lines.setdefault(key, []).append((label, prec))
    # a colour per line, named in the legend (no labels on the chart to collide); the style says the type
    for (r, names), style in zip(sorted(lines.items()), distinct_styles(len(lines), ("-",), offset=4)):
        reverse = any(p == "reverse" for _, p in names)
        kind = ("reverse" if all(p == "reverse" for _, p in names) else "direct and reverse") if reverse else "direct"
        ax.axvline(
            r,
            color=style["color"],
            ls="--" if reverse else ":",
            lw=1.4,
            label=f"ω_x,kr {', '.join(f'{lab} {p}' for lab, p in names)}: {r:.3f} °/s "
            f"({'dashed' if reverse else 'dotted'}: {kind})",
        )
    ax.axhline(
        summary.alpha_limit_rad * DEG_PER_RAD,
        color="tab:red",
        lw=0.8,
        ls="-.",
        label=f"α limit {summary.alpha_limit_rad * DEG_PER_RAD:g}°",
    )
    ax.set_xlim(lo - pad, hi + pad)
    ax.set_xlabel("initial ω_x [°/s]")
    ax.set_ylabel("α max [deg]")
    ax.set_title(
        f"α max against the initial spin; vertical lines: eq. (29) critical rates of the excitable "
        f"ratios at {summary.start_altitude_m / 1e3:g} km",
        fontsize=9,
    )
    ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0.0, fontsize=7, frameon=False)
    return fig


def convergence_figure(outcomes, summary):
    """P(violation) after each valid sample (in sample order) with its 95 % Wilson band."""
    valid, _, violated = _outcome_columns(outcomes)
    n, p, lo, hi = running_proportion(violated[valid])
    fig = _figure((9.5, 4.5))
    fig.subplots_adjust(right=0.76)
    ax = fig.add_subplot(1, 1, 1)
    ax.fill_between(n, lo, hi, color="tab:blue", alpha=0.25, label="95 % Wilson interval")
    ax.plot(n, p, color="tab:blue", lw=1.2, label="P(violation)")
    ax.set_xscale("log")
    ax.set_xlabel("valid samples [-]")
    ax.set_ylabel("P(violation) [-]")
    ax.set_ylim(0.0, min(1.0, max(0.05, float(hi[min(len(hi) - 1, 9) :].max()) * 1.1 if hi.size else 1.0)))
    ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0.0, fontsize=8, frameon=False)
    ax.set_title(
        f"{summary.name}: P(violation) = {format_probability(summary.p_violation, 4)} "
        f"[{summary.p_violation_ci95[0]:.4f}, {summary.p_violation_ci95[1]:.4f}]"
    )
    return fig


def spearman_p_value(rho: float, n: int) -> float:
    """Two-sided p-value of a Spearman ρ over ``n`` samples under no correlation (the t approximation,
    t = ρ sqrt((n − 2)/(1 − ρ²)) with n − 2 degrees of freedom); NaN below 3 samples or for a NaN ρ."""
    from scipy.stats import t as student_t

    if n < 3 or not math.isfinite(rho):
        return math.nan
    if abs(rho) >= 1.0:
        return 0.0
    return float(2.0 * student_t.sf(abs(rho) * math.sqrt((n - 2) / (1.0 - rho * rho)), n - 2))


def sensitivity_figure(summary):
    """Horizontal bars of Spearman ρ(field, α_max), largest |ρ| on top, each with its p-value; bars not
    significant at 5 % drawn hollow, the 5 % threshold of |ρ| marked."""
    n = summary.valid
    rows = sorted(
        summary.sensitivity, key=lambda s: -abs(s.spearman_alpha_max) if math.isfinite(s.spearman_alpha_max) else 0.0
    )
    fig = _figure((9.0, 1.6 + 0.45 * max(1, len(rows))))
    fig.subplots_adjust(left=0.32, right=0.8, bottom=0.25 if len(rows) > 2 else 0.35, top=0.85)
    ax = fig.add_subplot(1, 1, 1)
    rho = np.nan_to_num(np.array([s.spearman_alpha_max for s in rows], dtype=float))
    pv = [spearman_p_value(s.spearman_alpha_max, n) for s in rows]
    y = np.arange(len(rows))
    colours = ["tab:red" if r > 0 else "tab:blue" for r in rho]
    significant = np.array([math.isfinite(p) and p < 0.05 for p in pv], dtype=bool)
    if significant.any():
        ax.barh(
            y[significant],
            rho[significant],
            color=[c for c, s in zip(colours, significant) if s],
            label="significant (p < 0.05)",
        )
    if not significant.all():
        ax.barh(
            y[~significant],
            rho[~significant],
            color="none",
            hatch="///",
            label="not significant (p ≥ 0.05)",
            edgecolor=[c for c, s in zip(colours, significant) if not s],
        )
    for yi, r, p in zip(y, rho, pv):
        ax.annotate(
            f"ρ = {r:+.2f}, p = {format_probability(p, 2)}",
            (1.0, yi),
            xycoords=("axes fraction", "data"),
            xytext=(6, 0),
            textcoords="offset points",
            va="center",
            fontsize=8,
            annotation_clip=False,
        )
    ax.set_yticks(y, [s.path for s in rows], fontsize=8)
    ax.invert_yaxis()
    ax.axvline(0.0, color="black", lw=0.8)
    if n > 3:  # |ρ| above which p < 0.05
        from scipy.stats import t as student_t

        tc = float(student_t.isf(0.025, n - 2))
        rc = tc / math.sqrt(n - 2 + tc * tc)
        for sign in (-1, 1):
            ax.axvline(sign * rc, color="0.4", ls=":", lw=1.0, label=f"|ρ| = {rc:.2f}: p = 0.05" if sign > 0 else None)
    ax.set_xlim(-1.0, 1.0)
    ax.set_xlabel(f"Spearman rank correlation with α max [-] ({n} valid samples)")
    ax.set_title("sensitivity of α max to each dispersed field, strongest first", fontsize=10)
    ax.legend(
        loc="upper center", bbox_to_anchor=(0.5, -0.22 if len(rows) > 2 else -0.4), ncol=3, fontsize=7, frameon=False
    )
    return fig


def write_montecarlo_plots(outcomes, summary, folder: Path, name: str, omega_x_deg_s, critical) -> list[Path]:
    """Draw the four charts into ``folder``; returns their paths."""
    folder = Path(folder)
    if not _outcome_columns(outcomes)[0].any():
        return []
    return [
        _save(alpha_max_figure(outcomes, summary), folder / f"{name}-alpha-max.png"),
        _save(omega_x_figure(outcomes, summary, omega_x_deg_s, critical), folder / f"{name}-omega-x.png"),
        _save(convergence_figure(outcomes, summary), folder / f"{name}-convergence.png"),
        _save(sensitivity_figure(summary), folder / f"{name}-sensitivity.png"),
    ]
