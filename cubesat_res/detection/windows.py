"""The measurements of one analysis window: λ, ω, σ_{λ/ω}, the locked ratio and its critical rate
(Barinova et al. 2021, eqs (27)–(29)); the rule and its tolerances are described in :mod:`cubesat_res.detection`."""

from __future__ import annotations

import bisect
import math
from dataclasses import dataclass

import numpy as np

from cubesat_res.models import resonance as res
from cubesat_res.models.satellite import SatelliteParams


@dataclass(frozen=True)
class WindowStats:
    """Measured frequencies and amplitudes over one analysis window (SI units, radians)."""

    t_start_s: float
    t_end_s: float
    altitude_m: float
    precession: str
    lambda_rad_s: float
    omega_rad_s: float
    ratio: float
    nearest_label: str
    nearest_value: float
    critical_rate_rad_s: float  # NaN where eq. (29) has no solution
    omega_x_rad_s: float  # mean ω_rel,x in the window
    alpha_max_rad: float
    alpha_min_rad: float
    alpha_growth_rad: float  # trend of the per-period α maxima over the window (slope × window) [rad]
    ratio_sigma: float = float("nan")  # standard uncertainty of λ/ω (module docstring) [-]
    ratio_tol: float = float("nan")  # locking tolerance of this window [-]; NaN: the caller's ratio_tol
    matched_label: str | None = None  # the ratio λ/ω is locked to (nearest, within ratio_tol); None: none
    excitable: bool | None = None  # the matched ratio has one of the design's causes; None: no match


def default_window_s(omega_rad_s: float, output_step_s: float, periods: float = 6.0) -> float:
    """A window of ``periods`` attack-angle periods 2π/ω, a multiple of the output step [s]."""
    if not (omega_rad_s > 0 and math.isfinite(omega_rad_s)):
        return max(2000.0, 20 * output_step_s)
    w = periods * 2.0 * math.pi / omega_rad_s
    return max(20 * output_step_s, output_step_s * round(w / output_step_s))


def _upward_crossings(t_s, alpha_rad):
    a = np.asarray(alpha_rad, dtype=float) - float(np.mean(alpha_rad))
    idx = np.nonzero((a[:-1] < 0.0) & (a[1:] >= 0.0))[0]
    t = np.asarray(t_s, dtype=float)
    return idx, t[idx] + (t[idx + 1] - t[idx]) * (-a[idx]) / (a[idx + 1] - a[idx])


def _frequency(tc) -> float:
    """ω from the upward-crossing times ``tc`` [rad/s]; NaN with fewer than two."""
    if tc.size < 2:
        return float("nan")
    return 2.0 * math.pi * (tc.size - 1) / (tc[-1] - tc[0])


def _growth(t, a, idx, tc) -> float:
    """α max growth from the crossings (``idx``, ``tc``) of α (:func:`amplitude_growth`) [rad]."""
    if idx.size < 3:
        return 0.0
    # per-period maxima over a[idx[j] : idx[j+1] + 1]: the maxima of [idx[j], idx[j+1]) and the end sample
    seg = np.maximum.reduceat(a[: idx[-1] + 1], idx)[:-1]
    maxima = np.maximum(seg, a[idx[1:]])
    mid = 0.5 * (tc[:-1] + tc[1:])
    tm = mid - mid.mean()
    slope = float(np.dot(tm, maxima - maxima.mean()) / np.dot(tm, tm))
    return slope * (t[-1] - t[0])


def _slope(t, ph) -> float:
    """Least-squares slope of ``ph`` against ``t``."""
    tm = t - t.mean()
    return float(np.dot(tm, ph - ph.mean()) / np.dot(tm, tm))


def _ratio_sigma(t, tc, ph_unwrapped) -> float:
    """σ_{λ/ω} from the crossing times ``tc`` and the unwrapped φ (:func:`ratio_uncertainty`) [-]."""
    if tc.size < 3:
        return float("nan")
    ph = np.interp(tc, t, ph_unwrapped)
    period = np.diff(tc)
    n = period.size
    lam_i = np.diff(ph) / period
    t_mean = float(np.mean(period))
    om = 2.0 * math.pi / t_mean
    lam = float(np.mean(lam_i))
    s_lam = float(np.std(lam_i, ddof=1)) / math.sqrt(n)
    s_om = om * float(np.std(period, ddof=1)) / (math.sqrt(n) * t_mean)
    return math.hypot(s_lam / om, lam * s_om / (om * om))


