"""NRLMSIS along the orbit in the spatial right-hand side (``environment.atmosphere: {model: nrlmsis, along_orbit:
true}``; :func:`cubesat_res.analysis.simulate.run.build_setup`, :func:`cubesat_res.models.dynamics.density_along_nb`).

The density the right-hand side takes equals pymsis called point by point at the same times and places (within the
table's interpolation error), varies along the orbit (the diurnal bulge), gives the decay of the revolution mean,
is tabulated once for the runs of the same sky and orbit, and leaves the runs of a 1-D profile as they were.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from cubesat_res.analysis.ensemble_plans import TaskTemplate
from cubesat_res.analysis.simulate import inputs as si
from cubesat_res.analysis.simulate import run as sm
from cubesat_res.config import load_scenario, with_overrides
from cubesat_res.errors import ScenarioError
from cubesat_res.models import dynamics as dyn
from cubesat_res.models import dynamics_inputs as dyn_in
from cubesat_res.models.atmosphere import orbit_density as od
from cubesat_res.numerics.integrate import integrate_dopri853

ROOT = Path(__file__).resolve().parents[2]
ALONG = ROOT / "scenarios" / "fig07-along-orbit-nrlmsis.yaml"
DAY_S = 86400.0


@pytest.fixture(scope="module")
def scenario():
    return with_overrides(load_scenario(ALONG), {"simulation.duration_s": DAY_S}, "day")


@pytest.fixture(scope="module")
def setup(scenario):
    return sm.build_setup(scenario)


def _epoch_s(scenario) -> float:
    return scenario.epoch.timestamp()


def _pymsis(scenario, t_s, h_m, u_rad):
    """NRLMSIS at the satellite's place on the (fixed) orbit plane at epoch + t, point by point."""
    epoch = _epoch_s(scenario)
    orbit = scenario.orbit
    lat, lon = od.ring_places(epoch + t_s, u_rad, orbit.inclination_rad, orbit.raan_rad, 0.0, epoch)
    return od.msis_points(epoch + t_s, lat, lon, h_m, scenario.environment.atmosphere.indices_function())


def test_the_right_hand_side_density_is_pymsis_point_by_point(scenario, setup):
    p = setup.params
    assert p[dyn.P_RHO_ORBIT] > dyn.P_RHO_TABLE  # the block is there, after the 1-D table
    rng = np.random.default_rng(1)
    n = 2000
    t = rng.uniform(0.0, DAY_S, n)
    h = rng.uniform(151e3, 312e3, n)
    u = rng.uniform(0.0, 2 * math.pi, n)
    got = np.array([dyn.density_along_nb(a, b, c, p) for a, b, c in zip(t, h, u)])
    err = got / _pymsis(scenario, t, h, u) - 1.0
    # the table's interpolation error (Δt = 3 h, ΔH = 5 km, Δu = 10°, linear in ln ρ): measured max 1.06 %,
    # rms 0.26 % over these 2000 points (docs/validation.md)
    assert np.max(np.abs(err)) < 0.015
    assert np.sqrt(np.mean(err**2)) < 0.004


def test_the_right_hand_side_takes_the_block_at_the_state_s_time_and_place(setup):
    # H' = −2 σ q V / g with q = ½ ρ V²: the decay rate of the state is proportional to the density it reads
    p = setup.params
    p_profile = p.copy()
    p_profile[dyn.P_RHO_ORBIT] = 0.0  # the same vector read as a 1-D profile (the revolution mean at the epoch)
    y = setup.y0.copy()
    for t, u in ((0.0, 0.3), (30000.0, 2.0), (70000.0, 4.5)):
        y[8] = u
        ratio = dyn.rhs(t, y, p)[7] / dyn.rhs(t, y, p_profile)[7]
        expected = dyn.density_along_nb(t, y[7], u, p) / dyn.density_nb(y[7], p)
        assert ratio == pytest.approx(expected, rel=1e-12)  # one density, the rest of the arithmetic the same
        assert abs(expected - 1.0) > 1e-3  # and it is not the profile's


def test_the_density_varies_along_the_orbit(scenario):
    s = sm.build_setup(with_overrides(scenario, {"orbit.altitude_km": 400.0}, "400 km"), duration_s=6000.0)
    u = np.linspace(0.0, 2 * math.pi, 361)
    rho = np.array([dyn.density_along_nb(0.0, 400e3, x, s.params) for x in u])
    # the diurnal bulge at 400 km (51.6°, 2026-06-01, the cycle's median): measured max/min 2.34 over one revolution (2.38 at t = 3000 s)
    assert 1.5 < rho.max() / rho.min() < 3.0


def _constant_area(p):
    """A sphere of inertia without aerodynamic and gravity-gradient torques: the attitude, hence S̃, stays."""
    q = p.copy()
    inertia = np.eye(3) * 0.01
    q[dyn.P_INERTIA : dyn.P_INERTIA + 9] = inertia.ravel()
    q[dyn.P_INERTIA_INV : dyn.P_INERTIA_INV + 9] = np.linalg.inv(inertia).ravel()
    q[dyn.P_AERO_ON] = 0.0
    q[dyn.P_GG_ON] = 0.0
    return q


