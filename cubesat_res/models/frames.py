"""Frames and attitude parameterisations (docs/model.md#frames-and-angles; Barinova et al. 2021, Fig. 1 and eq. (4)).

Frames
------
- Trajectory frame ``OX_kY_kZ_k``: ``X_k`` along the orbital velocity, ``Z_k`` radially outward,
  ``Y_k = Z_k × X_k`` the orbit normal. It rotates about ``Y_k`` at the orbital rate ω0 with
  respect to the inertial frame; its orientation is the argument of latitude ``u``.
- Body frame ``Oxyz``: box edges, ``x`` the long axis.

Conventions
-----------
- ``B`` is the direction-cosine matrix trajectory → body: ``v_body = B @ v_traj``,
  ``B = A_x(φ) A_y(α) A_x(ψ)`` with the passive elementary rotations below
  (Belokonov & Kramlikh 2022, eq. (1.1); docs/model.md#frames-and-angles prints every ``b_ij``).
- Quaternion ``q = (w, x, y, z)`` (Hamilton, scalar first) of the body relative to the
  trajectory frame: the rotation matrix ``R(q)`` maps body components to trajectory components,
  ``v_traj = R(q) v_body``, so ``B = R(q)^T``. This is also the rotation of a Foxglove
  ``FrameTransform`` with parent ``trajectory`` and child ``body``.
- Kinematics: ``q' = ½ q ⊗ (0, ω_rel)`` with ω_rel the body rate relative to the trajectory
  frame in body axes.

The vectorised numpy functions accept arrays with any leading shape; the ``*_nb`` functions are
numba-compiled scalar versions for the right-hand side.
"""

from __future__ import annotations

import numpy as np

from cubesat_res.models.arrays import ArrayLike, FloatArray, Floats
from cubesat_res.models.jit import njit as njit  # re-exported: the models' compiled functions take it from here


def rot_x(angle_rad: ArrayLike) -> FloatArray:
    """Passive elementary rotation about x, ``A_x(θ)`` (Belokonov & Kramlikh 2022, eq. (1.1)).

    Parameters
    ----------
    angle_rad : array_like
        θ [rad].

    Returns
    -------
    numpy.ndarray, shape (..., 3, 3)
        ``[[1, 0, 0], [0, c, s], [0, −s, c]]``: components in the old frame → components in the
        frame turned by θ about x.
    """
    a = np.asarray(angle_rad, dtype=np.float64)
    c, s = np.cos(a), np.sin(a)
    one, zero = np.ones_like(a), np.zeros_like(a)
    return np.stack([np.stack([one, zero, zero], -1), np.stack([zero, c, s], -1), np.stack([zero, -s, c], -1)], -2)


def rot_y(angle_rad: ArrayLike) -> FloatArray:
    """Passive elementary rotation about y, ``A_y(θ) = [[c, 0, −s], [0, 1, 0], [s, 0, c]]``.

    Parameters
    ----------
    angle_rad : array_like
        θ [rad].

    Returns
    -------
    numpy.ndarray, shape (..., 3, 3)
    """
    a = np.asarray(angle_rad, dtype=np.float64)
    c, s = np.cos(a), np.sin(a)
    one, zero = np.ones_like(a), np.zeros_like(a)
    return np.stack([np.stack([c, zero, -s], -1), np.stack([zero, one, zero], -1), np.stack([s, zero, c], -1)], -2)


