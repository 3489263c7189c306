"""Orbit lifetime and the crossing timeline: when the decaying orbit brings each critical curve to the spin band.

The ``lifetime`` study (:func:`lifetime_and_timeline`, behind the command) runs the orbit-only decay of
:mod:`cubesat_res.models.decay` from the scenario's orbit and epoch down to a floor (re-entry), once per level of
the solar cycle; the timeline follows every excitable critical curve of Barinova et al. (2021), eq. (29), along
each decay and finds the dates it comes within the margin of the spin band (``check --until`` / ``--lifetime``
gate on them).

Which density (:func:`density_mode`):

- ``cycle``: NRLMSIS 2.1 along the orbit, averaged over each revolution
  (:func:`cubesat_res.models.atmosphere.orbit_density.orbit_mean_ln_density`), with F10.7, F10.7a and Ap from the
  bundled solar-cycle table at its 5th, 50th and 95th percentile — three runs, p05 / p50 / p95 — or from the
  scenario's space-weather file (one run, its own level). The scenario's atmosphere is NRLMSIS with
  ``activity: {cycle: …}`` or ``{file: …}``, or ``solar_cycle=True`` asks for it whatever the scenario's model.
- ``fixed``: NRLMSIS along the orbit with the scenario's constant indices (a preset or f107/f107a/ap): one run.
- ``profile``: the scenario's 1-D model (ussa76, exponential, a table), which has no date: one run, the paper's
  cases.

The critical rates along a run use the density that run's decay meets at that time and altitude (eq. (29) scales
with ω_a ∝ sqrt(ρ)), so in ``cycle`` mode a curve's altitude moves with the Sun, and in ``profile`` mode it stays
where ``critical`` puts it.

The NRLMSIS table of a run is built one year at a time from the altitude the orbit has reached (time step 2 days,
altitude step 10 km, 8 points of the orbit ring: an orbit mean, not the density at one point), so the cost grows
with the lifetime, not with a fixed horizon (≈ 30 ms a year and a level, measured; docs/commands/lifetime.md).
"""

from __future__ import annotations

import datetime as _dt
import math
from dataclasses import dataclass
from typing import Any, Optional

import numpy as np

from cubesat_res.analysis import timeline_atlas as tla
from cubesat_res.analysis.critical import require_resonance_inertia
from cubesat_res.analysis.results import compact_repr
from cubesat_res.analysis.timeline_atlas import AtlasMap
from cubesat_res.config.schema_environment import CycleActivity, NrlmsisAtmosphere
from cubesat_res.constants import R_EARTH_M
from cubesat_res.errors import ParameterError, ScenarioError, param
from cubesat_res.models import resonance
from cubesat_res.models.atmosphere import orbit_density as od
from cubesat_res.models.atmosphere.ranges import NRLMSIS_RANGE_M
from cubesat_res.models.decay import ATTITUDE_MODES, ballistic_sigma_m2_kg, integrate_decay, mean_area_ratio
from cubesat_res.models.earth_frames import j2_raan_rate_rad_s
from cubesat_res.models.resonance import PRECESSIONS
from cubesat_res.models.solar_activity import bundled_solar_cycle_table, nrlmsis_indices
from cubesat_res.units import deg_to_rad

#: The solar-cycle levels of a ``cycle`` run: name -> percentile of the table's prediction.
CYCLE_LEVELS = (("p05", 5.0), ("p50", 50.0), ("p95", 95.0))
#: The level a gate reports (``check --until``): the median prediction.
GATE_LEVEL = "p50"
#: Default re-entry floor [m]: below ≈ 120 km a CubeSat re-enters within hours (the decay rate grows tenfold
#: every ≈ 20 km); the lifetime to 120 km and to 100 km differ by less than a day.
DEFAULT_FLOOR_M = 120.0e3
#: Default horizon [s]: 25 years (a decay not done by then is reported as not reached).
DEFAULT_MAX_DURATION_S = 25.0 * 365.25 * 86400.0
#: The NRLMSIS table of a run, one chunk at a time: its span, time step, altitude step and ring step.
CHUNK_S = 365.25 * 86400.0
TABLE_STEP_S = 2.0 * 86400.0
TABLE_ALTITUDE_STEP_M = 10.0e3
TABLE_U_STEP_RAD = 2.0 * math.pi / 8.0
#: Relative tolerance of the decay's integrator (the lifetime within 0.01 % of rtol 1e-9, measured).
DECAY_RTOL = 1e-7
#: The sampling of a decay for the timeline: at most this time apart [s] (and every integrator step).
SAMPLE_STEP_S = 86400.0


