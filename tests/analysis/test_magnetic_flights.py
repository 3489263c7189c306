"""The satellite's magnetic elements in the spatial flights of ``damp`` (B-dot) and ``reorient --fly spatial``.

Both are set up by the one builder of ``simulate`` (:func:`cubesat_res.analysis.simulate.inputs.run_inputs`): without
magnetic elements the flights are bit for bit what they were before it (the parameters built as they used to be, and
values recorded on the tree before the change); with a residual dipole the flight differs from the one without by the
dipole's torque m × B alone (a hand integration: the flight without it plus I⁻¹ (m × B) of a numpy dipole field); with
hysteresis rods both commands run from the CLI, the rods' flux densities as states after the 9 attitude entries.
"""

from __future__ import annotations

import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from cubesat_res.analysis.damping import bdot as bdot_analysis
from cubesat_res.analysis.reorient import flight as rs
from cubesat_res.analysis.reorient.plan import analyse, reorient_problem
from cubesat_res.analysis.simulate import inputs as si
from cubesat_res.analysis.simulate import run as sm
from cubesat_res.analysis.simulate.types import SpatialRun
from cubesat_res.config import load_scenario, with_overrides
from cubesat_res.constants import R_EARTH_M
from cubesat_res.models import dynamics as dyn
from cubesat_res.models import dynamics_inputs as dyn_in
from cubesat_res.models.control_laws.bdot import bdot_params
from cubesat_res.models.control_laws.pitch_table import N_TABLE_PARAMS, append_torque_table
from cubesat_res.models.frames import dcm_from_quat
from cubesat_res.models.magnetic_field import field_trajectory_frame_T

ROOT = Path(__file__).resolve().parents[2]
SCEN = ROOT / "scenarios"
DEG = math.pi / 180.0
TARGET = 0.005 * DEG  # the damp scenario's target rate [rad/s]


def _with(sc, **changes):
    return with_overrides(sc, changes, sc.name)


def _bdot_scenario(duration_s=1500.0, **changes):
    sc = load_scenario(SCEN / "damp-bdot-10deg-s.yaml")
    return with_overrides(sc, {"simulation.duration_s": duration_s, **changes}, sc.name)


def _dipole_design(dipole_Am2):
    x, y, z = dipole_Am2
    return {
        "satellite.magnetic": {"residual_dipole_Am2": {"x": x, "y": y, "z": z}},
        "environment.magnetic_field": {"model": "dipole"},  # the B-dot law's field too (control.field: dipole, tilt 0)
    }


def _bdot_run(sc, inclination_rad=None):
    run, _ = bdot_analysis._bdot_runs(sc, float(sc.control.gain), inclination_rad, sc.simulation.duration_s, TARGET)
    return run


def _bdot_params_as_before(sc, inclination_rad):
    """The B-dot run's parameters and initial state built as ``run_bdot_spatial`` built them before the one builder."""
    c = sc.control
    cp = bdot_params(c.gain, c.max_dipole_Am2, inclination_rad, sc.orbit.raan_rad, c.field.tilt_rad)
    p = si.spatial_params(
        sc.satellite.derived(), sc.environment, sc.orbit.altitude_m, control_law="bdot", control_params=cp
    )
    return p, sm.initial_state_y0(sc.initial_state, sc.orbit, alpha_rate=False)


def _field_body_T(t_s, y, inclination_rad, raan_rad=0.0):
    """The centred-dipole field (tilt 0) in body axes at the states ``y`` (n, ≥ 9) [T]: numpy, independent of the
    compiled field (:func:`cubesat_res.models.magnetic_field.field_trajectory_frame_T` at the states' own u and H)."""
    out = np.empty((t_s.size, 3))
    for k, (t, yk) in enumerate(zip(t_s, y)):
        r = R_EARTH_M + yk[dyn.IDX_ALT]
        w0 = float(dyn.orbital_rate_rad_s(yk[dyn.IDX_ALT]))
        b_traj, _ = field_trajectory_frame_T(t, r, w0, inclination_rad, yk[dyn.IDX_U] - w0 * t, raan_rad)
        out[k] = dcm_from_quat(yk[0:4]) @ b_traj
    return out


