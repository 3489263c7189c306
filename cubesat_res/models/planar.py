"""The planar model: motion in the orbit plane (φ = ψ = 0, symmetric body), docs/model.md#planar-model.

α is measured from the velocity direction; the physically consistent form of
Belokonov & Kramlikh 2022, eqs (1.15), (2.6), (3.10) (docs/model.md#planar-model fixes the signs):

    α'' = −k_a sin α + |k_g| sin α cos α − k_d α' + u / J_n

All functions are pure; angles [rad], rates [rad/s], torques [N m].
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from cubesat_res.models.arrays import ArrayLike, FloatArray, Floats


def aerodynamic_coefficient_per_s2(
    dynamic_pressure_pa: ArrayLike,
    drag_coefficient: float,
    reference_area_m2: float,
    com_offset_x_m: float,
    m_nk_value: float,
    transverse_inertia_kg_m2: float,
) -> FloatArray:
    """k_a = c0 m_nk q S Δx / J_n [1/s^2] (Belokonov & Kramlikh 2022, eq. (1.14); docs/model.md#planar-model).

    Parameters
    ----------
    dynamic_pressure_pa : array_like
        q = ρ V²/2 [Pa].
    drag_coefficient : float
        c0 [-].
    reference_area_m2 : float
        S, front-face area [m^2].
    com_offset_x_m : float
        Δx, centre of mass ahead of the centre of pressure along body x [m].
    m_nk_value : float
        Sine-fit coefficient of the restoring moment [-] (Barinova et al. 2021, eq. (17)).
    transverse_inertia_kg_m2 : float
        J_n [kg m^2].
    """
    return (
        drag_coefficient
        * m_nk_value
        * np.asarray(dynamic_pressure_pa, dtype=np.float64)
        * reference_area_m2
        * com_offset_x_m
        / transverse_inertia_kg_m2
    )


def gravity_coefficient_per_s2(
    orbital_rate_rad_s: ArrayLike, transverse_inertia_kg_m2: float, axial_inertia_kg_m2: float
) -> FloatArray:
    """|k_g| = 3 ω0² (J_n − J_x) / J_n [1/s^2] (Belokonov & Kramlikh 2022, eq. (1.15); docs/model.md#planar-model).

    Parameters
    ----------
    orbital_rate_rad_s : array_like
        ω0 [rad/s].
    transverse_inertia_kg_m2 : float
        J_n [kg m^2].
    axial_inertia_kg_m2 : float
        J_x [kg m^2].
    """
    w0 = np.asarray(orbital_rate_rad_s, dtype=np.float64)
    return 3.0 * w0 * w0 * (transverse_inertia_kg_m2 - axial_inertia_kg_m2) / transverse_inertia_kg_m2


def restoring_acceleration(alpha_rad: ArrayLike, k_a_per_s2: Floats, k_g_per_s2: Floats) -> FloatArray:
    """f(α) = −k_a sin α + |k_g| sin α cos α [rad/s^2] (docs/model.md#planar-model).

    Parameters
    ----------
    alpha_rad : array_like
        Angle of attack in the orbit plane, from the velocity direction [rad].
    k_a_per_s2 : float
        Aerodynamic coefficient [1/s^2] (≥ 0).
    k_g_per_s2 : float
        Gravity-gradient coefficient |k_g| [1/s^2].
    """
    a = np.asarray(alpha_rad, dtype=np.float64)
    s = np.sin(a)
    return -k_a_per_s2 * s + k_g_per_s2 * s * np.cos(a)


def restoring_slope(alpha_rad: ArrayLike, k_a_per_s2: Floats, k_g_per_s2: Floats) -> FloatArray:
    """df/dα = −k_a cos α + |k_g| cos 2α [1/s^2] (Belokonov & Kramlikh 2022, eq. (2.7)).

    The linearised stiffness about an equilibrium is Δk = −df/dα; stable where Δk > 0.
    """
    a = np.asarray(alpha_rad, dtype=np.float64)
    return -k_a_per_s2 * np.cos(a) + k_g_per_s2 * np.cos(2.0 * a)


def planar_rhs(
    t: float,
    y: FloatArray,
    k_a_per_s2: float,
    k_g_per_s2: float,
    damping_per_s: float = 0.0,
    torque_Nm: float = 0.0,
    transverse_inertia_kg_m2: float = 1.0,
) -> FloatArray:
    """Right-hand side of the planar model, y = (α, α') (docs/model.md#planar-model; Belokonov & Kramlikh 2022, eq. (2.8)).

    α'' = −k_a sin α + |k_g| sin α cos α − k_d α' + u / J_n

    Parameters
    ----------
    t : float
        Time [s] (unused; the model is autonomous).
    y : array_like, shape (2, ...)
        α [rad], α' [rad/s].
    k_a_per_s2, k_g_per_s2 : float
        Aerodynamic and gravity-gradient coefficients [1/s^2].
    damping_per_s : float
        Passive damping coefficient k_d [1/s].
    torque_Nm : float or array_like
        Control torque u about the orbit normal [N m].
    transverse_inertia_kg_m2 : float
        J_n [kg m^2] (only scales u).

    Returns
    -------
    numpy.ndarray
        (α', α'').
    """
    alpha, rate = y[0], y[1]
    acc = (
        restoring_acceleration(alpha, k_a_per_s2, k_g_per_s2)
        - damping_per_s * rate
        + torque_Nm / transverse_inertia_kg_m2
    )
    return np.array([rate, acc])


@dataclass(frozen=True)
class Equilibrium:
    """An equilibrium of the undamped planar model.

    Attributes
    ----------
    alpha_rad : float
        Equilibrium angle [rad], in [0, 2π).
    stable : bool
        Linearised stability (a centre of the conservative model).
    stiffness_per_s2 : float
        Δk = −df/dα at the equilibrium [1/s^2] (Belokonov & Kramlikh 2022, eq. (2.7)).
    frequency_rad_s : float or None
        sqrt(Δk) for a stable point [rad/s]; None for a saddle.
    kind : str
        "velocity" (α = 0), "anti-velocity" (α = π), "balancing" (± α_b; the local vertical when k_a = 0).
    """

    alpha_rad: float
    stable: bool
    stiffness_per_s2: float
    frequency_rad_s: float | None
    kind: str


def balancing_angle_rad(k_a_per_s2: float, k_g_per_s2: float) -> float | None:
    """Balancing angle α_b with cos α_b = k_a / |k_g|, when k_a < |k_g| (Belokonov & Kramlikh 2022, eqs (2.1)–(2.2)).

    Returns None when k_a ≥ |k_g| (no balancing equilibrium) [rad].
    """
    if k_g_per_s2 <= 0.0 or k_a_per_s2 >= k_g_per_s2:
        return None
    return float(np.arccos(k_a_per_s2 / k_g_per_s2))


def equilibria(k_a_per_s2: float, k_g_per_s2: float) -> list[Equilibrium]:
    """All equilibria of α'' = f(α) in [0, 2π) with their stability (Belokonov & Kramlikh 2022, §2.1).

    Parameters
    ----------
    k_a_per_s2, k_g_per_s2 : float
        Aerodynamic and gravity-gradient coefficients [1/s^2].
    """
    points = [(0.0, "velocity"), (np.pi, "anti-velocity")]
    ab = balancing_angle_rad(k_a_per_s2, k_g_per_s2)
    if ab is not None and 0.0 < ab < np.pi:
        points += [(ab, "balancing"), (2.0 * np.pi - ab, "balancing")]
    out = []
    for a, kind in sorted(points):
        dk = float(-restoring_slope(a, k_a_per_s2, k_g_per_s2))
        stable = dk > 0.0
        out.append(Equilibrium(float(a), stable, dk, float(np.sqrt(dk)) if stable else None, kind))
    return out


def planar_energy(alpha_rad: ArrayLike, rate_rad_s: ArrayLike, k_a_per_s2: Floats, k_g_per_s2: Floats) -> FloatArray:
    """First integral of the undamped model, E = α'²/2 − k_a cos α − |k_g| sin² α / 2 [1/s^2].

    dE/dt = α' (α'' + k_a sin α − |k_g| sin α cos α) = 0 when k_d = u = 0.
    """
    a = np.asarray(alpha_rad, dtype=np.float64)
    w = np.asarray(rate_rad_s, dtype=np.float64)
    return 0.5 * w * w - k_a_per_s2 * np.cos(a) - 0.5 * k_g_per_s2 * np.sin(a) ** 2
