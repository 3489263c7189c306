"""U.S. Standard Atmosphere 1976 density from the packaged table (86–1000 km), interpolated in ln ρ;
provenance in ``cubesat_res/data/ussa76_density.README.md``."""

from __future__ import annotations

import functools
from importlib import resources

import numpy as np
import numpy.typing as npt

from cubesat_res.models.arrays import Floats
from cubesat_res.models.atmosphere.ranges import USSA76_RANGE_M, as_altitude, check_range, log_interp, shape_like

_USSA76_RESOURCE = "data/ussa76_density.csv"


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
    h = as_altitude(altitude_m)
    check_range("ussa76", h, *USSA76_RANGE_M)
    table_h, _, ln_rho = _load_ussa76_table()
    return shape_like(log_interp(h, table_h, ln_rho), h)
