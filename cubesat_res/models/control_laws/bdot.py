"""The B-dot law m = −k Ḃ_b and its compiled seam in the spatial right-hand side (Belokonov & Kramlikh 2022, §3.1).

B-dot (T 3.2–3.4)
-----------------
m = −k Ḃ_b (Ḃ_b the rate of the body-axis components of B), per-axis saturation, torque M = m × B_b (T 3.3).
Ḃ_b = B_tb Ḃ_t − ω_rel × B_b, with B_tb the DCM trajectory → body and ω_rel the body rate relative to the
trajectory frame. The "ideal" law keeps only the rotation term, Ḃ_b ≈ −ω × B_b (a field fixed in inertial
space), for which ω·M = −k |ω × B|² ≤ 0 — also with per-axis saturation, since clipping keeps every
component's sign. (T 3.5) is garbled in print and is not used; the torque follows from the field model.

The field is that of :mod:`cubesat_res.models.magnetic_field` (the compiled :func:`field_body_nb` is
the same model as :func:`~cubesat_res.models.magnetic_field.field_trajectory_frame_T`), or the IGRF
spherical-harmonic field of :mod:`cubesat_res.models.igrf` evaluated in the compiled right-hand side
(``cp[BDOT_FIELD] = FIELD_IGRF``; coefficient table appended to the parameter vector,
:func:`append_igrf_table`). For IGRF the rate of the ECI field along the orbit is a central difference over
±``IGRF_RATE_STEP_S`` along the circular orbit and the Earth's rotation (error ≈ (n ω0 h)²/6 relative for a
degree-n term, < 4e-7 for n = 13 at h = 0.1 s; rounding < 1e-10 relative).
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from cubesat_res.constants import DIPOLE_B0_T, DIPOLE_LONGITUDE_RAD, EARTH_ROTATION_RAD_S, R_EARTH_M
from cubesat_res.models.arrays import ArrayLike, FloatArray, Rotation9, State
from cubesat_res.models.control_laws.layout import offsets, pack, size
from cubesat_res.models.frames import njit
from cubesat_res.models.igrf import IGRF_REFERENCE_RADIUS_M, igrf_eci_nb


def bdot_dipole_Am2(field_rate_body_T_s: ArrayLike, gain: float, max_dipole_Am2: float | None = None) -> FloatArray:
    """B-dot dipole m = −k Ḃ_b with per-axis saturation [A m^2] (Belokonov & Kramlikh 2022, eq. (3.2)).

    Parameters
    ----------
    field_rate_body_T_s : array_like, shape (..., 3)
        Ḃ_b [T/s], body axes.
    gain : float
        k [A m^2 s / T] (> 0).
    max_dipole_Am2 : float or None
        Per-axis limit |m_i| ≤ m_max [A m^2]; None: unlimited.
    """
    m = -gain * np.asarray(field_rate_body_T_s, dtype=np.float64)
    if max_dipole_Am2 is not None:
        m = np.clip(m, -max_dipole_Am2, max_dipole_Am2)
    return m


def ideal_bdot_dipole_Am2(
    omega_rad_s: FloatArray, field_body_T: FloatArray, gain: float, max_dipole_Am2: float | None = None
) -> FloatArray:
    """Ideal B-dot, Ḃ_b ≈ −ω × B_b, so m = k ω × B_b, saturated per axis [A m^2] (T 3.2 for a fixed field).

    Parameters
    ----------
    omega_rad_s : array_like, shape (..., 3)
        Body rate relative to the field (inertial when the field is fixed), body axes [rad/s].
    field_body_T : array_like, shape (..., 3)
        B_b [T].
    gain : float
        k [A m^2 s / T].
    max_dipole_Am2 : float or None
        Per-axis limit [A m^2].
    """
    return bdot_dipole_Am2(-np.cross(omega_rad_s, field_body_T), gain, max_dipole_Am2)


def magnetic_torque_Nm(dipole_Am2: FloatArray, field_body_T: FloatArray) -> FloatArray:
    """M = m × B [N m], body axes (Belokonov & Kramlikh 2022, eqs (3.3)–(3.4)).

    Parameters
    ----------
    dipole_Am2 : array_like, shape (..., 3)
        m [A m^2].
    field_body_T : array_like, shape (..., 3)
        B [T].
    """
    return np.cross(dipole_Am2, field_body_T)


# --------------------------------------------------------------------------------------------
# Compiled B-dot torque for the spatial right-hand side (cubesat_res.models.dynamics control seam)
# --------------------------------------------------------------------------------------------
class BdotParams(NamedTuple):
    """Parameter block of the B-dot law (``cp = p[P_CONTROL:]`` of the spatial right-hand side), in slot order."""

    gain: float  # k [A m^2 s/T]
    max_dipole: float  # per-axis limit [A m^2]; <= 0: unlimited
    inclination: float  # i [rad]
    raan: float  # Ω [rad]
    tilt: float  # dipole tilt θ_d [rad]
    longitude0: float  # dipole ECI longitude at t = 0 [rad]
    earth_rate: float  # ω_E [rad/s]
    b0: float  # dipole strength [T]
    radius0: float  # reference radius of the field and of the orbit, r = R + H [m]
    ideal: float  # 1: ideal law Ḃ_b = −ω × B_b (field fixed in inertial space); 0: full Ḃ_b
    field: float  # field model code: FIELD_DIPOLE or FIELD_IGRF
    earth_angle0: float = 0.0  # IGRF: Earth rotation angle θ_E at t = 0 (GMST of the epoch) [rad]
    table_offset: float = 0.0  # IGRF: index of the coefficient table relative to P_CONTROL [-]
    nmax: float = 0.0  # IGRF: highest degree of the table [-]


_AT = offsets(BdotParams)
BDOT_GAIN = _AT["gain"]
BDOT_MAX_DIPOLE = _AT["max_dipole"]
BDOT_INCLINATION = _AT["inclination"]
BDOT_RAAN = _AT["raan"]
BDOT_TILT = _AT["tilt"]
BDOT_LONGITUDE0 = _AT["longitude0"]
BDOT_EARTH_RATE = _AT["earth_rate"]
BDOT_B0 = _AT["b0"]
BDOT_RADIUS0 = _AT["radius0"]
BDOT_IDEAL = _AT["ideal"]
BDOT_FIELD = _AT["field"]
BDOT_EARTH_ANGLE0 = _AT["earth_angle0"]
BDOT_TABLE_OFFSET = _AT["table_offset"]
BDOT_NMAX = _AT["nmax"]
N_BDOT_PARAMS = size(BdotParams)

#: Field models of the compiled seam: name -> code in ``cp[BDOT_FIELD]``.
FIELD_DIPOLE = 0
FIELD_IGRF = 1
FIELD_CODES = {"dipole": FIELD_DIPOLE, "igrf": FIELD_IGRF}
#: Half-step of the central difference giving the IGRF field rate along the orbit [s].
IGRF_RATE_STEP_S = 0.1


def bdot_params(
    gain: float,
    max_dipole_Am2: float | None,
    inclination_rad: float,
    raan_rad: float = 0.0,
    tilt_rad: float = 0.0,
    longitude0_rad: float = DIPOLE_LONGITUDE_RAD,
    earth_rate_rad_s: float = EARTH_ROTATION_RAD_S,
    b0_T: float = DIPOLE_B0_T,
    reference_radius_m: float = R_EARTH_M,
    ideal: bool = False,
    field_model: str = "dipole",
    earth_angle0_rad: float = 0.0,
) -> FloatArray:
    """Parameter vector of :func:`bdot_torque_nb` (the :class:`BdotParams` block).

    Parameters
    ----------
    gain : float
        k [A m^2 s / T].
    max_dipole_Am2 : float or None
        Per-axis limit [A m^2]; None: unlimited.
    inclination_rad, raan_rad, tilt_rad, longitude0_rad : float
        Orbit and dipole geometry [rad] (see :func:`field_trajectory_frame_T`).
    earth_rate_rad_s, b0_T, reference_radius_m : float
        ω_E [rad/s], B0 [T], R [m].
    ideal : bool
        Use Ḃ_b = −ω × B_b (absolute ω) instead of the full rate of the body-axis components.
    field_model : str
        A key of :data:`FIELD_CODES`; "igrf" also needs :func:`append_igrf_table` (tilt, longitude0 and b0 are
        then unused; the orbit radius is still ``reference_radius_m`` + H).
    earth_angle0_rad : float
        IGRF: θ_E at t = 0 [rad] (:func:`cubesat_res.models.igrf.gmst_rad` of the epoch).
    """
    return pack(
        BdotParams(
            gain=gain,
            max_dipole=-1.0 if max_dipole_Am2 is None else max_dipole_Am2,
            inclination=inclination_rad,
            raan=raan_rad,
            tilt=tilt_rad,
            longitude0=longitude0_rad,
            earth_rate=earth_rate_rad_s,
            b0=b0_T,
            radius0=reference_radius_m,
            ideal=1.0 if ideal else 0.0,
            field=FIELD_CODES[field_model],
            earth_angle0=earth_angle0_rad,
        )
    )


def append_igrf_table(p: FloatArray, p_control_index: int, gh: ArrayLike, nmax: int) -> FloatArray:
    """Append an IGRF coefficient table to a parameter vector and fill ``BDOT_TABLE_OFFSET``, ``BDOT_NMAX``.

    Parameters
    ----------
    p : numpy.ndarray
        Parameter vector of the spatial right-hand side with the B-dot law set (``cp[BDOT_FIELD] = FIELD_IGRF``).
    p_control_index : int
        ``P_CONTROL`` of :mod:`cubesat_res.models.dynamics`.
    gh : array_like
        :func:`cubesat_res.models.igrf.coefficient_table` [T].
    nmax : int
        Its highest degree.

    Returns
    -------
    numpy.ndarray
        A new vector: ``p`` followed by the table.
    """
    table = np.asarray(gh, dtype=np.float64).ravel()
    if table.size != 2 * (nmax + 1) ** 2:
        raise ValueError(f"an IGRF table of degree {nmax} has {2 * (nmax + 1) ** 2} entries, got {table.size}")
    out = np.concatenate([np.asarray(p, dtype=np.float64), table])
    out[p_control_index + BDOT_TABLE_OFFSET] = p.size - p_control_index
    out[p_control_index + BDOT_NMAX] = nmax
    return out


@njit(cache=True)
def _igrf_orbit_eci_nb(
    t: float,
    rad: float,
    rx: float,
    ry: float,
    rz: float,
    vx: float,
    vy: float,
    vz: float,
    omega0: float,
    cp: FloatArray,
) -> tuple[float, float, float, float, float, float]:
    """IGRF field [T] and its rate [T/s] in ECI at radius ``rad`` [m], radial r̂ and along-track v̂ (unit, ECI).

    The rate is the central difference along the circular orbit, r̂(u ± δ) = cos δ r̂ ± sin δ v̂ with
    δ = ω0 h, and the Earth's rotation θ_E ± ω_E h (h = ``IGRF_RATE_STEP_S``).
    """
    off = int(cp[BDOT_TABLE_OFFSET])
    nmax = int(cp[BDOT_NMAX])
    gh = cp[off:]
    a = IGRF_REFERENCE_RADIUS_M
    th = cp[BDOT_EARTH_ANGLE0] + cp[BDOT_EARTH_RATE] * t
    bx, by, bz = igrf_eci_nb(rad * rx, rad * ry, rad * rz, th, gh, nmax, a)
    h = IGRF_RATE_STEP_S
    cd, sd = math.cos(omega0 * h), math.sin(omega0 * h)
    dth = cp[BDOT_EARTH_RATE] * h
    px, py, pz = rad * (cd * rx + sd * vx), rad * (cd * ry + sd * vy), rad * (cd * rz + sd * vz)
    fx, fy, fz = igrf_eci_nb(px, py, pz, th + dth, gh, nmax, a)
    px, py, pz = rad * (cd * rx - sd * vx), rad * (cd * ry - sd * vy), rad * (cd * rz - sd * vz)
    ex, ey, ez = igrf_eci_nb(px, py, pz, th - dth, gh, nmax, a)
    return bx, by, bz, (fx - ex) / (2.0 * h), (fy - ey) / (2.0 * h), (fz - ez) / (2.0 * h)


@njit(cache=True)
def field_body_nb(
    t: float,
    u: float,
    altitude_m: float,
    cp: FloatArray,
    r: Rotation9,
    wrx: float,
    wry: float,
    wrz: float,
    omega0: float,
) -> tuple[float, float, float, float, float, float]:
    """Field (dipole or IGRF, ``cp[BDOT_FIELD]``) and the rate of its body-axis components, scalar compiled.

    Dipole: the model of :func:`field_trajectory_frame_T` followed by :func:`field_rate_body_T_s`; IGRF:
    :func:`cubesat_res.models.igrf.igrf_eci_nb` along the orbit (module docstring), same frame steps.

    Parameters
    ----------
    t : float
        Time [s] (turns the tilted dipole with the Earth).
    u : float
        Argument of latitude [rad].
    altitude_m : float
        H [m]; r = cp[BDOT_RADIUS0] + H.
    cp : numpy.ndarray
        ``BDOT_*`` parameters.
    r : tuple of 9 float
        ``R`` body → trajectory, row-major (``v_body = R^T v_traj``).
    wrx, wry, wrz : float
        ω_rel (body relative to the trajectory frame), body axes [rad/s].
    omega0 : float
        Orbital rate [rad/s].

    Returns
    -------
    tuple of 6 float
        (B_bx, B_by, B_bz) [T], (Ḃ_bx, Ḃ_by, Ḃ_bz) [T/s], body axes.
    """
    inc = cp[BDOT_INCLINATION]
    ci, si = math.cos(inc), math.sin(inc)
    co, so = math.cos(cp[BDOT_RAAN]), math.sin(cp[BDOT_RAAN])
    nx, ny = co, so  # node (z = 0)
    hx, hy, hz = so * si, -co * si, ci  # orbit normal
    mx, my, mz = hy * 0.0 - hz * ny, hz * nx - hx * 0.0, hx * ny - hy * nx  # h × n
    cu, su = math.cos(u), math.sin(u)
    rx, ry, rz = cu * nx + su * mx, cu * ny + su * my, su * mz
    vx, vy, vz = -su * nx + cu * mx, -su * ny + cu * my, cu * mz
    rad = cp[BDOT_RADIUS0] + altitude_m
    if cp[BDOT_FIELD] == FIELD_IGRF:
        bx, by, bz, bdx, bdy, bdz = _igrf_orbit_eci_nb(t, rad, rx, ry, rz, vx, vy, vz, omega0, cp)
    else:
        st, ct = math.sin(cp[BDOT_TILT]), math.cos(cp[BDOT_TILT])
        we = cp[BDOT_EARTH_RATE]
        lam = cp[BDOT_LONGITUDE0] + we * t
        dx, dy, dz = st * math.cos(lam), st * math.sin(lam), -ct
        ddx, ddy = -we * dy, we * dx
        q = cp[BDOT_RADIUS0] / rad
        k = cp[BDOT_B0] * q * q * q
        dr = dx * rx + dy * ry + dz * rz
        bx, by, bz = k * (3.0 * dr * rx - dx), k * (3.0 * dr * ry - dy), k * (3.0 * dr * rz - dz)
        # ṙ̂ = ω0 v̂
        dr_dot = ddx * rx + ddy * ry + omega0 * (dx * vx + dy * vy + dz * vz)
        bdx = k * (3.0 * dr_dot * rx + 3.0 * dr * omega0 * vx - ddx)
        bdy = k * (3.0 * dr_dot * ry + 3.0 * dr * omega0 * vy - ddy)
        bdz = k * (3.0 * dr_dot * rz + 3.0 * dr * omega0 * vz)
    # trajectory components (X_k = v̂, Y_k = ĥ, Z_k = r̂) and their rates (frame turns at ω0 about Y_k)
    btx, bty, btz = vx * bx + vy * by + vz * bz, hx * bx + hy * by + hz * bz, rx * bx + ry * by + rz * bz
    dtx = vx * bdx + vy * bdy + vz * bdz - omega0 * btz
    dty = hx * bdx + hy * bdy + hz * bdz
    dtz = rx * bdx + ry * bdy + rz * bdz + omega0 * btx
    # body components: v_body = R^T v_traj
    bbx = r[0] * btx + r[3] * bty + r[6] * btz
    bby = r[1] * btx + r[4] * bty + r[7] * btz
    bbz = r[2] * btx + r[5] * bty + r[8] * btz
    gx = r[0] * dtx + r[3] * dty + r[6] * dtz
    gy = r[1] * dtx + r[4] * dty + r[7] * dtz
    gz = r[2] * dtx + r[5] * dty + r[8] * dtz
    # Ḃ_b = R^T Ḃ_t − ω_rel × B_b
    gx -= wry * bbz - wrz * bby
    gy -= wrz * bbx - wrx * bbz
    gz -= wrx * bby - wry * bbx
    return bbx, bby, bbz, gx, gy, gz


@njit(cache=True)
def bdot_dipole_nb(
    t: float,
    u: float,
    altitude_m: float,
    cp: FloatArray,
    r: Rotation9,
    wx: float,
    wy: float,
    wz: float,
    wrx: float,
    wry: float,
    wrz: float,
    omega0: float,
) -> tuple[float, float, float, float, float, float]:
    """B-dot dipole m = −k Ḃ_b with per-axis saturation, and the body field (T 3.2), compiled.

    Parameters
    ----------
    t, u, altitude_m, cp, r, wrx, wry, wrz, omega0
        As :func:`field_body_nb`.
    wx, wy, wz : float
        Absolute body rate [rad/s] (used by the ideal law).

    Returns
    -------
    tuple of 6 float
        (m_x, m_y, m_z) [A m^2], (B_bx, B_by, B_bz) [T].
    """
    bbx, bby, bbz, gx, gy, gz = field_body_nb(t, u, altitude_m, cp, r, wrx, wry, wrz, omega0)
    if cp[BDOT_IDEAL] != 0.0:
        gx = -(wy * bbz - wz * bby)
        gy = -(wz * bbx - wx * bbz)
        gz = -(wx * bby - wy * bbx)
    kg = cp[BDOT_GAIN]
    m1, m2, m3 = -kg * gx, -kg * gy, -kg * gz
    lim = cp[BDOT_MAX_DIPOLE]
    if lim > 0.0:
        m1 = min(max(m1, -lim), lim)
        m2 = min(max(m2, -lim), lim)
        m3 = min(max(m3, -lim), lim)
    return m1, m2, m3, bbx, bby, bbz


@njit(cache=True)
def bdot_torque_nb(
    t: float, y: State, cp: FloatArray, r: Rotation9, wrx: float, wry: float, wrz: float, omega0: float
) -> tuple[float, float, float]:
    """B-dot control torque M = m × B_b [N m], body axes, for the spatial right-hand side's control seam.

    Signature of ``cubesat_res.models.dynamics.control_torque_nb``'s law branches:
    ``y`` the state (``y[4:7]`` absolute rate [rad/s], ``y[7]`` altitude [m], ``y[8]`` argument of latitude
    [rad]), ``cp`` the ``BDOT_*`` parameters, ``r`` = R body → trajectory (row-major), ω_rel [rad/s], ω0 [rad/s].
    (Belokonov & Kramlikh 2022, eqs (3.2)–(3.4).)
    """
    m1, m2, m3, bx, by, bz = bdot_dipole_nb(t, y[8], y[7], cp, r, y[4], y[5], y[6], wrx, wry, wrz, omega0)
    return m2 * bz - m3 * by, m3 * bx - m1 * bz, m1 * by - m2 * bx