@dataclass(frozen=True)
class DecayRun:
    """One orbit-only decay (one level of the solar cycle).

    Attributes
    ----------
    level : str
        ``p05`` | ``p50`` | ``p95`` (the bundled table's levels), ``file`` (a space-weather file), ``fixed``
        (NRLMSIS with constant indices) or ``profile`` (a 1-D model).
    percentile : float or None
        The table's percentile [%] (None when not a table level).
    time_s, altitude_m, density_kg_m3 : numpy.ndarray
        Samples of the decay: time from the epoch [s] (every integrator step and at most a day apart), altitude
        [m], the revolution-mean density there [kg/m³].
    reached_floor : bool
    lifetime_s : float or None
        Time from the epoch to the floor [s]; None when the horizon came first.
    rhs_evaluations : int
        Density evaluations of the integrator (all chunks).
    """

    level: str
    percentile: Optional[float]
    time_s: np.ndarray
    altitude_m: np.ndarray
    density_kg_m3: np.ndarray
    reached_floor: bool
    lifetime_s: Optional[float]
    rhs_evaluations: int


@compact_repr
@dataclass(frozen=True)
class LifetimeResult:
    """The decays of a design from its orbit and epoch to the floor.

    Attributes
    ----------
    satellite : str
    epoch_utc : datetime.datetime
        t = 0 of every run (UTC).
    initial_altitude_m, floor_altitude_m, max_duration_s : float
        [m], [m], [s].
    inclination_rad : float
    sigma_m2_kg : float
        σ = c0 S̃ S / m [m²/kg] (Barinova et al. 2021, eq. (12)).
    attitude : str
        How S̃ was averaged: ``front`` | ``tumbling`` (:func:`cubesat_res.models.decay.mean_area_ratio`).
    mode : str
        ``cycle`` | ``fixed`` | ``profile`` (module notes).
    atmosphere : dict
        The atmosphere (model, and for ``cycle`` the table's source and issue).
    runs : tuple of DecayRun
    """

    satellite: str
    epoch_utc: _dt.datetime
    initial_altitude_m: float
    floor_altitude_m: float
    max_duration_s: float
    inclination_rad: float
    sigma_m2_kg: float
    attitude: str
    mode: str
    atmosphere: dict
    runs: tuple[DecayRun, ...]

    def run(self, level: str) -> DecayRun:
        """The run of ``level`` (the gate's ``p50``; a single run stands for every level)."""
        for r in self.runs:
            if r.level == level:
                return r
        if len(self.runs) == 1:
            return self.runs[0]
        raise KeyError(level)

    @property
    def gate_run(self) -> DecayRun:
        """The run a gate judges: p50 of the cycle, or the one run."""
        return self.run(GATE_LEVEL)


def posix_s(t: _dt.datetime) -> float:
    """A UTC time as seconds since 1970-01-01 [s] (a naive time is UTC)."""
    t = t.replace(tzinfo=_dt.timezone.utc) if t.tzinfo is None else t
    return (t - _dt.datetime(1970, 1, 1, tzinfo=_dt.timezone.utc)).total_seconds()


def date_of(epoch_utc: _dt.datetime, time_s: float) -> _dt.datetime:
    """epoch + t as a UTC time (t [s])."""
    return epoch_utc + _dt.timedelta(seconds=float(time_s))


def density_mode(atmosphere, solar_cycle: bool = False) -> str:
    """``cycle`` | ``fixed`` | ``profile`` for a scenario's atmosphere (module notes)."""
    if solar_cycle:
        return "cycle"
    if isinstance(atmosphere, NrlmsisAtmosphere):
        return "cycle" if isinstance(atmosphere.activity, CycleActivity) else "fixed"
    return "profile"


