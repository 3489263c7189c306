"""A planned torque program checked on the plant: flown open-loop on the planar model, and its energy.

The final-state errors of the programs (``inverse``, ``min-energy``) are those of the program's torque
u(t) flown open-loop on the planar model with ``solve_ivp`` (DOP853, rtol 1e-10): a check of the program
on the plant, not just of its own trajectory. Energies are ∫u² dt [N² m² s].
"""

from __future__ import annotations

from typing import Callable

import numpy as np

from cubesat_res import defaults
from cubesat_res.analysis.reorient.problem import ReorientProblem
from cubesat_res.models.planar import planar_rhs

DENSE_POINTS = 20001  # grid for max |u| and the energy quadrature (Simpson); u is smooth on it
FLIGHT_RTOL = defaults.CONTROL_RTOL
FLIGHT_ATOL = defaults.CONTROL_ATOL
FEASIBILITY_RTOL = 1e-9  # |u| ≤ u_max (1 + this): rounding, not a physical margin


def program_energy(time_s: np.ndarray, torque_Nm: np.ndarray) -> float:
    """∫u² dt of a torque program sampled at ``time_s`` [s] (Simpson) [N² m² s]."""
    from scipy.integrate import simpson

    return float(simpson(torque_Nm * torque_Nm, x=time_s))


def fly_open_loop(p: ReorientProblem, torque_of_t: Callable[[float], float], duration_s: float):
    """Integrate the planar model under a torque program; return (α(T), α'(T))."""
    from scipy.integrate import solve_ivp

    def rhs(t, y):
        return planar_rhs(t, y, p.k_a_per_s2, p.k_g_per_s2, 0.0, torque_of_t(t), p.transverse_inertia_kg_m2)

    sol = solve_ivp(
        rhs, (0.0, duration_s), [p.alpha0_rad, p.rate0_rad_s], method="DOP853", rtol=FLIGHT_RTOL, atol=FLIGHT_ATOL
    )
    if not sol.success or not np.all(np.isfinite(sol.y[:, -1])):
        from cubesat_res.errors import IntegrationError

        raise IntegrationError(f"open-loop flight of the program failed: {sol.message}", source=p.name)
    return float(sol.y[0, -1]), float(sol.y[1, -1])