def dcm_from_euler(psi_rad: ArrayLike, alpha_rad: ArrayLike, phi_rad: ArrayLike) -> FloatArray:
    """DCM trajectory → body from the Euler angles (docs/model.md#frames-and-angles; Barinova et al. 2021, Fig. 1).

    Parameters
    ----------
    psi_rad : array_like
        Precession ψ about ``X_k`` [rad].
    alpha_rad : array_like
        Spatial angle of attack α about the intermediate y [rad].
    phi_rad : array_like
        Proper rotation φ about body x [rad].

    Returns
    -------
    numpy.ndarray, shape (..., 3, 3)
        ``B`` with ``v_body = B @ v_traj``; entries ``b_ij`` exactly as printed in docs/model.md#frames-and-angles.
    """
    psi, alpha, phi = np.broadcast_arrays(
        np.asarray(psi_rad, np.float64), np.asarray(alpha_rad, np.float64), np.asarray(phi_rad, np.float64)
    )
    ca, sa = np.cos(alpha), np.sin(alpha)
    cp, sp = np.cos(psi), np.sin(psi)
    cf, sf = np.cos(phi), np.sin(phi)
    b = np.empty(psi.shape + (3, 3))
    b[..., 0, 0] = ca
    b[..., 0, 1] = sa * sp
    b[..., 0, 2] = -sa * cp
    b[..., 1, 0] = sa * sf
    b[..., 1, 1] = cf * cp - ca * sf * sp
    b[..., 1, 2] = cf * sp + ca * sf * cp
    b[..., 2, 0] = sa * cf
    b[..., 2, 1] = -sf * cp - ca * cf * sp
    b[..., 2, 2] = -sf * sp + ca * cf * cp
    return b


