"""B-dot law and dipole field (Belokonov & Kramlikh 2022, eqs (3.2)–(3.4); docs/model.md#planar-model)."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from cubesat_res.constants import DIPOLE_B0_T, MU_EARTH_M3_S2, R_EARTH_M
from cubesat_res.models import magnetic_field
from cubesat_res.models.control_laws import bdot
from cubesat_res.models.frames import dcm_from_euler

vec = st.lists(st.floats(-1.0, 1.0), min_size=3, max_size=3).map(np.array)


@settings(max_examples=200, deadline=None)
@given(vec, vec, st.floats(1e2, 1e6), st.one_of(st.none(), st.floats(1e-3, 1.0)))
def test_ideal_bdot_never_adds_energy(w, b_dir, gain, limit):
    # ω·M ≤ 0 for the ideal law m = k ω × B (also with per-axis saturation, which keeps signs)
    omega = 0.2 * w  # up to ~11 °/s per axis [rad/s]
    b = 5e-5 * b_dir  # up to 50 µT per axis [T]
    m = bdot.ideal_bdot_dipole_Am2(omega, b, gain, limit)
    torque = bdot.magnetic_torque_Nm(m, b)
    assert float(omega @ torque) <= 1e-30  # exact in real arithmetic; 1e-30 allows for rounding at ~1e-12 N m·rad/s
    if limit is not None:
        assert np.all(np.abs(m) <= limit)


def test_aligned_field_closed_form():
    # the aligned dipole in trajectory axes is B0 (R/r)³ (sin i cos u, cos i, −2 sin i sin u) (module docstring)
    r = R_EARTH_M + 450e3
    w0 = math.sqrt(MU_EARTH_M3_S2 / r**3)
    t = np.linspace(0, 6000, 13)
    b, _ = magnetic_field.field_trajectory_frame_T(t, r, w0, 1.0, u0_rad=0.2)
    u = 0.2 + w0 * t
    k = DIPOLE_B0_T * (R_EARTH_M / r) ** 3
    ref = k * np.stack([math.sin(1.0) * np.cos(u), math.cos(1.0) * np.ones_like(u), -2 * math.sin(1.0) * np.sin(u)], -1)
    assert np.allclose(b, ref, rtol=1e-12, atol=1e-18)


@pytest.mark.parametrize("tilt", [0.0, magnetic_field.DIPOLE_LONGITUDE_RAD * 0 + 0.164])
def test_field_rate_is_derivative(tilt):
    # analytic Ḃ_t against central differences (h = 0.01 s: error ~1e-9 relative)
    r = R_EARTH_M + 400e3
    w0 = math.sqrt(MU_EARTH_M3_S2 / r**3)
    t = np.linspace(0, 9000, 7)
    f = lambda tt: magnetic_field.field_trajectory_frame_T(tt, r, w0, 0.9, 0.3, 0.5, tilt)
    num = (f(t + 0.01)[0] - f(t - 0.01)[0]) / 0.02
    assert np.allclose(f(t)[1], num, rtol=1e-6, atol=1e-6 * np.max(np.abs(num)))


def test_compiled_field_matches_numpy():
    # field_body_nb (for the spatial right-hand side) equals the vectorised model (rounding only)
    r = R_EARTH_M + 450e3
    w0 = math.sqrt(MU_EARTH_M3_S2 / r**3)
    cp = bdot.bdot_params(1e4, None, 0.9, 0.5, 0.3)
    B = dcm_from_euler(0.3, 1.1, -0.4)
    wrel = np.array([0.01, -0.02, 0.03])
    t, u = 1234.0, 0.7
    bt, btd = magnetic_field.field_trajectory_frame_T(t, r, w0, 0.9, u0_rad=u - w0 * t, raan_rad=0.5, tilt_rad=0.3)
    bb = B @ bt
    bbd = magnetic_field.field_rate_body_T_s(B @ btd, bb, wrel)
    out = bdot.field_body_nb(t, u, 450e3, cp, tuple(B.T.ravel()), *wrel, w0)
    assert np.allclose(out[:3], bb, rtol=1e-12, atol=1e-20)
    assert np.allclose(out[3:], bbd, rtol=1e-12, atol=1e-22)


def test_torque_free_body_loses_energy_monotonically():
    # a torque-free rigid body (spatial right-hand side with aerodynamics, gravity gradient and decay off) under
    # the ideal B-dot law: the kinetic energy never increases (ω·M ≤ 0) and falls substantially
    from scipy.integrate import solve_ivp

    from cubesat_res.models import dynamics, dynamics_inputs
    from cubesat_res.models.frames import body_to_traj_nb
    from cubesat_res.models.satellite import SatelliteParams

    inertia = np.diag([0.007, 0.029, 0.031])
    sat = SatelliteParams("t", 4.3, 0.3, 0.01, 3.0, 2.2, inertia, np.zeros(3))
    p = dynamics_inputs.build_params(
        sat,
        lambda h: np.full_like(np.asarray(h, float), 1e-12),
        (4.5e5, 4.5e5),
        aerodynamics=False,
        gravity_gradient=False,
        orbital_decay=False,
    )
    cp = bdot.bdot_params(5e4, 0.2, 1.2, ideal=True)
    y0 = dynamics_inputs.initial_state(0.2, 1.0, 0.3, np.radians([3.0, 8.0, -4.0]), 450e3)
    inv = np.linalg.inv(inertia)

    def fun(t, y):
        f = dynamics.rhs(t, y, p)
        w0 = math.sqrt(MU_EARTH_M3_S2 / (R_EARTH_M + y[7]) ** 3)
        r = body_to_traj_nb(*y[:4])
        wr = (y[4] - w0 * r[3], y[5] - w0 * r[4], y[6] - w0 * r[5])
        f[4:7] += inv @ np.array(bdot.bdot_torque_nb(t, y, cp, r, *wr, w0))
        return f

    sol = solve_ivp(fun, (0, 3000), y0, method="DOP853", rtol=1e-10, atol=1e-13, t_eval=np.linspace(0, 3000, 601))
    w = sol.y[4:7].T
    e = 0.5 * np.einsum("ni,ij,nj->n", w, inertia, w)
    assert np.all(np.diff(e) <= 1e-12 * e[0])  # monotone up to integration error
    assert e[-1] < 0.5 * e[0]


def test_planar_model_reaches_textbook_target():
    # the textbook's planar model (ideal law, aligned dipole, orbital field motion neglected): 10 → 0.005 °/s
    # with k = 42400 takes 5646 s in print; here it is reached within 1–3 orbits for i between 70° and 90°
    from cubesat_res.analysis.damping.bdot_runs import run_bdot_planar

    r = R_EARTH_M + 450e3
    w0 = math.sqrt(MU_EARTH_M3_S2 / r**3)
    for inc in (70.0, 90.0):
        run = run_bdot_planar(
            1.3e-6,
            2.8e-6,
            0.029,
            r,
            w0,
            math.radians(inc),
            math.radians(62.3),
            math.radians(10.0),
            42400.0,
            20000.0,
            target_rate_rad_s=math.radians(0.005),
            output_step_s=10.0,
        )
        assert run.time_to_target_s is not None and 3000.0 < run.time_to_target_s < 3 * 2 * math.pi / w0
        assert np.all(np.diff(run.energy_J) <= 1e-15)  # dE/dt = −k_d α'² ≤ 0


def test_compiled_seam_matches_scipy_path():
    """The B-dot branch of the compiled right-hand side (models.dynamics.control_torque_nb) against the
    scipy path (dynamics.rhs + I⁻¹ (m × B) added in Python): the same model integrated twice at
    rtol 1e-10 must agree to 1e-6 relative in |ω| over 1500 s of detumbling from 10 °/s."""
    from pathlib import Path

    from cubesat_res.analysis.damping.bdot_runs import run_bdot_spatial
    from cubesat_res.config import load_scenario

    sc = load_scenario(Path(__file__).resolve().parents[2] / "scenarios" / "damp-bdot-10deg-s.yaml")
    c = sc.control
    args = (
        sc.satellite.derived(),
        sc.environment,
        sc.orbit,
        sc.initial_state,
        c.gain,
        c.max_dipole_Am2,
        c.field.tilt_rad,
        1500.0,
    )
    a = run_bdot_spatial(*args, output_step_s=10.0, rtol=1e-10, atol=1e-12, integrator="compiled")
    b = run_bdot_spatial(*args, output_step_s=10.0, rtol=1e-10, atol=1e-12, integrator="scipy")
    assert a.t_s.shape == b.t_s.shape
    assert a.rate_rad_s[-1] < 0.5 * a.rate_rad_s[0]  # it does detumble
    np.testing.assert_allclose(a.rate_rad_s, b.rate_rad_s, rtol=1e-6)


def test_fixed_altitude_runs_use_the_density_at_the_orbit():
    """Regression: B-dot runs with orbital_decay false once tabulated the density at the top of the
    atmosphere model (1000 km) instead of at the orbit (450 km), switching the aerodynamic torque off.
    Both spatial analyses now build their parameters through analysis.simulate.spatial_params, and
    build_params refuses an ambiguous altitude range for a fixed-altitude run."""
    from pathlib import Path

    from cubesat_res.analysis.simulate.inputs import spatial_params
    from cubesat_res.config import load_scenario
    from cubesat_res.models import dynamics, dynamics_inputs

    sc = load_scenario(Path(__file__).resolve().parents[2] / "scenarios" / "damp-bdot-10deg-s.yaml")
    assert sc.environment.orbital_decay is False
    p = spatial_params(sc.satellite.derived(), sc.environment, sc.orbit.altitude_m)
    rho = float(sc.environment.atmosphere.density_function()(np.array([sc.orbit.altitude_m]))[0])
    assert int(p[dynamics.P_RHO_N]) == 1
    assert math.exp(p[dynamics.P_RHO_TABLE]) == pytest.approx(rho, rel=1e-12)
    with pytest.raises(ValueError, match="fixed altitude"):
        dynamics_inputs.build_params(
            sc.satellite.derived(), sc.environment.atmosphere.density_function(), (86e3, 1000e3), orbital_decay=False
        )