def _hand_flight(p_off, y0, t_s, dipole_Am2, inertia, inclination_rad, rtol):
    """The flight without magnetic elements (``p_off``, its control law compiled in) plus I⁻¹ (m × B) in Python."""
    inv = np.linalg.inv(inertia)
    m = np.asarray(dipole_Am2, dtype=float)

    def fun(t, y):
        f = dyn.rhs(t, y, p_off)
        b = _field_body_T(np.array([t]), y[None, :], inclination_rad)[0]
        f[4:7] += inv @ np.cross(m, b)
        return f

    sol = solve_ivp(fun, (0.0, float(t_s[-1])), y0, method="DOP853", rtol=rtol, atol=1e-13, t_eval=t_s)
    assert sol.success
    return sol.y.T


# ------------------------------------------------------------------------------------------------------------------
# (a) no magnetic elements: bit for bit as before
# ------------------------------------------------------------------------------------------------------------------
#: Final states recorded on the tree before the one builder (commit b7b93f9): damp-bdot-10deg-s over 1500 s at its
#: own settings, and reorient-appendix-b-all's inverse and time-optimal flights at w_x = 0.5 deg/s.
MAIN_BDOT_END = [
    0.43137009865121023,
    -0.4579269752521725,
    -0.7771751684332919,
    -0.014882290298140661,
    0.003611973692210407,
    0.04454499647507805,
    0.016344173731836272,
    450000.0,
    1.6810788050284247,
]
MAIN_REORIENT_END = {
    "inverse": [
        0.22311900478213834,
        -0.865875333022699,
        0.1663451127925542,
        0.4157007575930586,
        0.008726646259971937,
        -0.02236923462977334,
        0.016041183203667243,
        415000.0,
        1.5811611705000512,
    ],
    "time-optimal": [
        -0.2119181654082795,
        0.92329245168667,
        -0.2453347330008429,
        0.20599176669547908,
        0.008726646259971485,
        -0.030149726741529312,
        0.08041174982875864,
        415000.0,
        0.5500915992327756,
    ],
}
# Against the recorded values: 1e-10 relative, not ==, because another numpy / numba / LLVM (CI's lowest-versions
# lane) may round the last digits differently; on the machine that recorded them the runs matched bit for bit. The
# equality asserted (assert_array_equal) is with the parameters built as before, in the same process.
MAIN_RTOL = 1e-10


def test_bdot_without_magnetic_elements_is_unchanged():
    sc = _bdot_scenario()
    assert si.scenario_magnetics(sc) is None
    run = _bdot_run(sc)
    assert run.y.shape == (301, dyn.N_STATE) and run.magnetic_torque_Nm is None
    p, y0 = _bdot_params_as_before(sc, sc.orbit.inclination_rad)
    sim = sc.simulation
    before = sm.integrate(SpatialRun(p, y0, sim.duration_s, sim.output_step_s, sim.rtol, sim.atol))
    np.testing.assert_array_equal(run.t_s, before.t_s)
    np.testing.assert_array_equal(run.y, before.y)
    np.testing.assert_allclose(run.y[-1], MAIN_BDOT_END, rtol=MAIN_RTOL, atol=0.0)


@pytest.fixture(scope="module")
def reorient_all():
    sc = load_scenario(SCEN / "reorient-appendix-b-all.yaml")
    return sc, analyse(reorient_problem(sc), "all")


