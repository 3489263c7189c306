"""The one spatial right-hand side: attitude about the centre of mass with orbital decay.

Equations (docs/model.md#frames-and-angles, docs/model.md#kinematics, docs/model.md#mass-properties-and-torques):

- kinematics: ``q' = ½ q ⊗ (0, ω_rel)``, ``ω_rel = ω − ω0 (b12, b22, b32)`` (Barinova et al. 2021,
  eq. (4) in quaternion form), q the body relative to the trajectory frame;
- dynamics: ``I ω' = M_a + M_g + M_c − ω × (I ω)`` (Barinova et al. 2021, eq. (3)), ω absolute;
- decay: ``H' = −2 σ q V / g``, ``σ = c0 S̃ S / m`` (Barinova et al. 2021, eq. (12));
- argument of latitude: ``u' = ω0``.

The trajectory frame turns about ``Y_k`` at the instantaneous orbital rate ``ω0(H) = sqrt(μ / r³)``,
``r = R_E + H``; the quaternion is relative to that frame and ``u`` integrates its angle, so a
slowly decaying orbit is handled consistently (the flight-path angle of the decaying orbit,
``|H'| / V`` ≈ 1e-7 rad, is neglected: the frame stays the circular-orbit frame at the current H).

State vector ``y`` (``N_STATE`` = 9), SI units:

=====  ==========================================================================
index  meaning
=====  ==========================================================================
0–3    quaternion (w, x, y, z) of the body in the trajectory frame [-]
4–6    absolute body rate ω, body axes [rad/s]
7      altitude H [m]
8      argument of latitude u [rad] (angle of the trajectory frame about Y_k)
=====  ==========================================================================

Parameter vector ``p`` (float64; build it with :func:`build_params`): see the ``P_*`` indices.
Environment switches are 0/1 entries. The atmosphere is a table of ln ρ on a uniform altitude
grid (any model of :mod:`cubesat_res.models.atmosphere` sampled once; linear interpolation in
ln ρ, exact for an exponential atmosphere; one node = constant density).

Control-torque seam: ``p[P_CONTROL_LAW]`` holds the integer id of a law of the registry
:data:`cubesat_res.models.control_laws.registry.LAWS`; its compiled dispatch
:func:`~cubesat_res.models.control_laws.registry.control_torque_nb` receives the law's parameter block
``p[P_CONTROL : P_CONTROL + N_CONTROL]`` together with the state, the rotation matrix and ω_rel.
Id 0 (``"none"``) gives no torque. A new law is a module of :mod:`cubesat_res.models.control_laws`
and an entry in that registry (see its docstring); this module does not change.
"""

from __future__ import annotations

import math

import numpy as np

from cubesat_res.constants import MU_EARTH_M3_S2, R_EARTH_M
from cubesat_res.models.arrays import ArrayLike, FloatArray
from cubesat_res.models.control_laws.registry import (  # noqa: F401 - the seam's names, re-exported
    CONTROL_BDOT,
    CONTROL_LAWS,
    CONTROL_NONE,
    CONTROL_PITCH_BANG_BANG,
    CONTROL_PITCH_TABLE,
    LAWS_BY_NAME,
    control_torque_nb,
)
from cubesat_res.models.frames import body_to_traj_nb, njit
from cubesat_res.models.torques import aerodynamic_torque_signed_nb, gravity_gradient_torque_nb

N_STATE = 9
IDX_Q = 0
IDX_OMEGA = 4
IDX_ALT = 7
IDX_U = 8