def attack_angle_frequency(t_s, alpha_rad):
    """ω from the upward crossings of α − mean α [rad/s]; NaN with fewer than two crossings.

    Parameters
    ----------
    t_s : numpy.ndarray
        Times [s], increasing.
    alpha_rad : numpy.ndarray
        α(t) [rad].
    """
    return _frequency(_upward_crossings(t_s, alpha_rad)[1])


def amplitude_growth(t_s, alpha_rad):
    """Growth of α max across a window [rad]: least-squares slope of the per-period maxima × window length.

    The periods are delimited by the upward crossings of α − mean α; with fewer than two complete
    periods the growth is 0.
    """
    t = np.asarray(t_s, dtype=float)
    a = np.asarray(alpha_rad, dtype=float)
    idx, tc = _upward_crossings(t, a)
    return _growth(t, a, idx, tc)


def proper_rotation_rate(t_s, phi_rad):
    """λ: least-squares slope of the unwrapped φ(t) [rad/s]."""
    return _slope(np.asarray(t_s, dtype=float), np.unwrap(np.asarray(phi_rad, dtype=float)))


def ratio_uncertainty(t_s, alpha_rad, phi_rad):
    """Standard uncertainty of λ/ω over a window, one sample per attack-angle period [-].

    σ_λ = s(λ_i)/√N, σ_ω = ω s(T_i)/(√N T̄), σ_{λ/ω} = √((σ_λ/ω)² + (λ σ_ω/ω²)²) over the N complete
    periods T_i between upward crossings of α − mean α, λ_i = Δφ_i / T_i (module docstring).

    Parameters
    ----------
    t_s : numpy.ndarray
        Times [s], increasing.
    alpha_rad, phi_rad : numpy.ndarray
        α(t), φ(t) [rad] (φ wrapped or not).

    Returns
    -------
    float
        σ_{λ/ω} [-]; NaN with fewer than two complete periods.
    """
    t = np.asarray(t_s, dtype=float)
    _, tc = _upward_crossings(t, alpha_rad)
    return _ratio_sigma(t, tc, np.unwrap(np.asarray(phi_rad, dtype=float)))


def locking_tolerance(ratio_sigma: float, floor: float, max_sigma: float) -> float:
    """max(floor, 2 σ_{λ/ω}) [-]; NaN where σ exceeds ``max_sigma`` (the window does not resolve the ratio)."""
    if not math.isfinite(ratio_sigma):
        return float(floor)
    if ratio_sigma > max_sigma:
        return float("nan")
    return max(float(floor), 2.0 * ratio_sigma)


_CANDIDATES: dict = {}


def _nearest(ratio: float, precession: str):
    """The ratio of the table for ``precession`` nearest to ``ratio`` (the lower of two at equal distance)."""
    cands = _CANDIDATES.get(precession)
    if cands is None:
        rs = tuple(sorted(res.ratios_for(precession), key=lambda r: r.value))
        cands = _CANDIDATES[precession] = (tuple(r.value for r in rs), rs)
    values, rs = cands
    i = bisect.bisect_left(values, ratio)
    if i == 0:
        return rs[0]
    if i == len(values) or abs(values[i - 1] - ratio) <= abs(values[i] - ratio):
        return rs[i - 1]
    return rs[i]