@pytest.mark.parametrize("method", ["inverse", "time-optimal"])
def test_reorient_flights_without_magnetic_elements_are_unchanged(reorient_all, method):
    sc, planar = reorient_all
    setup = rs.setup_from_scenario(sc, 0.5 * DEG)
    assert setup.magnetics is None
    p, r = planar.problem, planar.methods[method]
    f = rs.fly_method(setup, p, r)
    assert f.y.shape[1] == dyn.N_STATE and f.magnetic_torque_Nm is None
    if method == "inverse":  # the parameters as fly_method built them before the one builder
        u, t0, dt = rs._torque_table(p, r)
        base = si.spatial_params(
            setup.sat,
            setup.environment,
            setup.altitude_m,
            control_law="pitch-table",
            control_params=np.zeros(N_TABLE_PARAMS),
        )
        params = append_torque_table(base, dyn.P_CONTROL, u, t0, dt)
        y0 = dyn_in.initial_state(0.0, p.alpha0_rad, 0.0, [0.5 * DEG, p.rate0_rad_s, 0.0], setup.altitude_m)
        T = float(r.duration_s)
        before = sm.integrate(
            SpatialRun(params, y0, T, T / rs.OUTPUT_SAMPLES, rs.RTOL, rs.ATOL), chunk_s=max(T, 1.0), end_sample=True
        )
        np.testing.assert_array_equal(f.t_s, before.t_s)
        np.testing.assert_array_equal(f.y, before.y)
    np.testing.assert_allclose(f.y[-1], MAIN_REORIENT_END[method], rtol=MAIN_RTOL, atol=0.0)


# ------------------------------------------------------------------------------------------------------------------
# (b) a residual dipole: the flight differs by m × B
# ------------------------------------------------------------------------------------------------------------------
def test_bdot_with_a_residual_dipole_adds_its_torque():
    """damp's B-dot run of a design with a 0.01 A m^2 residual dipole along z: its torque history is m × B at the
    flight's own states, and the flight is the flight without it plus I⁻¹ (m × B) integrated by hand."""
    m = (0.0, 0.0, 0.01)
    # 600 s at rtol 1e-10: the run and its hand integration agree to ~1e-8 of |ω|, the dipole moves ω by ~0.8 of it
    off = _bdot_scenario(600.0, **{"simulation.rtol": 1e-10, "simulation.atol": 1e-12})
    dip = _with(off, **_dipole_design(m))
    run_off, run = _bdot_run(off), _bdot_run(dip)
    incl = dip.orbit.inclination_rad
    assert run.y.shape == run_off.y.shape == (121, dyn.N_STATE)  # a dipole adds no state
    # the torque history: m × B of a numpy dipole field at the saved states (1e-9 relative: rounding of the
    # differences of ω̇ that torques_along takes, the gyroscopic term ~1e3 times the torque)
    tau = np.cross(np.asarray(m), _field_body_T(run.t_s, run.y, incl))
    np.testing.assert_allclose(run.magnetic_torque_Nm, tau, rtol=1e-9, atol=1e-9 * np.max(np.abs(tau)))
    # the flight: the no-dipole parameters plus I⁻¹ (m × B) by hand (scipy DOP853 at rtol 1e-11)
    p_off, y0 = _bdot_params_as_before(dip, incl)
    hand = _hand_flight(p_off, y0, run.t_s, m, np.asarray(dip.satellite.derived().inertia_kg_m2), incl, 1e-11)
    w, w_hand, w_off = (a[:, 4:7] for a in (run.y, hand, run_off.y))
    scale = np.max(np.linalg.norm(w, axis=1))
    # 1e-7 of |ω|: two integrations (rtol 1e-10 and 1e-11) of the same model with the law's saturation kinks
    # (observed 8e-9); the dipole's effect is ~0.8 of |ω| (asserted > 1e-2, 1e5 times the tolerance)
    assert np.max(np.abs(w - w_hand)) < 1e-7 * scale
    assert np.max(np.abs(w - w_off)) > 1e-2 * scale


