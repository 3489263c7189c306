"""Planned reorientation in the orbit plane: inverse dynamics, time-optimal and minimum-energy programs.

docs/model.md#planar-model (reorientation); Belokonov & Kramlikh 2022, §3.3–3.4, eqs (3.10)–(3.35). The plant is
the planar model of :mod:`cubesat_res.models.planar`,

    α'' = f(α) + u / J_n,     f(α) = −k_a sin α + |k_g| sin α cos α,

with α measured from the velocity direction [rad], α' [rad/s] and the control torque u about the
orbit normal [N m]. The time-optimal law is designed on the double integrator α'' = u / J_n
(T 3.17); the inverse-dynamics and minimum-energy programs use the full f(α).

Everything here is a pure function of arrays (no I/O, no state). Angles are not wrapped: a target
of 0 and one of 2π are different targets (the scenario chooses).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from cubesat_res.models.arrays import FloatArray, Floats
from cubesat_res.models.planar import restoring_acceleration, restoring_slope


# ------------------------------------------------------------------------------------------
# Inverse dynamics (T 3.10–3.16)
# ------------------------------------------------------------------------------------------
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


# ------------------------------------------------------------------------------------------
# Time-optimal, double integrator (T 3.17–3.28)
# ------------------------------------------------------------------------------------------
def switching_function(
    alpha_error_rad: Floats, rate_rad_s: Floats, rate_target_rad_s: Floats, control_accel_rad_s2: Floats
) -> FloatArray:
    """Switching function s of the time-optimal double integrator [rad] (Belokonov & Kramlikh 2022, eq. (3.28)).

    s = α1 + |α2 − α'^T| (α2 + α'^T) / (2 a),  α1 = α − α^T,  α2 = α',  a = u_max / J_n.

    With a zero target rate this is docs/model.md#planar-model's α1 + α2|α2| / (2 u_max/J_n) (the textbook prints
    2 u_max, dropping J_n). For a non-zero target rate α'^T the curve s = 0 is the pair of parabolas
    of the last arc through the target point: u = +u_max for α2 ≤ α'^T, u = −u_max for α2 ≥ α'^T.
    The law is u = −u_max sign(s); s = 0 is the switching curve.

    Parameters
    ----------
    alpha_error_rad : array_like
        α1 = α − α^T [rad].
    rate_rad_s : array_like
        α2 = α' [rad/s].
    rate_target_rad_s : float
        α'^T [rad/s].
    control_accel_rad_s2 : float
        a = u_max / J_n > 0 [rad/s²].
    """
    v = np.asarray(rate_rad_s, dtype=np.float64)
    return np.asarray(alpha_error_rad, dtype=np.float64) + np.abs(v - rate_target_rad_s) * (v + rate_target_rad_s) / (
        2.0 * control_accel_rad_s2
    )


def switching_function_rate_derivative(
    rate_rad_s: Floats, rate_target_rad_s: Floats, control_accel_rad_s2: Floats
) -> FloatArray:
    """∂s/∂α2 = sign(α2 − α'^T) α2 / a [s] of :func:`switching_function` (∂s/∂α1 = 1).

    Parameters
    ----------
    rate_rad_s : array_like
        α2 = α' [rad/s].
    rate_target_rad_s : float
        α'^T [rad/s].
    control_accel_rad_s2 : float
        a = u_max / J_n [rad/s²].
    """
    v = np.asarray(rate_rad_s, dtype=np.float64)
    return np.sign(v - rate_target_rad_s) * v / control_accel_rad_s2


def bang_bang_torque(
    alpha_error_rad: Floats,
    rate_rad_s: Floats,
    rate_target_rad_s: Floats,
    max_torque_Nm: Floats,
    transverse_inertia_kg_m2: Floats,
) -> FloatArray:
    """Time-optimal feedback u = −u_max sign(s) [N m] (Belokonov & Kramlikh 2022, eqs (3.26)–(3.28); docs/model.md#planar-model).

    On the switching curve (s = 0) the torque of the last arc is returned, −u_max sign(α2 − α'^T),
    and 0 at the target point itself.

    Parameters
    ----------
    alpha_error_rad : array_like
        α1 = α − α^T [rad].
    rate_rad_s : array_like
        α' [rad/s].
    rate_target_rad_s : float
        α'^T [rad/s].
    max_torque_Nm : float
        u_max [N m].
    transverse_inertia_kg_m2 : float
        J_n [kg m²].
    """
    a = max_torque_Nm / transverse_inertia_kg_m2
    s = switching_function(alpha_error_rad, rate_rad_s, rate_target_rad_s, a)
    on_curve = -np.sign(np.asarray(rate_rad_s, dtype=np.float64) - rate_target_rad_s)
    return max_torque_Nm * np.where(s != 0.0, -np.sign(s), on_curve)


@dataclass(frozen=True)
class TimeOptimalProgram:
    """The analytic time-optimal bang-bang program of the double integrator (T 3.22–3.25).

    Attributes
    ----------
    first_sign : int
        Sign σ of the first arc, u = σ u_max on [0, t_s), −σ u_max on [t_s, T] [-].
    switch_time_s : float
        t_s [s] (0 when the start is on the switching curve).
    duration_s : float
        Minimum time T* [s].
    switch_alpha_rad, switch_rate_rad_s : float
        State at the switch [rad], [rad/s].
    alpha0_rad, rate0_rad_s : float
        Initial state [rad], [rad/s].
    control_accel_rad_s2 : float
        a = u_max / J_n [rad/s²].
    """

    first_sign: int
    switch_time_s: float
    duration_s: float
    switch_alpha_rad: float
    switch_rate_rad_s: float
    alpha0_rad: float
    rate0_rad_s: float
    control_accel_rad_s2: float


def time_optimal_program(
    alpha0_rad: float,
    rate0_rad_s: float,
    alpha_target_rad: float,
    rate_target_rad_s: float,
    max_torque_Nm: float,
    transverse_inertia_kg_m2: float,
) -> TimeOptimalProgram:
    """Analytic switching time and minimum duration of the double integrator α'' = u/J_n, |u| ≤ u_max.

    Belokonov & Kramlikh 2022, eqs (3.17)–(3.28): the optimal control is bang-bang with at most one
    switch (ψ2 is linear in t, T 3.22–3.23), each arc a parabola in the phase plane (T 3.24–3.25).
    With a = u_max/J_n and a first arc u = σ u_max, the rate at the switch v_s solves
    2 v_s² = v0² + v_T² + 2σa(α^T − α0), v_s = σ sqrt(·); t_s = (v_s − v0)/(σa) and the last arc
    lasts (v_s − v_T)/(σa). σ = −sign(s(α0, α'0)) (:func:`switching_function`); on the curve
    (s = 0) the program is the single last arc.

    Parameters
    ----------
    alpha0_rad, alpha_target_rad : float
        Initial and target α [rad].
    rate0_rad_s, rate_target_rad_s : float
        Initial and target α' [rad/s].
    max_torque_Nm : float
        u_max > 0 [N m].
    transverse_inertia_kg_m2 : float
        J_n [kg m²].
    """
    a = float(max_torque_Nm) / float(transverse_inertia_kg_m2)
    x0, v0 = float(alpha0_rad), float(rate0_rad_s)
    xT, vT = float(alpha_target_rad), float(rate_target_rad_s)
    s0 = float(switching_function(x0 - xT, v0, vT, a))
    if s0 == 0.0:
        sigma = int(-np.sign(v0 - vT)) or 1
        dur = abs(v0 - vT) / a
        return TimeOptimalProgram(sigma, 0.0, dur, x0, v0, x0, v0, a)
    sigma = -1 if s0 > 0.0 else 1
    vs2 = 0.5 * (v0 * v0 + vT * vT) + sigma * a * (xT - x0)
    vs = sigma * np.sqrt(max(vs2, 0.0))
    t1 = max((vs - v0) / (sigma * a), 0.0)
    t2 = max((vs - vT) / (sigma * a), 0.0)
    xs = x0 + (vs * vs - v0 * v0) / (2.0 * sigma * a)
    return TimeOptimalProgram(sigma, float(t1), float(t1 + t2), float(xs), float(vs), x0, v0, a)


def time_optimal_state(time_s: Floats, program: TimeOptimalProgram) -> tuple[FloatArray, FloatArray, FloatArray]:
    """α, α', u/u_max of the analytic time-optimal program (Belokonov & Kramlikh 2022, eq. (3.24)).

    Parameters
    ----------
    time_s : array_like
        Time in [0, T*] [s].
    program : TimeOptimalProgram
        From :func:`time_optimal_program`.

    Returns
    -------
    tuple of numpy.ndarray
        α [rad], α' [rad/s], u / u_max [-] (the torque is this times u_max [N m]).
    """
    t = np.asarray(time_s, dtype=np.float64)
    a, s, ts = program.control_accel_rad_s2, program.first_sign, program.switch_time_s
    first = t < ts
    t2 = t - ts
    alpha = np.where(
        first,
        program.alpha0_rad + program.rate0_rad_s * t + 0.5 * s * a * t * t,
        program.switch_alpha_rad + program.switch_rate_rad_s * t2 - 0.5 * s * a * t2 * t2,
    )
    rate = np.where(first, program.rate0_rad_s + s * a * t, program.switch_rate_rad_s - s * a * t2)
    sign = np.where(first, float(s), float(-s))
    return alpha, rate, sign


def sliding_torque(
    alpha_rad: Floats,
    rate_rad_s: Floats,
    branch_sign: Floats,
    k_a_per_s2: Floats,
    k_g_per_s2: Floats,
    max_torque_Nm: Floats,
    transverse_inertia_kg_m2: Floats,
) -> FloatArray:
    """Equivalent (Filippov) torque that keeps ds/dt = 0 on the switching curve [N m].

    From ds/dt = α2 + (∂s/∂α2)(f(α) + u/J_n) = 0 with ∂s/∂α2 = b α2 / a, b = sign(α2 − α'^T):
    u_eq = −b u_max − J_n f(α). The relay realises it by chattering between ±u_max; it exists
    (the state slides along the curve) while |u_eq| ≤ u_max. Derived here from (T 3.28) and the
    planar model (docs/model.md#planar-model); the textbook does not treat sliding.

    Parameters
    ----------
    alpha_rad : array_like
        α [rad].
    rate_rad_s : array_like
        α' [rad/s] (only its branch matters, given by ``branch_sign``).
    branch_sign : float
        b = sign(α2 − α'^T) on the branch being followed (+1 or −1).
    k_a_per_s2, k_g_per_s2 : float
        k_a, |k_g| [1/s²].
    max_torque_Nm : float
        u_max [N m].
    transverse_inertia_kg_m2 : float
        J_n [kg m²].
    """
    del rate_rad_s  # the equivalent control does not depend on α' beyond its branch
    return -branch_sign * max_torque_Nm - transverse_inertia_kg_m2 * restoring_acceleration(
        alpha_rad, k_a_per_s2, k_g_per_s2
    )


# ------------------------------------------------------------------------------------------
# Minimum energy, Pontryagin (T 3.29–3.35)
# ------------------------------------------------------------------------------------------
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
