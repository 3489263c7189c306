"""Orbit lifetime: the orbit-only decay of a design, once per level of the solar cycle.

:func:`lifetime_study` runs the orbit-only decay of :mod:`cubesat_res.models.decay` from the scenario's orbit and
epoch down to a floor (re-entry), once per level of the solar cycle; :mod:`cubesat_res.analysis.timeline` follows
the critical curves along each decay (the ``lifetime`` command's timeline; ``check --until`` / ``--lifetime`` gate
on it).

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

from cubesat_res.analysis.results import compact_repr
from cubesat_res.config.schema_environment import CycleActivity, NrlmsisAtmosphere
from cubesat_res.constants import R_EARTH_M
from cubesat_res.errors import ParameterError, ScenarioError, param
from cubesat_res.models.atmosphere import orbit_density as od
from cubesat_res.models.atmosphere.ranges import NRLMSIS_RANGE_M
from cubesat_res.models.decay import ATTITUDE_MODES, ballistic_sigma_m2_kg, integrate_decay, mean_area_ratio
from cubesat_res.models.earth_frames import j2_raan_rate_rad_s
from cubesat_res.models.solar_activity import bundled_solar_cycle_table, nrlmsis_indices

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
