"""NRLMSIS 2.1 density through pymsis, with explicit space-weather indices (imported on first use)."""

from __future__ import annotations

import math

import numpy as np
import numpy.typing as npt

from cubesat_res.models.arrays import Floats
from cubesat_res.models.atmosphere.ranges import NRLMSIS_RANGE_M, as_altitude, check_range, shape_like
from cubesat_res.units import rad_to_deg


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
    h = as_altitude(altitude_m)
    check_range("nrlmsis", h, *NRLMSIS_RANGE_M)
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
    return shape_like(rho, h)