def _levels(atmosphere, mode: str) -> tuple[tuple[str, Optional[float], Any], ...]:
    """(name, percentile, indices(t)) per run."""
    if mode == "fixed":
        idx = atmosphere.indices()
        return (("fixed", None, lambda t: idx),)
    if mode == "profile":
        return (("profile", None, None),)
    activity = atmosphere.activity if isinstance(atmosphere, NrlmsisAtmosphere) else None
    if isinstance(activity, CycleActivity) and activity.file is not None:
        table = activity.table()
        return (("file", None, lambda t: nrlmsis_indices(table, t, 50.0)),)
    table = bundled_solar_cycle_table()
    return tuple((name, pct, (lambda t, p=pct: nrlmsis_indices(table, t, p))) for name, pct in CYCLE_LEVELS)


def _atmosphere_record(atmosphere, mode: str) -> dict:
    if mode == "profile":
        return {"model": atmosphere.model, "density_scale": atmosphere.density_scale, "along_orbit": False}
    out: dict[str, Any] = {"model": "nrlmsis", "along_orbit": "revolution mean"}
    out["density_scale"] = atmosphere.density_scale
    if mode == "fixed":
        out["f107"], out["f107a"], out["ap"] = atmosphere.indices()
        return out
    activity = atmosphere.activity if isinstance(atmosphere, NrlmsisAtmosphere) else None
    if isinstance(activity, CycleActivity) and activity.file is not None:
        table = activity.table()
        out["solar_cycle"] = {"table": table.source, "issue": table.issue, "levels": ["file"]}
    else:
        table = bundled_solar_cycle_table()
        out["solar_cycle"] = {"table": table.source, "issue": table.issue, "levels": [n for n, _ in CYCLE_LEVELS]}
    return out


def _decay_profile(h0, sigma, density_fn, floor, horizon) -> DecayRun:
    def rho(t: float, h: float) -> float:
        return float(density_fn(np.array([h]))[0])

    res = integrate_decay(h0, sigma, rho, floor_altitude_m=floor, max_duration_s=horizon, rtol=DECAY_RTOL)
    t = _sample_times(res.time_s)
    h = res.altitude_at(t)
    return DecayRun(
        "profile",
        None,
        t,
        h,
        np.asarray(density_fn(h), dtype=float),
        res.reached_floor,
        res.lifetime_s,
        res.rhs_evaluations,
    )


def _sample_times(steps_s: np.ndarray) -> np.ndarray:
    """Every integrator step, with points added so that no two are more than :data:`SAMPLE_STEP_S` apart."""
    t = np.asarray(steps_s, dtype=float)
    if t.size < 2:
        return t
    parts = [t[:1]]
    for a, b in zip(t[:-1], t[1:]):
        n = int(math.ceil((b - a) / SAMPLE_STEP_S))
        parts.append(np.linspace(a, b, n + 1)[1:] if n > 1 else np.array([b]))
    return np.concatenate(parts)


def _decay_along_orbit(level: str, pct, indices, epoch_s, h0, inc, raan, sigma, scale, floor, horizon) -> DecayRun:
    """A decay through NRLMSIS along the orbit, the table built chunk by chunk from the altitude reached."""
    times: list[np.ndarray] = []
    alts: list[np.ndarray] = []
    rhos: list[np.ndarray] = []
    t_start, h_start, calls = 0.0, h0, 0
    lifetime = None
    raan_rate = j2_raan_rate_rad_s(R_EARTH_M + h0, inc)
    while True:
        span = min(CHUNK_S, horizon - t_start)
        top = h_start + TABLE_ALTITUDE_STEP_M
        table = od.tabulate_orbit_density(
            epoch_s + t_start,
            inc,
            raan + raan_rate * t_start,
            span,
            indices,
            altitude_range_m=(floor - TABLE_ALTITUDE_STEP_M, top),
            altitude_step_m=TABLE_ALTITUDE_STEP_M,
            u_step_rad=TABLE_U_STEP_RAD,
            step_s=TABLE_STEP_S,
            raan_rate_rad_s=raan_rate,
        )
        ln_mean = od.orbit_mean_ln_density(table)
        t0, step, a0, da = table.arrays()[:4]
        origin = epoch_s + t_start

        def rho(t: float, h: float, o=origin, a=(t0, step, a0, da), m=ln_mean) -> float:
            return scale * od.orbit_mean_density_nb(o + t, h, a[0], a[1], a[2], a[3], m)

        res = integrate_decay(h_start, sigma, rho, floor_altitude_m=floor, max_duration_s=span, rtol=DECAY_RTOL)
        calls += res.rhs_evaluations
        t = _sample_times(res.time_s)
        h = res.altitude_at(t)
        if times:
            t, h = t[1:], h[1:]  # the chunk's first point is the previous chunk's last
        times.append(t + t_start)
        alts.append(h)
        rhos.append(np.array([rho(x, y) for x, y in zip(t, h)]))
        if res.reached_floor:
            assert res.lifetime_s is not None
            lifetime = t_start + res.lifetime_s
            break
        t_start += span
        h_start = float(res.altitude_m[-1])
        if t_start >= horizon - 1.0:
            break
    return DecayRun(
        level,
        pct,
        np.concatenate(times),
        np.concatenate(alts),
        np.concatenate(rhos),
        lifetime is not None,
        lifetime,
        calls,
    )