def euler_from_dcm(dcm: ArrayLike) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Euler angles (ψ, α, φ) from the DCM trajectory → body (docs/model.md#frames-and-angles, inverse).

    ``α = arccos b11`` ∈ [0, π], ``ψ = atan2(b12, −b13)``, ``φ = atan2(b21, b31)``, both in (−π, π].
    At α = 0 or π the split between ψ and φ is undefined; then ψ = 0 is chosen and φ carries
    the whole rotation about x.

    Parameters
    ----------
    dcm : array_like, shape (..., 3, 3)
        ``B`` [-].

    Returns
    -------
    tuple of numpy.ndarray
        (ψ, α, φ) [rad].
    """
    b = np.asarray(dcm, dtype=np.float64)
    b11 = np.clip(b[..., 0, 0], -1.0, 1.0)
    # sin α from the off-diagonal entries is accurate near α = 0, π where arccos is not
    s_alpha = np.hypot(b[..., 1, 0], b[..., 2, 0])
    alpha = np.arctan2(s_alpha, b11)
    psi = np.arctan2(b[..., 0, 1], -b[..., 0, 2])
    phi = np.arctan2(b[..., 1, 0], b[..., 2, 0])
    singular = s_alpha < 1e-12
    if np.any(singular):
        # B = A_x(φ) A_y(0 or π) A_x(ψ) with ψ = 0 gives b22 = cos φ, b32 = −sin φ in both cases
        phi_sing = np.arctan2(-b[..., 2, 1], b[..., 1, 1])
        psi = np.where(singular, 0.0, psi)
        phi = np.where(singular, phi_sing, phi)
    return psi, alpha, phi


def dcm_from_quat(q: ArrayLike) -> FloatArray:
    """DCM trajectory → body ``B = R(q)^T`` from the quaternion of the body in the trajectory frame.

    Parameters
    ----------
    q : array_like, shape (..., 4)
        (w, x, y, z) [-]; normalised here.

    Returns
    -------
    numpy.ndarray, shape (..., 3, 3)
        ``B`` [-].
    """
    qn: FloatArray = np.asarray(q, dtype=np.float64)
    qn = qn / np.linalg.norm(qn, axis=-1, keepdims=True)
    w, x, y, z = qn[..., 0], qn[..., 1], qn[..., 2], qn[..., 3]
    r = np.empty(qn.shape[:-1] + (3, 3))
    r[..., 0, 0] = 1 - 2 * (y * y + z * z)
    r[..., 0, 1] = 2 * (x * y - w * z)
    r[..., 0, 2] = 2 * (x * z + w * y)
    r[..., 1, 0] = 2 * (x * y + w * z)
    r[..., 1, 1] = 1 - 2 * (x * x + z * z)
    r[..., 1, 2] = 2 * (y * z - w * x)
    r[..., 2, 0] = 2 * (x * z - w * y)
    r[..., 2, 1] = 2 * (y * z + w * x)
    r[..., 2, 2] = 1 - 2 * (x * x + y * y)
    return np.swapaxes(r, -1, -2)


def quat_from_dcm(dcm: ArrayLike) -> FloatArray:
    """Quaternion (w, x, y, z) of the body in the trajectory frame from ``B`` (Shepperd's method).

    Parameters
    ----------
    dcm : array_like, shape (..., 3, 3)
        ``B`` trajectory → body [-].

    Returns
    -------
    numpy.ndarray, shape (..., 4)
        Unit quaternion with w ≥ 0.
    """
    r = np.swapaxes(np.asarray(dcm, dtype=np.float64), -1, -2)  # R = B^T, body → trajectory
    shape = r.shape[:-2]
    r = r.reshape((-1, 3, 3))
    tr = r[:, 0, 0] + r[:, 1, 1] + r[:, 2, 2]
    cand = np.stack([tr, r[:, 0, 0], r[:, 1, 1], r[:, 2, 2]], -1)
    k = np.argmax(cand, axis=-1)
    q = np.empty((r.shape[0], 4))
    for i in range(4):
        m = k == i
        if not np.any(m):
            continue
        rr = r[m]
        if i == 0:
            s = 2.0 * np.sqrt(1.0 + tr[m])
            q[m] = np.stack(
                [
                    0.25 * s,
                    (rr[:, 2, 1] - rr[:, 1, 2]) / s,
                    (rr[:, 0, 2] - rr[:, 2, 0]) / s,
                    (rr[:, 1, 0] - rr[:, 0, 1]) / s,
                ],
                -1,
            )
        elif i == 1:
            s = 2.0 * np.sqrt(max_(1.0 + rr[:, 0, 0] - rr[:, 1, 1] - rr[:, 2, 2]))
            q[m] = np.stack(
                [
                    (rr[:, 2, 1] - rr[:, 1, 2]) / s,
                    0.25 * s,
                    (rr[:, 0, 1] + rr[:, 1, 0]) / s,
                    (rr[:, 0, 2] + rr[:, 2, 0]) / s,
                ],
                -1,
            )
        elif i == 2:
            s = 2.0 * np.sqrt(max_(1.0 + rr[:, 1, 1] - rr[:, 0, 0] - rr[:, 2, 2]))
            q[m] = np.stack(
                [
                    (rr[:, 0, 2] - rr[:, 2, 0]) / s,
                    (rr[:, 0, 1] + rr[:, 1, 0]) / s,
                    0.25 * s,
                    (rr[:, 1, 2] + rr[:, 2, 1]) / s,
                ],
                -1,
            )
        else:
            s = 2.0 * np.sqrt(max_(1.0 + rr[:, 2, 2] - rr[:, 0, 0] - rr[:, 1, 1]))
            q[m] = np.stack(
                [
                    (rr[:, 1, 0] - rr[:, 0, 1]) / s,
                    (rr[:, 0, 2] + rr[:, 2, 0]) / s,
                    (rr[:, 1, 2] + rr[:, 2, 1]) / s,
                    0.25 * s,
                ],
                -1,
            )
    q = q / np.linalg.norm(q, axis=-1, keepdims=True)
    q = np.where(q[:, :1] < 0.0, -q, q)
    return q.reshape(shape + (4,))


def max_(x: ArrayLike) -> FloatArray:
    """``max(x, 0)`` elementwise (guards a square root against rounding) [-]."""
    out: FloatArray = np.maximum(x, 0.0)
    return out


def quat_from_euler(psi_rad: ArrayLike, alpha_rad: ArrayLike, phi_rad: ArrayLike) -> FloatArray:
    """Quaternion (w, x, y, z) of the body in the trajectory frame from (ψ, α, φ) [rad].

    Returns
    -------
    numpy.ndarray, shape (..., 4)
    """
    return quat_from_dcm(dcm_from_euler(psi_rad, alpha_rad, phi_rad))


def euler_from_quat(q: ArrayLike) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Euler angles (ψ, α, φ) [rad] from the quaternion (w, x, y, z) of the body in the trajectory frame."""
    return euler_from_dcm(dcm_from_quat(q))


def trajectory_to_inertial(u_rad: ArrayLike) -> FloatArray:
    """Rotation matrix trajectory → inertial (orbit-plane) components, ``v_i = C(u) v_traj``.

    The trajectory frame turns about ``Y_k`` by the argument of latitude ``u`` (its angular
    velocity is +ω0 ``Y_k``, since ``dZ_k/dt = ω0 X_k``). At u = 0 both frames coincide.

    Parameters
    ----------
    u_rad : array_like
        Argument of latitude u [rad].

    Returns
    -------
    numpy.ndarray, shape (..., 3, 3)
        ``C(u) = A_y(u)^T``.
    """
    return np.swapaxes(rot_y(u_rad), -1, -2)


def omega_rel_from_absolute(omega_body_rad_s: ArrayLike, dcm: ArrayLike, omega0_rad_s: ArrayLike) -> FloatArray:
    """Body rate relative to the trajectory frame, ``ω_rel = ω − ω0 (b12, b22, b32)`` (docs/model.md#kinematics).

    Parameters
    ----------
    omega_body_rad_s : array_like, shape (..., 3)
        Absolute body rate ω, body axes [rad/s].
    dcm : array_like, shape (..., 3, 3)
        ``B`` trajectory → body [-].
    omega0_rad_s : array_like, shape (...)
        Orbital rate ω0 [rad/s].

    Returns
    -------
    numpy.ndarray, shape (..., 3)
        ω_rel, body axes [rad/s].
    """
    b = np.asarray(dcm, dtype=np.float64)
    return np.asarray(omega_body_rad_s, np.float64) - np.asarray(omega0_rad_s, np.float64)[..., None] * b[..., :, 1]


def omega_absolute_from_rel(omega_rel_rad_s: ArrayLike, dcm: ArrayLike, omega0_rad_s: ArrayLike) -> FloatArray:
    """Absolute body rate ``ω = ω_rel + ω0 (b12, b22, b32)`` [rad/s], body axes (docs/model.md#kinematics)."""
    b = np.asarray(dcm, dtype=np.float64)
    return np.asarray(omega_rel_rad_s, np.float64) + np.asarray(omega0_rad_s, np.float64)[..., None] * b[..., :, 1]


def euler_rates_to_omega_rel(
    psi_dot: Floats, alpha_dot: Floats, phi_dot: Floats, alpha_rad: Floats, phi_rad: Floats
) -> FloatArray:
    """ω_rel in body axes from the Euler-angle rates (Barinova et al. 2021, eq. (4), corrected in docs/model.md#kinematics).

    Parameters
    ----------
    psi_dot, alpha_dot, phi_dot : array_like
        ψ', α', φ' [rad/s].
    alpha_rad, phi_rad : array_like
        α, φ [rad].

    Returns
    -------
    numpy.ndarray, shape (..., 3)
        ``(ψ' cos α + φ', ψ' sin α sin φ + α' cos φ, ψ' sin α cos φ − α' sin φ)`` [rad/s].
    """
    ca, sa = np.cos(alpha_rad), np.sin(alpha_rad)
    cf, sf = np.cos(phi_rad), np.sin(phi_rad)
    return np.stack(
        [psi_dot * ca + phi_dot, psi_dot * sa * sf + alpha_dot * cf, psi_dot * sa * cf - alpha_dot * sf], -1
    )


@njit(cache=True)
def body_to_traj_nb(
    qw: float, qx: float, qy: float, qz: float
) -> tuple[float, float, float, float, float, float, float, float, float]:
    """Rotation matrix ``R(q)`` body → trajectory (= ``B^T``), scalar numba version.

    Parameters
    ----------
    qw, qx, qy, qz : float
        Quaternion of the body in the trajectory frame [-], normalised here.

    Returns
    -------
    tuple of 9 floats
        ``R`` row-major. Row 0 = ``e_v`` = (b11, b21, b31) (flow direction in body axes), row 1 =
        (b12, b22, b32) (orbit normal in body axes), row 2 = ``e_r`` = (b13, b23, b33) (local vertical).
    """
    s = 2.0 / (qw * qw + qx * qx + qy * qy + qz * qz)
    r00 = 1.0 - s * (qy * qy + qz * qz)
    r01 = s * (qx * qy - qw * qz)
    r02 = s * (qx * qz + qw * qy)
    r10 = s * (qx * qy + qw * qz)
    r11 = 1.0 - s * (qx * qx + qz * qz)
    r12 = s * (qy * qz - qw * qx)
    r20 = s * (qx * qz - qw * qy)
    r21 = s * (qy * qz + qw * qx)
    r22 = 1.0 - s * (qx * qx + qy * qy)
    return r00, r01, r02, r10, r11, r12, r20, r21, r22
