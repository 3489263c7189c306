"""``damp`` in bdot mode: m = −k Ḃ detumbling (Belokonov & Kramlikh 2022, §3.1).

The scenario's spatial run, the textbook's planar model at the same inclination, a sweep of inclinations and
the gain design; the runs themselves are :mod:`cubesat_res.analysis.damping.bdot_runs`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from cubesat_res.analysis.damping.bdot_runs import BdotRun, run_bdot_planar, run_bdot_spatial
from cubesat_res.analysis.environment import planar_coefficients
from cubesat_res.analysis.results import compact_repr
from cubesat_res.constants import R_EARTH_M
from cubesat_res.errors import InfeasibleError, ParameterError, ScenarioError, param
from cubesat_res.units import deg_to_rad, rad_to_deg

#: Inclinations [deg] of the B-dot comparison (the textbook does not give its inclination).
BDOT_INCLINATIONS_RAD = tuple(deg_to_rad(x) for x in (30.0, 51.6, 70.0, 90.0, 97.5))


@compact_repr
@dataclass(frozen=True)
class BdotResult:
    """Result of ``damp`` with ``control.mode: bdot``.

    Attributes
    ----------
    run : BdotRun
        The scenario's spatial run.
    planar_run : BdotRun
        The textbook's planar model at the same inclination (ideal law, aligned dipole).
    inclination_runs : tuple of (float, BdotRun, BdotRun)
        (i [rad], spatial run, planar run) for :data:`BDOT_INCLINATIONS_RAD` (only the times are kept).
    designed : bool
    design_trials : tuple of (float, float or None, float)
        (gain, time to target [s] or None, final rate [rad/s]) of the gains tried by the design.
    field_model : str
        "dipole" or "igrf".
    field_epoch : str or None
        ISO 8601 epoch of the IGRF coefficients (igrf only).
    target_met : bool or None
        ``run`` settled at or below the target rate by the target time (:func:`target_met`); None without a target.
    textbook_example : bool
        The scenario is the textbook's example (:func:`is_textbook_example`).
    """

    scenario_name: str
    gain: float
    max_dipole_Am2: float | None
    tilt_rad: float
    inclination_rad: float
    target_rate_rad_s: float | None
    target_time_s: float | None
    run: BdotRun
    planar_run: BdotRun
    inclination_runs: tuple
    designed: bool
    design_trials: tuple = ()
    field_model: str = "dipole"
    field_epoch: str | None = None
    target_met: bool | None = None
    textbook_example: bool = False


#: The textbook's B-dot example (Belokonov & Kramlikh 2022, §3.1, Fig. 3.2): k = 42400 A m^2 s/T from 10 °/s about
#: the orbit normal to 0.005 °/s in 5646 s. A scenario is "the textbook's" when its gain, initial body rates and
#: target rate are these (:func:`is_textbook_example`); only then is the 5646 s drawn as a reference.
TEXTBOOK_GAIN = 42400.0
TEXTBOOK_INITIAL_RATES_RAD_S = (0.0, deg_to_rad(10.0), 0.0)
TEXTBOOK_TARGET_RATE_RAD_S = deg_to_rad(0.005)
TEXTBOOK_TIME_TO_TARGET_S = 5646.0


def is_textbook_example(gain, initial_rates_rad_s, target_rate_rad_s, rel=1e-9) -> bool:
    """True when the gain [A m^2 s/T], the initial body rates [rad/s] (body axes) and the target rate [rad/s]
    are those of the textbook's example (:data:`TEXTBOOK_GAIN` etc., Belokonov & Kramlikh 2022, §3.1)."""
    if target_rate_rad_s is None:
        return False
    if not math.isclose(float(gain), TEXTBOOK_GAIN, rel_tol=rel):
        return False
    if not math.isclose(float(target_rate_rad_s), TEXTBOOK_TARGET_RATE_RAD_S, rel_tol=rel):
        return False
    return all(
        math.isclose(float(a), b, rel_tol=rel, abs_tol=1e-12)
        for a, b in zip(initial_rates_rad_s, TEXTBOOK_INITIAL_RATES_RAD_S)
    )


