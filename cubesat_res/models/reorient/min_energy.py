"""The minimum-energy program of a planar reorientation: Pontryagin's canonical system (Belokonov & Kramlikh
2022, eqs (3.29)–(3.35)).

The canonical system in time and in dimensionless time τ = t/T (as solved by ``solve_bvp``) and the
residuals of its boundary conditions; the plant is the planar model of :mod:`cubesat_res.models.planar`.
Pure functions of arrays, SI units, angles not wrapped.
"""

from __future__ import annotations

import numpy as np

from cubesat_res.models.arrays import FloatArray
from cubesat_res.models.planar import restoring_acceleration, restoring_slope


def min_energy_rhs(
    time_s: float, y: FloatArray, k_a_per_s2: float, k_g_per_s2: float, transverse_inertia_kg_m2: float
) -> FloatArray:
    """Canonical system of the minimum-energy problem (Belokonov & Kramlikh 2022, eqs (3.31)–(3.35)).

    With H = ψ1 α2 + ψ2 (f(α1) + u/J_n) − u²/2, the maximum over u is at u = ψ2 / J_n (T 3.33), and

        α1' = α2,  α2' = f(α1) + ψ2/J_n²,  ψ1' = −ψ2 f'(α1),  ψ2' = −ψ1.

    (T 3.34–3.35) print the gravity term of ψ1' as 2 k_r sin 2α; the derivative of f is
    −k_a cos α + |k_g| cos 2α (:func:`cubesat_res.models.planar.restoring_slope`).

    Parameters
    ----------
    time_s : float or array_like
        Time [s] (the system is autonomous).
    y : array_like, shape (4, ...)
        α [rad], α' [rad/s], ψ1 [N m kg m²/s], ψ2 [N m kg m²] (so that u = ψ2/J_n [N m]).
    k_a_per_s2, k_g_per_s2 : float
        k_a, |k_g| [1/s²].
    transverse_inertia_kg_m2 : float
        J_n [kg m²].
    """
    del time_s
    alpha, rate, psi1, psi2 = y[0], y[1], y[2], y[3]
    jn = transverse_inertia_kg_m2
    return np.array(
        [
            rate,
            restoring_acceleration(alpha, k_a_per_s2, k_g_per_s2) + psi2 / jn**2,
            -psi2 * restoring_slope(alpha, k_a_per_s2, k_g_per_s2),
            -psi1,
        ]
    )


def min_energy_rhs_scaled(
    tau: float, z: FloatArray, duration_s: float, k_a_per_s2: float, k_g_per_s2: float
) -> FloatArray:
    """The canonical system (T 3.35) in dimensionless time τ = t/T, as solved numerically.

    Variables z = (α, T α', T² w, T³ μ) with w = u/J_n = ψ2/J_n² [rad/s²] and μ = ψ1/J_n² [rad/s³];
    then dz0/dτ = z1, dz1/dτ = T² f(z0) + z2, dz2/dτ = −z3, dz3/dτ = −T² f'(z0) z2. All entries are
    of order 1–100 for the textbook's examples, which keeps solve_bvp's relative tolerance meaningful.
    Same equations as :func:`min_energy_rhs`.

    Parameters
    ----------
    tau : array_like
        Dimensionless time in [0, 1] [-].
    z : array_like, shape (4, ...)
        Scaled state (rad, rad, rad, rad).
    duration_s : float
        T [s].
    k_a_per_s2, k_g_per_s2 : float
        k_a, |k_g| [1/s²].
    """
    del tau
    t2 = float(duration_s) ** 2
    return np.array(
        [
            z[1],
            t2 * restoring_acceleration(z[0], k_a_per_s2, k_g_per_s2) + z[2],
            -z[3],
            -t2 * restoring_slope(z[0], k_a_per_s2, k_g_per_s2) * z[2],
        ]
    )


def min_energy_bc(
    z_start: FloatArray,
    z_end: FloatArray,
    alpha0_rad: float,
    rate0_rad_s: float,
    alpha_target_rad: float,
    rate_target_rad_s: float,
    duration_s: float,
) -> FloatArray:
    """Residuals of the boundary conditions (Belokonov & Kramlikh 2022, eq. (3.30)) for the scaled state.

    Parameters
    ----------
    z_start, z_end : array_like, shape (4,)
        Scaled state (see :func:`min_energy_rhs_scaled`) at τ = 0 and τ = 1.
    alpha0_rad, alpha_target_rad : float
        α at t = 0 and t = T [rad].
    rate0_rad_s, rate_target_rad_s : float
        α' at t = 0 and t = T [rad/s].
    duration_s : float
        T [s].

    Returns
    -------
    numpy.ndarray, shape (4,)
        Residuals [rad] (rates multiplied by T).
    """
    T = float(duration_s)
    return np.array(
        [
            z_start[0] - alpha0_rad,
            z_start[1] - T * rate0_rad_s,
            z_end[0] - alpha_target_rad,
            z_end[1] - T * rate_target_rad_s,
        ]
    )
