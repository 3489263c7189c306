"""Atmospheric mass density models, SI units (altitude in m, density in kg/m^3).

Models (looked up by name in :data:`ATMOSPHERE_MODELS`, valid ranges in :data:`ALTITUDE_RANGE_M`):

``"ussa76"``
    U.S. Standard Atmosphere 1976 (NOAA-S/T 76-1562, NASA-TM-X-74335), 86-1000 km, from a table
    packaged as ``cubesat_res/data/ussa76_density.csv`` and interpolated linearly in ln(rho).
    The table was computed from the standard's defining equations by
    ``tools/ussa76/generate_ussa76.py``; it reproduces the 104 published Table I values it was
    checked against within 0.035 % (their 4-digit rounding), and its log-interpolation error
    is < 0.04 % everywhere (< 0.012 % in 150-600 km). Provenance: ``ussa76_density.README.md``.
``"exponential"``
    Single-scale-height law rho = rho0 exp(-(h - h0)/H).
``"nrlmsis"``
    NRLMSIS 2.1 (Emmert et al. 2022, doi:10.1029/2022JA030896) through the ``pymsis`` package,
    always with explicit space-weather indices (it never downloads anything).
``"table"``
    A user table (altitude, density), interpolated linearly in ln(rho).

All functions are vectorised: an array of altitudes gives an array of densities of the same
shape (float64); a scalar gives a scalar. Out-of-range altitudes raise ``ValueError`` (the
config layer checks ranges first; this is a safety net).

This module holds no mutable state and does no I/O at import. The one exception to "no I/O"
is :func:`_load_ussa76_table`, a cached loader that reads the packaged CSV (via
importlib.resources) on the first call of :func:`ussa76_density` and returns read-only arrays.
Only numpy is imported at module level; pymsis is imported inside :func:`nrlmsis_density`.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable
from importlib import resources
from typing import Any

import numpy as np
import numpy.typing as npt

from cubesat_res.models.arrays import Floats
from cubesat_res.units import rad_to_deg

__all__ = [
    "ALTITUDE_RANGE_M",
    "ATMOSPHERE_MODELS",
    "exponential_density",
    "nrlmsis_density",
    "table_altitude_range_m",
    "table_density",
    "ussa76_density",
    "ussa76_table",
]

_USSA76_RESOURCE = "data/ussa76_density.csv"

#: [m] geometric-altitude range of the U.S. Standard Atmosphere 1976 table (86-1000 km).
_USSA76_RANGE_M = (86.0e3, 1000.0e3)
#: [m] NRLMSIS 2.1 is defined from the surface to the exosphere; we allow 0-1000 km.
_NRLMSIS_RANGE_M = (0.0, 1000.0e3)
#: [m] exponential law: from sea level to the top of low Earth orbit (2000 km, the usual LEO
#: ceiling); above it the aerodynamic torque this tool is about is negligible, and a single
#: scale height fitted in LEO would be meaningless further out.
_EXPONENTIAL_RANGE_M = (0.0, 2000.0e3)
#: [m] outer bound for a user table; the table's own span applies (table_altitude_range_m).
_TABLE_RANGE_M = (0.0, math.inf)


def _as_altitude(altitude_m: npt.ArrayLike) -> np.ndarray:
    return np.asarray(altitude_m, dtype=np.float64)


def _check_range(model: str, altitude_m: np.ndarray, lo_m: float, hi_m: float) -> None:
    """Raise ValueError if any altitude is non-finite or outside [lo_m, hi_m]."""
    if altitude_m.size == 0:
        return
    if not np.all(np.isfinite(altitude_m)):
        raise ValueError(f"atmosphere model {model!r}: altitude must be finite")
    a_min = float(np.min(altitude_m))
    a_max = float(np.max(altitude_m))
    if a_min < lo_m or a_max > hi_m:
        raise ValueError(
            f"atmosphere model {model!r} is valid for altitudes {lo_m / 1e3:g}-{hi_m / 1e3:g} km; "
            f"got {a_min / 1e3:g}-{a_max / 1e3:g} km"
        )


def _shape_like(values: np.ndarray, altitude_m: np.ndarray) -> Floats:
    """Return float64 ``values`` with the shape of ``altitude_m`` (a numpy scalar for 0-d input)."""
    out = np.asarray(values, dtype=np.float64).reshape(altitude_m.shape)
    return out[()] if out.ndim == 0 else out


def _log_interp(altitude_m: np.ndarray, table_altitude_m: np.ndarray, ln_density: np.ndarray) -> np.ndarray:
    """exp of ln(rho) interpolated linearly in altitude (callers check the range first)."""
    return np.exp(np.interp(altitude_m, table_altitude_m, ln_density))


@functools.lru_cache(maxsize=1)
def _load_ussa76_table() -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Read the packaged USSA76 table once; return read-only (altitude [m], density [kg/m^3], ln density).

    The only I/O in this module: reads ``cubesat_res/data/ussa76_density.csv`` through
    ``importlib.resources`` on first use and caches the result (the arrays are made read-only so
    the cache cannot be altered by a caller).
    """
    text = resources.files("cubesat_res").joinpath(_USSA76_RESOURCE).read_text(encoding="utf-8")
    rows = [
        line.split(",")
        for line in text.splitlines()
        if line and not line.startswith("#") and not line.startswith("altitude_km")
    ]
    data = np.array(rows, dtype=np.float64)
    altitude_m = data[:, 0] * 1e3  # the file is in km (a table edge); the model works in m
    density = data[:, 1]
    if np.any(np.diff(altitude_m) <= 0.0) or np.any(density <= 0.0):
        raise RuntimeError("packaged ussa76_density.csv is corrupt (altitudes not increasing)")
    ln_density = np.log(density)
    for arr in (altitude_m, density, ln_density):
        arr.setflags(write=False)
    return altitude_m, density, ln_density