def _bdot_runs(scenario, gain, inclination_rad, duration_s, target_rate):
    """The spatial run at the scenario's inclination, or at ``inclination_rad`` [rad] when given; the satellite's
    magnetic elements (``satellite.magnetic``) act in ``environment.magnetic_field`` at that inclination."""
    from cubesat_res.analysis.simulate.inputs import scenario_magnetics

    ctl = scenario.control
    sim = scenario.simulation
    incl = scenario.orbit.inclination_rad if inclination_rad is None else float(inclination_rad)
    try:
        magnetics = scenario_magnetics(scenario, inclination_rad=incl)
        sp = run_bdot_spatial(
            scenario.satellite.derived(),
            scenario.environment,
            scenario.orbit,
            scenario.initial_state,
            gain,
            ctl.max_dipole_Am2,
            ctl.field.tilt_rad,
            duration_s,
            target_rate_rad_s=target_rate,
            output_step_s=sim.output_step_s,
            rtol=sim.rtol,
            atol=sim.atol,
            inclination_rad=incl,
            field_model=ctl.field.model,
            epoch=scenario.epoch,
            magnetics=magnetics,
        )
    except ScenarioError as exc:  # name the scenario (the CLI shows its file) in a field error
        if exc.source is None:
            exc.source = scenario.name
        raise exc from None
    return sp, incl


def _bdot_planar(scenario, inclination_rad, gain, duration_s, target_rate):
    c = planar_coefficients(scenario)
    ist = scenario.initial_state
    w_ref = float(np.linalg.norm(ist.rates_rad_s))
    rate0 = float(ist.rates_rad_s[1]) if abs(ist.rates_rad_s[1]) > 0 else w_ref
    return run_bdot_planar(
        c.k_a_per_s2,
        c.k_g_per_s2,
        c.transverse_inertia_kg_m2,
        R_EARTH_M + c.altitude_m,
        c.orbital_rate_rad_s,
        inclination_rad,
        ist.alpha_rad,
        rate0,
        gain,
        duration_s,
        u0_rad=scenario.orbit.argument_of_latitude_rad,
        max_dipole_Am2=scenario.control.max_dipole_Am2,
        target_rate_rad_s=target_rate,
        output_step_s=scenario.simulation.output_step_s,
    )


def design_bdot_gain(scenario, gains=None, refine=6):
    """Smallest gain whose spatial run meets the target (the dipole limit applied), verified on the final run.

    Every candidate is integrated with exactly the settings of the run that reports the design (the
    scenario's ``simulation.duration_s``, output step and tolerances, :func:`_bdot_runs`): the time to the
    target is the time after which |ω| *stays* at or below the target rate to the end of the run, so a
    shorter trial run (ending at the target time) can accept a gain whose rate climbs back above the target
    later in the reported run. A log grid of gains is tried in increasing order; the first feasible one is
    refined by bisection in log k against the previous (infeasible) grid point. Time to target is not
    monotone in k (a large gain saturates and, unsaturated, locks the body to the field), so the grid, not a
    single root search, decides feasibility, and the returned gain is always one whose own run met the target.

    Returns
    -------
    tuple
        (gain or None, trials as (gain, time_to_target_s, final_rate_rad_s), the accepted gain's
        :class:`BdotRun` or None).
    """
    tg = scenario.control.target
    duration = scenario.simulation.duration_s
    grid = gains if gains is not None else np.geomspace(1e3, 1e6, 13)
    trials = []
    runs = {}

    def ok(k):
        run, _ = _bdot_runs(scenario, float(k), None, duration, tg.rate_rad_s)
        trials.append((float(k), run.time_to_target_s, run.final_rate_rad_s))
        runs[float(k)] = run
        return target_met(run, tg.time_s)

    prev = None
    for k in grid:
        if ok(k):
            if prev is None:
                return float(k), tuple(trials), runs[float(k)]
            lo, hi = math.log(prev), math.log(float(k))
            best = float(k)
            for _ in range(refine):
                mid = 0.5 * (lo + hi)
                if ok(math.exp(mid)):
                    hi, best = mid, math.exp(mid)
                else:
                    lo = mid
            return best, tuple(trials), runs[best]
        prev = float(k)
    return None, tuple(trials), None


def target_met(run: BdotRun, target_time_s: float) -> bool:
    """The run's rate settled at or below the target (for good, to the end of the run) by ``target_time_s`` [s]."""
    return run.time_to_target_s is not None and run.time_to_target_s <= target_time_s