def lifetime_study(
    scenario,
    *,
    floor_km: Optional[float] = None,
    max_years: Optional[float] = None,
    attitude: str = "front",
    solar_cycle: bool = False,
) -> LifetimeResult:
    """The orbit-only decays of the scenario's satellite from its orbit and epoch to the floor.

    Parameters
    ----------
    scenario : cubesat_res.config.Scenario
        Needs ``orbit`` (given, or from a TLE/OMM).
    floor_km : float, optional
        Re-entry floor [km] (edge units, as given); default 120 km (:data:`DEFAULT_FLOOR_M`), at least the bottom
        of the atmosphere model's range.
    max_years : float, optional
        Horizon [years of 365.25 days]; default 25.
    attitude : str
        ``front`` (aerodynamically stabilised, S̃ = 1) or ``tumbling`` (S̃ = (1 + 2 k_s)/2).
    solar_cycle : bool
        NRLMSIS along the orbit with the bundled solar-cycle table (p05/p50/p95) whatever the scenario's model.

    Raises
    ------
    ScenarioError
        No orbit; a floor outside the model's range or not below the orbit; a horizon not > 0.
    """
    scenario.require("orbit")
    if attitude not in ATTITUDE_MODES:
        raise ParameterError(f"{param('attitude')}: {attitude!r}: give one of {', '.join(ATTITUDE_MODES)}")
    atm = scenario.environment.atmosphere
    mode = density_mode(atm, solar_cycle)
    lo_m, hi_m = atm.altitude_range_m() if mode == "profile" else NRLMSIS_RANGE_M
    floor = DEFAULT_FLOOR_M if floor_km is None else float(floor_km) * 1e3
    floor = max(floor, lo_m) if floor_km is None else floor
    h0 = scenario.orbit.altitude_m
    if not lo_m <= floor < h0:
        raise ParameterError(
            f"{param('floor_km')}: {floor / 1e3:g} km must lie in the atmosphere's range {lo_m / 1e3:g}.."
            f"{hi_m / 1e3:g} km and below the orbit ({h0 / 1e3:g} km)"
        )
    if h0 > hi_m - (0.0 if mode == "profile" else TABLE_ALTITUDE_STEP_M):
        raise ScenarioError(
            f"{h0 / 1e3:g} km is above the atmosphere's range (to {hi_m / 1e3:g} km)",
            source=scenario.name,
            field="orbit.altitude_km",
        )
    years = 25.0 if max_years is None else float(max_years)
    if not (years > 0.0 and math.isfinite(years)):
        raise ParameterError(f"{param('max_years')}: must be > 0, got {years:g}")
    horizon = years * 365.25 * 86400.0
    sat = scenario.satellite.derived()
    sigma = ballistic_sigma_m2_kg(
        sat.drag_coefficient, mean_area_ratio(attitude, sat.side_area_ratio), sat.reference_area_m2, sat.mass_kg
    )
    if mode == "profile":
        runs: tuple[DecayRun, ...] = (_decay_profile(h0, sigma, atm.density_function(), floor, horizon),)
    else:
        orbit = scenario.orbit
        epoch_s = posix_s(scenario.epoch)
        runs = tuple(
            _decay_along_orbit(
                name,
                pct,
                fn,
                epoch_s,
                h0,
                orbit.inclination_rad,
                orbit.raan_rad,
                sigma,
                atm.density_scale,
                floor,
                horizon,
            )
            for name, pct, fn in _levels(atm, mode)
        )
    return LifetimeResult(
        satellite=sat.name,
        epoch_utc=scenario.epoch,
        initial_altitude_m=h0,
        floor_altitude_m=floor,
        max_duration_s=horizon,
        inclination_rad=scenario.orbit.inclination_rad,
        sigma_m2_kg=sigma,
        attitude=attitude,
        mode=mode,
        atmosphere=_atmosphere_record(atm, mode),
        runs=runs,
    )