def ussa76_table() -> tuple[np.ndarray, np.ndarray]:
    """The packaged U.S. Standard Atmosphere 1976 table, as read-only arrays.

    Returns
    -------
    altitude_m : ndarray, shape (n,)
        Geometric altitude [m], 86-1000 km, 0.5 km steps below 150 km and 1 km above.
    density_kg_m3 : ndarray, shape (n,)
        Mass density [kg/m^3] at those altitudes.

    Notes
    -----
    Source: NOAA-S/T 76-1562 (1976), computed from its defining equations above 86 km by
    ``tools/ussa76/generate_ussa76.py``; see ``cubesat_res/data/ussa76_density.README.md``.
    Provided for compiled loops that interpolate the table themselves (``np.interp`` of
    ``log(density_kg_m3)``, exactly as :func:`ussa76_density` does).
    """
    altitude_m, density, _ = _load_ussa76_table()
    return altitude_m, density


def ussa76_density(altitude_m: npt.ArrayLike) -> Floats:
    """Mass density of the U.S. Standard Atmosphere 1976, 86-1000 km.

    Parameters
    ----------
    altitude_m : float or array_like
        Geometric altitude above mean sea level [m], 86 000-1 000 000 m.

    Returns
    -------
    float or ndarray
        Mass density [kg/m^3], float64, same shape as ``altitude_m``.

    Raises
    ------
    ValueError
        If an altitude is outside 86-1000 km or not finite.

    Notes
    -----
    Source: "U.S. Standard Atmosphere, 1976", NOAA-S/T 76-1562 (NASA-TM-X-74335), Part 1
    sec. 1.3 and Part 4 Table I. The packaged table (0.5 km steps to 150 km, 1 km above) is
    interpolated linearly in ln(rho):
    ``rho = exp(np.interp(h, h_i, ln rho_i))``. Measured against the published Table I values
    (e.g. 1.916e-11 kg/m^3 at 300 km, 2.803e-12 at 400 km) the table agrees within 0.035 %,
    and the interpolation adds < 0.012 % in 150-600 km (< 0.04 % anywhere).
    The first call reads the packaged CSV (cached, see :func:`_load_ussa76_table`).
    """
    h = _as_altitude(altitude_m)
    _check_range("ussa76", h, *_USSA76_RANGE_M)
    table_h, _, ln_rho = _load_ussa76_table()
    return _shape_like(_log_interp(h, table_h, ln_rho), h)