def test_bdot_sweep_takes_the_field_at_its_inclination():
    """The inclination sweep's runs: the dipole acts in the field of the swept orbit, not the scenario's."""
    m = (0.0, 0.01, 0.0)
    sc = _with(_bdot_scenario(100.0), **_dipole_design(m))
    run = _bdot_run(sc, 90.0 * DEG)
    tau = np.cross(np.asarray(m), _field_body_T(run.t_s, run.y, 90.0 * DEG))
    # 1e-9 relative: as above
    np.testing.assert_allclose(run.magnetic_torque_Nm, tau, rtol=1e-9, atol=1e-9 * np.max(np.abs(tau)))


@pytest.fixture(scope="module")
def time_optimal_scenario():
    sc = load_scenario(SCEN / "reorient-appendix-b-time-optimal.yaml")
    return sc, analyse(reorient_problem(sc), "inverse")


def test_reorient_flight_with_a_residual_dipole_adds_its_torque(time_optimal_scenario):
    """reorient --fly spatial (inverse, open loop) of a design with a 1e-4 A m^2 residual dipole along z: the torque
    history is m × B at the flight's states and the flight is the one without it plus I⁻¹ (m × B) by hand."""
    sc0, planar = time_optimal_scenario
    m = (0.0, 0.0, 1e-4)
    sc = _with(sc0, **_dipole_design(m))
    p, r = planar.problem, planar.methods["inverse"]
    off = rs.fly_method(rs.setup_from_scenario(sc0), p, r, samples=400)
    f = rs.fly_method(rs.setup_from_scenario(sc), p, r, samples=400)
    incl = sc.orbit.inclination_rad
    assert f.y.shape == off.y.shape == (401, dyn.N_STATE)
    tau = np.cross(np.asarray(m), _field_body_T(f.t_s, f.y, incl))
    np.testing.assert_allclose(f.magnetic_torque_Nm, tau, rtol=1e-9, atol=1e-9 * np.max(np.abs(tau)))  # as above
    # the no-dipole parameters (the program's torque table compiled in) plus I⁻¹ (m × B) by hand
    u, t0, dt = rs._torque_table(p, r)
    setup = rs.setup_from_scenario(sc0)
    base = si.spatial_params(
        setup.sat,
        setup.environment,
        setup.altitude_m,
        control_law="pitch-table",
        control_params=np.zeros(N_TABLE_PARAMS),
    )
    p_off = append_torque_table(base, dyn.P_CONTROL, u, t0, dt)
    hand = _hand_flight(p_off, off.y[0], f.t_s, m, np.asarray(setup.sat.inertia_kg_m2), incl, 1e-10)
    w, w_hand, w_off = (a[:, 4:7] for a in (f.y, hand, off.y))
    scale = np.max(np.linalg.norm(w, axis=1))
    # 1e-7 of |ω|: two integrations (rtol 1e-10) of a program tabulated on 20001 nodes, its kinks (observed 2e-8);
    # the dipole's effect is ~5e-2 of |ω| (asserted > 1e-2, 1e5 times the tolerance)
    assert np.max(np.abs(w - w_hand)) < 1e-7 * scale
    assert np.max(np.abs(w - w_off)) > 1e-2 * scale


# ------------------------------------------------------------------------------------------------------------------
# (c) hysteresis rods: their states pass through, and both commands run from the CLI
# ------------------------------------------------------------------------------------------------------------------
RODS = [
    {"axis": "y", "length_m": 0.095, "diameter_m": 0.001, "material": "hymu80"},
    {"axis": "z", "length_m": 0.095, "diameter_m": 0.001, "material": "hymu80"},
]


def test_rods_are_states_of_the_bdot_run_and_the_reorient_flight(time_optimal_scenario):
    sc = _with(_bdot_scenario(300.0), **{"satellite.magnetic": {"rods": RODS}})
    run = _bdot_run(sc)
    assert run.y.shape == (61, dyn.N_STATE + 2)
    assert np.all(np.ptp(run.y[:, dyn.N_STATE :], axis=0) > 1e-3)  # the tumbling body moves each rod's B [T]
    assert run.magnetic_torque_Nm.shape == (61, 3) and np.max(np.abs(run.magnetic_torque_Nm)) > 0.0
    sc0, planar = time_optimal_scenario
    sc_r = _with(sc0, **{"satellite.magnetic": {"rods": RODS[:1]}})
    f = rs.fly_method(rs.setup_from_scenario(sc_r), planar.problem, planar.methods["inverse"], samples=200)
    assert f.y.shape == (201, dyn.N_STATE + 1)
    assert f.pitch_rad.shape == f.t_s.shape == (201,) and np.all(np.isfinite(f.pitch_rad))
    assert np.ptp(f.y[:, dyn.N_STATE]) > 1e-3


