"""Single-scale-height density law ρ = ρ0 exp(−(h − h0)/H)."""

from __future__ import annotations

import math

import numpy as np
import numpy.typing as npt

from cubesat_res.models.arrays import Floats
from cubesat_res.models.atmosphere.ranges import EXPONENTIAL_RANGE_M, as_altitude, check_range, shape_like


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
    h = as_altitude(altitude_m)
    check_range("exponential", h, *EXPONENTIAL_RANGE_M)
    rho = reference_density_kg_m3 * np.exp(-(h - reference_altitude_m) / scale_height_m)
    return shape_like(rho, h)