def exponential_density(
    altitude_m: npt.ArrayLike,
    reference_density_kg_m3: float,
    reference_altitude_m: float,
    scale_height_m: float,
) -> Floats:
    """Exponential atmosphere: rho = rho0 exp(-(h - h0) / H).

    Parameters
    ----------
    altitude_m : float or array_like
        Geometric altitude above mean sea level [m], 0-2000 km.
    reference_density_kg_m3 : float
        Density rho0 at the reference altitude [kg/m^3], > 0.
    reference_altitude_m : float
        Reference altitude h0 [m].
    scale_height_m : float
        Density scale height H [m], > 0.

    Returns
    -------
    float or ndarray
        Mass density [kg/m^3], float64, same shape as ``altitude_m``.

    Raises
    ------
    ValueError
        If an altitude is outside 0-2000 km or not finite, or rho0 or H is not positive.

    Notes
    -----
    Source: the isothermal barometric law, as in the exponential atmosphere model of Vallado,
    "Fundamentals of Astrodynamics and Applications", 4th ed. (2013), ch. 8 (one layer of it).
    Fit rho0, h0, H to the altitude band of the mission.
    """
    if not (reference_density_kg_m3 > 0.0 and math.isfinite(reference_density_kg_m3)):
        raise ValueError("exponential atmosphere: reference density must be positive and finite")
    if not (scale_height_m > 0.0 and math.isfinite(scale_height_m)):
        raise ValueError("exponential atmosphere: scale height must be positive and finite")
    if not math.isfinite(reference_altitude_m):
        raise ValueError("exponential atmosphere: reference altitude must be finite")
    h = _as_altitude(altitude_m)
    _check_range("exponential", h, *_EXPONENTIAL_RANGE_M)
    rho = reference_density_kg_m3 * np.exp(-(h - reference_altitude_m) / scale_height_m)
    return _shape_like(rho, h)


def nrlmsis_density(
    altitude_m: npt.ArrayLike,
    *,
    f107_sfu: float,
    f107a_sfu: float,
    ap: float,
    time_utc: np.datetime64,
    latitude_rad: float,
    longitude_rad: float,
) -> Floats:
    """Mass density of NRLMSIS 2.1 (via pymsis) along a vertical profile.

    Parameters
    ----------
    altitude_m : float or array_like
        Geodetic altitude above the WGS-84 ellipsoid [m], 0-1000 km.
    f107_sfu : float
        Daily F10.7 solar radio flux of the previous day [sfu = 1e-22 W m^-2 Hz^-1].
    f107a_sfu : float
        81-day centred average of F10.7 [sfu].
    ap : float
        Daily geomagnetic Ap index [-] (also used for the six 3-hour slots, which the default
        model switches ignore).
    time_utc : numpy.datetime64
        Epoch (UTC).
    latitude_rad : float
        Geodetic latitude [rad], WGS-84.
    longitude_rad : float
        Geodetic longitude [rad], east positive.

    Returns
    -------
    float or ndarray
        Total mass density [kg/m^3], float64 (pymsis returns float32), same shape as
        ``altitude_m``.

    Raises
    ------
    ValueError
        If an altitude is outside 0-1000 km or not finite, or an index is not finite.

    Notes
    -----
    Source: Emmert et al. (2022), "NRLMSIS 2.1: An Empirical Model of Nitric Oxide Incorporated
    Into MSIS", J. Geophys. Res. Space Physics 127, e2022JA030896; implementation: the
    ``pymsis`` package (``pymsis.calculate``, version=2.1, default switches). The indices are
    always passed explicitly, so pymsis never looks up or downloads space-weather files.
    pymsis is imported inside this function (it is a heavy import).
    """
    for name, value in (("f107_sfu", f107_sfu), ("f107a_sfu", f107a_sfu), ("ap", ap)):
        if not math.isfinite(value):
            raise ValueError(f"atmosphere model 'nrlmsis': {name} must be finite")
    h = _as_altitude(altitude_m)
    _check_range("nrlmsis", h, *_NRLMSIS_RANGE_M)
    if h.size == 0:
        return np.zeros(h.shape)

    import pymsis  # lazy: heavy compiled extension

    output = pymsis.calculate(
        np.array([np.datetime64(time_utc, "ms")]),  # type: ignore[call-overload]  # numpy's stubs lack (datetime64, unit)
        np.array([rad_to_deg(longitude_rad)]),  # pymsis API takes degrees
        np.array([rad_to_deg(latitude_rad)]),
        h.ravel() / 1e3,  # pymsis API takes km
        np.array([f107_sfu], dtype=np.float64),
        np.array([f107a_sfu], dtype=np.float64),
        np.full((1, 7), ap, dtype=np.float64),
        version=2.1,
    )
    rho = np.asarray(output, dtype=np.float64).reshape(-1, output.shape[-1])[:, 0]
    return _shape_like(rho, h)


