"""What would pass a failing ``check`` (formula method): clear spin windows, or the crossings to expect.

With ``check``'s distance (0 inside the band [lo, hi], (lo − ω_c)/lo below, (ω_c − hi)/hi above), a band
keeps the margin m from one critical curve of Barinova et al. 2021, eq. (29), whose rates over the mission
altitudes span [c_min, c_max] exactly when hi ≤ c_min/(1 + m) or lo ≥ c_max/(1 − m): each excitable curve
forbids the open spin interval (c_min/(1 + m), c_max/(1 − m)). The clear windows are what is left of
[0, ∞); any band inside one of them passes. Where no part of the requested band is clear (a decaying
mission sweeps the curves through it), the advice lists, per excitable ratio, the altitudes at which its
curve lies inside the requested band — where a spin held in the band meets it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from cubesat_res.analysis.check import _intervals
from cubesat_res.analysis.critical import CriticalResult

_EDGE = 1e-9


@dataclass(frozen=True)
class BandCrossing:
    """An excitable curve inside the requested spin band over ``intervals_m`` [m] (grid resolution)."""

    ratio_label: str
    precession: str
    intervals_m: tuple[tuple[float, float], ...]


@dataclass(frozen=True)
class CheckAdvice:
    """Clear spin windows [rad/s] (the last may end at ``math.inf``), their parts inside the requested band,
    and the band's crossings (listed when no part of it is clear)."""

    windows_rad_s: tuple[tuple[float, float], ...]
    in_band_rad_s: tuple[tuple[float, float], ...]
    crossings: tuple[BandCrossing, ...]


def clear_spin_windows(
    result: CriticalResult, precessions: tuple[str, ...], margin: float
) -> tuple[tuple[float, float], ...]:
    """Spin intervals [rad/s] that keep the relative ``margin`` from every excitable curve at every altitude.

    Parameters
    ----------
    result : CriticalResult
        Curves over the mission's altitude range.
    precessions : tuple of str
        Precession types that count.
    margin : float
        Relative margin, 0 ≤ margin < 1.
    """
    forbidden = []
    for c in result.curves:
        if c.excitable and c.precession in precessions and c.has_solution:
            rate = c.rate_rad_s[np.isfinite(c.rate_rad_s)]
            forbidden.append((float(rate.min()) / (1.0 + margin), float(rate.max()) / (1.0 - margin)))
    forbidden.sort()
    windows, start = [], 0.0
    for a, b in forbidden:
        if a > start:
            windows.append((start, a))
        start = max(start, b)
    windows.append((start, math.inf))
    # edges pulled in by 1e-9 (relative) so that rounding cannot leave an edge exactly on the margin
    return tuple((a * (1.0 + _EDGE), b * (1.0 - _EDGE)) for a, b in windows if b * (1.0 - _EDGE) > a * (1.0 + _EDGE))


def advise(
    result: CriticalResult, spin_rad_s: tuple[float, float], precessions: tuple[str, ...], margin: float
) -> CheckAdvice:
    """Clear windows, the clear parts of the requested band [lo, hi] [rad/s], and its crossings."""
    lo, hi = spin_rad_s
    windows = clear_spin_windows(result, precessions, margin)
    in_band = tuple((max(a, lo), min(b, hi)) for a, b in windows if min(b, hi) > max(a, lo))
    crossings = []
    for c in result.curves:
        if c.excitable and c.precession in precessions and c.has_solution:
            inside = np.isfinite(c.rate_rad_s) & (c.rate_rad_s >= lo) & (c.rate_rad_s <= hi)
            if inside.any():
                crossings.append(BandCrossing(c.ratio.label, c.precession, _intervals(result.altitudes_m, inside)))
    crossings.sort(key=lambda x: (x.intervals_m[0][0], x.precession))
    return CheckAdvice(windows, in_band, tuple(crossings))
