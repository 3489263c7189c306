"""Telemetry against the critical curves (``cubesat-res monitor``): distance now, trend, predicted crossings.

The critical curves are those of Barinova et al. 2021, eq. (29) (see :mod:`cubesat_res.analysis.critical`);
only the design's excitable ratios count. The distance of the latest sample's spin ω_x from a critical
rate ω_c is the one ``check`` uses with the band [ω_x, ω_x]: |ω_c − ω_x| / ω_x. The trend is a
least-squares straight line of altitude and of ω_x against time over the last ``window_s``; the track
is extrapolated with its slopes from the latest sample itself (not from the line's value there, which
lags a curving track, e.g. an accelerating decay), and a crossing is where
ω_x(t) − ω_c(H(t)) changes sign within the horizon. The spin is taken as |ω_x| (eq. (29) gives
positive rates).

Only the precession type of the latest sample is watched when it is known (recorded in the MCAP, or
from the rates by eq. (6)); otherwise both types are.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np

from cubesat_res.analysis.check import band_distance
from cubesat_res.analysis.results import compact_repr
from cubesat_res.models import resonance
from cubesat_res.models.resonance import PRECESSIONS
from cubesat_res.models.satellite import SatelliteParams
from cubesat_res.telemetry import BadRow, Telemetry

DAY_S = 86400.0
#: Points of the extrapolated track over the horizon (30 days -> 14 min apart; roots interpolated linearly).
_PREDICTION_POINTS = 4001


#: A fit is poor when its line explains less than this share of the variance (R²) ...
POOR_FIT_R2 = 0.9
#: ... or the latest sample is more than this many RMS residuals off the line (the track curves away),
#: in both cases only when the trend is resolved (the line's change over the window exceeds the RMS residual).
POOR_FIT_LAST_RESIDUALS = 2.0


@dataclass(frozen=True)
class FitQuality:
    """How well one straight line fits its samples: R² [-], RMS residual and the latest sample's residual
    [the quantity's unit], the line's change over the window [same unit]; NaN with fewer than 3 samples."""

    r2: float = float("nan")
    rms_residual: float = float("nan")
    last_residual: float = float("nan")
    change: float = float("nan")

    @property
    def poor(self) -> bool:
        if not np.isfinite(self.r2) or not abs(self.change) > self.rms_residual:
            return False
        return bool(self.r2 < POOR_FIT_R2 or abs(self.last_residual) > POOR_FIT_LAST_RESIDUALS * self.rms_residual)


def _quality(tt: np.ndarray, y: np.ndarray, slope: float, intercept: float) -> FitQuality:
    if tt.size < 3:
        return FitQuality()
    res = y - (intercept + slope * tt)
    ss_tot = float(np.sum((y - y.mean()) ** 2))
    r2 = 1.0 - float(np.sum(res**2)) / ss_tot if ss_tot > 0 else 1.0
    return FitQuality(r2, float(np.sqrt(np.mean(res**2))), float(res[-1]), float(slope * (tt[-1] - tt[0])))


@dataclass(frozen=True)
class Trend:
    """Straight-line fit over the trend window; the track starts from the latest sample with its slopes.

    Attributes
    ----------
    window_s : float
        Requested window [s].
    n_samples : int
        Samples in the window (a fit needs two; with one the rates are 0).
    span_s : float
        Time covered by those samples [s].
    altitude_m, omega_x_rad_s : float
        Latest sample's altitude [m] and |ω_x| [rad/s]: where the extrapolation starts.
    altitude_rate_m_s, omega_x_rate_rad_s2 : float
        Slopes [m/s], [rad/s^2].
    altitude_fit, omega_x_fit : FitQuality
        Quality of the two lines (:attr:`poor_fits` names the poor ones).
    """

    window_s: float
    n_samples: int
    span_s: float
    altitude_m: float
    omega_x_rad_s: float
    altitude_rate_m_s: float
    omega_x_rate_rad_s2: float
    altitude_fit: FitQuality = FitQuality()
    omega_x_fit: FitQuality = FitQuality()

    @property
    def poor_fits(self) -> tuple[str, ...]:
        """ "altitude" and/or "omega_x" when that line fits poorly (see :data:`POOR_FIT_R2`)."""
        return tuple(n for n, q in (("altitude", self.altitude_fit), ("omega_x", self.omega_x_fit)) if q.poor)


@dataclass(frozen=True)
class CurveDistance:
    """Distance of the latest sample from one excitable critical curve (rate at the latest altitude)."""

    ratio_label: str
    precession: str
    omega_crit_rad_s: float
    distance: float


@dataclass(frozen=True)
class Crossing:
    """Predicted meeting of the extrapolated track with an excitable curve."""

    ratio_label: str
    precession: str
    t_from_last_s: float
    altitude_m: float
    omega_x_rad_s: float


@compact_repr
@dataclass(frozen=True)
class MonitorResult:
    """Everything ``monitor`` reports; ``warning`` when inside the margin now or a crossing is predicted."""

    satellite: str
    source: str
    t_last_s: float
    time_last_iso: str | None
    altitude_m: float
    omega_x_rad_s: float
    precession: str | None
    watched: tuple[str, ...]
    margin: float
    horizon_s: float
    nearest: dict
    within_margin: tuple[CurveDistance, ...]
    trend: Trend
    crossings: tuple[Crossing, ...]
    prediction_end_s: float
    prediction_stop: str
    track_t_s: np.ndarray
    track_altitude_m: np.ndarray
    track_omega_x_rad_s: np.ndarray
    bad_rows: tuple[BadRow, ...]

    @property
    def warning(self) -> bool:
        return bool(self.within_margin or self.crossings)

    @property
    def status(self) -> str:
        return "warning" if self.warning else "clear"


def fit_trend(t_s: np.ndarray, altitude_m: np.ndarray, omega_x_rad_s: np.ndarray, window_s: float) -> Trend:
    """Least-squares lines of altitude and ω_x over the samples with t ≥ t_last − window_s: their slopes and
    quality, with the latest sample as the start of the extrapolation.

    Parameters
    ----------
    t_s : numpy.ndarray
        Strictly increasing times [s].
    altitude_m : numpy.ndarray
        Altitudes [m].
    omega_x_rad_s : numpy.ndarray
        Longitudinal rates (magnitudes) [rad/s].
    window_s : float
        Trend window [s] (> 0).
    """
    t = np.asarray(t_s, dtype=float)
    sel = t >= t[-1] - window_s
    tt, hh, ww = t[sel] - t[-1], np.asarray(altitude_m)[sel], np.asarray(omega_x_rad_s)[sel]
    if tt.size < 2:
        return Trend(window_s, int(tt.size), 0.0, float(hh[-1]), float(ww[-1]), 0.0, 0.0)
    a = np.vstack([tt, np.ones_like(tt)]).T
    (vh, h0), (vw, w0) = np.linalg.lstsq(a, np.vstack([hh, ww]).T, rcond=None)[0].T
    return Trend(
        window_s,
        int(tt.size),
        float(-tt[0]),
        float(hh[-1]),
        float(ww[-1]),
        float(vh),
        float(vw),
        _quality(tt, hh, float(vh), float(h0)),
        _quality(tt, ww, float(vw), float(w0)),
    )


def sample_precession(omega_rel_rad_s: np.ndarray, alpha_rad: float, phi_rad: float, ix_bar: float) -> str | None:
    """Precession type of one sample from its rates (Barinova et al. 2021, eq. (6)), or None when undetermined.

    Parameters
    ----------
    omega_rel_rad_s : numpy.ndarray, shape (3,)
        Rates relative to the trajectory frame, body axes [rad/s]; y, z NaN when not measured.
    alpha_rad, phi_rad : float
        Angle of attack α and proper-rotation angle φ [rad]; NaN when not measured.
    ix_bar : float
        Ī_x = I_x / I_n [-].

    Without φ, G − R = R (cos α − 1) + ω_t sin α sin(φ + θ) with ω_t = sqrt(ω_y² + ω_z²); the type is
    returned only when it is the same for every φ (|R (1 − cos α)| > ω_t |sin α|).
    """
    w = np.asarray(omega_rel_rad_s, dtype=float)
    if not (np.isfinite(w).all() and np.isfinite(alpha_rad)):
        return None
    if np.isfinite(phi_rad):
        r, g = resonance.rg_from_rates(w, alpha_rad, phi_rad, ix_bar)
        return str(resonance.precession_type(r, g))
    r = ix_bar * w[0]
    fixed = r * (np.cos(alpha_rad) - 1.0)
    swing = float(np.hypot(w[1], w[2]) * abs(np.sin(alpha_rad)))
    if abs(fixed) <= swing:
        return None
    return "direct" if fixed > 0 else "reverse"


def _excitable(sat: SatelliteParams, precessions: tuple[str, ...]):
    present = resonance.design_causes(sat)
    for prec in precessions:
        for r in resonance.ratios_for(prec):
            if resonance.is_excitable(r, present):
                yield prec, r


def curve_distances(
    sat: SatelliteParams, omega_a_rad_s: float, omega_x_rad_s: float, precessions: tuple[str, ...]
) -> list[CurveDistance]:
    """Distance of |ω_x| from every excitable curve with a solution, at one altitude.

    Parameters
    ----------
    sat : SatelliteParams
    omega_a_rad_s : float
        Aerodynamic frequency at the sample's altitude [rad/s] (Barinova et al. 2021, eq. (27)).
    omega_x_rad_s : float
        Longitudinal rate magnitude [rad/s].
    precessions : tuple of str
    """
    ix_bar = resonance.relative_axial_inertia(sat)
    out = []
    for prec, r in _excitable(sat, precessions):
        wc = float(resonance.critical_rate_rad_s(r.value, prec, np.array([omega_a_rad_s]), ix_bar)[0])
        if np.isfinite(wc):
            d = float(band_distance(np.array([wc]), omega_x_rad_s, omega_x_rad_s)[0])
            out.append(CurveDistance(r.label, prec, wc, d))
    return out


def predict_crossings(
    sat: SatelliteParams,
    density_function: Callable[[np.ndarray], np.ndarray],
    trend: Trend,
    horizon_s: float,
    floor_m: float,
    ceiling_m: float,
    precessions: tuple[str, ...],
) -> tuple[tuple[Crossing, ...], np.ndarray, np.ndarray, np.ndarray, str]:
    """First meeting of the extrapolated track with each excitable curve within ``horizon_s``.

    The track is H(t) = H0 + H' t, ω_x(t) = |ω0 + ω' t| from the latest sample (t = 0) with the fit's slopes; it
    stops at the atmosphere model's range (``floor_m``, ``ceiling_m`` [m]). Returns the crossings
    (sorted by time), the predicted track (t [s], H [m], ω_x [rad/s]) and why it ends
    ("horizon" | "altitude range").
    """
    t = np.linspace(0.0, horizon_s, _PREDICTION_POINTS)
    h = trend.altitude_m + trend.altitude_rate_m_s * t
    inside = (h >= floor_m) & (h <= ceiling_m)
    stop = "horizon"
    if not inside.all():
        n = int(np.argmin(inside))  # the first point outside
        t, h, stop = t[: max(n, 1)], h[: max(n, 1)], "altitude range"
    w = np.abs(trend.omega_x_rad_s + trend.omega_x_rate_rad_s2 * t)
    rho = np.asarray(density_function(h), dtype=float)
    wa = resonance.omega_a_rad_s(h, rho, sat)
    ix_bar = resonance.relative_axial_inertia(sat)
    out = []
    for prec, r in _excitable(sat, precessions):
        g = w - resonance.critical_rate_rad_s(r.value, prec, wa, ix_bar)
        ok = np.isfinite(g)
        if g.size < 2 or not ok.any():
            continue
        change = np.flatnonzero(ok[:-1] & ok[1:] & (np.sign(g[:-1]) != np.sign(g[1:])) & (g[1:] != 0.0))
        hit = np.flatnonzero(ok & (g == 0.0))
        hit = hit[hit > 0]
        cands = []
        if change.size:
            i = int(change[0])
            f = g[i] / (g[i] - g[i + 1])
            cands.append(t[i] + f * (t[i + 1] - t[i]))
        if hit.size:
            cands.append(t[int(hit[0])])
        if not cands:
            continue
        tc = min(cands)
        out.append(
            Crossing(
                r.label,
                prec,
                float(tc),
                float(trend.altitude_m + trend.altitude_rate_m_s * tc),
                float(abs(trend.omega_x_rad_s + trend.omega_x_rate_rad_s2 * tc)),
            )
        )
    out.sort(key=lambda c: c.t_from_last_s)
    return tuple(out), t, h, w, stop


def check_monitor_parameters(margin_pct: float, window_days: float, horizon_days: float) -> None:
    """Reject a warning margin outside [0, 100) % and a trend window or horizon outside (0, 3650] days.

    Raises
    ------
    ParameterError
        Naming the parameter (the CLI shows its flag).
    """
    from cubesat_res.errors import ParameterError, param

    if not 0.0 <= margin_pct < 100.0:
        raise ParameterError(f"{param('margin_pct')}: must be in [0, 100) %, got {margin_pct:g}")
    for name, value in (("window_days", window_days), ("horizon_days", horizon_days)):
        if not value > 0.0 or value > 3650.0:
            raise ParameterError(f"{param(name)}: must be in (0, 3650] days, got {value:g}")


def monitor_track(
    tel: Telemetry,
    sat: SatelliteParams,
    density_function: Callable[[np.ndarray], np.ndarray],
    altitude_range_m: tuple[float, float],
    margin: float,
    window_s: float,
    horizon_s: float,
) -> MonitorResult:
    """Watch a telemetry track against the satellite's excitable critical curves.

    Parameters
    ----------
    tel : Telemetry
        The validated track.
    sat : SatelliteParams
    density_function : callable
        ρ(H) [kg/m^3] for H [m].
    altitude_range_m : (float, float)
        The atmosphere model's range [m] (the prediction stops at its edges).
    margin : float
        Relative margin (0.1 = 10 %).
    window_s, horizon_s : float
        Trend window and prediction horizon [s].
    """
    ix_bar = resonance.relative_axial_inertia(sat)
    h_last = float(tel.altitude_m[-1])
    w_last = float(abs(tel.omega_rel_rad_s[-1, 0]))
    prec = tel.precession[-1] or sample_precession(
        tel.omega_rel_rad_s[-1], float(tel.alpha_rad[-1]), float(tel.phi_rad[-1]), ix_bar
    )
    watched = (prec,) if prec is not None else PRECESSIONS
    wa = float(resonance.omega_a_rad_s(np.array([h_last]), np.asarray(density_function(np.array([h_last]))), sat)[0])
    dists = curve_distances(sat, wa, w_last, PRECESSIONS)
    nearest = {}
    for p in PRECESSIONS:
        mine = [d for d in dists if d.precession == p]
        nearest[p] = min(mine, key=lambda d: d.distance) if mine else None
    within = tuple(
        sorted((d for d in dists if d.precession in watched and d.distance < margin), key=lambda d: d.distance)
    )
    trend = fit_trend(tel.t_s, tel.altitude_m, np.abs(tel.omega_rel_rad_s[:, 0]), window_s)
    crossings, t_pred, _, _, stop = predict_crossings(
        sat, density_function, trend, horizon_s, altitude_range_m[0], altitude_range_m[1], watched
    )
    return MonitorResult(
        satellite=sat.name,
        source=tel.path,
        t_last_s=float(tel.t_s[-1]),
        time_last_iso=tel.time_iso(tel.t_s[-1]),
        altitude_m=h_last,
        omega_x_rad_s=w_last,
        precession=prec,
        watched=tuple(watched),
        margin=margin,
        horizon_s=horizon_s,
        nearest=nearest,
        within_margin=within,
        trend=trend,
        crossings=crossings,
        prediction_end_s=float(t_pred[-1]),
        prediction_stop=stop,
        track_t_s=tel.t_s,
        track_altitude_m=tel.altitude_m,
        track_omega_x_rad_s=np.abs(tel.omega_rel_rad_s[:, 0]),
        bad_rows=tel.bad_rows,
    )