def analyse_bdot(scenario, design: bool = False, inclinations_rad=BDOT_INCLINATIONS_RAD, on_phase=None) -> BdotResult:
    """``damp`` in bdot mode: the spatial run, the textbook's planar model, and a sweep of inclinations.

    Parameters
    ----------
    scenario : cubesat_res.config.Scenario
        Needs ``orbit``, ``initial_state`` (spatial), ``simulation``, ``control.mode: bdot``.
    design : bool
        Find the gain from ``control.target`` (:func:`design_bdot_gain`).
    inclinations_rad : sequence of float
        Inclinations of the comparison sweep [rad] (empty to skip).
    on_phase : callable, optional
        Called with the name of each sub-phase entered ("design", "spatial run", "planar model",
        "inclination sweep"), so that an interrupted run can say where it stopped.

    Raises
    ------
    InfeasibleError
        When the design finds no gain.
    """
    scenario.require("orbit", "initial_state", "simulation")
    ctl = scenario.control
    tg = ctl.target
    trials = ()
    phase = on_phase if on_phase is not None else (lambda name: None)
    if design:
        phase("design")
        if tg is None:
            raise ParameterError(f"{param('design')} needs control.target (rate_deg_s, time_s)", source=scenario.name)
        if scenario.simulation.duration_s < tg.time_s:
            raise ParameterError(
                f"simulation.duration_s: must be >= control.target.time_s = {tg.time_s:g} s for "
                f"{param('design')} (the design is verified on the run that reports it), got {scenario.simulation.duration_s:g}",
                source=scenario.name,
            )
        gain, trials, verified_run = design_bdot_gain(scenario)
        if gain is None:
            best = min(trials, key=lambda x: x[2])
            raise InfeasibleError(
                f"no gain in 1e3..1e6 A m^2 s/T brings |ω| to {tg.rate_deg_s:g} °/s within "
                f"{tg.time_s:g} s (dipole limit {ctl.max_dipole_Am2} A m^2); the lowest final rate was "
                f"{rad_to_deg(best[2]):.3g} °/s at k = {best[0]:.3g}. Larger gains saturate the dipole, so the "
                "torque, not the gain, limits the decay; and B-dot cannot bring |ω| below the rotation of the field "
                "along the orbit (of the order of the orbital rate, 0.06–0.2 °/s here), around which the "
                "gravity-gradient and aerodynamic torques keep the body oscillating",
                source=scenario.name,
            )
    else:
        if ctl.gain is None:
            raise ParameterError(f"control.gain is missing (or run with {param('design')})", source=scenario.name)
        gain = float(ctl.gain)
    duration = scenario.simulation.duration_s
    target = tg.rate_rad_s if tg is not None else 0.0
    if design:
        run, incl = verified_run, scenario.orbit.inclination_rad  # the design's own run: same model and settings
    else:
        phase("spatial run")
        run, incl = _bdot_runs(scenario, gain, None, duration, target)
    phase("planar model")
    planar_run = _bdot_planar(scenario, incl, gain, duration, target)
    phase("inclination sweep")
    sweep = []
    for i_rad in inclinations_rad:
        sp, _ = _bdot_runs(scenario, gain, i_rad, duration, target)
        sweep.append((i_rad, sp, _bdot_planar(scenario, i_rad, gain, duration, target)))
    return BdotResult(
        scenario.name,
        gain,
        ctl.max_dipole_Am2,
        ctl.field.tilt_rad,
        scenario.orbit.inclination_rad,
        None if tg is None else tg.rate_rad_s,
        None if tg is None else tg.time_s,
        run,
        planar_run,
        tuple(sweep),
        design,
        trials,
        ctl.field.model,
        scenario.epoch.isoformat() if ctl.field.model == "igrf" else None,
        None if tg is None else target_met(run, tg.time_s),
        is_textbook_example(gain, scenario.initial_state.rates_rad_s, None if tg is None else tg.rate_rad_s),
    )


def bdot_verdict(result: BdotResult) -> str | None:
    """The ``MISSED:`` message when the run misses the scenario's target rate in time (``damp`` exits 1), else None.

    A target in the scenario (``control.target``) is a requirement: a given gain that misses it is a verdict as
    much as a ``--design`` whose reported gain misses it (the design verifies its candidates on the run that
    reports them, :func:`design_bdot_gain`, so for it this is the last check of that promise). No target, no
    verdict.
    """
    if result.target_met is not False:
        return None
    what = "design" if result.designed else "given"
    t = result.run.time_to_target_s
    when = "is never reached for good" if t is None else f"is reached for good only at {t:.0f} s"
    assert result.target_rate_rad_s is not None and result.target_time_s is not None  # target_met needs a target
    return (
        f"{result.scenario_name}: k = {result.gain:.5g} A m^2 s/T ({what}) missed the target: "
        f"{rad_to_deg(result.target_rate_rad_s):g} °/s {when}, the target time is {result.target_time_s:g} s"
    )