def table_altitude_range_m(table_altitude_m: npt.ArrayLike) -> tuple[float, float]:
    """Valid altitude range of a user density table.

    Parameters
    ----------
    table_altitude_m : array_like, shape (n,)
        Table altitudes [m], strictly increasing.

    Returns
    -------
    tuple of float
        (lowest, highest) table altitude [m].
    """
    h = np.asarray(table_altitude_m, dtype=np.float64)
    return float(h[0]), float(h[-1])


def table_density(
    altitude_m: npt.ArrayLike,
    table_altitude_m: npt.ArrayLike,
    table_density_kg_m3: npt.ArrayLike,
) -> Floats:
    """Density from a user table, interpolated linearly in ln(rho).

    Parameters
    ----------
    altitude_m : float or array_like
        Geometric altitude [m], within the table's span.
    table_altitude_m : array_like, shape (n,)
        Table altitudes [m], strictly increasing, n >= 2.
    table_density_kg_m3 : array_like, shape (n,)
        Table densities [kg/m^3], all > 0.

    Returns
    -------
    float or ndarray
        Mass density [kg/m^3], float64, same shape as ``altitude_m``.

    Raises
    ------
    ValueError
        If the table is malformed, or an altitude is outside the table or not finite.

    Notes
    -----
    Piecewise-exponential interpolation (linear in ln rho between nodes), exact at the nodes;
    the same scheme as the packaged U.S. Standard Atmosphere 1976 table (:func:`ussa76_density`).
    The config layer reads the user's CSV and passes the arrays here.
    """
    th = np.asarray(table_altitude_m, dtype=np.float64)
    tr = np.asarray(table_density_kg_m3, dtype=np.float64)
    if th.ndim != 1 or th.shape != tr.shape or th.size < 2:
        raise ValueError("atmosphere table: need two 1-D arrays of equal length >= 2")
    if not (np.all(np.isfinite(th)) and np.all(np.isfinite(tr))):
        raise ValueError("atmosphere table: values must be finite")
    if np.any(np.diff(th) <= 0.0):
        raise ValueError("atmosphere table: altitudes must be strictly increasing")
    if np.any(tr <= 0.0):
        raise ValueError("atmosphere table: densities must be positive")
    h = _as_altitude(altitude_m)
    _check_range("table", h, *table_altitude_range_m(th))
    return _shape_like(_log_interp(h, th, np.log(tr)), h)


#: Model name -> density function. Signatures differ: ``ussa76(altitude_m)``,
#: ``exponential(altitude_m, rho0, h0, H)``, ``nrlmsis(altitude_m, *, indices...)``,
#: ``table(altitude_m, table_altitude_m, table_density_kg_m3)``; the config layer binds the
#: parameters (functools.partial) to get a callable of altitude alone.
ATMOSPHERE_MODELS: dict[str, Callable[..., Floats]] = {
    "ussa76": ussa76_density,
    "exponential": exponential_density,
    "nrlmsis": nrlmsis_density,
    "table": table_density,
}

#: Model name -> (lowest, highest) valid altitude [m]. For "table" this is only the outer bound;
#: the table's own span applies, see :func:`table_altitude_range_m`.
ALTITUDE_RANGE_M: dict[str, tuple[float, float]] = {
    "ussa76": _USSA76_RANGE_M,
    "exponential": _EXPONENTIAL_RANGE_M,
    "nrlmsis": _NRLMSIS_RANGE_M,
    "table": _TABLE_RANGE_M,
}


def scaled_density(altitude_m: npt.ArrayLike, *, model: str, density_scale: float = 1.0, **model_kwargs: Any) -> Floats:
    """Density of ``ATMOSPHERE_MODELS[model]`` times a multiplier [kg/m^3].

    The multiplier is the usual way to carry atmosphere uncertainty (solar activity, model error)
    through an ensemble: ρ = density_scale · ρ_model(H).

    Parameters
    ----------
    altitude_m : array_like
        Geometric altitude H [m].
    model : str
        A key of :data:`ATMOSPHERE_MODELS`.
    density_scale : float
        Multiplier on the density [-], > 0.
    **model_kwargs
        The model's own parameters (SI), as bound by the config layer.

    Returns
    -------
    float or numpy.ndarray
        ρ [kg/m^3], shaped like ``altitude_m``.
    """
    if not density_scale > 0.0:
        raise ValueError(f"density_scale must be > 0, got {density_scale!r}")
    rho = ATMOSPHERE_MODELS[model](altitude_m, **model_kwargs)
    return rho if density_scale == 1.0 else density_scale * np.asarray(rho, dtype=np.float64)
