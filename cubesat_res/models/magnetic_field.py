"""Geomagnetic dipole field along a circular orbit (Belokonov & Kramlikh 2022, §3.1).

Frames
------
- ECI: z along Earth's spin axis, x towards the (arbitrary) epoch's reference direction.
- Orbit: circular, inclination i, right ascension of the ascending node Ω, argument of latitude u.
  Unit vectors in ECI: r̂ = cos u n̂ + sin u m̂ (radial, = Z_k), v̂ = −sin u n̂ + cos u m̂ (= X_k),
  ĥ = r̂ × v̂ (= Y_k), with n̂ = (cos Ω, sin Ω, 0) the node and m̂ = ĥ × n̂. These are the trajectory-frame axes
  of :mod:`cubesat_res.models.frames` (X_k along the velocity, Z_k radially out, Y_k = Z_k × X_k).

Field
-----
Centred dipole, B(r) = B0 (R_E / r)³ [3 (d̂·r̂) r̂ − d̂], d̂ the unit dipole moment. With the IGRF-13 (2020)
degree-1 Gauss coefficients the moment is ∝ (g11, h11, g10) in Earth-fixed axes (the potential
a (a/r)² [g10 cos θ + (g11 cos λ + h11 sin λ) sin θ] is that of a dipole with those components), so it points to
the southern hemisphere: d̂ = (sin θ_d cos λ_d, sin θ_d sin λ_d, −cos θ_d), θ_d the tilt
(``constants.DIPOLE_TILT_RAD`` ≈ 9.4°), λ_d(t) = λ_d0 + ω_E t its ECI longitude turning with the Earth.
B0 = ``constants.DIPOLE_B0_T``. Aligned dipole (θ_d = 0) in trajectory axes:
B = B0 (R_E/r)³ (sin i cos u, cos i, −2 sin i sin u).

The B-dot law that uses this field is :mod:`cubesat_res.models.control_laws.bdot`.
"""

from __future__ import annotations

import math

import numpy as np

from cubesat_res.constants import DIPOLE_B0_T, DIPOLE_LONGITUDE_RAD, EARTH_ROTATION_RAD_S, R_EARTH_M
from cubesat_res.models.arrays import ArrayLike, FloatArray


def orbit_axes_eci(u_rad: ArrayLike, inclination_rad: float, raan_rad: float = 0.0) -> FloatArray:
    """Trajectory-frame axes (X_k = v̂, Y_k = ĥ, Z_k = r̂) in ECI along a circular orbit.

    Parameters
    ----------
    u_rad : array_like
        Argument of latitude u [rad].
    inclination_rad : float
        i [rad].
    raan_rad : float
        Ω [rad].

    Returns
    -------
    numpy.ndarray, shape (..., 3, 3)
        Columns X_k, Y_k, Z_k in ECI: ``v_eci = E @ v_traj``.
    """
    u = np.asarray(u_rad, dtype=np.float64)
    ci, si = math.cos(inclination_rad), math.sin(inclination_rad)
    co, so = math.cos(raan_rad), math.sin(raan_rad)
    node = np.array([co, so, 0.0])
    normal = np.array([so * si, -co * si, ci])
    mid = np.cross(normal, node)
    cu, su = np.cos(u)[..., None], np.sin(u)[..., None]
    r_hat = cu * node + su * mid
    v_hat = -su * node + cu * mid
    h_hat = np.broadcast_to(normal, r_hat.shape)
    return np.stack([v_hat, h_hat, r_hat], axis=-1)


def dipole_axis_eci(
    t_s: ArrayLike,
    tilt_rad: float,
    longitude0_rad: float = DIPOLE_LONGITUDE_RAD,
    earth_rate_rad_s: float = EARTH_ROTATION_RAD_S,
) -> FloatArray:
    """Unit dipole moment d̂ in ECI, turning with the Earth (module docstring; IGRF-13 degree 1).

    Parameters
    ----------
    t_s : array_like
        Time since the epoch at which Earth-fixed and ECI x coincide [s].
    tilt_rad : float
        θ_d, angle between −d̂ and the spin axis [rad] (0: aligned).
    longitude0_rad : float
        λ_d at t = 0 [rad].
    earth_rate_rad_s : float
        ω_E [rad/s].

    Returns
    -------
    numpy.ndarray, shape (..., 3)
        d̂ [-], ECI.
    """
    lam = longitude0_rad + earth_rate_rad_s * np.asarray(t_s, dtype=np.float64)
    st, ct = math.sin(tilt_rad), math.cos(tilt_rad)
    return np.stack([st * np.cos(lam), st * np.sin(lam), np.full_like(lam, -ct)], axis=-1)


def dipole_field_eci_T(
    position_m: ArrayLike, dipole_axis: ArrayLike, b0_T: float = DIPOLE_B0_T, reference_radius_m: float = R_EARTH_M
) -> FloatArray:
    """Centred-dipole field B = B0 (R/r)³ [3 (d̂·r̂) r̂ − d̂] [T], ECI.

    Parameters
    ----------
    position_m : array_like, shape (..., 3)
        Position, ECI [m].
    dipole_axis : array_like, shape (..., 3)
        Unit dipole moment d̂, ECI [-].
    b0_T : float
        Equatorial surface field of the dipole [T] (IGRF-13 2020: ``DIPOLE_B0_T``).
    reference_radius_m : float
        R [m] (the Earth radius of the coefficients; the project uses the mean radius).
    """
    r = np.asarray(position_m, dtype=np.float64)
    d = np.asarray(dipole_axis, dtype=np.float64)
    rn = np.linalg.norm(r, axis=-1, keepdims=True)
    rh = r / rn
    k = b0_T * (reference_radius_m / rn) ** 3
    return k * (3.0 * np.sum(d * rh, axis=-1, keepdims=True) * rh - d)


