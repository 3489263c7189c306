"""Environment quantities of a scenario at its altitude: density, dynamic pressure, planar coefficients."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from cubesat_res.models import planar, resonance


@dataclass(frozen=True)
class PlanarCoefficients:
    """Coefficients of the planar model α'' = −k_a sin α + |k_g| sin α cos α + u/J_n (docs/model.md#planar-model).

    Attributes
    ----------
    k_a_per_s2 : float
        Aerodynamic coefficient [1/s^2] (0 when aerodynamics is off).
    k_g_per_s2 : float
        |k_g| [1/s^2] (0 when gravity gradient is off).
    altitude_m : float
        Altitude [m].
    orbital_rate_rad_s : float
        ω0 [rad/s].
    orbital_period_s : float
        2π / ω0 [s].
    transverse_inertia_kg_m2, axial_inertia_kg_m2 : float
        J_n, J_x [kg m^2].
    density_kg_m3 : float
        Density used for k_a [kg/m^3].
    overridden : tuple of str
        Coefficients taken from ``environment.planar_override``.
    """

    k_a_per_s2: float
    k_g_per_s2: float
    altitude_m: float
    orbital_rate_rad_s: float
    orbital_period_s: float
    transverse_inertia_kg_m2: float
    axial_inertia_kg_m2: float
    density_kg_m3: float
    overridden: tuple[str, ...] = ()


def planar_coefficients(scenario) -> PlanarCoefficients:
    """k_a and |k_g| of a scenario at ``orbit.altitude_km``, honouring the environment switches and override.

    Parameters
    ----------
    scenario : cubesat_res.config.Scenario
        Needs ``orbit``.
    """
    scenario.require("orbit")
    sat = scenario.satellite.derived()
    env = scenario.environment
    h = scenario.orbit.altitude_m
    rho = float(env.atmosphere.density_function()(np.array([h]))[0])
    w0 = float(resonance.orbital_rate_rad_s(h))
    jn = sat.transverse_inertia_kg_m2
    jx = float(sat.inertia_kg_m2[0, 0])
    k_a = 0.0
    if env.aerodynamics:
        q = float(resonance.dynamic_pressure_pa(h, rho))
        k_a = float(
            planar.aerodynamic_coefficient_per_s2(
                q,
                sat.drag_coefficient,
                sat.reference_area_m2,
                float(sat.com_offset_m[0]),
                resonance.m_nk(sat.side_area_ratio),
                jn,
            )
        )
    k_g = float(planar.gravity_coefficient_per_s2(w0, jn, jx)) if env.gravity_gradient else 0.0
    overridden = []
    ov = env.planar_override
    if ov is not None:
        if ov.k_a_per_s2 is not None:
            k_a = ov.k_a_per_s2
            overridden.append("k_a_per_s2")
        if ov.k_g_per_s2 is not None:
            k_g = ov.k_g_per_s2
            overridden.append("k_g_per_s2")
    return PlanarCoefficients(k_a, k_g, h, w0, 2.0 * np.pi / w0, jn, jx, rho, tuple(overridden))
