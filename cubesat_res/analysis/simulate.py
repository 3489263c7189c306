"""Spatial attitude simulation of a scenario (issue 3): parameters, integration, derived outputs.

The scenario is turned into the right-hand-side parameters of
:func:`cubesat_res.models.dynamics.build_params`, integrated by one of
:data:`cubesat_res.analysis.integrate.INTEGRATORS`, and the output states are turned into
α, ψ, φ (MODEL.md §1), ω_rel (§2), R, G and the precession type (Barinova et al. 2021, eq. (6)),
with the resonance windows of :mod:`cubesat_res.analysis.detect`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable, Optional

import numpy as np

from cubesat_res.analysis.detect import Detection, default_window_s, detect_resonances
from cubesat_res.errors import ScenarioError
from cubesat_res.models import dynamics as dyn
from cubesat_res.models import frames
from cubesat_res.models import resonance as res
from cubesat_res.models.satellite import SatelliteParams


@dataclass(frozen=True)
class SimulationSetup:
    """Everything the integrator needs, built from a scenario (SI units)."""

    name: str
    sat: SatelliteParams
    params: np.ndarray
    y0: np.ndarray
    duration_s: float
    output_step_s: float
    rtol: float
    atol: float
    integrator: str
    floor_altitude_m: float
    window_s: Optional[float]
    density_fn: Callable
    orbital_decay: bool
    inclination_rad: float


@dataclass(frozen=True)
class SimulationResult:
    """A simulated time history with derived quantities (SI units, radians; body axes for vectors).

    ``quaternion`` is of the body in the trajectory frame (w, x, y, z), renormalised for output;
    ``quaternion_norm_drift`` is the largest | |q| − 1 | of the integrated (unnormalised) quaternion.
    """

    name: str
    integrator: str
    t_s: np.ndarray
    altitude_m: np.ndarray
    u_rad: np.ndarray
    quaternion: np.ndarray
    omega_body_rad_s: np.ndarray
    omega_rel_rad_s: np.ndarray
    alpha_rad: np.ndarray
    psi_rad: np.ndarray
    phi_rad: np.ndarray
    r_rad_s: np.ndarray
    g_rad_s: np.ndarray
    precession: np.ndarray
    n_steps: int
    n_rejected: int
    n_rhs: int
    integration_wall_s: float
    stop_reason: str
    duration_requested_s: float
    t_end_s: float
    floor_altitude_m: float
    quaternion_norm_drift: float
    detection: Detection
    sat: SatelliteParams
    density_fn: Callable  # ρ(H) [kg/m^3] of the run's atmosphere

    @property
    def precession_start(self) -> str:
        """Precession type at t = 0 (P eq. (6))."""
        return str(self.precession[0]) if self.precession.size else ""

    @property
    def alpha_max_rad(self) -> float:
        """Largest α over the run [rad]."""
        return float(np.max(self.alpha_rad)) if self.alpha_rad.size else float("nan")


def build_setup(scenario, *, duration_s: Optional[float] = None, integrator: Optional[str] = None) -> SimulationSetup:
    """Check a :class:`cubesat_res.config.Scenario` for ``simulate`` and build the run's inputs.

    Raises
    ------
    ScenarioError
        A missing section, duration ≤ 0, an output step longer than the duration, an unknown integrator.
    """
    from cubesat_res.analysis.integrate import INTEGRATORS

    scenario.require("orbit", "initial_state")
    sim = scenario.simulation
    if sim is None and duration_s is None:
        raise ScenarioError(f"{scenario.name}: simulate needs the 'simulation' section (or --duration)")
    dur = float(duration_s if duration_s is not None else sim.duration_s)
    if not (dur > 0 and math.isfinite(dur)):
        raise ScenarioError(f"{scenario.name}: duration must be > 0 s, got {dur:g}")
    out_step = float(sim.output_step_s) if sim is not None else 5.0
    if out_step > dur:
        raise ScenarioError(f"{scenario.name}: simulation.output_step_s ({out_step:g} s) must not exceed the "
                            f"duration ({dur:g} s)")
    name = integrator or (sim.integrator if sim is not None else "dopri853")
    if name not in INTEGRATORS:
        raise ScenarioError(f"{scenario.name}: integrator must be one of {', '.join(INTEGRATORS)}, got {name!r}")
    env = scenario.environment
    sat = scenario.satellite.to_params()
    density_fn = env.atmosphere.density_function()
    lo, hi = env.atmosphere.altitude_range_m()
    h0 = float(scenario.orbit.altitude_m)
    floor = float(env.floor_altitude_km) * 1e3 if env.floor_altitude_km is not None else float(lo)
    if env.orbital_decay and h0 <= floor:
        raise ScenarioError(f"{scenario.name}: orbit.altitude_km ({h0 / 1e3:g}) must be above the floor "
                            f"({floor / 1e3:g} km)")
    params = spatial_params(sat, env, h0)
    st = scenario.initial_state
    rates = np.array(st.rates_rad_s, dtype=float)
    if st.alpha_rate_rad_s != 0.0:
        # α' given separately adds its share of ω_rel (P eq. (4) with ψ' = φ' = 0)
        rates = rates + frames.euler_rates_to_omega_rel(0.0, st.alpha_rate_rad_s, 0.0, st.alpha_rad, st.phi_rad)
    y0 = dyn.initial_state(st.psi_rad, st.alpha_rad, st.phi_rad, rates, h0, rates_frame=st.rates_frame,
                           u0_rad=float(scenario.orbit.argument_of_latitude_rad))
    return SimulationSetup(
        name=scenario.name, sat=sat, params=params, y0=y0, duration_s=dur, output_step_s=out_step,
        rtol=float(sim.rtol) if sim is not None else 1e-9, atol=float(sim.atol) if sim is not None else 1e-12,
        integrator=name, floor_altitude_m=floor if env.orbital_decay else -math.inf,
        window_s=(float(sim.window_s) if sim is not None and sim.window_s is not None else None),
        density_fn=density_fn, orbital_decay=bool(env.orbital_decay),
        inclination_rad=float(scenario.orbit.inclination_rad))


def derive_outputs(t_s, y, sat: SatelliteParams):
    """Derived quantities of output states (MODEL.md §1–2; Barinova et al. 2021, eq. (6)).

    Parameters
    ----------
    t_s : numpy.ndarray, shape (n,)
        Times [s].
    y : numpy.ndarray, shape (n, N_STATE)
        States (:mod:`cubesat_res.models.dynamics` layout).
    sat : SatelliteParams
        For Ī_x.

    Returns
    -------
    dict
        quaternion (normalised), dcm, psi, alpha, phi [rad], omega_body, omega_rel [rad/s],
        R, G [rad/s], precession (str array), quaternion_norm_drift [-].
    """
    q_raw = y[:, 0:4]
    norm = np.linalg.norm(q_raw, axis=1)
    q = q_raw / norm[:, None]
    q = np.where(q[:, :1] < 0.0, -q, q)
    b = frames.dcm_from_quat(q)
    psi, alpha, phi = frames.euler_from_dcm(b)
    omega0 = dyn.orbital_rate_rad_s(y[:, dyn.IDX_ALT])
    w = y[:, 4:7]
    w_rel = frames.omega_rel_from_absolute(w, b, omega0)
    ix_bar = res.relative_axial_inertia(sat)
    r, g = res.rg_from_rates(w_rel, alpha, phi, ix_bar)
    prec = res.precession_type(r, g)
    return dict(quaternion=q, dcm=b, psi=psi, alpha=alpha, phi=phi, omega_body=w, omega_rel=w_rel, R=r, G=g,
                precession=prec, quaternion_norm_drift=float(np.max(np.abs(norm - 1.0))) if norm.size else 0.0)


def run_setup(setup: SimulationSetup, *, progress: Optional[Callable[[float], None]] = None,
              chunk_s: float = 1000.0) -> SimulationResult:
    """Integrate a :class:`SimulationSetup` and derive the outputs (Ctrl-C ends the run early, kept)."""
    from cubesat_res.analysis.integrate import INTEGRATORS

    integ = INTEGRATORS[setup.integrator]
    out = integ(setup.params, setup.y0, 0.0, setup.duration_s, rtol=setup.rtol, atol=setup.atol,
                output_step_s=setup.output_step_s, floor_altitude_m=setup.floor_altitude_m, chunk_s=chunk_s,
                progress=progress)
    d = derive_outputs(out.t_s, out.y, setup.sat)
    ix_bar = res.relative_axial_inertia(setup.sat)
    h0 = float(setup.y0[dyn.IDX_ALT])
    if setup.window_s is not None:
        window = setup.window_s
    else:
        rho0 = float(np.asarray(setup.density_fn(np.array([h0])), dtype=float).ravel()[0])
        om_a = float(res.omega_a_rad_s(h0, rho0, setup.sat))
        r0 = float(d["R"][0]) if d["R"].size else 0.0
        _, om = res.lambda_omega(r0, float(d["G"][0]) if d["G"].size else 0.0, om_a, ix_bar)
        window = default_window_s(float(om), setup.output_step_s)
    # the detector works on the regular grid (the last sample at an event time may be off-grid)
    det = detect_resonances(out.t_s, d["alpha"], d["phi"], out.y[:, dyn.IDX_ALT], d["omega_rel"], d["precession"],
                            setup.sat, setup.density_fn, window)
    return SimulationResult(
        name=setup.name, integrator=setup.integrator, t_s=out.t_s, altitude_m=out.y[:, dyn.IDX_ALT].copy(),
        u_rad=out.y[:, dyn.IDX_U].copy(), quaternion=d["quaternion"], omega_body_rad_s=d["omega_body"].copy(),
        omega_rel_rad_s=d["omega_rel"], alpha_rad=d["alpha"], psi_rad=d["psi"], phi_rad=d["phi"],
        r_rad_s=d["R"], g_rad_s=d["G"], precession=d["precession"], n_steps=out.n_steps,
        n_rejected=out.n_rejected, n_rhs=out.n_rhs, integration_wall_s=out.wall_s, stop_reason=out.stop_reason,
        duration_requested_s=setup.duration_s, t_end_s=out.t_end_s, floor_altitude_m=setup.floor_altitude_m,
        quaternion_norm_drift=d["quaternion_norm_drift"], detection=det, sat=setup.sat,
        density_fn=setup.density_fn)


def spatial_params(sat, env, altitude_m: float, *, control_law: str = "none", control_params=None):
    """The spatial right-hand side's parameter vector for a scenario environment starting at ``altitude_m``.

    With orbital decay the density is tabulated from 1 km below the floor (or the bottom of the
    atmosphere model) up to ``altitude_m``; without it, the density is the one at ``altitude_m``.

    Parameters
    ----------
    sat : SatelliteParams
    env : cubesat_res.config.Environment
        Atmosphere, torque switches, floor.
    altitude_m : float
        Initial altitude [m].
    control_law, control_params
        As :func:`cubesat_res.models.dynamics.build_params`.
    """
    lo, _ = env.atmosphere.altitude_range_m()
    floor = float(env.floor_altitude_km) * 1e3 if env.floor_altitude_km is not None else float(lo)
    table_lo = max(float(lo), min(floor - 1e3, altitude_m))
    h = float(altitude_m)
    return dyn.build_params(sat, env.atmosphere.density_function(), (table_lo, h) if env.orbital_decay else (h, h),
                            aerodynamics=env.aerodynamics, gravity_gradient=env.gravity_gradient,
                            orbital_decay=env.orbital_decay, control_law=control_law, control_params=control_params)


def simulate(scenario, *, duration_s: Optional[float] = None, integrator: Optional[str] = None,
             progress: Optional[Callable[[float], None]] = None) -> SimulationResult:
    """Simulate a scenario: :func:`build_setup` then :func:`run_setup`."""
    return run_setup(build_setup(scenario, duration_s=duration_s, integrator=integrator), progress=progress)