def window_stats(
    t_start_s: float,
    t_end_s: float,
    altitude_m: float,
    precession: str,
    lambda_rad_s: float,
    omega_rad_s: float,
    ratio_sigma: float,
    omega_x_rad_s: float,
    alpha_max_rad: float,
    alpha_min_rad: float,
    alpha_growth_rad: float,
    sat: SatelliteParams,
    density_kg_m3: float,
    *,
    ratio_tol: float = 0.03,
    max_sigma: float = 0.1,
    ix_bar: float | None = None,
    causes: frozenset | None = None,
    omega_a_rad_s: float | None = None,
) -> WindowStats:
    """A window's :class:`WindowStats` from its measurements: λ/ω, the locking tolerance, the nearest ratio of
    the table for ``precession``, its critical rate at the window's altitude (P eq. (29), ``density_kg_m3``
    the density there) and whether λ/ω is locked to it (module docstring). ``ix_bar`` and ``causes``
    (:func:`cubesat_res.models.resonance.design_causes`) default to the design's, ``omega_a_rad_s`` to ω_a at the
    window's altitude and density (P eq. (27))."""
    ix_bar = res.relative_axial_inertia(sat) if ix_bar is None else ix_bar
    causes = res.design_causes(sat) if causes is None else causes
    om = omega_rad_s
    ratio = lambda_rad_s / om if om > 0 else float("nan")
    tol = locking_tolerance(ratio_sigma, ratio_tol, max_sigma)
    matched, excitable = None, None
    if math.isfinite(ratio):
        near = _nearest(ratio, precession)
        label, value = near.label, near.value
        om_a = float(res.omega_a_rad_s(altitude_m, density_kg_m3, sat)) if omega_a_rad_s is None else omega_a_rad_s
        crit = float(res.critical_rate_rad_s(value, precession, om_a, ix_bar))
        if abs(ratio - value) <= tol:  # False for NaN (unresolved)
            matched, excitable = label, res.is_excitable(near, causes)
    else:
        label, value, crit = "", float("nan"), float("nan")
    return WindowStats(
        t_start_s=t_start_s,
        t_end_s=t_end_s,
        altitude_m=altitude_m,
        precession=precession,
        lambda_rad_s=lambda_rad_s,
        omega_rad_s=om,
        ratio=ratio,
        nearest_label=label,
        nearest_value=value,
        critical_rate_rad_s=crit,
        omega_x_rad_s=omega_x_rad_s,
        alpha_max_rad=alpha_max_rad,
        alpha_min_rad=alpha_min_rad,
        alpha_growth_rad=alpha_growth_rad,
        ratio_sigma=ratio_sigma,
        ratio_tol=tol,
        matched_label=matched,
        excitable=excitable,
    )


def history_windows(
    t_s,
    alpha_rad,
    phi_rad,
    altitude_m,
    omega_rel_rad_s,
    precession,
    sat: SatelliteParams,
    density_fn,
    window_s: float,
    *,
    ratio_tol: float,
    max_sigma: float,
) -> list[WindowStats]:
    """The measurements of every whole window of length ``window_s`` of a history (windows with fewer
    than 10 samples skipped); the arguments are those of :func:`cubesat_res.detection.batch.detect_resonances`."""
    t = np.asarray(t_s, dtype=float)
    ix_bar = res.relative_axial_inertia(sat)
    present = res.design_causes(sat)
    windows: list[WindowStats] = []
    if t.size >= 2:
        t0 = t[0]
        n_win = int(math.floor((t[-1] - t0) / window_s + 1e-9))
        for k in range(n_win):
            a, b = t0 + k * window_s, t0 + (k + 1) * window_s
            # t increases: the samples in [a, b] are a slice (contiguous copies, as a boolean mask gives,
            # so that the reductions sum in the same order)
            m = slice(int(np.searchsorted(t, a, side="left")), int(np.searchsorted(t, b, side="right")))
            if m.stop - m.start < 10:
                continue
            tw = np.ascontiguousarray(t[m])
            aw = np.ascontiguousarray(alpha_rad[m], dtype=float)
            alt = float(np.mean(np.ascontiguousarray(altitude_m[m])))
            prec_w = precession[m]
            prec = "direct" if np.count_nonzero(prec_w == "direct") * 2 > prec_w.size else "reverse"
            ph = np.unwrap(np.ascontiguousarray(phi_rad[m], dtype=float))
            idx, tc = _upward_crossings(tw, aw)
            windows.append(
                window_stats(
                    float(a),
                    float(b),
                    alt,
                    prec,
                    _slope(tw, ph),
                    _frequency(tc),
                    _ratio_sigma(tw, tc, ph),
                    float(np.mean(np.ascontiguousarray(omega_rel_rad_s[m, 0]))),
                    float(np.max(aw)),
                    float(np.min(aw)),
                    _growth(tw, aw, idx, tc),
                    sat,
                    float(np.asarray(density_fn(np.array([alt])), dtype=float).ravel()[0]),
                    ratio_tol=ratio_tol,
                    max_sigma=max_sigma,
                    ix_bar=ix_bar,
                    causes=present,
                )
            )
    return windows


def first_period_alpha_max(t_s, alpha_rad, windows, window_s: float) -> float:
    """α max over the first attack-angle period 2π/ω of the first window (a sixth of the window if
    ω is unknown) [rad]; NaN with fewer than two samples. The reference a growth is measured from."""
    t = np.asarray(t_s, dtype=float)
    if t.size < 2:
        return float("nan")
    om0 = windows[0].omega_rad_s if windows else float("nan")
    first = t <= t[0] + (2.0 * math.pi / om0 if om0 > 0 else window_s / 6.0)
    return float(np.max(np.asarray(alpha_rad)[first]))


#: Consecutive unresolved windows an open run may span; one more ends it (at the window before them).