P_INERTIA = 0  # 9 entries, inertia tensor row-major [kg m^2]
P_INERTIA_INV = 9  # 9 entries, its inverse [1/(kg m^2)]
P_DELTA = 18  # 3 entries, Δ [m]
P_C0S = 21  # c0 · S [m^2]
P_KS = 22  # k_s [-]
P_MASS = 23  # m [kg]
P_AERO_ON = 24  # 1: aerodynamic torque on
P_GG_ON = 25  # 1: gravity-gradient torque on
P_DECAY_ON = 26  # 1: orbital decay on
P_MU = 27  # μ [m^3/s^2]
P_RE = 28  # R_E [m]
P_CONTROL_LAW = 29  # integer id of the control law (control_laws.registry.LAWS)
P_CONTROL = 30  # first of N_CONTROL law parameters (meaning defined by the law)
N_CONTROL = 16  # slots reserved for the law's parameter block (every block of the registry fits)
P_RHO_H0 = P_CONTROL + N_CONTROL  # altitude of the first density node [m]
P_RHO_DH = P_RHO_H0 + 1  # node spacing [m]
P_RHO_N = P_RHO_H0 + 2  # number of nodes
P_RHO_TABLE = P_RHO_H0 + 3  # ln ρ [ln(kg/m^3)] at the nodes follow


@njit(cache=True, inline="always")
def density_nb(altitude_m: float, p: FloatArray) -> float:
    """Density from the ln ρ table in ``p`` [kg/m^3], linear in ln ρ, extrapolated at the ends.

    Parameters
    ----------
    altitude_m : float
        H [m].
    p : numpy.ndarray
        Parameter vector (:func:`build_params`).
    """
    n = int(p[P_RHO_N])
    if n == 1:
        return math.exp(p[P_RHO_TABLE])
    x = (altitude_m - p[P_RHO_H0]) / p[P_RHO_DH]
    i = int(math.floor(x))
    if i < 0:
        i = 0
    elif i > n - 2:
        i = n - 2
    f = x - i
    a = p[P_RHO_TABLE + i]
    return math.exp(a + f * (p[P_RHO_TABLE + i + 1] - a))


@njit(cache=True)
def rhs_nb(t: float, y: FloatArray, p: FloatArray, dydt: FloatArray) -> None:
    """Right-hand side of the spatial motion, written into ``dydt`` (docs/model.md#frames-and-angles, docs/model.md#kinematics, docs/model.md#mass-properties-and-torques).

    Parameters
    ----------
    t : float
        Time [s].
    y : numpy.ndarray, shape (N_STATE,)
        State (module docstring).
    p : numpy.ndarray
        Parameters (:func:`build_params`).
    dydt : numpy.ndarray, shape (N_STATE,)
        Output: dy/dt in the units of y per second.
    """
    _store(rhs_state_nb(t, state_tuple(y), p, False, 1.0, 1.0, 1.0), dydt)


@njit(cache=True)
def rhs_branch_nb(t: float, y: FloatArray, p: FloatArray, signs: FloatArray, dydt: FloatArray) -> None:
    """:func:`rhs_nb` on one smooth branch: S̃ with the signs of the flow direction's body components held fixed.

    S̃ = |b11| + k_s (|b21| + |b31|) (Barinova et al. 2021, eq. (2)) has kinks where a component of
    ``e_v`` = (b11, b21, b31) changes sign (:func:`switching_nb`). Here ``|b_i1|`` is replaced by
    ``signs[i] · b_i1``: equal to :func:`rhs_nb` wherever ``signs`` are the signs of ``e_v``, and smooth
    across the kinks, so that an integrator can hold the branch within a step and restart at a located
    sign change.

    Parameters
    ----------
    t : float
        Time [s].
    y : numpy.ndarray, shape (N_STATE,)
        State (module docstring).
    p : numpy.ndarray
        Parameters (:func:`build_params`).
    signs : numpy.ndarray, shape (3,)
        ±1 for b11, b21, b31 [-].
    dydt : numpy.ndarray, shape (N_STATE,)
        Output: dy/dt in the units of y per second.
    """
    _store(rhs_state_nb(t, state_tuple(y), p, True, signs[0], signs[1], signs[2]), dydt)