# --------------------------------------------------------------------------------------------
# the crossing timeline
# --------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class CrossingWindow:
    """A stretch of a decay during which a curve is within the margin of the spin band.

    Attributes
    ----------
    start_s, end_s : float
        Entry and exit [s from the epoch] (linear between samples); ``end_s`` is the run's end when it never
        leaves.
    start_altitude_m, end_altitude_m : float
        The orbit's altitude then [m].
    start_rate_rad_s : float
        The critical rate at the entry [rad/s].
    at_start : bool
        Already within the margin at the start of the run (or of the window judged).
    """

    start_s: float
    end_s: float
    start_altitude_m: float
    end_altitude_m: float
    start_rate_rad_s: float
    at_start: bool


@dataclass(frozen=True)
class CurveTimeline:
    """One excitable curve along one run: its rate at the run's samples and its windows within the margin.

    ``source`` "eq29": a curve of eq. (29) (``rate_rad_s`` its critical rate); "atlas": an atlas's bands of one
    ratio (:mod:`cubesat_res.analysis.timeline_atlas`; ``rate_rad_s`` the band's rate nearest the spin band, NaN
    where the atlas has no band of the ratio or does not reach; ``ratio_value`` NaN, ``causes`` empty).
    """

    ratio_label: str
    ratio_value: float
    precession: str
    causes: tuple[str, ...]
    excitable: bool
    level: str
    rate_rad_s: np.ndarray
    windows: tuple[CrossingWindow, ...]
    source: str = "eq29"

    @property
    def first(self) -> Optional[CrossingWindow]:
        return self.windows[0] if self.windows else None


@compact_repr
@dataclass(frozen=True)
class TimelineResult:
    """The crossing timeline of a design: its decays and every excitable curve's windows on each.

    Attributes
    ----------
    lifetime : LifetimeResult
    spin_rad_s : (float, float)
        The band [lo, hi] [rad/s].
    margin : float
        Relative margin [-] (the distance of :func:`cubesat_res.analysis.check.gate.band_distance`).
    precessions : tuple of str
    curves : tuple of CurveTimeline
        Per run and excitable curve (every curve with ``all_curves``) with a solution somewhere along the run.
    all_curves : bool
    atlas_source : str, optional
        The atlas file whose bands are among the curves (None: eq. (29) only).
    """

    lifetime: LifetimeResult
    spin_rad_s: tuple[float, float]
    margin: float
    precessions: tuple[str, ...]
    curves: tuple[CurveTimeline, ...]
    all_curves: bool = False
    atlas_source: Optional[str] = None

    def for_level(self, level: str) -> tuple[CurveTimeline, ...]:
        return tuple(c for c in self.curves if c.level == level)

    def first_crossings(self, level: str) -> list[tuple[CrossingWindow, CurveTimeline]]:
        """The curves that enter the margin on the run of ``level``, by date of their first entry."""
        out = [(c.first, c) for c in self.for_level(level) if c.first is not None]
        return sorted(out, key=lambda x: x[0].start_s)  # type: ignore[union-attr]


