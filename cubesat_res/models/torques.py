"""Environmental torques on a box-shaped CubeSat (docs/model.md#mass-properties-and-torques; Barinova et al. 2021, eq. (2)).

All vectors in body axes. Vectorised numpy functions for analysis and tests, and scalar numba
versions (``*_nb``) used by the right-hand side in :mod:`cubesat_res.models.dynamics`.
"""

from __future__ import annotations

import numpy as np

from cubesat_res.models.arrays import ArrayLike, FloatArray
from cubesat_res.models.frames import njit


def projected_area_ratio(flow_dir_body: ArrayLike, side_area_ratio: float) -> FloatArray:
    """S̃ = |b11| + k_s (|b21| + |b31|): projected area over the front-face area S (Barinova et al. 2021, eq. (2)).

    Parameters
    ----------
    flow_dir_body : array_like, shape (..., 3)
        ``e_v`` = (b11, b21, b31), the unit velocity direction in body axes [-].
    side_area_ratio : float
        k_s = side-face area / S [-].

    Returns
    -------
    numpy.ndarray, shape (...)
        S̃ [-] (= |cos α| + k_s sin α (|sin φ| + |cos φ|)).
    """
    e = np.abs(np.asarray(flow_dir_body, dtype=float))
    return e[..., 0] + side_area_ratio * (e[..., 1] + e[..., 2])


def aerodynamic_torque_Nm(
    flow_dir_body: ArrayLike,
    dynamic_pressure_pa: ArrayLike,
    drag_coefficient: float,
    reference_area_m2: float,
    side_area_ratio: float,
    com_offset_m: ArrayLike,
) -> FloatArray:
    """Aerodynamic torque about the centre of mass, ``M_a = c0 q S S̃ (Δ × e_v)`` (Barinova et al. 2021, eq. (2)).

    Free-molecular flow with fully inelastic impact: the drag ``−c0 q S S̃ e_v`` acts at the
    geometric centre, which lies at ``−Δ`` from the centre of mass. Component form:
    ``M_ax = −c0 q S S̃ (Δz b21 − Δy b31)`` etc. With Δ = (Δx, 0, 0), Δx > 0 and φ = 0,
    ``M_y = −c0 q S S̃ Δx sin α``: restoring.

    Parameters
    ----------
    flow_dir_body : array_like, shape (..., 3)
        ``e_v`` in body axes [-].
    dynamic_pressure_pa : array_like, shape (...)
        q = ρ V² / 2 [Pa].
    drag_coefficient : float
        c0 [-].
    reference_area_m2 : float
        S [m^2].
    side_area_ratio : float
        k_s [-].
    com_offset_m : array_like, shape (3,)
        Δ, centre of mass relative to the geometric centre, body axes [m].

    Returns
    -------
    numpy.ndarray, shape (..., 3)
        M_a, body axes [N m].
    """
    ev = np.asarray(flow_dir_body, dtype=float)
    s_tilde = projected_area_ratio(ev, side_area_ratio)
    k = drag_coefficient * np.asarray(dynamic_pressure_pa, dtype=float) * reference_area_m2 * s_tilde
    return k[..., None] * np.cross(np.asarray(com_offset_m, dtype=float), ev)


def gravity_gradient_torque_Nm(
    radial_dir_body: ArrayLike, inertia_kg_m2: ArrayLike, omega0_rad_s: ArrayLike
) -> FloatArray:
    """Gravity-gradient torque ``M_g = 3 μ/r³ e_r × (I e_r)`` (docs/model.md#mass-properties-and-torques; 3μ/r³ = 3 ω0²).

    Parameters
    ----------
    radial_dir_body : array_like, shape (..., 3)
        ``e_r`` = (b13, b23, b33), local vertical (radially outward) in body axes [-].
    inertia_kg_m2 : array_like, shape (3, 3)
        Full inertia tensor, body axes [kg m^2] (Barinova et al. 2021, eq. (1) convention).
    omega0_rad_s : array_like, shape (...)
        Orbital rate ω0 = sqrt(μ / r³) [rad/s].

    Returns
    -------
    numpy.ndarray, shape (..., 3)
        M_g, body axes [N m].
    """
    er = np.asarray(radial_dir_body, dtype=float)
    i_er = np.einsum("ij,...j->...i", np.asarray(inertia_kg_m2, dtype=float), er)
    return 3.0 * np.asarray(omega0_rad_s, dtype=float)[..., None] ** 2 * np.cross(er, i_er)


@njit(cache=True)
def aerodynamic_torque_signed_nb(
    evx: float,
    evy: float,
    evz: float,
    sx: float,
    sy: float,
    sz: float,
    dynamic_pressure_pa: float,
    c0_s_m2: float,
    side_area_ratio: float,
    dx: float,
    dy: float,
    dz: float,
) -> tuple[float, float, float, float]:
    """Scalar numba version of :func:`aerodynamic_torque_Nm` with the signs of the ``e_v`` components given
    (Barinova et al. 2021, eq. (2)).

    ``S̃ = sx b11 + k_s (sy b21 + sz b31)``: with ``s = sign(e_v)`` this is eq. (2) exactly (``|x| = sign(x) x``);
    with the signs held fixed it is the smooth branch of S̃ on one side of the kinks ``b_i1 = 0``, which an
    integrator with event location uses within a step (:mod:`cubesat_res.numerics.integrate`).

    Parameters
    ----------
    evx, evy, evz : float
        ``e_v`` in body axes [-].
    sx, sy, sz : float
        ±1, the signs taken for ``evx``, ``evy``, ``evz`` [-].
    dynamic_pressure_pa : float
        q [Pa].
    c0_s_m2 : float
        c0 · S [m^2].
    side_area_ratio : float
        k_s [-].
    dx, dy, dz : float
        Δ, body axes [m].

    Returns
    -------
    tuple
        (M_x, M_y, M_z) [N m], S̃ [-].
    """
    s_tilde = sx * evx + side_area_ratio * (sy * evy + sz * evz)
    k = c0_s_m2 * dynamic_pressure_pa * s_tilde
    return k * (dy * evz - dz * evy), k * (dz * evx - dx * evz), k * (dx * evy - dy * evx), s_tilde


@njit(cache=True, inline="always")
def gravity_gradient_torque_nb(
    erx: float, ery: float, erz: float, inertia: FloatArray, omega0_sq: float, first: int = 0
) -> tuple[float, float, float]:
    """Scalar numba version of :func:`gravity_gradient_torque_Nm`.

    Parameters
    ----------
    erx, ery, erz : float
        ``e_r`` in body axes [-].
    inertia : numpy.ndarray
        ``inertia[first : first + 9]``: the inertia tensor row-major, body axes [kg m^2] (an offset, not a
        slice: the right-hand side passes its parameter vector without taking a view of it).
    omega0_sq : float
        ω0² = μ / r³ [1/s^2].
    first : int
        Index of the tensor's first entry in ``inertia``.

    Returns
    -------
    tuple
        (M_x, M_y, M_z) [N m].
    """
    j = first
    ix = inertia[j] * erx + inertia[j + 1] * ery + inertia[j + 2] * erz
    iy = inertia[j + 3] * erx + inertia[j + 4] * ery + inertia[j + 5] * erz
    iz = inertia[j + 6] * erx + inertia[j + 7] * ery + inertia[j + 8] * erz
    k = 3.0 * omega0_sq
    return k * (ery * iz - erz * iy), k * (erz * ix - erx * iz), k * (erx * iy - ery * ix)
