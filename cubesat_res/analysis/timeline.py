"""The crossing timeline: the dates the decaying orbit brings each critical curve within the margin of a spin band.

Along each decay of :func:`cubesat_res.analysis.lifetime.lifetime_study`, every excitable critical curve of
Barinova et al. (2021), eq. (29) — at the density that decay meets at that time and altitude, so in the solar cycle
a curve's altitude moves with the Sun — and, given one, an atlas's resonant bands
(:mod:`cubesat_res.analysis.timeline_atlas`); each curve's windows within the margin, located between the daily
samples (:func:`band_gaps`). :func:`lifetime_and_timeline` is the ``lifetime`` command's study.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Optional

import numpy as np

from cubesat_res.analysis import timeline_atlas as tla
from cubesat_res.analysis.critical import require_resonance_inertia
from cubesat_res.analysis.lifetime import LifetimeResult, lifetime_study
from cubesat_res.analysis.results import compact_repr
from cubesat_res.analysis.timeline_atlas import AtlasMap
from cubesat_res.errors import ParameterError, param
from cubesat_res.models import resonance
from cubesat_res.models.resonance import PRECESSIONS
from cubesat_res.units import deg_to_rad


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
    where the atlas has no band of the ratio or does not reach; ``band_rad_s`` the band's (lo, hi) [rad/s] at the
    run's samples; ``ratio_value`` NaN, ``causes`` empty).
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
    band_rad_s: Optional[tuple[np.ndarray, np.ndarray]] = None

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
                curves.append(
                    CurveTimeline(
                        g.ratio, math.nan, g.precession, (), True, run.level, rate, wins, "atlas", (band_lo, band_hi)
                    )
                )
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
            raise ParameterError(
                f"{param('atlas')}: the timeline needs a spin band ({param('spin_deg_s')} or requirements.spin_deg_s)"
            )
        return res, None
    spin, margin, precs = band
    amap = tla.atlas_map(options.atlas, scenario) if options.atlas is not None else None
    return res, timeline(res, scenario, spin, margin, precs, all_curves=options.all_curves, atlas=amap)
