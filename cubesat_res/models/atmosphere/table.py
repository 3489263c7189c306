"""A user density table (altitude, density), interpolated linearly in ln ρ."""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from cubesat_res.models.arrays import Floats
from cubesat_res.models.atmosphere.ranges import as_altitude, check_range, log_interp, shape_like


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
    h = as_altitude(altitude_m)
    check_range("table", h, *table_altitude_range_m(th))
    return shape_like(log_interp(h, th, np.log(tr)), h)
