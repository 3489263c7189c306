"""An atlas's resonant bands along a decay: the crossing timeline's second source beside eq. (29).

An ``atlas`` maps the full spatial model's resonant spin bands over altitude at its own atmosphere. Along a decay
the density at an altitude changes with the solar cycle, so a band is carried over by the aerodynamic frequency
ω_a = sqrt(−m0 m_nk) that sets the critical rates (Barinova et al. 2021, eqs. (27), (29)), not by the altitude:
at a time t of a decay with ω_a(t), a band seen at two neighbouring rows moves linearly in ω_a between them (so it
sweeps the spins between its two positions, as the atlas's clear windows assume), a band seen at one row stands
for the ω_a up to half-way to its neighbours, and outside the first and last rows' half-spacing the atlas says
nothing. With the atlas's own density profile the bands simply follow the altitude. The
orbital rate's small share in the bands (gravity gradient) is not carried over.

Bands are grouped by the ratio they lock to and its precession type ("" = unlocked), and at each row a group
stands for the hull of its bands there, widened by half the spin grid's spacing on each side (a cell stands for
the spins up to half-way to its neighbours), so a band is never narrower than the cells that found it.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from cubesat_res.errors import ScenarioError
from cubesat_res.models import resonance

#: Group label of the bands that lock to no ratio.
UNLOCKED = "unlocked"


@dataclass(frozen=True)
class AtlasGroup:
    """One ratio's bands over the atlas rows: ``lo_rad_s``/``hi_rad_s`` [rad/s] per row (NaN where the row has
    none), widened by half a spin step."""

    ratio: str
    precession: str
    lo_rad_s: np.ndarray
    hi_rad_s: np.ndarray


@dataclass(frozen=True)
class AtlasMap:
    """An atlas ready for a timeline: ``source`` (the file, for messages), the rows' altitudes [m] and aerodynamic
    frequencies [rad/s] (both in the atlas's order of increasing ω_a), and the groups."""

    source: str
    altitudes_m: np.ndarray
    omega_a_rad_s: np.ndarray
    groups: tuple[AtlasGroup, ...]


def _satellite_mapping(scenario) -> dict:
    data = scenario.satellite.model_dump(mode="json", by_alias=True)
    data.pop("name", None)
    return data


def atlas_map(atlas, design) -> AtlasMap:
    """The bands of a finished atlas (:class:`cubesat_res.atlas_file.AtlasFile`) of ``design``.

    Parameters
    ----------
    atlas : cubesat_res.atlas_file.AtlasFile
    design : cubesat_res.config.Scenario
        The scenario of the timeline; its satellite must be the atlas's.

    Raises
    ------
    ScenarioError
        The atlas was made for another satellite (the first differing field named), or its design has no
        aerodynamic frequency (Δx ≤ 0).
    """
    mine, theirs = _satellite_mapping(design), _satellite_mapping(atlas.scenario)
    if mine != theirs:
        diff = sorted(k for k in set(mine) | set(theirs) if mine.get(k) != theirs.get(k))
        raise ScenarioError(
            f"{atlas.path}: made for another satellite (satellite.{diff[0]}: {theirs.get(diff[0])!r} there, "
            f"{mine.get(diff[0])!r} here); run `cubesat-res atlas` on this design",
            source=str(atlas.path),
        )
    sat = atlas.scenario.satellite.derived()
    h = np.asarray(atlas.altitudes_m, dtype=float)
    rho = np.asarray(atlas.scenario.environment.atmosphere.density_function()(h), dtype=float)  # scale applied
    wa = resonance.omega_a_rad_s(h, rho, sat)
    if not np.all(np.isfinite(wa)):
        raise ScenarioError(
            f"{atlas.path}: the design has no aerodynamic frequency (Δx ≤ 0): no band can be carried over",
            source=str(atlas.path),
        )
    order = np.argsort(wa)
    h, wa = h[order], wa[order]
    row_of = {round(float(a), 3): i for i, a in enumerate(h)}
    half = 0.5 * atlas.spin_step_rad_s
    keys = sorted({(b.ratio, b.precession) for b in atlas.bands})
    groups = []
    for ratio, prec in keys:
        lo = np.full(h.size, np.nan)
        hi = np.full(h.size, np.nan)
        for b in atlas.bands:
            if (b.ratio, b.precession) != (ratio, prec):
                continue
            i = row_of[round(b.altitude_m, 3)]
            lo[i] = np.fmin(lo[i], max(b.spin_lo_rad_s - half, 0.0))
            hi[i] = np.fmax(hi[i], b.spin_hi_rad_s + half)
        groups.append(AtlasGroup(ratio or UNLOCKED, prec, lo, hi))
    return AtlasMap(str(atlas.path), h, wa, tuple(groups))


def group_along(atlas: AtlasMap, group: AtlasGroup, omega_a_rad_s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(lo, hi) [rad/s] of ``group`` at each aerodynamic frequency ω_a [rad/s] of a decay (NaN where none).

    Between two rows that both have the group's band, the band moves linearly in ω_a from one to the other (it
    sweeps the spins between them, as the atlas's clear windows assume); where only one of two neighbours has it,
    it stands up to half-way; beyond the first and last rows, for half a row spacing.
    """
    wa = np.asarray(omega_a_rad_s, dtype=float)
    rows = atlas.omega_a_rad_s
    n = rows.size
    k = np.clip(np.searchsorted(rows, wa, side="right") - 1, 0, n - 2)  # the bracketing rows k, k + 1
    f = (wa - rows[k]) / (rows[k + 1] - rows[k])
    lo0, lo1 = group.lo_rad_s[k], group.lo_rad_s[k + 1]
    hi0, hi1 = group.hi_rad_s[k], group.hi_rad_s[k + 1]
    both = np.isfinite(lo0) & np.isfinite(lo1)
    lo = np.where(both, lo0 + f * (lo1 - lo0), np.where(f <= 0.5, lo0, lo1))
    hi = np.where(both, hi0 + f * (hi1 - hi0), np.where(f <= 0.5, hi0, hi1))
    inside = np.isfinite(wa) & (f >= -0.5) & (f <= 1.5)  # beyond the ends: half a spacing
    beyond = (f < 0.0) | (f > 1.0)
    lo = np.where(beyond, np.where(f < 0.0, lo0, lo1), lo)
    hi = np.where(beyond, np.where(f < 0.0, hi0, hi1), hi)
    return np.where(inside, lo, np.nan), np.where(inside, hi, np.nan)


def nearest_rate(band_lo_rad_s: np.ndarray, band_hi_rad_s: np.ndarray, lo: float, hi: float) -> np.ndarray:
    """The rate of each interval [band_lo, band_hi] nearest the spin band [lo, hi] [rad/s] (the band's middle,
    clipped to the interval, where they overlap; NaN without a band)."""
    blo = np.asarray(band_lo_rad_s, dtype=float)
    bhi = np.asarray(band_hi_rad_s, dtype=float)
    with np.errstate(invalid="ignore"):
        return np.where(bhi < lo, bhi, np.where(blo > hi, blo, np.clip(0.5 * (lo + hi), blo, bhi)))
