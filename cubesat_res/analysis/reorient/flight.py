"""Planned reorientation flown on the spatial model of ``simulate`` (``reorient --fly spatial``).

The planar programs of :mod:`cubesat_res.analysis.reorient.plan` (Belokonov & Kramlikh 2022, §3.3–3.4) assume
that the body pitch axis y stays along the orbit normal. Here their torque is applied about body y in
the full spatial right-hand side (:func:`cubesat_res.models.dynamics.rhs_nb`: spin, transverse rates,
products of inertia, aerodynamic torque of the box with S̃(α, φ), gravity gradient with the full
tensor) through its control seam:

- ``inverse``, ``min-energy`` and ``inverse-at-time-optimal``: the planned u(t) as a table, open loop
  (:func:`cubesat_res.models.control_laws.pitch_table.pitch_table_torque_nb`);
- ``time-optimal``: the closed-loop bang-bang law (T eq. (3.28)) with α, α' measured from the spatial
  attitude (:func:`cubesat_res.models.control_laws.pitch_bang_bang.pitch_bang_bang_torque_nb`), boundary layer
  :data:`BOUNDARY_LAYER_RAD`.

The flights are set up by the one builder of ``simulate`` (:func:`cubesat_res.analysis.simulate.inputs.run_inputs`):
the satellite's residual dipole, magnet and hysteresis rods (``satellite.magnetic``, in ``environment.magnetic_field``)
act beside the program's torque, each rod's flux density a state after the 9 attitude entries.

Each flight lasts the planar method's duration (for time-optimal, the planar closed-loop time to the
target). The result is the state at its end: pitch angle θ (the planar α), its rate, the out-of-plane
tilt of the long axis, ψ, α, φ and the rates, and whether the target box (scenario
``control.target_box``) holds. :func:`cubesat_res.analysis.reorient.spin_scan.largest_spin` scans the spin ω_x for the largest value at which a
method still lands in the box.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Mapping

import numpy as np

from cubesat_res import defaults
from cubesat_res.analysis.reorient.problem import MethodResult, ReorientProblem, ReorientResult
from cubesat_res.analysis.simulate import inputs as spatial_inputs
from cubesat_res.analysis.simulate import run as spatial_run
from cubesat_res.analysis.simulate.derived import StateHistory, chunk_from_derived, derive_outputs
from cubesat_res.analysis.simulate.types import SpatialRun
from cubesat_res.errors import ScenarioError
from cubesat_res.models import dynamics as dyn
from cubesat_res.models import dynamics_inputs as dyn_in
from cubesat_res.models.control_laws.pitch_bang_bang import bang_bang_params
from cubesat_res.models.control_laws.pitch_table import N_TABLE_PARAMS, append_torque_table
from cubesat_res.models.frames import body_to_traj_nb
from cubesat_res.models.reorient.inverse_dynamics import inverse_dynamics_torque
from cubesat_res.models.reorient.time_optimal import time_optimal_program
from cubesat_res.models.torque_history import torques_along
from cubesat_res.units import DEG_PER_RAD, deg_to_rad

if TYPE_CHECKING:
    from cubesat_res.config.schema_environment import Environment
    from cubesat_res.models.satellite import SatelliteParams


BOUNDARY_LAYER_RAD = 1e-5  # ε of the regularised relay: a switch crosses it in < 1 ms at the Appendix-B rates
RTOL = defaults.CONTROL_RTOL
ATOL = defaults.CONTROL_ATOL
OUTPUT_SAMPLES = 2000  # output intervals per flight
TABLE_SAMPLES = 20001  # nodes of a tabulated program computed in closed form (the cubic)
CLOSED_LOOP = ("time-optimal",)


@dataclass(frozen=True)
class TargetBox:
    """Arrival tolerances: |θ − α^T| and the out-of-plane tilt ≤ ``alpha_rad`` [rad], |θ' − α'^T| ≤ ``rate_rad_s`` [rad/s]."""

    alpha_rad: float = deg_to_rad(1.0)
    rate_rad_s: float = deg_to_rad(0.01)


@dataclass(frozen=True, eq=False)
class SpatialFlight(StateHistory):
    """One program flown on the spatial model.

    The per-sample fields of a spatial run (``t_s``, ``quaternion``, ``omega_body_rad_s``, ``omega_rel_rad_s``,
    ``alpha_rad``, ``psi_rad``, ``phi_rad``, ``r_rad_s``, ``g_rad_s``, ``precession``, ``altitude_m``, ``u_rad``:
    :class:`~cubesat_res.analysis.simulate.derived.StateHistory`, derived as in ``simulate`` by
    :func:`cubesat_res.analysis.simulate.derived.derive_outputs`) are read from ``history``.

    Attributes
    ----------
    method : str
        Key of the planar method.
    law : str
        ``pitch-table`` (open loop) or ``pitch-bang-bang`` (closed loop).
    duration_s : float
        Flight time [s] (the planar method's duration).
    y : numpy.ndarray, shape (n, N_STATE + n_rods)
        States at ``t_s`` (:mod:`cubesat_res.models.dynamics` layout: the attitude, then each hysteresis rod's flux
        density [T]); the attributes below it have one row per sample.
    pitch_rad, pitch_rate_rad_s : numpy.ndarray
        θ (unwrapped from α0) [rad], θ' [rad/s].
    tilt_rad : numpy.ndarray
        Out-of-plane tilt of the long axis, asin(b12) [rad].
    torque_Nm : numpy.ndarray, shape (n, 3)
        Control torque, body axes [N m].
    magnetic_torque_Nm : numpy.ndarray, shape (n, 3), or None
        Torque of the satellite's magnetic elements, body axes [N m], from the flight's own right-hand side
        (:func:`cubesat_res.models.torque_history.torques_along`); None without them.
    planned_t_s, planned_alpha_rad, planned_rate_rad_s : numpy.ndarray
        The planar program (for time-optimal, its planar closed-loop flight).
    final_alpha_error_rad, final_rate_error_rad_s, final_tilt_rad : float
        θ(T) − α^T [rad], θ'(T) − α'^T [rad/s], tilt at T [rad].
    planar_final_alpha_error_rad, planar_final_rate_error_rad_s : float
        The same errors of the planar flight [rad], [rad/s].
    reached : bool
        All three errors inside the target box at T.
    energy_N2m2s : float
        ∫|u|² dt of the flown torque [N² m² s] (trapezoid on the samples).
    work_J : float
        ∫ ω·M_c dt, the work of the control torque [J] (trapezoid on the samples).
    spin_rad_s, transverse_rate_rad_s : float
        Initial ω_x and ω_z relative to the trajectory frame [rad/s].
    n_steps, n_rhs : int
        Integrator statistics.
    history : dict
        The history fields by name.
    """

    method: str
    law: str
    duration_s: float
    y: np.ndarray
    pitch_rad: np.ndarray
    pitch_rate_rad_s: np.ndarray
    tilt_rad: np.ndarray
    torque_Nm: np.ndarray
    planned_t_s: np.ndarray
    planned_alpha_rad: np.ndarray
    planned_rate_rad_s: np.ndarray
    final_alpha_error_rad: float
    final_rate_error_rad_s: float
    final_tilt_rad: float
    planar_final_alpha_error_rad: float
    planar_final_rate_error_rad_s: float
    reached: bool
    energy_N2m2s: float
    work_J: float
    spin_rad_s: float
    transverse_rate_rad_s: float
    n_steps: int
    n_rhs: int
    history: dict
    magnetic_torque_Nm: np.ndarray | None = None


@dataclass(frozen=True, eq=False)
class SpatialReorientResult:
    """Every method of a planar result flown on the spatial model."""

    problem: ReorientProblem
    box: TargetBox
    flights: Mapping[str, SpatialFlight]


@dataclass(frozen=True)
class SpatialSetup:
    """What the flights need from a scenario: satellite, environment, altitude [m], box, initial rates [rad/s] and
    the satellite's magnetic elements in their field (:func:`cubesat_res.analysis.simulate.inputs.scenario_magnetics`;
    None: none)."""

    sat: SatelliteParams
    environment: Environment
    altitude_m: float
    box: TargetBox
    spin_rad_s: float
    transverse_rate_rad_s: float
    magnetics: spatial_inputs.MagneticInputs | None = None


def setup_from_scenario(scenario, spin_rad_s: float | None = None) -> SpatialSetup:
    """Setup of the spatial flights; spin ω_x and transverse ω_z from ``initial_state.rates_deg_s`` (default 0).

    ``spin_rad_s`` overrides ``initial_state.rates_deg_s.x``.
    """
    scenario.require("orbit")
    ctl = scenario.control
    if getattr(ctl, "mode", None) != "reorient":
        raise ScenarioError("reorient needs control.mode: reorient", source=scenario.name)
    box = TargetBox(ctl.target_box.alpha_rad, ctl.target_box.rate_rad_s)
    spin, transverse = 0.0, 0.0
    ini = getattr(scenario, "initial_state", None)
    if ini is not None:
        w = ini.rates_rad_s
        spin, transverse = float(w[0]), float(w[2])
    if spin_rad_s is not None:
        spin = float(spin_rad_s)
    try:
        magnetics = spatial_inputs.scenario_magnetics(scenario)
    except ScenarioError as exc:  # name the scenario (the CLI shows its file)
        if exc.source is None:
            exc.source = scenario.name
        raise exc from None
    return SpatialSetup(
        scenario.satellite.derived(),
        scenario.environment,
        float(scenario.orbit.altitude_m),
        box,
        spin,
        transverse,
        magnetics,
    )


def _torque_table(p: ReorientProblem, r: MethodResult):
    """(u on a uniform grid [N m], t0 [s], dt [s]) of an open-loop program."""
    coeffs = r.details.get("cubic_coefficients")
    if coeffs is not None:
        t = np.linspace(0.0, r.duration_s, TABLE_SAMPLES)
        u = inverse_dynamics_torque(t, coeffs, p.k_a_per_s2, p.k_g_per_s2, p.transverse_inertia_kg_m2)
        return u, 0.0, float(t[1] - t[0])
    tr = r.trajectory
    t = np.linspace(0.0, r.duration_s, max(tr.time_s.size, 2))
    return np.interp(t, tr.time_s, tr.torque_Nm), 0.0, float(t[1] - t[0])


def _control(p: ReorientProblem, r: MethodResult) -> tuple[str, spatial_inputs.ControlBlock]:
    """The law flying method ``r`` and its block in the control seam (:class:`~cubesat_res.analysis.simulate.inputs.ControlBlock`)."""
    if r.method in CLOSED_LOOP:
        prog = time_optimal_program(
            p.alpha0_rad,
            p.rate0_rad_s,
            p.alpha_target_rad,
            p.rate_target_rad_s,
            p.max_torque_Nm,
            p.transverse_inertia_kg_m2,
        )
        cp = bang_bang_params(
            p.alpha_target_rad,
            p.rate_target_rad_s,
            p.max_torque_Nm,
            p.transverse_inertia_kg_m2,
            prog,
            BOUNDARY_LAYER_RAD,
            math.inf,
        )
        return "pitch-bang-bang", spatial_inputs.ControlBlock("pitch-bang-bang", cp)
    u, t0, dt = _torque_table(p, r)

    def extend(base):
        return append_torque_table(base, dyn.P_CONTROL, u, t0, dt)

    return "pitch-table", spatial_inputs.ControlBlock("pitch-table", np.zeros(N_TABLE_PARAMS), extend)


def _control_torque(t_s, y, params):
    """Control torque of the seam at the output samples [N m] (n, 3), from the compiled law of ``params`` itself."""

    law_code = int(params[dyn.P_CONTROL_LAW])
    out = np.empty((t_s.size, 3))
    cp = params[dyn.P_CONTROL :]
    for i in range(t_s.size):
        q = y[i, 0:4] / np.linalg.norm(y[i, 0:4])
        r = body_to_traj_nb(q[0], q[1], q[2], q[3])
        om0 = float(dyn.orbital_rate_rad_s(y[i, dyn.IDX_ALT]))
        wrx = y[i, 4] - om0 * r[3]
        wry = y[i, 5] - om0 * r[4]
        wrz = y[i, 6] - om0 * r[5]
        out[i] = dyn.control_torque_nb(law_code, float(t_s[i]), y[i], cp, r, wrx, wry, wrz, om0)
    return out


def fly_method(
    setup: SpatialSetup,
    p: ReorientProblem,
    r: MethodResult,
    *,
    spin_rad_s: float | None = None,
    samples: int = OUTPUT_SAMPLES,
) -> SpatialFlight:
    """Fly one planar method's torque about body y on the spatial model for the method's duration.

    Initial attitude ψ = φ = 0, α = α0 (the planar start); relative rates (ω_x, α'0, ω_z) in body axes with
    ω_x the spin and ω_z the transverse rate of ``setup`` (``spin_rad_s`` overrides the spin).
    """
    spin = setup.spin_rad_s if spin_rad_s is None else float(spin_rad_s)
    law, control = _control(p, r)
    T = float(r.duration_s)
    y0 = dyn_in.initial_state(
        0.0, p.alpha0_rad, 0.0, [spin, p.rate0_rad_s, setup.transverse_rate_rad_s], setup.altitude_m
    )
    params, y0 = spatial_inputs.run_inputs(
        setup.sat, setup.environment, setup.altitude_m, y0, control=control, magnetics=setup.magnetics
    )
    flown = SpatialRun(params, y0, T, T / samples, RTOL, ATOL)
    out = spatial_run.integrate(flown, chunk_s=max(T, 1.0), end_sample=True)
    t, y = out.t_s, out.y
    d = derive_outputs(t, y, setup.sat)
    b = d["dcm"]
    theta = np.unwrap(np.arctan2(-b[:, 0, 2], b[:, 0, 0]))
    theta += 2.0 * math.pi * round((p.alpha0_rad - theta[0]) / (2.0 * math.pi))
    w = d["omega_rel"]
    x_, z_ = b[:, 0, 0], b[:, 0, 2]
    xd = b[:, 1, 0] * w[:, 2] - b[:, 2, 0] * w[:, 1]
    zd = b[:, 1, 2] * w[:, 2] - b[:, 2, 2] * w[:, 1]
    rate = (z_ * xd - x_ * zd) / np.maximum(x_ * x_ + z_ * z_, 1e-300)
    tilt = np.arcsin(np.clip(b[:, 0, 1], -1.0, 1.0))
    torque = _control_torque(t, y, params)
    power = np.einsum("ij,ij->i", y[:, dyn.IDX_OMEGA : dyn.IDX_OMEGA + 3], torque)
    ea = float(math.remainder(theta[-1] - p.alpha_target_rad, 2.0 * math.pi))  # α is modulo 2π: a turn more arrives too
    er, et = float(rate[-1] - p.rate_target_rad_s), float(tilt[-1])
    box = setup.box
    reached = abs(ea) <= box.alpha_rad and abs(et) <= box.alpha_rad and abs(er) <= box.rate_rad_s
    tr = r.trajectory
    return SpatialFlight(
        method=r.method,
        law=law,
        duration_s=T,
        y=y,
        pitch_rad=theta,
        pitch_rate_rad_s=rate,
        tilt_rad=tilt,
        torque_Nm=torque,
        planned_t_s=tr.time_s,
        planned_alpha_rad=tr.alpha_rad,
        planned_rate_rad_s=tr.rate_rad_s,
        final_alpha_error_rad=ea,
        final_rate_error_rad_s=er,
        final_tilt_rad=et,
        planar_final_alpha_error_rad=float(r.final_alpha_error_rad),
        planar_final_rate_error_rad_s=float(r.final_rate_error_rad_s),
        reached=bool(reached),
        energy_N2m2s=float(np.trapezoid(np.sum(torque * torque, axis=1), t)),
        work_J=float(np.trapezoid(power, t)),
        spin_rad_s=spin,
        transverse_rate_rad_s=setup.transverse_rate_rad_s,
        n_steps=out.n_steps,
        n_rhs=out.n_rhs,
        history=chunk_from_derived(t, y, d).history,
        magnetic_torque_Nm=None if params[dyn.P_MAG_ON] == 0.0 else torques_along(t, y, params)["magnetic_Nm"],
    )


def fly(setup: SpatialSetup, planar: ReorientResult) -> SpatialReorientResult:
    """Fly every method of ``planar`` on the spatial model."""
    flights = {key: fly_method(setup, planar.problem, r) for key, r in planar.methods.items()}
    return SpatialReorientResult(planar.problem, setup.box, flights)


def missed_lines(result: SpatialReorientResult, method: str) -> list[str]:
    """``MISSED:`` lines when the spatial flight fails its verdict (exit 1), else an empty list.

    The rule of :func:`cubesat_res.analysis.reorient.plan.verdict`: a single method fails when its flight misses the
    target box; ``all`` fails when every flight of :data:`~cubesat_res.analysis.reorient.plan.VERDICT_METHODS` misses
    (``inverse-at-time-optimal`` breaks the torque limit by design and does not count).
    """
    from cubesat_res.analysis.reorient.plan import VERDICT_METHODS

    keys = [method] if method != "all" else [k for k in VERDICT_METHODS if k in result.flights]
    missed = [result.flights[k] for k in keys if k in result.flights and not result.flights[k].reached]
    if not missed or len(missed) < len(keys):
        return []
    deg = DEG_PER_RAD
    return [
        f"MISSED: {result.problem.name}: {f.method} flown on the spatial model misses the target box "
        f"(alpha error {f.final_alpha_error_rad * deg:+.4g} deg, rate error {f.final_rate_error_rad_s * deg:+.4g} "
        f"deg/s, tilt {f.final_tilt_rad * deg:+.4g} deg; box {result.box.alpha_rad * deg:g} deg, "
        f"{result.box.rate_rad_s * deg:g} deg/s)"
        for f in missed
    ]