SATELLITE_WITH_RODS = """\
satellite:
  name: appendix-b-rods
  mass_kg: 2.0
  length_m: 0.3
  reference_area_m2: 0.01
  side_area_ratio: 3.0
  drag_coefficient: 2.2
  inertia_kg_m2: {xx: 0.004, yy: 0.01975, zz: 0.01975}
  com_offset_m: {x: 0.06}
  magnetic:
    residual_dipole_Am2: {x: 0.0, y: 0.0, z: 1.0e-5}
    rods:
      - {axis: y, length_m: 0.05, diameter_m: 1.0e-4, material: hymu80}
      - {axis: z, length_m: 0.05, diameter_m: 1.0e-4, material: hymu80}
"""


def _cli(*args):
    return subprocess.run([sys.executable, "-m", "cubesat_res.cli", *map(str, args)], capture_output=True, text=True)


@pytest.mark.slow  # > 2 s (a subprocess, a Dask cluster or a long run); CI runs it
def test_cli_damp_with_rods(tmp_path):
    path = tmp_path / "damp-rods.yaml"
    path.write_text(
        "name: damp-rods\n"
        + SATELLITE_WITH_RODS
        + (
            "orbit: {altitude_km: 450, inclination_deg: 51.6}\n"
            "environment: {atmosphere: {model: ussa76}, orbital_decay: false}\n"
            "initial_state: {alpha_deg: 62.3, rates_deg_s: {x: 0.0, y: 10.0, z: 0.0}}\n"
            "control: {mode: bdot, gain: 42400, max_dipole_Am2: 0.2, field: {model: dipole, tilt_deg: 0}}\n"
            "simulation: {duration_s: 300, output_step_s: 5, rtol: 1.0e-9, atol: 1.0e-10}\n"
        )
    )
    done = _cli("damp", path, "--out", tmp_path / "out", "--no-plots")
    assert done.returncode == 0, done.stderr
    assert (tmp_path / "out" / "summary.json").is_file()


@pytest.mark.slow  # > 2 s (a subprocess, a Dask cluster or a long run); CI runs it
def test_cli_reorient_fly_spatial_with_rods(tmp_path):
    import json

    path = tmp_path / "reorient-rods.yaml"
    path.write_text(
        "name: reorient-rods\n"
        + SATELLITE_WITH_RODS
        + (
            "orbit: {altitude_km: 415.0, inclination_deg: 51.6}\n"
            "environment: {atmosphere: {model: ussa76}, orbital_decay: false}\n"
            "control: {mode: reorient, max_torque_Nm: 5.0e-6, from: {alpha_deg: 180, rate_deg_s: 2},\n"
            "          to: {alpha_deg: 0, rate_deg_s: 0}, duration_s: 1400, target_turns: as_written,\n"
            # the rods tilt the light long axis by a few degrees in 487 s: a 10° box, so the verdict passes (exit 0)
            "          target_box: {alpha_deg: 10, rate_deg_s: 0.05}}\n"
        )
    )
    out = tmp_path / "out"
    done = _cli("reorient", path, "--method", "time-optimal", "--fly", "spatial", "--out", out)
    assert done.returncode == 0, done.stderr
    summary = json.loads((out / "time-optimal" / "spatial-summary.json").read_text())
    assert summary["flights"]["time-optimal"]["reached"] is True
    assert (out / "time-optimal" / "reorient-rods-spatial-time-optimal.mcap").stat().st_size > 0
