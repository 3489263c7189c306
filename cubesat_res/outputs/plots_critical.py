"""Critical curves against altitude (like Barinova et al. 2021, Figs 11–12)."""

from __future__ import annotations

import numpy as np

from cubesat_res.analysis.critical import CriticalResult
from cubesat_res.units import rad_to_deg
from cubesat_res.models.resonance import PRECESSIONS
from cubesat_res.outputs.figures import pyplot


def critical_figure(result: CriticalResult, spin_deg_s: tuple[float, float] | None = None,
                    omega_x_track: tuple[np.ndarray, np.ndarray] | None = None, band=None,
                    margin: float | None = None, violations: frozenset | set | None = None):
    """A figure with one panel per precession type: critical rate [°/s] against altitude [km].

    Excitable ratios are drawn bold and solid, the others thin and dashed; ``spin_deg_s``
    shades the spin band; ``omega_x_track`` = (altitude_m, omega_x_rad_s) overlays a trajectory; ``band``
    (:class:`~cubesat_res.analysis.activity.ActivityBand`, ``result`` its moderate curves) shades each excitable
    curve between its low- and high-activity edges.
    ``margin`` (a fraction, with ``spin_deg_s``) shades the margin band [lo (1 − m), hi (1 + m)] around the
    spin band (``check``'s distance, lightly hatched); ``violations`` = {(ratio label, precession)} draws
    those curves extra wide and marks them in the legend, the other curves faded.
    """
    plt = pyplot()
    fig, axes = plt.subplots(1, 2, figsize=(15, 6.5), sharey=False, constrained_layout=True)
    h_km = result.altitudes_m / 1000.0
    for ax, prec in zip(axes, PRECESSIONS):
        curves = [c for c in result.curves_for(prec) if c.has_solution]
        top, bottom = 0.0, np.inf
        cmap = plt.get_cmap("tab20")
        n_violating = 0
        for i, c in enumerate(sorted(curves, key=lambda c: -c.ratio.value)):
            y = rad_to_deg(c.rate_rad_s)
            top = max(top, float(np.nanmax(y)))
            bottom = min(bottom, float(np.nanmin(y)))
            style = dict(lw=2.4, ls="-") if c.excitable else dict(lw=1.0, ls="--", alpha=0.8)
            label = f"λ/ω = {c.ratio.label}" + ("  (excitable)" if c.excitable else "")
            if violations:
                if (c.ratio.label, prec) in violations:
                    style = dict(lw=4.0, ls="-", zorder=5, color=plt.get_cmap("tab10")(n_violating % 10))
                    n_violating += 1
                    label = f"λ/ω = {c.ratio.label}  VIOLATES the margin"
                else:
                    style["alpha"] = 0.35
            style.setdefault("color", cmap(i % 20))
            if h_km.size == 1:  # one altitude: a line of one point is invisible, draw a marker
                style.update(marker="o", ms=7 if c.excitable else 5)
            (line,) = ax.plot(h_km, y, label=label, **style)
            if band is not None and c.excitable:
                lo_e, hi_e = band.edges_rad_s(next(k for k, cc in enumerate(result.curves) if cc is c))
                ax.fill_between(h_km, rad_to_deg(lo_e), rad_to_deg(hi_e), color=line.get_color(), alpha=0.22, lw=0)
                top = max(top, float(np.nanmax(rad_to_deg(hi_e))))
                bottom = min(bottom, float(np.nanmin(rad_to_deg(lo_e))))
            finite = np.flatnonzero(np.isfinite(y))
            if finite.size:
                j = finite[-1]
                ax.annotate(c.ratio.label, (h_km[j], y[j]), xytext=(3, 0), textcoords="offset points",
                            fontsize=7, color=line.get_color(), va="center",
                            fontweight="bold" if c.excitable else "normal")
        if spin_deg_s is not None and margin:
            lo_m, hi_m = spin_deg_s[0] * (1.0 - margin), spin_deg_s[1] * (1.0 + margin)
            for a, b, lab in ((max(lo_m, 1e-6), spin_deg_s[0], f"margin ±{100 * margin:g} %: {lo_m:.3g}–{hi_m:.3g} °/s"),
                              (spin_deg_s[1], hi_m, None)):
                ax.axhspan(a, b, facecolor="tab:orange", alpha=0.10, edgecolor="tab:orange", hatch="...", lw=0.0,
                           label=lab)
        if spin_deg_s is not None:
            ax.axhspan(max(spin_deg_s[0], 1e-6), spin_deg_s[1], color="tab:red", alpha=0.12,
                       label=f"spin band {spin_deg_s[0]:g}–{spin_deg_s[1]:g} °/s")
        if omega_x_track is not None:
            ax.plot(omega_x_track[0] / 1000.0, rad_to_deg(omega_x_track[1]), ".", ms=1.5, color="k",
                    label="ω_x relative to the trajectory frame (simulation)")
        ax.set_xlabel("altitude H [km]")
        ax.set_ylabel("critical longitudinal rate ω_x,kr [°/s] (log scale)")
        note = "\nshaded: low–high solar activity (ECSS-E-ST-10-04C), line: moderate" if band is not None else ""
        key = ("wide: excitable and within the margin of the spin band; faded: clear" if violations
               else "bold: excitable ratios; dashed: not excited by this design")
        ax.set_title(f"{prec} precession — {result.satellite}\n({key}){note}", fontsize=10)
        if h_km.size == 1 or h_km[-1] <= h_km[0]:  # one altitude: a ±5 km window around it, no offset ticks
            ax.set_xlim(h_km[0] - 5.0, h_km[0] + 5.0)
            ax.ticklabel_format(axis="x", useOffset=False)
        else:
            ax.set_xlim(h_km[0], h_km[-1] + 0.06 * (h_km[-1] - h_km[0]))
        ax.set_yscale("log")
        if spin_deg_s is not None:  # keep the band (and its margin) in view even when no curve comes near it
            m = margin or 0.0
            top = max(top, spin_deg_s[1] * (1.0 + m))
            if spin_deg_s[0] > 0:
                bottom = min(bottom, spin_deg_s[0] * (1.0 - m))
        if np.isfinite(bottom) and top > 0:
            ax.set_ylim(bottom / 1.3, top * 1.3)
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize=7, frameon=False)
    return fig