def band_gaps(rate_lo_rad_s, rate_hi_rad_s, lo: float, hi: float) -> tuple[np.ndarray, np.ndarray]:
    """How far the rates [rate_lo, rate_hi] (a critical rate: both the same) lie below and above the spin band
    [lo, hi], relative as in :func:`cubesat_res.analysis.check.gate.band_distance`: ``below`` = (lo − rate_hi)/lo,
    ``above`` = (rate_lo − hi)/hi [-], each negative once the rates reach into the band from that side (NaN where
    no rate). Within the margin m means below ≤ m and above ≤ m; both are continuous, so the entry is located
    between samples even where the band or the rates have a width."""
    r_lo = np.asarray(rate_lo_rad_s, dtype=float)
    r_hi = np.asarray(rate_hi_rad_s, dtype=float)
    big = 1e30  # a side that cannot be missed (a band from 0): a finite stand-in for -inf
    with np.errstate(divide="ignore", invalid="ignore"):
        below = (lo - r_hi) / lo if lo > 0 else np.where(r_hi >= lo, -big, big)
        above = (r_lo - hi) / hi if hi > 0 else np.where(r_lo <= hi, -big, big)
    return np.clip(below, -big, big), np.clip(above, -big, big)


def _within(a: np.ndarray, b: np.ndarray, margin: float) -> tuple[np.ndarray, np.ndarray]:
    """Per segment between samples (values a then b, linear in between), the fractions [s_lo, s_hi] of it where the
    value is ≤ margin (empty: s_lo > s_hi)."""
    d = b - a
    with np.errstate(divide="ignore", invalid="ignore"):
        s = (margin - a) / d
    flat = d == 0.0
    s_lo = np.where(flat, np.where(a <= margin, 0.0, np.inf), np.where(d > 0, 0.0, np.maximum(0.0, s)))
    s_hi = np.where(flat, np.where(a <= margin, 1.0, -np.inf), np.where(d > 0, np.minimum(1.0, s), 1.0))
    return s_lo, s_hi


def _windows(t, h, gaps, rate, margin, lo_s: float, hi_s: float) -> tuple[CrossingWindow, ...]:
    """The windows where both gaps of :func:`band_gaps` are ≤ margin within [lo_s, hi_s], each taken linear in t
    between samples (so a curve that passes a narrow band between two samples is found, as a short window)."""
    below, above = gaps
    lo1, hi1 = _within(below[:-1], below[1:], margin)
    lo2, hi2 = _within(above[:-1], above[1:], margin)
    s_lo, s_hi = np.maximum(lo1, lo2), np.minimum(hi1, hi2)
    finite = np.isfinite(below[:-1]) & np.isfinite(below[1:]) & np.isfinite(above[:-1]) & np.isfinite(above[1:])
    dt = t[1:] - t[:-1]
    ok = finite & (s_lo <= s_hi)
    start = np.maximum(t[:-1] + np.where(ok, s_lo, 0.0) * dt, lo_s)
    end = np.minimum(t[:-1] + np.where(ok, s_hi, 0.0) * dt, hi_s)
    ok &= start <= end
    out: list[CrossingWindow] = []
    cur: Optional[list[float]] = None
    for k in np.nonzero(ok)[0]:
        ts, te = float(start[k]), float(end[k])
        if cur is not None and ts <= cur[1] + 1e-6:
            cur[1] = max(cur[1], te)
            continue
        if cur is not None:
            out.append(_window(cur, t, h, rate, lo_s))
        cur = [ts, te]
    if cur is not None:
        out.append(_window(cur, t, h, rate, lo_s))
    return tuple(out)


def _window(span: list[float], t, h, rate, lo_s: float) -> CrossingWindow:
    ts, te = span
    return CrossingWindow(
        ts,
        te,
        float(np.interp(ts, t, h)),
        float(np.interp(te, t, h)),
        float(np.interp(ts, t, rate)),
        at_start=ts <= max(lo_s, float(t[0])) + 1e-6,
    )


