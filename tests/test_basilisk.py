"""Cross-validation against Basilisk (PyPI ``bsk``, the ``validation`` extra; skipped when absent).

The same SamSat-218D as six facets (facet drag, free-molecular c0 = 2.2, facet centres on the box
faces, centre of mass offset Δ from the geometric centre), the gravity-gradient effector, an
exponential atmosphere, a circular start with the Fig. 7 initial state. Basilisk integrates the
full translational orbit (RK4); cubesat-res the circular-decay model. α(t) must agree within 0.2°
over 5000 s; the remaining difference is the orbit model.
"""

import math

import numpy as np
import pytest

bsk = pytest.importorskip("Basilisk")

from cubesat_res.constants import MU_EARTH_M3_S2, R_EARTH_M  # noqa: E402
from cubesat_res.models import dynamics_inputs as dyn_in
from cubesat_res.models import frames  # noqa: E402
from cubesat_res.models.satellite import SatelliteParams  # noqa: E402
from cubesat_res.numerics.integrate import integrate_dopri853  # noqa: E402

pytestmark = [pytest.mark.validation, pytest.mark.slow]

H0 = 312.5e3
# exponential atmosphere through the USSA76 density at 312.5 km (1.474e-11 kg/m^3) with its local scale
# height there (48.5 km), so that the motion is the resonant Fig. 7 motion of the simulate runs
RHO_REF, H_REF, SCALE_H = 1.474e-11, 312.5e3, 48.5e3
SAT = SatelliteParams(
    "SamSat-218D", 1.8, 0.328, 0.01, 3.28, 2.2, np.diag([0.004, 0.014, 0.014]), np.array([0.05, 0.0, 0.0])
)
T_END, DT = 5000.0, 0.25


def exp_density(h):
    return RHO_REF * np.exp(-(np.asarray(h, dtype=float) - H_REF) / SCALE_H)


def _initial():
    return dyn_in.initial_state(0.0, math.radians(30.0), 0.0, np.radians([0.35, 0.0, 0.0]), H0)


def _run_basilisk(y0):
    from Basilisk.simulation import GravityGradientEffector, exponentialAtmosphere, facetDragDynamicEffector, spacecraft
    from Basilisk.utilities import RigidBodyKinematics as rbk
    from Basilisk.utilities import SimulationBaseClass, macros, simIncludeGravBody

    sim = SimulationBaseClass.SimBaseClass()
    proc = sim.CreateNewProcess("p")
    proc.addTask(sim.CreateNewTask("t", macros.sec2nano(DT)))

    sc = spacecraft.Spacecraft()
    sc.ModelTag = "samsat"
    sc.hub.mHub = SAT.mass_kg
    sc.hub.r_BcB_B = [[float(v)] for v in SAT.com_offset_m]  # B = geometric centre, Bc = centre of mass
    sc.hub.IHubPntBc_B = SAT.inertia_kg_m2.tolist()
    r = R_EARTH_M + H0
    v = math.sqrt(MU_EARTH_M3_S2 / r)
    # inertial frame = trajectory frame at t = 0: Z radial, X along the velocity, Y the orbit normal.
    # Position/velocity of the centre of mass: a circular orbit.
    b0 = frames.dcm_from_quat(y0[0:4])  # [BN] at t = 0
    sc.hub.r_CN_NInit = [[0.0], [0.0], [r]]
    sc.hub.v_CN_NInit = [[v], [0.0], [0.0]]
    sc.hub.sigma_BNInit = [[float(s)] for s in rbk.C2MRP(b0)]
    sc.hub.omega_BN_BInit = [[float(w)] for w in y0[4:7]]
    sim.AddModelToTask("t", sc)

    grav = simIncludeGravBody.gravBodyFactory()
    earth = grav.createEarth()
    earth.isCentralBody = True
    earth.mu = MU_EARTH_M3_S2
    earth.radEquator = R_EARTH_M
    grav.addBodiesTo(sc)

    gg = GravityGradientEffector.GravityGradientEffector()
    gg.ModelTag = "gg"
    gg.addPlanetName(earth.planetName)
    sc.addDynamicEffector(gg)
    sim.AddModelToTask("t", gg)

    atmo = exponentialAtmosphere.ExponentialAtmosphere()
    atmo.ModelTag = "atmo"
    atmo.planetRadius = R_EARTH_M
    atmo.scaleHeight = SCALE_H
    atmo.baseDensity = RHO_REF * math.exp(H_REF / SCALE_H)  # ρ = ρ_base exp(−(r − R_E)/H_s)
    atmo.addSpacecraftToModel(sc.scStateOutMsg)
    sim.AddModelToTask("t", atmo)

    drag = facetDragDynamicEffector.FacetDragDynamicEffector()
    drag.ModelTag = "drag"
    half_l, half_w = 0.5 * SAT.length_m, 0.05
    s_front, s_side = SAT.reference_area_m2, SAT.side_area_ratio * SAT.reference_area_m2
    for normal, area, loc in (
        ((1, 0, 0), s_front, (half_l, 0, 0)),
        ((-1, 0, 0), s_front, (-half_l, 0, 0)),
        ((0, 1, 0), s_side, (0, half_w, 0)),
        ((0, -1, 0), s_side, (0, -half_w, 0)),
        ((0, 0, 1), s_side, (0, 0, half_w)),
        ((0, 0, -1), s_side, (0, 0, -half_w)),
    ):
        drag.addFacet(area, SAT.drag_coefficient, list(map(float, normal)), list(map(float, loc)))
    drag.atmoDensInMsg.subscribeTo(atmo.envOutMsgs[0])
    sc.addDynamicEffector(drag)
    sim.AddModelToTask("t", drag)

    rec = sc.scStateOutMsg.recorder(macros.sec2nano(5.0))
    sim.AddModelToTask("t", rec)
    sim.InitializeSimulation()
    sim.ConfigureStopTime(macros.sec2nano(T_END))
    sim.ExecuteSimulation()
    t = rec.times() * 1e-9
    alpha = np.empty(t.size)
    for k, (sig, rr, vv) in enumerate(zip(rec.sigma_BN, rec.r_BN_N, rec.v_BN_N)):
        bn = rbk.MRP2C(sig)
        x_body_n = bn[0]  # body x in inertial components (first row of [BN])
        alpha[k] = math.acos(float(np.clip(np.dot(x_body_n, vv / np.linalg.norm(vv)), -1, 1)))
    return t, alpha


def test_alpha_agrees_with_basilisk_over_5000_s():
    y0 = _initial()
    p = dyn_in.build_params(SAT, exp_density, (2.0e5, H0))
    ours = integrate_dopri853(p, y0, 0.0, T_END, rtol=1e-11, atol=1e-14, output_step_s=5.0)
    a_ours = frames.euler_from_quat(ours.y[:, 0:4])[1]
    t_b, a_b = _run_basilisk(y0)
    a_b_i = np.interp(ours.t_s, t_b, a_b)
    diff = np.degrees(np.abs(a_ours - a_b_i))
    print(
        f"max |Δα| over {T_END:.0f} s: {diff.max():.4f} deg; α range {np.degrees(a_ours).min():.1f}–"
        f"{np.degrees(a_ours).max():.1f} deg"
    )
    assert diff.max() < 0.2
