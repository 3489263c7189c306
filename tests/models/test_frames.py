"""Frames and attitude parameterisations (docs/model.md#frames-and-angles, docs/model.md#kinematics)."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from cubesat_res.models import frames

angle = st.floats(-math.pi, math.pi, allow_nan=False)
alpha_s = st.floats(0.0, math.pi, allow_nan=False)


@settings(max_examples=200, deadline=None)
@given(angle, alpha_s, angle)
def test_every_bij_matches_composition_of_three_rotations(psi, alpha, phi):
    # docs/model.md#frames-and-angles: B = A(φ) A(α) A(ψ); the printed b_ij must equal the matrix product to rounding (1e-14).
    b = frames.dcm_from_euler(psi, alpha, phi)
    direct = frames.rot_x(phi) @ frames.rot_y(alpha) @ frames.rot_x(psi)
    np.testing.assert_allclose(b, direct, atol=1e-14)
    # spot-check printed entries independently of the implementation (docs/model.md#frames-and-angles table)
    ca, sa, cp, sp, cf, sf = (
        math.cos(alpha),
        math.sin(alpha),
        math.cos(psi),
        math.sin(psi),
        math.cos(phi),
        math.sin(phi),
    )
    assert b[0, 2] == pytest.approx(-sa * cp, abs=1e-14)
    assert b[1, 1] == pytest.approx(cf * cp - ca * sf * sp, abs=1e-14)
    assert b[2, 1] == pytest.approx(-sf * cp - ca * cf * sp, abs=1e-14)


@settings(max_examples=200, deadline=None)
@given(angle, st.floats(1e-6, math.pi - 1e-6), angle)
def test_euler_quaternion_round_trip(psi, alpha, phi):
    # away from the singularity the angles come back to rounding (1e-9 rad: arctan2 of products near α→0)
    q = frames.quat_from_euler(psi, alpha, phi)
    assert np.linalg.norm(q) == pytest.approx(1.0, abs=1e-15)
    p2, a2, f2 = frames.euler_from_quat(q)
    assert a2 == pytest.approx(alpha, abs=1e-9)
    assert math.remainder(p2 - psi, 2 * math.pi) == pytest.approx(0.0, abs=1e-6 / max(math.sin(alpha), 1e-3))
    assert math.remainder(f2 - phi, 2 * math.pi) == pytest.approx(0.0, abs=1e-6 / max(math.sin(alpha), 1e-3))
    # the attitude itself always round-trips to rounding
    np.testing.assert_allclose(frames.dcm_from_euler(p2, a2, f2), frames.dcm_from_euler(psi, alpha, phi), atol=1e-12)


@pytest.mark.parametrize("alpha", [0.0, 1e-14, 1e-9, math.pi - 1e-9, math.pi])
@pytest.mark.parametrize("psi,phi", [(0.3, -1.1), (2.9, 0.4), (-1.0, 3.0)])
def test_round_trip_near_alpha_0_and_pi(alpha, psi, phi):
    # At α = 0, π only ψ ± φ is defined: the DCM must still come back exactly (1e-9, angle rounding).
    b = frames.dcm_from_euler(psi, alpha, phi)
    q = frames.quat_from_dcm(b)
    p2, a2, f2 = frames.euler_from_quat(q)
    assert a2 == pytest.approx(alpha, abs=1e-8)
    np.testing.assert_allclose(frames.dcm_from_euler(p2, a2, f2), b, atol=1e-9)


def test_quaternion_dcm_consistency_and_numba_matrix():
    rng = np.random.default_rng(1)
    q = rng.normal(size=(50, 4))
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    b = frames.dcm_from_quat(q)
    np.testing.assert_allclose(b @ np.swapaxes(b, 1, 2), np.broadcast_to(np.eye(3), b.shape), atol=1e-14)
    np.testing.assert_allclose(np.linalg.det(b), 1.0, atol=1e-14)
    q2 = frames.quat_from_dcm(b)
    # same rotation up to the sign of q
    np.testing.assert_allclose(np.abs(np.sum(q * q2, axis=1)), 1.0, atol=1e-14)
    for i in range(5):
        r = np.array(frames.body_to_traj_nb(*q[i])).reshape(3, 3)
        np.testing.assert_allclose(r, b[i].T, atol=1e-15)


def test_quaternion_rotation_maps_body_to_trajectory():
    # q of a +90° turn about Z_k: body x points along trajectory Y_k, so v_traj = R v_body.
    q = np.array([math.cos(math.pi / 4), 0.0, 0.0, math.sin(math.pi / 4)])
    r = frames.dcm_from_quat(q).T
    np.testing.assert_allclose(r @ [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], atol=1e-15)


@settings(max_examples=50, deadline=None)
@given(angle, st.floats(0.05, math.pi - 0.05), angle, st.floats(-0.1, 0.1), st.floats(-0.1, 0.1), st.floats(-0.1, 0.1))
def test_euler_rates_give_omega_rel(psi, alpha, phi, dpsi, dalpha, dphi):
    # docs/model.md#kinematics (P eq. 4, corrected): dB/dt = −[ω_rel×] B; central differences, tolerance 1e-7 rad/s
    # (h = 1e-4 s: truncation ~h² |ω|³ ≈ 1e-11, rounding ~1e-16/h = 1e-12).
    h = 1e-4
    bp = frames.dcm_from_euler(psi + dpsi * h, alpha + dalpha * h, phi + dphi * h)
    bm = frames.dcm_from_euler(psi - dpsi * h, alpha - dalpha * h, phi - dphi * h)
    b = frames.dcm_from_euler(psi, alpha, phi)
    w_skew = -((bp - bm) / (2 * h)) @ b.T
    w_fd = np.array([w_skew[2, 1], w_skew[0, 2], w_skew[1, 0]])
    w = frames.euler_rates_to_omega_rel(dpsi, dalpha, dphi, alpha, phi)
    np.testing.assert_allclose(w, w_fd, atol=1e-7)


def test_absolute_and_relative_rates_are_inverse():
    b = frames.dcm_from_euler(0.2, 0.5, -0.7)
    w_rel = np.array([0.01, -0.002, 0.003])
    w = frames.omega_absolute_from_rel(w_rel, b, 0.0011)
    np.testing.assert_allclose(frames.omega_rel_from_absolute(w, b, 0.0011), w_rel, atol=1e-18)
    # with ψ = φ = 0 the orbit normal is body y: ω_y = ω_rel,y + ω0 (docs/model.md#kinematics)
    b0 = frames.dcm_from_euler(0.0, 0.5, 0.0)
    assert frames.omega_absolute_from_rel(np.zeros(3), b0, 0.0011)[1] == pytest.approx(0.0011, abs=1e-18)


def test_trajectory_frame_rotation():
    # Z_k(u) turns toward X_k: dZ/du = X_k (docs/model.md#frames-and-angles: rotation about +Y_k at ω0)
    u, h = 0.7, 1e-6
    c = frames.trajectory_to_inertial
    dz = (c(u + h) @ [0, 0, 1] - c(u - h) @ [0, 0, 1]) / (2 * h)
    np.testing.assert_allclose(dz, c(u) @ [1, 0, 0], atol=1e-9)
