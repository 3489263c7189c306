"""The one driver of a spatial run of :mod:`cubesat_res.models.dynamics`: ``simulate``, the Monte Carlo samples and
atlas cells (:mod:`~cubesat_res.analysis.montecarlo.run`, :mod:`~cubesat_res.analysis.atlas.cells`), the B-dot
spatial runs (:mod:`~cubesat_res.analysis.damping.bdot_runs`) and the reorientation flights
(:mod:`~cubesat_res.analysis.reorient.flight`) all go through it.

- The set-up: :func:`cubesat_res.analysis.simulate.inputs.run_inputs`, the one builder of every run's parameter
  vector and initial state (:mod:`cubesat_res.analysis.simulate.inputs`), from the initial attitude state
  (:func:`initial_state_y0` of a scenario's ``initial_state`` on its ``orbit``, or a flight's own); for a scenario,
  :func:`build_setup` adds the checks, the tolerances, the output step, the floor and the density function (a
  :class:`~cubesat_res.analysis.simulate.types.SimulationSetup`; an ensemble task's set-up takes from its
  template's what the task does not change).
- The integration: :func:`integrate`, the one call of :data:`cubesat_res.numerics.integrate.INTEGRATORS`, in chunks
  of simulated time, the output states streamed block by block to a consumer or collected; how it stopped is one
  of :data:`STOP_COMPLETED`, :data:`STOP_FLOOR`, :data:`STOP_INTERRUPTED`.
- The stream of a scenario's run: :func:`run_setup` feeds the blocks to the reductions of
  :mod:`cubesat_res.analysis.simulate.reduction` (derived angles, the resonance detector, chart series, the history
  fields of :class:`~cubesat_res.analysis.simulate.derived.StateHistory`) and returns a
  :class:`~cubesat_res.analysis.simulate.types.SimulationResult`; :func:`simulate` is the two in a row.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any, Callable, Optional

import numpy as np

from cubesat_res import defaults
from cubesat_res.analysis.critical import critical_curves
from cubesat_res.analysis.simulate.inputs import (
    along_orbit,
    has_magnetics,
    orbit_density_table,
    run_inputs,
    scenario_field,
    scenario_magnetics,
)
from cubesat_res.analysis.simulate.reduction import RunAccumulator
from cubesat_res.analysis.simulate.types import SimulationResult, SimulationSetup, SpatialRun
from cubesat_res.errors import Interrupted, ParameterError, ScenarioError, param
from cubesat_res.models import dynamics_inputs as dyn_in
from cubesat_res.models import frames
from cubesat_res.models.atmosphere.orbit_density import orbit_mean_profile
from cubesat_res.numerics import ivp

#: How a run stopped (``IntegrationResult.stop_reason``, ``SimulationResult.stop_reason``).
STOP_COMPLETED = ivp.STOP_COMPLETED
STOP_FLOOR = ivp.STOP_FLOOR
STOP_INTERRUPTED = ivp.STOP_INTERRUPTED

#: [deg] The spatial model's range of the Euler angle α (the angle between the long axis and the velocity).
SPATIAL_ALPHA_RANGE_DEG = (0.0, 180.0)


def check_spatial_alpha(state, name: str | None = None) -> None:
    """Refuse an initial α outside 0..180° for the spatial model (the schema's wider [-180, 360] is for the
    planar analyses, whose α is an angle in the orbit plane). Raises ScenarioError naming the field."""
    lo, hi = SPATIAL_ALPHA_RANGE_DEG
    if not lo <= state.alpha_deg <= hi:
        raise ScenarioError(
            f"the spatial model takes {lo:g}..{hi:g} deg (the Euler angle between the long axis and "
            f"the velocity), got {state.alpha_deg:g}",
            source=name or None,
            field="initial_state.alpha_deg",
        )


def initial_state_y0(state, orbit, *, source: str | None = None, alpha_rate: bool = True) -> np.ndarray:
    """The spatial model's initial state (:func:`cubesat_res.models.dynamics_inputs.initial_state`) of a scenario's
    ``initial_state`` on its ``orbit`` (altitude, argument of latitude), after :func:`check_spatial_alpha`.

    ``alpha_rate``: add the share of ω_rel of a separately given α' (P eq. (4) with ψ' = φ' = 0), as ``simulate``
    reads the section; False takes the body rates alone (the B-dot runs, as their planar twin does).
    """
    check_spatial_alpha(state, source)
    rates = np.array(state.rates_rad_s, dtype=float)
    if alpha_rate and state.alpha_rate_rad_s != 0.0:
        rates = rates + frames.euler_rates_to_omega_rel(
            0.0, state.alpha_rate_rad_s, 0.0, state.alpha_rad, state.phi_rad
        )
    return dyn_in.initial_state(
        state.psi_rad,
        state.alpha_rad,
        state.phi_rad,
        rates,
        float(orbit.altitude_m),
        rates_frame=state.rates_frame,
        u0_rad=float(orbit.argument_of_latitude_rad),
    )


def build_setup(
    scenario,
    *,
    duration_s: Optional[float] = None,
    integrator: Optional[str] = None,
    reuse: Optional[tuple[Any, SimulationSetup]] = None,
) -> SimulationSetup:
    """Check a :class:`cubesat_res.config.Scenario` for a spatial run and build the run's inputs.

    ``reuse``: a scenario and its set-up (an ensemble's template) whose parameter vector and initial state are
    taken when ``scenario`` shares the sections they are made of (the same objects, as
    :func:`cubesat_res.config.with_overrides` leaves the sections a task does not change), instead of being
    built again (the same numbers).

    Raises
    ------
    ScenarioError
        A missing section, duration ≤ 0, an output step longer than the duration, an unknown integrator.
    """
    from cubesat_res.numerics.integrate import INTEGRATORS

    scenario.require("orbit", "initial_state")
    sim = scenario.simulation
    if sim is None and duration_s is None:
        raise ParameterError(
            f"simulate needs the 'simulation' section (or {param('duration_s')})", source=scenario.name
        )
    dur = float(duration_s if duration_s is not None else sim.duration_s)
    if not (dur > 0 and math.isfinite(dur)):
        raise ParameterError(f"{param('duration_s')}: must be > 0 s, got {dur:g}", source=scenario.name)
    out_step = float(sim.output_step_s) if sim is not None else defaults.OUTPUT_STEP_S
    if out_step > dur:
        raise ScenarioError(
            f"simulation.output_step_s ({out_step:g} s) must not exceed the duration ({dur:g} s)", source=scenario.name
        )
    name = integrator or (sim.integrator if sim is not None else "dopri853")
    if name not in INTEGRATORS:
        raise ScenarioError(f"integrator must be one of {', '.join(INTEGRATORS)}, got {name!r}", source=scenario.name)
    env = scenario.environment
    sat = scenario.satellite.derived()
    density_fn = env.atmosphere.density_function()
    lo, hi = env.atmosphere.altitude_range_m()
    h0 = float(scenario.orbit.altitude_m)
    floor = float(env.floor_altitude_km) * 1e3 if env.floor_altitude_km is not None else float(lo)
    if env.orbital_decay and h0 <= floor:
        raise ScenarioError(
            f"orbit.altitude_km ({h0 / 1e3:g}) must be above the floor ({floor / 1e3:g} km)", source=scenario.name
        )
    along = along_orbit(env.atmosphere)
    atmosphere_range = (float(lo), float(hi))
    table = None
    if along:  # ρ(t, H, u) tabulated over the run (shared by the runs of the same sky and orbit, the cache)
        table_lo = max(float(lo), min(floor - 1e3, h0)) if env.orbital_decay else h0
        table = orbit_density_table(scenario, dur, table_lo, h0)
        atmosphere_range = table.altitude_range_m
        density_fn = orbit_mean_profile(table, table.t0_s, env.atmosphere.density_scale)
    params = y0 = None
    avoiding = scenario.control.mode == "resonance_avoidance"
    if reuse is not None and not has_magnetics(scenario) and not avoiding:
        # the template's parts made of the same (shared) sections; a magnetic design's parameters and state also
        # hang on the orbit's plane and the epoch (the field), so such a scenario builds its own, and so do the
        # parameters of a density along the orbit (the plane, the epoch and the span)
        like, like_setup = reuse
        same_sky = not along or (
            like.orbit is scenario.orbit and like.epoch == scenario.epoch and like_setup.duration_s == dur
        )
        if (
            like.satellite is scenario.satellite
            and like.environment is env
            and float(like.orbit.altitude_m) == h0
            and same_sky
        ):
            params = like_setup.params
        if like.initial_state is scenario.initial_state and like.orbit is scenario.orbit:
            y0 = like_setup.y0
    if y0 is None:
        y0 = initial_state_y0(scenario.initial_state, scenario.orbit, source=scenario.name)
    params, y0 = run_inputs(
        sat,
        env,
        h0,
        y0,
        params=params,
        density_fn=density_fn if along else None,
        orbit_density=None if table is None else (table, env.atmosphere.density_scale),
        magnetics=scenario_magnetics(scenario),
    )
    avoidance = None
    if avoiding:
        from cubesat_res.analysis.simulate.avoidance import with_avoidance

        params, avoidance = with_avoidance(scenario, params, y0, *scenario_field(scenario))
    return SimulationSetup(
        name=scenario.name,
        sat=sat,
        params=params,
        y0=y0,
        duration_s=dur,
        output_step_s=out_step,
        rtol=float(sim.rtol) if sim is not None else defaults.RTOL,
        atol=float(sim.atol) if sim is not None else defaults.ATOL,
        integrator=name,
        floor_altitude_m=floor if env.orbital_decay else -math.inf,
        window_s=(float(sim.window_s) if sim is not None and sim.window_s is not None else None),
        density_fn=density_fn,
        orbital_decay=bool(env.orbital_decay),
        inclination_rad=float(scenario.orbit.inclination_rad),
        atmosphere_range_m=atmosphere_range,
        avoidance=avoidance,
    )


def integrate(
    run: SpatialRun,
    *,
    on_output: Optional[ivp.OutputSink] = None,
    chunk_s: float = defaults.CHUNK_S,
    progress: Optional[Callable[[float], None]] = None,
    end_sample: bool = False,
) -> ivp.IntegrationResult:
    """Integrate a spatial run from t = 0 with its integrator (:data:`cubesat_res.numerics.integrate.INTEGRATORS`).

    Parameters
    ----------
    on_output : callable, optional
        ``on_output(t_s, y)`` with each block of output states, in time order, the last state included (the
        floor event or the interruption sample, or the end): the stream; the result then holds the last state
        only. Without it the result holds every output state.
    chunk_s : float
        Simulated time between returns to Python (progress, Ctrl-C, the blocks of the stream) [s]; the steps
        taken do not depend on it.
    progress : callable, optional
        Called with the simulated time reached [s] after each chunk.
    end_sample : bool
        Collected output only: when the output grid stops short of the end (a rounding of the step), integrate
        on from its last sample to the end and add the state there.

    Raises
    ------
    cubesat_res.errors.Interrupted
        Ctrl-C or SIGTERM, with the result up to the stop as ``partial`` (stop reason :data:`STOP_INTERRUPTED`).
    """
    from cubesat_res.numerics.integrate import INTEGRATORS

    solver = INTEGRATORS[run.integrator]
    options = dict(rtol=run.rtol, atol=run.atol, floor_altitude_m=run.floor_altitude_m)
    out = solver(
        run.params,
        run.y0,
        0.0,
        run.duration_s,
        output_step_s=run.output_step_s,
        chunk_s=chunk_s,
        progress=progress,
        on_output=on_output,
        **options,
    )
    t_last = float(out.t_s[-1])
    if end_sample and on_output is None and out.stop_reason == STOP_COMPLETED and t_last < run.duration_s * (1 - 1e-9):
        rest = solver(run.params, out.y[-1], t_last, run.duration_s, output_step_s=run.duration_s - t_last, **options)
        out = dataclasses.replace(out, t_s=np.append(out.t_s, run.duration_s), y=np.vstack([out.y, rest.y[-1:]]))
    return out


def critical_over_run(setup: SimulationSetup, lo_m: float, hi_m: float, n: int = 400):
    """Critical curves (P eq. (29)) over the run's altitudes ± 2 km (at least 5 %), within the atmosphere
    model's range [m]; values for the ω_x chart."""

    pad = max(2e3, 0.05 * (hi_m - lo_m))
    a_lo, a_hi = setup.atmosphere_range_m
    grid = np.linspace(max(lo_m - pad, a_lo), min(hi_m + pad, a_hi), n)
    return critical_curves(setup.sat, setup.density_fn, grid)


def run_setup(
    setup: SimulationSetup,
    *,
    progress: Optional[Callable[[float], None]] = None,
    chunk_s: float = defaults.CHUNK_S,
    on_block: Optional[Callable] = None,
    keep_history: bool = True,
    reduced: bool = False,
    alpha_limit_rad: Optional[float] = None,
) -> SimulationResult:
    """Integrate a :class:`SimulationSetup`, streaming the samples through the reductions.

    Parameters
    ----------
    progress : callable, optional
        Called with the simulated time reached [s] after each chunk.
    chunk_s : float
        Simulated time per block [s].
    on_block : callable, optional
        ``on_block(chunk, windows)`` for each block: a :class:`StateChunk` (``None`` for the windows
        that end with the run) and the analysis windows it completed as ``(WindowStats, flag)``
        (``flag``: the window belongs to a run flagged as a resonance so far). For the MCAP log.
    keep_history : bool
        Keep every sample in the result (tests, library use); the CLI streams instead.
    reduced : bool
        Only what an ensemble sample needs (``montecarlo``): no chart series (``stats.series`` empty) and
        no critical curves (``critical`` None); the detector, α max, altitudes and precessions as usual.
    alpha_limit_rad : float, optional
        Record the first output time with α above this [rad] in ``stats.t_exceed_s``.

    Raises
    ------
    cubesat_res.errors.Interrupted
        Ctrl-C (or SIGTERM) ends the integration early: its ``partial`` is the :class:`SimulationResult` of
        what was integrated (``stop_reason`` :data:`STOP_INTERRUPTED`).
    """
    acc = RunAccumulator(setup, on_block, keep_history, series=not reduced, alpha_limit_rad=alpha_limit_rad)
    loop = None
    sink: Callable = acc
    if setup.avoidance is not None:  # the loop's report from the same stream
        from cubesat_res.analysis.simulate.avoidance import AvoidanceAccumulator

        loop = AvoidanceAccumulator(setup)

        def sink(t_s, y) -> None:
            acc(t_s, y)
            loop(t_s, y)

    try:
        out = integrate(setup, on_output=sink, chunk_s=chunk_s, progress=progress)
    except Interrupted as exc:
        raise Interrupted(_result(setup, acc, exc.partial, reduced, loop), exc.exit_code) from exc
    return _result(setup, acc, out, reduced, loop)


def _result(setup: SimulationSetup, acc: RunAccumulator, out, reduced: bool, loop=None) -> SimulationResult:
    """The :class:`SimulationResult` of an integration ``out`` whose samples ``acc`` (and ``loop``) reduced."""
    det, flags = acc.finish()
    stats = acc.statistics()
    crit = (
        critical_over_run(setup, stats.min_altitude_m, stats.max_altitude_m)
        if stats.n_samples and not reduced
        else None
    )
    return SimulationResult(
        name=setup.name,
        integrator=setup.integrator,
        n_steps=out.n_steps,
        n_rejected=out.n_rejected,
        n_rhs=out.n_rhs,
        integration_wall_s=out.wall_s - acc.consumer_wall_s,
        stop_reason=out.stop_reason,
        duration_requested_s=setup.duration_s,
        t_end_s=out.t_end_s,
        floor_altitude_m=setup.floor_altitude_m,
        detection=det,
        resonance_flags=flags,
        stats=stats,
        critical=crit,
        sat=setup.sat,
        density_fn=setup.density_fn,
        history=acc.history_dict(),
        rods=acc.rod_series(),
        avoidance=loop.finish() if loop is not None else None,
    )


def simulate(
    scenario,
    *,
    duration_s: Optional[float] = None,
    integrator: Optional[str] = None,
    progress: Optional[Callable[[float], None]] = None,
    keep_history: bool = True,
) -> SimulationResult:
    """Simulate a scenario: :func:`build_setup` then :func:`run_setup` (the history kept by default)."""
    return run_setup(
        build_setup(scenario, duration_s=duration_s, integrator=integrator),
        progress=progress,
        keep_history=keep_history,
    )
