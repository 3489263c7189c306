"""What every density model shares: the valid altitude ranges, the range check, the output shape and
the interpolation in ln ρ (SI units: altitude in m, density in kg/m^3)."""

from __future__ import annotations

import math

import numpy as np
import numpy.typing as npt

from cubesat_res.models.arrays import Floats

#: [m] geometric-altitude range of the U.S. Standard Atmosphere 1976 table (86-1000 km).
USSA76_RANGE_M = (86.0e3, 1000.0e3)
#: [m] NRLMSIS 2.1 is defined from the surface to the exosphere; we allow 0-1000 km.
NRLMSIS_RANGE_M = (0.0, 1000.0e3)
#: [m] exponential law: from sea level to the top of low Earth orbit (2000 km, the usual LEO
#: ceiling); above it the aerodynamic torque this tool is about is negligible, and a single
#: scale height fitted in LEO would be meaningless further out.
EXPONENTIAL_RANGE_M = (0.0, 2000.0e3)
#: [m] outer bound for a user table; the table's own span applies (table_altitude_range_m).
TABLE_RANGE_M = (0.0, math.inf)


def as_altitude(altitude_m: npt.ArrayLike) -> np.ndarray:
    return np.asarray(altitude_m, dtype=np.float64)


def check_range(model: str, altitude_m: np.ndarray, lo_m: float, hi_m: float) -> None:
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


def shape_like(values: np.ndarray, altitude_m: np.ndarray) -> Floats:
    """Return float64 ``values`` with the shape of ``altitude_m`` (a numpy scalar for 0-d input)."""
    out = np.asarray(values, dtype=np.float64).reshape(altitude_m.shape)
    return out[()] if out.ndim == 0 else out


def log_interp(altitude_m: np.ndarray, table_altitude_m: np.ndarray, ln_density: np.ndarray) -> np.ndarray:
    """exp of ln(rho) interpolated linearly in altitude (callers check the range first)."""
    return np.exp(np.interp(altitude_m, table_altitude_m, ln_density))