def test_a_day_of_decay_is_the_decay_of_the_revolution_mean(scenario, setup):
    p = _constant_area(setup.params)
    p_mean = p.copy()
    p_mean[dyn.P_RHO_ORBIT] = 0.0  # the 1-D table of the same vector: the revolution mean at the epoch
    y0 = dyn_in.initial_state(0.0, math.radians(30.0), 0.0, [0.0, 0.0, 0.0], setup.y0[7])
    kw = dict(rtol=setup.rtol, atol=setup.atol, output_step_s=600.0, floor_altitude_m=setup.floor_altitude_m)
    along = y0[7] - integrate_dopri853(p, y0, 0.0, DAY_S, **kw).y[-1, 7]
    mean = y0[7] - integrate_dopri853(p_mean, y0, 0.0, DAY_S, **kw).y[-1, 7]
    # measured 1928.2 m against 1914.9 m (+0.69 %): the revolution mean rises over the day (+0.64 % on average, the
    # indices and the local time of the plane); what is left is the interpolation in u and t (0.05 %)
    assert along / mean - 1.0 == pytest.approx(0.0069, abs=0.002)
    table = si.orbit_density_table(scenario, DAY_S, 149e3, float(y0[7]))
    ln_mean = od.orbit_mean_ln_density(table)
    args = (table.t0_s, table.step_s, table.altitude0_m, table.altitude_step_m)
    day = [od.orbit_mean_density_nb(table.t0_s + x, 311.5e3, *args, ln_mean) for x in np.linspace(0, DAY_S, 97)]
    assert along / mean == pytest.approx(np.mean(day) / day[0], abs=0.001)


def test_the_compiled_reader_and_its_plain_python_body_agree(scenario, setup):
    # the JIT-free lane (NUMBA_DISABLE_JIT=1 runs the plain bodies): same value from both, and from the array reader
    p = setup.params
    k = int(p[dyn.P_RHO_ORBIT])
    plain = getattr(od.orbit_density_flat_nb, "py_func", od.orbit_density_flat_nb)
    along_plain = getattr(dyn.density_along_nb, "py_func", dyn.density_along_nb)
    table = si.orbit_density_table(scenario, DAY_S, 149e3, float(setup.y0[7]))
    for t, h, u in ((0.0, 312e3, 0.0), (12345.6, 250e3, 3.1), (DAY_S, 160e3, -7.0), (5e3, 151e3, 100.0)):
        a = od.orbit_density_flat_nb(t, h, u, p, k)
        assert plain(t, h, u, p, k) == a and along_plain(t, h, u, p) == a
        assert a == pytest.approx(od.orbit_density_nb(table.t0_s + t, h, u, *table.arrays()), rel=1e-12)


def test_the_table_spans_the_run_and_the_decay_to_the_floor(setup):
    p = setup.params
    k = int(p[dyn.P_RHO_ORBIT])
    t0, dt, h0, dh, _, n_t, n_h, _ = p[k : k + od.BLOCK_HEADER]
    assert t0 == 0.0 and t0 + (n_t - 1) * dt >= DAY_S  # epoch to epoch + duration
    assert h0 <= setup.floor_altitude_m - 1e3 and h0 + (n_h - 1) * dh > setup.y0[7]  # the floor to the start
    lo, hi = setup.atmosphere_range_m
    assert lo == h0 and hi == h0 + (n_h - 1) * dh  # the critical curves of the run stay inside it


def test_the_samples_of_one_sky_share_the_table(scenario, setup):
    template = TaskTemplate(scenario, setup)
    sc1, s1 = template.task({"environment.atmosphere.density_scale": 1.3}, "s1", DAY_S)
    sc2, s2 = template.task({"orbit.altitude_km": 311.0}, "s2", DAY_S)
    _, s3 = template.task({"initial_state.alpha_deg": 20.0}, "s3", DAY_S)
    assert s3.params is setup.params  # nothing of its sky changed: the template's vector
    n_before = len(si._ORBIT_TABLES)
    key_tables = list(si._ORBIT_TABLES.values())
    assert any(t is si.orbit_density_table(sc2, DAY_S, 149e3, 311e3) for t in key_tables)  # one table for all
    assert len(si._ORBIT_TABLES) == n_before
    k1, k = int(s1.params[dyn.P_RHO_ORBIT]), int(setup.params[dyn.P_RHO_ORBIT])
    assert dyn.density_along_nb(100.0, 300e3, 1.0, s1.params) == pytest.approx(
        1.3 * dyn.density_along_nb(100.0, 300e3, 1.0, setup.params), rel=1e-12
    )
    assert k1 == k  # the same 1-D table before it (s2's is shorter: it starts lower)


def test_only_nrlmsis_has_a_density_along_the_orbit(scenario):
    with pytest.raises(ScenarioError, match="along_orbit"):
        with_overrides(scenario, {"environment.atmosphere": {"model": "ussa76", "along_orbit": True}}, "ussa76")


def test_the_profile_is_the_default_and_leaves_no_trace(scenario):
    profile = with_overrides(scenario, {"environment.atmosphere.along_orbit": False}, "profile")
    s = sm.build_setup(profile, duration_s=600.0)
    assert s.params[dyn.P_RHO_ORBIT] == 0.0 and s.params.size == dyn.P_RHO_TABLE + int(s.params[dyn.P_RHO_N])
    atm = profile.environment.atmosphere
    assert "along_orbit" not in atm.model_dump() and "along_orbit" not in atm.describe()
    assert scenario.environment.atmosphere.model_dump()["along_orbit"] is True
    with pytest.raises(ValueError, match="already holds"):
        dyn_in.with_orbit_density(sm.build_setup(scenario, duration_s=600.0).params, np.zeros(9))


def test_the_header_says_along_the_orbit(scenario):
    from cubesat_res.outputs.reports.atmosphere_label import atmosphere_label

    assert atmosphere_label(scenario.environment.atmosphere.describe()).endswith("along the orbit in spatial runs)")
    profile = with_overrides(scenario, {"environment.atmosphere.along_orbit": False}, "profile")
    assert "along" not in atmosphere_label(profile.environment.atmosphere.describe())