def field_trajectory_frame_T(
    t_s: ArrayLike,
    radius_m: float,
    orbital_rate_rad_s: float,
    inclination_rad: float,
    u0_rad: float = 0.0,
    raan_rad: float = 0.0,
    tilt_rad: float = 0.0,
    longitude0_rad: float = DIPOLE_LONGITUDE_RAD,
    earth_rate_rad_s: float = EARTH_ROTATION_RAD_S,
    b0_T: float = DIPOLE_B0_T,
    reference_radius_m: float = R_EARTH_M,
) -> tuple[FloatArray, FloatArray]:
    """Dipole field and the rate of its components in the trajectory frame along a circular orbit.

    u = u0 + ω0 t. Ḃ_t = E^T Ḃ_eci − Ω_t × B_t with Ω_t = (0, ω0, 0) the frame's rotation, and
    Ḃ_eci = K [3 (ḋ·r̂ + d̂·ṙ̂) r̂ + 3 (d̂·r̂) ṙ̂ − ḋ], ṙ̂ = ω0 v̂, ḋ = ω_E ẑ × d̂ (K = B0 (R/r)³, r constant).

    Parameters
    ----------
    t_s : array_like
        Time [s].
    radius_m : float
        Orbit radius r = R_E + H [m].
    orbital_rate_rad_s : float
        ω0 [rad/s].
    inclination_rad, u0_rad, raan_rad : float
        i, u at t = 0, Ω [rad].
    tilt_rad, longitude0_rad, earth_rate_rad_s : float
        Dipole tilt [rad], its ECI longitude at t = 0 [rad], Earth's rate [rad/s] (see :func:`dipole_axis_eci`).
    b0_T, reference_radius_m : float
        Dipole strength [T] and reference radius [m].

    Returns
    -------
    tuple of numpy.ndarray, shape (..., 3)
        (B_t [T], Ḃ_t [T/s]) in trajectory axes (X_k along the velocity, Y_k orbit normal, Z_k radial).
    """
    t = np.asarray(t_s, dtype=np.float64)
    w0 = orbital_rate_rad_s
    axes = orbit_axes_eci(u0_rad + w0 * t, inclination_rad, raan_rad)
    v_hat, r_hat = axes[..., :, 0], axes[..., :, 2]
    d = dipole_axis_eci(t, tilt_rad, longitude0_rad, earth_rate_rad_s)
    d_dot = earth_rate_rad_s * np.stack([-d[..., 1], d[..., 0], np.zeros_like(d[..., 2])], axis=-1)
    k = b0_T * (reference_radius_m / radius_m) ** 3
    dr = np.sum(d * r_hat, axis=-1, keepdims=True)
    r_hat_dot = w0 * v_hat
    b_eci = k * (3.0 * dr * r_hat - d)
    dr_dot = np.sum(d_dot * r_hat + d * r_hat_dot, axis=-1, keepdims=True)
    b_eci_dot = k * (3.0 * dr_dot * r_hat + 3.0 * dr * r_hat_dot - d_dot)
    et = np.swapaxes(axes, -1, -2)
    b_t = np.einsum("...ij,...j->...i", et, b_eci)
    omega_t = np.zeros_like(b_t)
    omega_t[..., 1] = w0
    b_t_dot = np.einsum("...ij,...j->...i", et, b_eci_dot) - np.cross(omega_t, b_t)
    return b_t, b_t_dot


def field_rate_body_T_s(
    field_rate_traj_in_body_T_s: ArrayLike, field_body_T: FloatArray, omega_rel_rad_s: FloatArray
) -> FloatArray:
    """Rate of the body-axis field components, Ḃ_b = B_tb Ḃ_t − ω_rel × B_b [T/s].

    Parameters
    ----------
    field_rate_traj_in_body_T_s : array_like, shape (..., 3)
        B_tb Ḃ_t: the trajectory-frame component rates rotated into body axes [T/s].
    field_body_T : array_like, shape (..., 3)
        B_b [T], body axes.
    omega_rel_rad_s : array_like, shape (..., 3)
        Body rate relative to the trajectory frame, body axes [rad/s].
    """
    return np.asarray(field_rate_traj_in_body_T_s, float) - np.cross(omega_rel_rad_s, field_body_T)


def planar_field_rate_coefficient(
    u_rad: ArrayLike,
    radius_m: float,
    inclination_rad: float,
    b0_T: float = DIPOLE_B0_T,
    reference_radius_m: float = R_EARTH_M,
) -> FloatArray:
    """|B_⊥|² = B_x² + B_z² of the aligned dipole in the orbit plane [T^2] (for the planar B-dot model).

    For rotation α' about the orbit normal, the ideal law gives the torque about the normal
    M = −k α' (B_x² + B_z²) = −k α' B0² (R/r)⁶ sin² i (cos² u + 4 sin² u): a time-varying damping
    k_d(t) = k |B_⊥|² / J_n of the planar model (orbital motion of the field neglected, as the textbook
    neglects the orbital rate, T §1.4).

    Parameters
    ----------
    u_rad : array_like
        Argument of latitude [rad].
    radius_m : float
        Orbit radius [m].
    inclination_rad : float
        i [rad].
    b0_T, reference_radius_m : float
        Dipole strength [T], reference radius [m].
    """
    u = np.asarray(u_rad, dtype=np.float64)
    k = b0_T * (reference_radius_m / radius_m) ** 3
    return (k * math.sin(inclination_rad)) ** 2 * (np.cos(u) ** 2 + 4.0 * np.sin(u) ** 2)


FIELD_MODELS = {"dipole": field_trajectory_frame_T}