@njit(cache=True, inline="always")
def state_tuple(y: FloatArray) -> tuple[float, ...]:
    """The ``N_STATE`` (= 9) entries of a state array as a tuple, the argument of :func:`rhs_state_nb`."""
    return (y[0], y[1], y[2], y[3], y[4], y[5], y[6], y[7], y[8])


@njit(cache=True, inline="always")
def _store(d: tuple[float, ...], out: FloatArray) -> None:
    """Write the tuple ``d`` of :func:`rhs_state_nb` into the array ``out``."""
    for i in range(N_STATE):
        out[i] = d[i]


@njit(cache=True, inline="always")
def switching_nb(y: FloatArray, p: FloatArray, out: FloatArray) -> int:
    """The switching functions of the right-hand side: the flow direction's body components (b11, b21, b31).

    Parameters
    ----------
    y : numpy.ndarray, shape (N_STATE,)
        State (module docstring).
    p : numpy.ndarray
        Parameters (:func:`build_params`).
    out : numpy.ndarray, shape (3,)
        Output: ``e_v`` in body axes [-] (the arguments of the |·| in S̃, Barinova et al. 2021, eq. (2)).

    Returns
    -------
    int
        How many of them the right-hand side depends on: 3 with aerodynamics or decay on, else 0.
    """
    r = body_to_traj_nb(y[0], y[1], y[2], y[3])
    out[0] = r[0]
    out[1] = r[1]
    out[2] = r[2]
    if p[P_AERO_ON] != 0.0 or p[P_DECAY_ON] != 0.0:
        return 3
    return 0


@njit(cache=True)
def rhs_state_nb(
    t: float, y: tuple[float, ...], p: FloatArray, frozen: bool, sx: float, sy: float, sz: float
) -> tuple[float, ...]:
    """:func:`rhs_state_inline_nb` as a function of its own (compiled once, called)."""
    return rhs_state_inline_nb(t, y, p, frozen, sx, sy, sz)


