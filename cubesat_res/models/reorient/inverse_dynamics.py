"""The inverse-dynamics program of a planar reorientation (Belokonov & Kramlikh 2022, eqs (3.10)–(3.16)).

The cubic α̃(t) through the four boundary conditions, the torque u = J_n(α̃'' − f(α̃)) that makes the
planar model (:mod:`cubesat_res.models.planar`) follow it, and the costates along it that start the
minimum-energy solve (:mod:`cubesat_res.models.reorient.min_energy`). Pure functions of arrays, SI units,
angles not wrapped.
"""

from __future__ import annotations

import numpy as np

from cubesat_res.models.arrays import FloatArray, Floats
from cubesat_res.models.planar import restoring_acceleration, restoring_slope


def cubic_coefficients(
    alpha0_rad: float, rate0_rad_s: float, alpha_target_rad: float, rate_target_rad_s: float, duration_s: float
) -> FloatArray:
    """Coefficients (c1, c2, c3, c4) of α̃(t) = c1 + c2 t + c3 t² + c4 t³ (Belokonov & Kramlikh 2022, eqs (3.13)–(3.15)).

    The cubic meets the four boundary conditions (T 3.12) α̃(0) = α⁰, α̃'(0) = α'⁰, α̃(T) = α^T,
    α̃'(T) = α'^T with t0 = 0. The linear system (T 3.15) is solved in closed form, which is exact
    and better conditioned than a 4×4 solve with entries up to T³.

    Parameters
    ----------
    alpha0_rad, alpha_target_rad : float
        Initial and final angle of attack α [rad] (orbit plane, from the velocity).
    rate0_rad_s, rate_target_rad_s : float
        Initial and final rate α' [rad/s].
    duration_s : float
        Manoeuvre time T > 0 [s].

    Returns
    -------
    numpy.ndarray, shape (4,)
        c1 [rad], c2 [rad/s], c3 [rad/s²], c4 [rad/s³].
    """
    T = float(duration_s)
    if not T > 0.0:
        raise ValueError(f"duration_s must be > 0, got {duration_s!r}")
    d = float(alpha_target_rad) - float(alpha0_rad)
    v0 = float(rate0_rad_s)
    vT = float(rate_target_rad_s)
    c3 = (3.0 * d - (2.0 * v0 + vT) * T) / T**2
    c4 = (-2.0 * d + (v0 + vT) * T) / T**3
    return np.array([float(alpha0_rad), v0, c3, c4])


def cubic_state(time_s: Floats, coefficients: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
    """α̃, α̃', α̃'', α̃''' of the cubic (Belokonov & Kramlikh 2022, eqs (3.13)–(3.14)).

    Parameters
    ----------
    time_s : array_like
        Time from the start of the manoeuvre [s].
    coefficients : array_like, shape (4,)
        From :func:`cubic_coefficients`.

    Returns
    -------
    tuple of numpy.ndarray
        α̃ [rad], α̃' [rad/s], α̃'' [rad/s²], α̃''' [rad/s³].
    """
    t = np.asarray(time_s, dtype=np.float64)
    c1, c2, c3, c4 = (float(c) for c in coefficients)
    alpha = c1 + t * (c2 + t * (c3 + t * c4))
    rate = c2 + t * (2.0 * c3 + 3.0 * c4 * t)
    acc = 2.0 * c3 + 6.0 * c4 * t
    jerk = np.full_like(t, 6.0 * c4)
    return alpha, rate, acc, jerk


def inverse_dynamics_torque(
    time_s: Floats, coefficients: FloatArray, k_a_per_s2: Floats, k_g_per_s2: Floats, transverse_inertia_kg_m2: Floats
) -> FloatArray:
    """u(t) = J_n (α̃'' − f(α̃)) [N m] (Belokonov & Kramlikh 2022, eq. (3.16), signs of docs/model.md#planar-model).

    Parameters
    ----------
    time_s : array_like
        Time [s].
    coefficients : array_like, shape (4,)
        Cubic coefficients from :func:`cubic_coefficients`.
    k_a_per_s2, k_g_per_s2 : float
        Aerodynamic and gravity-gradient coefficients k_a, |k_g| [1/s²].
    transverse_inertia_kg_m2 : float
        J_n [kg m²].

    Returns
    -------
    numpy.ndarray
        Control torque about the orbit normal [N m].
    """
    alpha, _, acc, _ = cubic_state(time_s, coefficients)
    return transverse_inertia_kg_m2 * (acc - restoring_acceleration(alpha, k_a_per_s2, k_g_per_s2))


def inverse_dynamics_costates(
    time_s: Floats, coefficients: FloatArray, k_a_per_s2: Floats, k_g_per_s2: Floats
) -> tuple[FloatArray, FloatArray]:
    """w = u/J_n and μ = −w' along the cubic, the inverse-dynamics guess for the costates (T 3.16, 3.33).

    w = α̃'' − f(α̃) [rad/s²]; μ = −(α̃''' − f'(α̃) α̃') [rad/s³], so that ψ2 = J_n² w and ψ1 = J_n² μ
    would satisfy ψ2' = −ψ1 (T 3.34) exactly; only ψ1' = −ψ2 f' is not met by the cubic.

    Parameters
    ----------
    time_s : array_like
        Time [s].
    coefficients : array_like, shape (4,)
        Cubic coefficients.
    k_a_per_s2, k_g_per_s2 : float
        k_a, |k_g| [1/s²].
    """
    alpha, rate, acc, jerk = cubic_state(time_s, coefficients)
    w = acc - restoring_acceleration(alpha, k_a_per_s2, k_g_per_s2)
    mu = -(jerk - restoring_slope(alpha, k_a_per_s2, k_g_per_s2) * rate)
    return w, mu
