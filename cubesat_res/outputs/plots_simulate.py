"""PNG charts of a ``simulate`` run (matplotlib, Agg backend imported lazily).

- ``<name>-alpha.png``: α(t) with the altitude on a twin axis;
- ``<name>-phi.png``: φ(t) unwrapped;
- ``<name>-hodograph.png``: the trace of the long axis on the unit sphere in the trajectory frame
  (as Barinova et al. 2021, Figs 2 and 6) in the first window and in the widest-amplitude window;
- ``<name>-ratio.png``: measured λ/ω per window against time with the resonant ratios as lines;
- ``<name>-omega-x.png``: measured ω_x against altitude over the critical curves (P eq. (29)).
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

_DEG = 180.0 / math.pi


def _figure(figsize=(8.0, 4.5)):
    import matplotlib

    matplotlib.use("Agg", force=True)
    from matplotlib.figure import Figure

    fig = Figure(figsize=figsize, dpi=100)
    fig.subplots_adjust(left=0.09, right=0.90, bottom=0.12, top=0.90, wspace=0.3)
    return fig


def _save(fig, path: Path) -> Path:
    from cubesat_res.outputs.figures import save_figure

    path.parent.mkdir(parents=True, exist_ok=True)
    return save_figure(fig, path, dpi=100)


def _decimate(n: int, limit: int = 20000) -> slice:
    return slice(None, None, max(1, n // limit))


def plot_alpha(result):
    """α(t) [deg] with H(t) [km] on a twin axis; returns the Figure."""
    fig = _figure()
    ax = fig.subplots()
    s = _decimate(result.t_s.size)
    ax.plot(result.t_s[s], result.alpha_rad[s] * _DEG, lw=0.6, color="tab:blue")
    ax.set_xlabel("time t [s]")
    ax.set_ylabel("angle of attack α [deg]", color="tab:blue")
    ax2 = ax.twinx()
    ax2.plot(result.t_s[s], result.altitude_m[s] / 1e3, lw=1.2, color="tab:red")
    ax2.set_ylabel("altitude H [km]", color="tab:red")
    for e in result.detection.events:
        ax.axvspan(e.t_s, e.t_end_s, color="orange", alpha=0.2)
    ax.set_title(f"{result.name}: angle of attack and altitude")
    return fig


def plot_phi(result):
    """Unwrapped φ(t) [deg]; returns the Figure."""
    fig = _figure()
    ax = fig.subplots()
    s = _decimate(result.t_s.size)
    ax.plot(result.t_s[s], np.unwrap(result.phi_rad)[s] * _DEG, lw=0.8)
    ax.set_xlabel("time t [s]")
    ax.set_ylabel("proper rotation φ, unwrapped [deg]")
    ax.set_title(f"{result.name}: proper rotation")
    return fig


def _hodograph_xy(result, m):
    # long axis x_b in trajectory axes = first row of B = (b11, b12, b13); project orthographically
    # onto the plane normal to the flow (X_k): (Y_k, Z_k) components, marking the rear hemisphere.
    from cubesat_res.models.frames import dcm_from_quat

    b = dcm_from_quat(result.quaternion[m])
    return b[:, 0, 0], b[:, 0, 1], b[:, 0, 2]


def plot_hodograph(result):
    """Long-axis trace on the unit sphere (view along the flow) in the first and the widest-amplitude window."""
    fig = _figure((9.0, 4.6))
    axes = fig.subplots(1, 2)
    det = result.detection
    windows = det.windows
    t = result.t_s
    if windows:
        first = windows[0]
        widest = max(windows, key=lambda w: w.alpha_max_rad - w.alpha_min_rad)
        spans = [(first.t_start_s, first.t_end_s, "start"), (widest.t_start_s, widest.t_end_s, "widest amplitude")]
    else:
        spans = [(t[0], t[-1], "whole run"), (t[0], t[-1], "whole run")]
    th = np.linspace(0, 2 * np.pi, 361)
    for ax, (a, b, label) in zip(axes, spans):
        m = (t >= a) & (t <= b)
        x, y, z = _hodograph_xy(result, m)
        front = x >= 0
        ax.plot(np.cos(th), np.sin(th), color="0.6", lw=0.8)
        ax.plot(np.where(front, y, np.nan), np.where(front, z, np.nan), lw=0.6, color="tab:blue",
                label="front hemisphere (α < 90°)")
        ax.plot(np.where(~front, y, np.nan), np.where(~front, z, np.nan), lw=0.6, color="tab:red",
                label="rear hemisphere (α > 90°)")
        ax.set_aspect("equal")
        ax.set_xlim(-1.05, 1.05)
        ax.set_ylim(-1.05, 1.05)
        ax.set_xlabel("long axis · Y_k (orbit normal) [-]")
        ax.set_ylabel("long axis · Z_k (radial) [-]")
        ax.set_title(f"{label}: {a:.0f}–{b:.0f} s")
    axes[0].legend(loc="lower left", fontsize=7)
    fig.suptitle(f"{result.name}: hodograph of the long axis (view along the velocity)")
    return fig


def plot_ratio(result):
    """Measured λ/ω per window against time, with the table's ratios as lines."""
    from cubesat_res.models.resonance import ratios_for

    fig = _figure()
    ax = fig.subplots()
    w = result.detection.windows
    tm = np.array([0.5 * (x.t_start_s + x.t_end_s) for x in w])
    ratio = np.array([x.ratio for x in w])
    direct = np.array([x.precession == "direct" for x in w], dtype=bool)
    if w:
        ax.plot(tm[direct], ratio[direct], "o", ms=3, color="tab:blue", label="measured, direct precession")
        ax.plot(tm[~direct], ratio[~direct], "s", ms=3, color="tab:red", label="measured, reverse precession")
    finite = ratio[np.isfinite(ratio)] if w else np.array([0.0])
    lo = min(-0.5, float(finite.min()) - 0.2) if finite.size else -0.5
    hi = max(1.0, float(finite.max()) + 0.2) if finite.size else 1.0
    for prec, style in (("direct", ":"), ("reverse", "--")):
        for r in ratios_for(prec):
            if lo <= r.value <= hi:
                ax.axhline(r.value, ls=style, lw=0.7, color="tab:blue" if prec == "direct" else "tab:red")
                ax.text(tm[-1] if w else 0.0, r.value, f" {r.label}", fontsize=7, va="center")
    for e in result.detection.events:
        ax.axvspan(e.t_s, e.t_end_s, color="orange", alpha=0.2)
    ax.set_ylim(lo, hi)
    ax.set_xlabel("time t [s]")
    ax.set_ylabel("λ/ω [-]")
    ax.set_title(f"{result.name}: measured λ/ω (dotted: direct ratios, dashed: reverse)")
    if w:
        ax.legend(loc="best", fontsize=7)
    return fig


