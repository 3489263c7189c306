"""An independent implementation of docs/model.md#frames-and-angles, docs/model.md#kinematics, docs/model.md#mass-properties-and-torques against the compiled model.

The reference below is written from docs/model.md alone, deliberately unlike ``models/dynamics.py``: the
state is the DCM B (trajectory → body, built from docs/model.md's printed b_ij) and the absolute rate;
B' = −[ω_rel×] B with ω_rel = ω − ω0 (b12, b22, b32); torques c0 q S S̃ (Δ × e_v) with
e_v = B[:, 0] and 3 ω0² e_r × (I e_r) with e_r = B[:, 2]; scipy's DOP853 at fixed altitude.
Sharing nothing with the package but the density, it checks every convention (Euler angles, the
rate frame, the torque signs, the flow and vertical directions) on the paper's cases, where the
motion is strongly nonlinear (Fig. 7 resonant growth, Fig. 10 with φ0 = 45°, Iy ≠ Iz and rates on
two axes).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from cubesat_res.models import dynamics_inputs as dyn_in
from cubesat_res.models import frames
from cubesat_res.models.atmosphere import ussa76_density
from cubesat_res.models.satellite import SatelliteParams
from cubesat_res.numerics.integrate import integrate_dopri853

pytestmark = pytest.mark.slow  # five 1 s runs of an independent DCM model

MU = 3.986004418e14  # [m^3/s^2] docs/model.md#constants (written out: the reference shares no constants module)
RE = 6.371e6  # [m] docs/model.md#constants


def reference_alpha(h_m, alpha0, phi0, psi0, w_rel0, inertia, delta, t_eval):
    r = RE + h_m
    w0 = math.sqrt(MU / r**3)
    q = 0.5 * float(ussa76_density(h_m)) * MU / r
    c0, s, ks = 2.2, 0.01, 3.28
    ca, sa, cf, sf, cp, sp = (
        math.cos(alpha0),
        math.sin(alpha0),
        math.cos(phi0),
        math.sin(phi0),
        math.cos(psi0),
        math.sin(psi0),
    )
    b = np.array(
        [
            [ca, sa * sp, -sa * cp],  # docs/model.md#frames-and-angles, as printed
            [sa * sf, cf * cp - ca * sf * sp, cf * sp + ca * sf * cp],
            [sa * cf, -sf * cp - ca * cf * sp, -sf * sp + ca * cf * cp],
        ]
    )
    w = np.asarray(w_rel0) + w0 * b[:, 1]
    inv = np.linalg.inv(inertia)

    def rhs(t, y):
        bb = y[:9].reshape(3, 3)
        om = y[9:]
        wr = om - w0 * bb[:, 1]
        skew = np.array([[0, -wr[2], wr[1]], [wr[2], 0, -wr[0]], [-wr[1], wr[0], 0]])
        ev, er = bb[:, 0], bb[:, 2]
        st = abs(ev[0]) + ks * (abs(ev[1]) + abs(ev[2]))
        m = c0 * q * s * st * np.cross(delta, ev) + 3 * w0**2 * np.cross(er, inertia @ er)
        return np.concatenate([(-skew @ bb).ravel(), inv @ (m - np.cross(om, inertia @ om))])

    sol = solve_ivp(
        rhs, (0.0, t_eval[-1]), np.concatenate([b.ravel(), w]), method="DOP853", rtol=1e-11, atol=1e-13, t_eval=t_eval
    )
    assert sol.success
    return np.arccos(np.clip(sol.y[0], -1.0, 1.0))


CASES = [
    # (name, H km, α0°, φ0°, ψ0°, ω_rel °/s, Iy, Iz, Δz)
    ("Fig. 7 fixed", 312.5, 30.0, 0.0, 0.0, (0.35, 0.0, 0.0), 0.014, 0.014, 0.0),
    ("Fig. 4 fixed", 319.0, 30.0, 0.0, 0.0, (0.6, 0.0, 0.25), 0.014, 0.014, 0.0),
    ("Fig. 10 fixed", 296.8, 20.0, 45.0, 0.0, (0.3, 0.0, 0.3), 0.0125, 0.0155, 0.0),
    ("Fig. 8 fixed, ψ0 = 20°", 324.0, 25.0, 0.0, 20.0, (0.12, 0.05, -0.03), 0.014, 0.014, 0.005),
]


@pytest.mark.parametrize("name,h_km,a0,f0,p0,w,iy,iz,dz", CASES, ids=[c[0] for c in CASES])
def test_compiled_model_matches_independent_dcm_model(name, h_km, a0, f0, p0, w, iy, iz, dz):
    inertia = np.diag([0.004, iy, iz])
    delta = np.array([0.05, 0.0, dz])
    sat = SatelliteParams("SamSat-218D", 1.8, 0.328, 0.01, 3.28, 2.2, inertia, delta)
    h = h_km * 1e3
    t_end = 3000.0
    p = dyn_in.build_params(sat, ussa76_density, (h, h), orbital_decay=False)  # fixed altitude: density at h
    y0 = dyn_in.initial_state(math.radians(p0), math.radians(a0), math.radians(f0), np.radians(w), h)
    ours = integrate_dopri853(p, y0, 0.0, t_end, rtol=1e-11, atol=1e-14, output_step_s=10.0)
    a_ours = frames.euler_from_quat(ours.y[:, 0:4])[1]
    a_ref = reference_alpha(
        h, math.radians(a0), math.radians(f0), math.radians(p0), np.radians(w), inertia, delta, ours.t_s
    )
    # Tolerance 1e-4°: both integrate the same equations at rtol 1e-11 (the agreement seen is ~1e-7° over
    # 3000 s of motions spanning 20–42°); a convention error (a transposed DCM, a sign of Δ, a rate frame)
    # shows up as degrees within the first minutes.
    assert np.degrees(np.max(np.abs(a_ours - a_ref))) < 1e-4, name
    assert np.degrees(np.ptp(a_ref)) > 5.0  # a case that actually moves
