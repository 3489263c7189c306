"""The ``inverse`` method: the inverse-dynamics program of duration T (Belokonov & Kramlikh 2022, eqs (3.13)–(3.16)).

The cubic through the boundary conditions and u = J_n(α̃'' − f(α̃)); max |u| is checked against u_max and,
if it is exceeded, the shortest feasible duration is found by a scan and bisection on T.
"""

from __future__ import annotations

import numpy as np

from cubesat_res.analysis.reorient.problem import MethodResult, ReorientProblem, Trajectory, required_duration
from cubesat_res.analysis.reorient.program_check import DENSE_POINTS, FEASIBILITY_RTOL, fly_open_loop, program_energy
from cubesat_res.errors import InfeasibleError
from cubesat_res.models.reorient.inverse_dynamics import cubic_coefficients, cubic_state, inverse_dynamics_torque
from cubesat_res.models.reorient.time_optimal import time_optimal_program


def _cubic_torque(p: ReorientProblem, coeffs, t):
    return inverse_dynamics_torque(t, coeffs, p.k_a_per_s2, p.k_g_per_s2, p.transverse_inertia_kg_m2)


def inverse_max_torque_Nm(p: ReorientProblem, duration_s: float) -> float:
    """max |u| of the inverse-dynamics program of duration T [N m] (T 3.16), on a dense grid."""
    coeffs = cubic_coefficients(p.alpha0_rad, p.rate0_rad_s, p.alpha_target_rad, p.rate_target_rad_s, duration_s)
    t = np.linspace(0.0, duration_s, DENSE_POINTS)
    return float(np.max(np.abs(_cubic_torque(p, coeffs, t))))


def shortest_feasible_inverse_duration(
    p: ReorientProblem, lower_s: float | None = None, upper_s: float | None = None
) -> float:
    """Shortest T for which the inverse-dynamics program keeps |u| ≤ u_max [s].

    Scans T upwards on a geometric grid (ratio 1.02) from ``lower_s`` (default: half the double-integrator
    minimum time, a lower bound up to the disturbances) to ``upper_s`` (default 200 × that time), then
    bisects between the last infeasible and the first feasible grid point to 1e-6 relative. max |u| need
    not be monotonic in T: the result is the shortest found on that grid.

    Raises
    ------
    InfeasibleError
        When no T in the range is feasible.
    """
    t_star = time_optimal_program(
        p.alpha0_rad,
        p.rate0_rad_s,
        p.alpha_target_rad,
        p.rate_target_rad_s,
        p.max_torque_Nm,
        p.transverse_inertia_kg_m2,
    ).duration_s
    base = max(t_star, 1.0)
    lo = 0.5 * base if lower_s is None else lower_s
    hi = 200.0 * base if upper_s is None else upper_s
    limit = p.max_torque_Nm * (1.0 + FEASIBILITY_RTOL)

    def ok(T):
        return inverse_max_torque_Nm(p, T) <= limit

    if ok(lo):
        return float(lo)
    prev = lo
    T = lo
    while True:
        T = min(T * 1.02, hi)
        if ok(T):
            break
        if T >= hi:
            raise InfeasibleError(
                f"inverse dynamics: no duration in [{lo:.6g}, {hi:.6g}] s keeps |u| <= {p.max_torque_Nm:g} N m",
                source=p.name,
            )
        prev = T
    a, b = prev, T
    while b - a > 1e-6 * b:
        m = 0.5 * (a + b)
        a, b = (a, m) if ok(m) else (m, b)
    return float(b)


def run_inverse(
    p: ReorientProblem, duration_s: float | None = None, key: str = "inverse", search: bool = True
) -> MethodResult:
    """Inverse-dynamics program (Belokonov & Kramlikh 2022, eqs (3.13)–(3.16)) of duration T.

    ``duration_s`` defaults to ``p.duration_s``. When max |u| > u_max and ``search`` is set, the
    shortest feasible duration is in ``details['shortest_feasible_duration_s']`` (None if none found).
    """
    T = required_duration(p, key) if duration_s is None else float(duration_s)
    coeffs = cubic_coefficients(p.alpha0_rad, p.rate0_rad_s, p.alpha_target_rad, p.rate_target_rad_s, T)
    t = np.linspace(0.0, T, DENSE_POINTS)
    alpha, rate, _, _ = cubic_state(t, coeffs)
    u = _cubic_torque(p, coeffs, t)
    umax = float(np.max(np.abs(u)))
    feasible = umax <= p.max_torque_Nm * (1.0 + FEASIBILITY_RTOL)
    aT, vT = fly_open_loop(p, lambda tt: float(_cubic_torque(p, coeffs, tt)), T)
    details: dict[str, object] = {"cubic_coefficients": [float(c) for c in coeffs]}
    if not feasible and search:
        try:
            details["shortest_feasible_duration_s"] = shortest_feasible_inverse_duration(p)
        except InfeasibleError:
            details["shortest_feasible_duration_s"] = None
    step = max(1, (DENSE_POINTS - 1) // 2000)
    traj = Trajectory(t[::step], alpha[::step], rate[::step], u[::step])
    return MethodResult(
        key,
        T,
        program_energy(t, u),
        umax,
        aT - p.alpha_target_rad,
        vT - p.rate_target_rad_s,
        bool(feasible),
        traj,
        None,
        details,
    )