def plot_omega_x(result, density_fn):
    """Measured ω_x against altitude over the critical curves of the table (P eq. (29)), both precession types.

    The same chart as ``cubesat-res critical --plot`` over the run's altitude range (at least ±2 km),
    with the simulated ω_x (relative to the trajectory frame) overlaid.
    """
    from cubesat_res.analysis.critical import critical_curves
    from cubesat_res.outputs.plots_critical import critical_figure

    h = result.altitude_m
    lo, hi = float(np.min(h)), float(np.max(h))
    pad = max(2e3, 0.05 * (hi - lo))
    grid = np.linspace(lo - pad, hi + pad, 400)
    try:
        curves = critical_curves(result.sat, density_fn, grid)
    except ValueError:  # the padding left the atmosphere model's range (a run down to its floor)
        curves = critical_curves(result.sat, density_fn, np.linspace(lo, hi, 400) if hi > lo else np.array([lo, lo]))
    s = _decimate(h.size)
    return critical_figure(curves, omega_x_track=(h[s], result.omega_rel_rad_s[s, 0]))


def write_simulation_plots(result, out_dir, name: str) -> list[Path]:
    """Draw and write all charts atomically into ``out_dir``; returns the paths."""
    out_dir = Path(out_dir)
    density_fn = result.density_fn
    figs = [("alpha", plot_alpha(result)), ("phi", plot_phi(result)), ("hodograph", plot_hodograph(result)),
            ("ratio", plot_ratio(result)), ("omega-x", plot_omega_x(result, density_fn))]
    return [_save(fig, out_dir / f"{name}-{suffix}.png") for suffix, fig in figs]