def timeline(
    lifetime: LifetimeResult,
    scenario,
    spin_rad_s: tuple[float, float],
    margin: float,
    precessions: tuple[str, ...] = PRECESSIONS,
    *,
    altitude_m: Optional[tuple[float, float]] = None,
    until_s: Optional[float] = None,
    all_curves: bool = False,
    atlas: Optional[AtlasMap] = None,
) -> TimelineResult:
    """Every excitable curve (eq. (29)) along each decay of ``lifetime``, with its windows within the margin, and
    the bands of an atlas of the design when one is given.

    Parameters
    ----------
    lifetime : LifetimeResult
        From :func:`lifetime_study` on the same scenario.
    scenario : cubesat_res.config.Scenario
        Gives the satellite.
    spin_rad_s : (float, float)
        Spin band [lo, hi] [rad/s] (lo = hi: one measured ω_x).
    margin : float
        Relative margin [-] (0.1 = 10 %).
    precessions : tuple of str
    altitude_m : (float, float), optional
        Judge only while the orbit is within these altitudes [m] (``check``'s mission range); default all.
    until_s : float, optional
        Judge only up to this time from the epoch [s]; default the whole run.
    all_curves : bool
        Every curve of eq. (29), not only those the design can excite (the paper's Figs. 11–12).
    atlas : AtlasMap, optional
        The design's atlas (:func:`cubesat_res.analysis.timeline_atlas.atlas_map`): each ratio's bands become a
        curve of ``source`` "atlas", judged like the eq. (29) ones (the full model found them, so excitable).

    Raises
    ------
    ScenarioError
        Īx outside (0, 1).
    """
    sat = scenario.satellite.derived()
    ix_bar = require_resonance_inertia(sat, scenario.name)
    present = resonance.design_causes(sat)
    lo, hi = spin_rad_s
    curves = []
    for run in lifetime.runs:
        t, h = run.time_s, run.altitude_m
        wa = resonance.omega_a_rad_s(h, run.density_kg_m3, sat)
        if altitude_m is not None:
            a, b = altitude_m
            in_range = (h >= a - 1e-6) & (h <= b + 1e-6)
            idx = np.nonzero(in_range)[0]
            lo_s, hi_s = (float(t[idx[0]]), float(t[idx[-1]])) if idx.size else (math.inf, -math.inf)
        else:
            lo_s, hi_s = 0.0, float(t[-1])
        if until_s is not None:
            hi_s = min(hi_s, until_s)
        for prec in precessions:
            for r in resonance.ratios_for(prec):
                if not (all_curves or resonance.is_excitable(r, present)):
                    continue
                rate = resonance.critical_rate_rad_s(r.value, prec, wa, ix_bar)
                if not np.isfinite(rate).any():
                    continue
                wins = _windows(t, h, band_gaps(rate, rate, lo, hi), rate, margin, lo_s, hi_s)
                excitable = resonance.is_excitable(r, present)
                curves.append(CurveTimeline(r.label, r.value, prec, r.causes, excitable, run.level, rate, wins))
        if atlas is not None:
            for g in atlas.groups:
                if g.precession and g.precession not in precessions:
                    continue
                band_lo, band_hi = tla.group_along(atlas, g, wa)
                if not np.isfinite(band_lo).any():
                    continue
                rate = tla.nearest_rate(band_lo, band_hi, lo, hi)
                wins = _windows(t, h, band_gaps(band_lo, band_hi, lo, hi), rate, margin, lo_s, hi_s)
                curves.append(CurveTimeline(g.ratio, math.nan, g.precession, (), True, run.level, rate, wins, "atlas"))
    return TimelineResult(
        lifetime,
        (float(lo), float(hi)),
        float(margin),
        tuple(precessions),
        tuple(curves),
        all_curves,
        atlas.source if atlas is not None else None,
    )


@dataclass(frozen=True)
class LifetimeOptions:
    """The options of ``lifetime``, from the command line down.

    ``floor_km`` [km], ``max_years`` [years]: the re-entry floor and the horizon (None: 120 km, 25 years);
    ``attitude``: front | tumbling; ``solar_cycle``: the bundled solar-cycle table whatever the scenario's
    atmosphere; ``spin_deg_s`` (lo, hi) [°/s], ``margin_pct`` [%], ``precession`` direct | reverse | both: the
    timeline's band (None: the design's requirements; no band at all: no timeline); ``all_curves``: every curve
    of eq. (29), not only the excitable ones; ``atlas``: a finished atlas of the design
    (:class:`cubesat_res.atlas_file.AtlasFile`) whose bands join the timeline.
    """

    floor_km: Optional[float] = None
    max_years: Optional[float] = None
    attitude: str = "front"
    solar_cycle: bool = False
    spin_deg_s: Optional[tuple[float, float]] = None
    margin_pct: Optional[float] = None
    precession: Optional[str] = None
    all_curves: bool = False
    atlas: Any = None