@njit(cache=True, inline="always")
def rhs_state_inline_nb(
    t: float, y: tuple[float, ...], p: FloatArray, frozen: bool, sx: float, sy: float, sz: float
) -> tuple[float, ...]:
    """:func:`rhs_nb` (``frozen`` False: S̃ with |·|) or :func:`rhs_branch_nb` (True: the signs sx, sy, sz)
    of a state given as a tuple, dy/dt returned as a tuple: the form the compiled integrator calls.

    The one source of the spatial equations (module docstring: Barinova et al. 2021, eqs (2)–(4) and (12));
    :func:`rhs_state_nb` is this function compiled on its own, :func:`rhs_nb` and :func:`rhs_branch_nb` its
    array forms, and the DOP853 loop compiles it into its stage loop.

    Parameters
    ----------
    t : float
        Time [s].
    y : tuple of N_STATE float
        State (module docstring; :func:`state_tuple`).
    p : numpy.ndarray
        Parameters (:func:`build_params`).
    frozen : bool
        True: S̃ on the branch of the signs ``sx, sy, sz`` (:func:`rhs_branch_nb`); False: with |·|.
    sx, sy, sz : float
        ±1, the signs taken for b11, b21, b31 when ``frozen`` [-].

    Returns
    -------
    tuple of N_STATE float
        dy/dt in the units of y per second.

    Notes
    -----
    Only ``p`` is an array: numba takes and drops a reference (two atomic operations) for each array
    argument of a call it does not inline, which for array states and outputs cost about as much as
    the arithmetic of this function.
    """
    qw, qx, qy, qz = y[0], y[1], y[2], y[3]
    wx, wy, wz = y[4], y[5], y[6]
    alt = y[7]
    mu = p[P_MU]
    rad = p[P_RE] + alt
    omega0_sq = mu / (rad * rad * rad)
    omega0 = math.sqrt(omega0_sq)

    r = body_to_traj_nb(qw, qx, qy, qz)
    # rows of R: e_v = (b11, b21, b31); orbit normal (b12, b22, b32); e_r = (b13, b23, b33)
    wrx = wx - omega0 * r[3]
    wry = wy - omega0 * r[4]
    wrz = wz - omega0 * r[5]

    d0 = -0.5 * (qx * wrx + qy * wry + qz * wrz)
    d1 = 0.5 * (qw * wrx + qy * wrz - qz * wry)
    d2 = 0.5 * (qw * wry + qz * wrx - qx * wrz)
    d3 = 0.5 * (qw * wrz + qx * wry - qy * wrx)

    mx = 0.0
    my = 0.0
    mz = 0.0
    aero = p[P_AERO_ON] != 0.0
    decay = p[P_DECAY_ON] != 0.0
    if aero or decay:
        rho = density_nb(alt, p)
        v_sq = mu / rad
        qdyn = 0.5 * rho * v_sq
        if not frozen:
            sx = math.copysign(1.0, r[0])
            sy = math.copysign(1.0, r[1])
            sz = math.copysign(1.0, r[2])
        ax, ay, az, s_tilde = aerodynamic_torque_signed_nb(
            r[0], r[1], r[2], sx, sy, sz, qdyn, p[P_C0S], p[P_KS], p[P_DELTA], p[P_DELTA + 1], p[P_DELTA + 2]
        )
        if aero:
            mx += ax
            my += ay
            mz += az
        if decay:
            g = mu / (rad * rad)
            sigma = p[P_C0S] * s_tilde / p[P_MASS]
            d7 = -2.0 * sigma * qdyn * math.sqrt(v_sq) / g
        else:
            d7 = 0.0
    else:
        d7 = 0.0
    if p[P_GG_ON] != 0.0:
        gx, gy, gz = gravity_gradient_torque_nb(r[6], r[7], r[8], p, omega0_sq, P_INERTIA)
        mx += gx
        my += gy
        mz += gz
    law = int(p[P_CONTROL_LAW])
    if law != CONTROL_NONE:
        cx, cy, cz = control_torque_nb(law, t, y, p[P_CONTROL:], r, wrx, wry, wrz, omega0)
        mx += cx
        my += cy
        mz += cz

    # gyroscopic term: M − ω × (I ω)
    hx = p[0] * wx + p[1] * wy + p[2] * wz
    hy = p[3] * wx + p[4] * wy + p[5] * wz
    hz = p[6] * wx + p[7] * wy + p[8] * wz
    tx = mx - (wy * hz - wz * hy)
    ty = my - (wz * hx - wx * hz)
    tz = mz - (wx * hy - wy * hx)
    j = P_INERTIA_INV
    d4 = p[j] * tx + p[j + 1] * ty + p[j + 2] * tz
    d5 = p[j + 3] * tx + p[j + 4] * ty + p[j + 5] * tz
    d6 = p[j + 6] * tx + p[j + 7] * ty + p[j + 8] * tz
    d8 = omega0
    return d0, d1, d2, d3, d4, d5, d6, d7, d8


def rhs(t: float, y: ArrayLike, p: FloatArray) -> FloatArray:
    """Python-callable wrapper of :func:`rhs_nb` returning a new array (for scipy's solvers).

    Parameters
    ----------
    t : float
        Time [s].
    y : array_like, shape (N_STATE,)
        State.
    p : numpy.ndarray
        Parameters.

    Returns
    -------
    numpy.ndarray, shape (N_STATE,)
        dy/dt.
    """
    out = np.empty(N_STATE)
    rhs_nb(float(t), np.ascontiguousarray(y, dtype=float), p, out)
    return out


def orbital_rate_rad_s(altitude_m: ArrayLike) -> FloatArray:
    """ω0 = sqrt(μ / (R_E + H)³) [rad/s] (docs/model.md#frames-and-angles).

    Parameters
    ----------
    altitude_m : array_like
        H [m].
    """
    return np.sqrt(MU_EARTH_M3_S2 / (R_EARTH_M + np.asarray(altitude_m, dtype=float)) ** 3)