def timeline_band(scenario, options: LifetimeOptions) -> Optional[tuple[tuple[float, float], float, tuple[str, ...]]]:
    """((lo, hi) [rad/s], margin [-], precessions) of the timeline: the options over the design's requirements;
    None when neither gives a spin band."""
    req = scenario.requirements
    spin = options.spin_deg_s if options.spin_deg_s is not None else (req.spin_deg_s if req is not None else None)
    if spin is None:
        return None
    pct = options.margin_pct if options.margin_pct is not None else (req.margin_pct if req is not None else 10.0)
    if not 0.0 <= pct < 100.0:
        raise ParameterError(f"{param('margin_pct')}: must be in [0, 100) %, got {pct:g}")
    prec = options.precession if options.precession is not None else (req.precession if req is not None else "both")
    precs = PRECESSIONS if prec == "both" else (prec,)
    return (deg_to_rad(float(spin[0])), deg_to_rad(float(spin[1]))), pct / 100.0, tuple(precs)


def lifetime_and_timeline(
    scenario, options: LifetimeOptions = LifetimeOptions()
) -> tuple[LifetimeResult, Optional[TimelineResult]]:
    """The study of ``lifetime``: the decays (:func:`lifetime_study`) and, when a spin band is given or required,
    the crossing timeline (:func:`timeline`) over the whole descent."""
    res = lifetime_study(
        scenario,
        floor_km=options.floor_km,
        max_years=options.max_years,
        attitude=options.attitude,
        solar_cycle=options.solar_cycle,
    )
    band = timeline_band(scenario, options)
    if band is None:
        if options.atlas is not None:
            raise ParameterError("--atlas: the timeline needs a spin band (--spin LO:HI or requirements.spin_deg_s)")
        return res, None
    spin, margin, precs = band
    amap = tla.atlas_map(options.atlas, scenario) if options.atlas is not None else None
    return res, timeline(res, scenario, spin, margin, precs, all_curves=options.all_curves, atlas=amap)


def level_densities(
    scenario,
    *,
    epoch_s: float,
    initial_altitude_m: float,
    inclination_rad: float,
    raan_rad: float,
    floor_m: float,
    span_s: float,
    solar_cycle: bool = False,
) -> tuple[str, tuple[tuple[str, Optional[float], Any], ...]]:
    """The density each level of a decay meets, as ``lifetime`` builds it, for a decay from ``epoch_s`` over
    ``span_s`` between ``floor_m`` and ``initial_altitude_m`` (``monitor --tle-history``'s prediction).

    Returns
    -------
    mode : str
        ``cycle`` | ``fixed`` | ``profile`` (:func:`density_mode`).
    levels : tuple of (name, percentile or None, rho)
        ``rho(t [s from epoch_s], H [m]) -> ρ [kg/m³]``, the revolution-mean density (the scenario's
        ``density_scale`` applied); one table over the whole span (NRLMSIS modes).
    """
    atm = scenario.environment.atmosphere
    mode = density_mode(atm, solar_cycle)
    if mode == "profile":
        fn = atm.density_function()
        return mode, (("profile", None, lambda t, h: float(fn(np.array([h]))[0])),)
    raan_rate = j2_raan_rate_rad_s(R_EARTH_M + initial_altitude_m, inclination_rad)
    out = []
    for name, pct, indices in _levels(atm, mode):
        table = od.tabulate_orbit_density(
            epoch_s,
            inclination_rad,
            raan_rad,
            span_s,
            indices,
            altitude_range_m=(floor_m - TABLE_ALTITUDE_STEP_M, initial_altitude_m + TABLE_ALTITUDE_STEP_M),
            altitude_step_m=TABLE_ALTITUDE_STEP_M,
            u_step_rad=TABLE_U_STEP_RAD,
            step_s=TABLE_STEP_S,
            raan_rate_rad_s=raan_rate,
        )
        ln_mean = od.orbit_mean_ln_density(table)
        t0, step, a0, da = table.arrays()[:4]

        def rho(t: float, h: float, a=(t0, step, a0, da), m=ln_mean, s=atm.density_scale) -> float:
            return s * od.orbit_mean_density_nb(epoch_s + t, h, a[0], a[1], a[2], a[3], m)

        out.append((name, pct, rho))
    return mode, tuple(out)
