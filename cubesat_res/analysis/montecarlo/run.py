"""Probability of resonance over dispersed initial conditions and parameters (``cubesat-res montecarlo``).

A scenario with ``monte_carlo`` and ``dispersions`` sections becomes a :class:`MonteCarloPlan`
(:func:`plan_montecarlo`, which rejects what can never give a valid sample). Sample i — its
dispersed values from :func:`cubesat_res.ensemble.sampling.sample_values` — is run by
:func:`evaluate_sample`: its values set in the plan's template, validated once
(:class:`~cubesat_res.analysis.ensemble_plans.TaskTemplate`: only the sections a sample changes are validated
again, with the one-line errors of the file), its set-up by :func:`~cubesat_res.analysis.simulate.run.build_setup`
(the template's parameter vector or initial state when the sample leaves what they are made of) and its run by
:func:`~cubesat_res.analysis.simulate.run.run_setup`, as ``simulate`` (same compiled right-hand side, integrator
and resonance detector); it is reduced to a :class:`SampleOutcome`; no time history leaves the worker. :func:`cubesat_res.analysis.montecarlo.summary.summarise` turns the outcomes into
P(violation) with its Wilson interval, the probability of each resonant ratio, α_max quantiles and a
rank-correlation sensitivity table.
"""

from __future__ import annotations

import copy
import math
import time
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, Callable, Iterable, Optional

import numpy as np

from cubesat_res.analysis.critical import critical_curves
from cubesat_res.analysis.ensemble_plans import TaskTemplate, plan_fingerprint, reason, scenario_template
from cubesat_res.config import MonteCarlo, set_paths
from cubesat_res.ensemble import sampling
from cubesat_res.errors import CubesatResError, ParameterError, ScenarioError, attach_source, param
from cubesat_res.models.resonance import static_instability

#: Simulated time per block of a sample [s]: the step sequence does not depend on it (the integrator
#: never shortens a step to a block's end), nor do the detector's windows; only the per-block overheads do
#: (fewer blocks: fewer Python calls; a block of ~8 600 output rows stays below the size where each
#: allocation is a fresh mapping whose pages fault in, ~1 ms per 17 000 rows).
SAMPLE_CHUNK_S = 43200.0


@dataclass(frozen=True)
class SampleContext:
    """What every sample shares (sent to each worker once)."""

    base: dict  # the scenario as a mapping (file units), without monte_carlo / dispersions
    alpha_limit_rad: float
    duration_s: Optional[float]
    template: TaskTemplate  # ``base`` validated, with its set-up


@dataclass(frozen=True)
class SampleTask:
    """Sample ``index`` with its dispersed values ``{path: value}`` (file units)."""

    index: int
    values: dict


@dataclass(frozen=True)
class SampleOutcome:
    """The reduced result of one sample (SI units, radians).

    ``valid`` False: the sampled scenario did not validate (``reason`` says why); the physical
    fields are then NaN / empty. ``resonances`` lists every detected event as (ratio label,
    precession); the ``resonance_*`` fields describe the first.
    """

    index: int
    values: dict
    valid: bool
    reason: str = ""
    alpha_max_rad: float = math.nan
    t_exceed_s: float = math.nan  # first output time with α > the limit; NaN if never
    violated: bool = False
    precession_start: str = ""
    resonances: tuple = ()
    resonance_t_s: float = math.nan
    resonance_altitude_m: float = math.nan
    end_altitude_m: float = math.nan
    wall_s: float = 0.0
    # the resonance-avoidance loop's twin with the loop off (control.compare_off); None: not run
    violated_off: Optional[bool] = None
    alpha_max_off_rad: float = math.nan

    @property
    def resonance_ratio(self) -> str:
        return self.resonances[0][0] if self.resonances else ""

    @property
    def resonance_precession(self) -> str:
        return self.resonances[0][1] if self.resonances else ""


@dataclass(frozen=True)
class MonteCarloPlan:
    """A validated ensemble: base scenario, dispersions, sampling, limit."""

    name: str
    context: SampleContext
    dispersions: tuple  # ((path, Dispersion), ...) in file order
    samples: int
    seed: int
    sampling: str
    alpha_limit_rad: float
    duration_s: float
    start_altitude_m: float
    fingerprint: str  # identifies everything a sample depends on (not the sample count)
    unstable: Optional[str] = None  # why the nominal design is statically unstable (None: it is stable)
    loop_off: bool = False  # every sample also runs with the resonance-avoidance loop off (control.compare_off)

    @property
    def paths(self) -> tuple[str, ...]:
        return tuple(p for p, _ in self.dispersions)

    def tasks(self, start: int, stop: int, skip: Iterable[int] = ()) -> "SampleTasks":
        """The tasks of samples ``start … stop − 1`` except those in ``skip`` (a lazy sequence: nothing is
        drawn, and no list of the indices is made, until a slice is taken)."""
        return SampleTasks(self, sampling.IndexRuns(start, stop, skip))


class SampleTasks(Sequence):
    """Sample tasks made on access (their values drawn only when a slice is taken, one draw of the sample
    design per run of consecutive indices), so that memory does not grow with the number of samples.
    Sample i's values depend only on (seed, i): not on the slices taken, their size or their order."""

    def __init__(self, plan: MonteCarloPlan, indices: "sampling.IndexRuns"):
        self.plan, self.indices = plan, indices

    def __len__(self) -> int:
        return len(self.indices)

    def __getitem__(self, key):
        if isinstance(key, slice):
            lo, hi, step = key.indices(len(self.indices))
            if step != 1:
                return [self[k] for k in range(lo, hi, step)]
            return self._make(self.indices.runs(lo, hi))
        k = int(key) + (len(self.indices) if int(key) < 0 else 0)
        if not 0 <= k < len(self.indices):
            raise IndexError(f"task {key} out of range for {len(self.indices)} tasks")
        return self._make(self.indices.runs(k, k + 1))[0]

    def _make(self, runs) -> list[SampleTask]:
        out: list[SampleTask] = []
        p = self.plan
        for a, b in runs:  # one draw of the sample design per run of consecutive indices
            vals = sampling.sample_values(p.dispersions, p.sampling, p.seed, a, b)
            out.extend(SampleTask(i, v) for i, v in zip(range(a, b), vals))
        return out


def plan_montecarlo(
    scenario, source: str = "<scenario>", *, samples: Optional[int] = None, seed: Optional[int] = None
) -> MonteCarloPlan:
    """Check a scenario for ``montecarlo`` and build its plan.

    Each dispersion is probed at both ends of its support (a large magnitude for an unbounded
    one) with the other fields at their base values: a support that can give a scenario that
    does not validate (e.g. a normal distribution on a mass, an altitude outside the atmosphere
    model) is rejected here, before any sample runs.

    Raises
    ------
    ScenarioError
        ``<source>: <field>: <what is allowed>``.
    """
    from cubesat_res.analysis.simulate.run import build_setup

    if not scenario.dispersions:
        raise ScenarioError("dispersions: montecarlo needs at least one dispersed field", source=str(source))
    mc = scenario.monte_carlo or MonteCarlo()
    n = int(samples if samples is not None else mc.samples)
    if n < 1:
        raise ParameterError(f"{param('samples')}: must be >= 1, got {n}", source=str(source))
    if mc.sampling == "sobol" and n > sampling.SOBOL_MAX_POINTS:
        raise ParameterError(
            f"{param('samples')}: the sobol design has at most 2^30 = {sampling.SOBOL_MAX_POINTS} points, got {n} "
            "(give fewer samples, or monte_carlo.sampling: random)",
            source=str(source),
        )
    s = int(seed if seed is not None else mc.seed)
    if s < 0:
        raise ParameterError(f"{param('seed')}: must be >= 0, got {s}", source=str(source))
    base, template = scenario_template(scenario, ("monte_carlo", "dispersions"), str(source))
    with attach_source(template.scenario.name, str(source)):  # the file, with the field and range the setup names
        setup = build_setup(template.scenario, duration_s=mc.duration_s)
    template = TaskTemplate(template.scenario, setup)
    disp = tuple(scenario.dispersions.items())
    for path, d in disp:
        for end in sampling.support(d):
            probe = end if math.isfinite(end) else math.copysign(1e12, end)
            if d.kind == "lognormal" and end == 0.0:
                probe = 1e-12 * d.params.median
            try:
                template.task({path: probe}, source, mc.duration_s)
            except ScenarioError as exc:
                raise ScenarioError(
                    f"dispersions.{path}: the {d.kind} distribution can give {probe:g}, "
                    f"which gives an invalid scenario ({reason(exc, source)}); narrow its support "
                    "(uniform, truncnormal, lognormal or choice)",
                    source=str(source),
                ) from None
    ctx = SampleContext(base=base, alpha_limit_rad=mc.alpha_limit_rad, duration_s=mc.duration_s, template=template)
    ident = dict(
        base=base,
        dispersions={p: d.model_dump(mode="json", exclude_none=True) for p, d in disp},
        seed=s,
        sampling=mc.sampling,
        alpha_limit_deg=mc.alpha_limit_deg,
        duration_s=setup.duration_s,
    )
    fingerprint = plan_fingerprint(ident)

    return MonteCarloPlan(
        name=scenario.name,
        context=ctx,
        dispersions=disp,
        samples=n,
        seed=s,
        sampling=mc.sampling,
        alpha_limit_rad=mc.alpha_limit_rad,
        duration_s=setup.duration_s,
        start_altitude_m=float(scenario.orbit.altitude_m),
        fingerprint=fingerprint,
        unstable=static_instability(scenario.satellite.derived()),
        loop_off=setup.avoidance is not None and setup.avoidance.compare_off,
    )


def sample_scenario(plan: MonteCarloPlan, index: int) -> tuple[dict, dict]:
    """The scenario (a mapping in file units) that sample ``index`` of ``plan`` runs, and its dispersed values.

    The base scenario with the sample's values set, the sample's duration in ``simulation.duration_s``, named
    ``<name>-sample-<index>``, without ``monte_carlo`` and ``dispersions``: ``simulate`` of it reruns the sample.

    Raises
    ------
    ScenarioError
        ``index`` outside the plan's samples.
    """
    if not 0 <= index < plan.samples:
        raise ScenarioError(
            f"sample index: must be in [0, {plan.samples - 1}] (the plan's samples), got {index}", source=plan.name
        )
    task = plan.tasks(index, index + 1)[0]
    changes = {**task.values, "name": f"{plan.name}-sample-{index}", "simulation.duration_s": plan.duration_s}
    mapping = copy.deepcopy(set_paths(plan.context.base, changes))  # the caller's to edit
    return mapping, dict(task.values)


def evaluate_sample(context: SampleContext, task: SampleTask) -> SampleOutcome:
    """Run one sample (its values set in the plan's template) through ``simulate``'s set-up, integrator and
    detector; reduce it.

    A sampled scenario that does not validate, or whose integration fails, gives an invalid
    outcome with the reason; it never raises for bad samples. A sample whose design is statically
    unstable (Δx ≤ 0) is a violation whatever α did within the run: it has no restoring torque.
    """
    from dataclasses import replace

    from cubesat_res.analysis.simulate.run import run_setup

    wall0 = time.perf_counter()
    try:
        sc, setup = context.template.task(task.values, "sample", context.duration_s)
        result = run_setup(
            setup,
            keep_history=False,
            reduced=True,
            alpha_limit_rad=context.alpha_limit_rad,
            chunk_s=SAMPLE_CHUNK_S,
        )
    except CubesatResError as exc:
        return SampleOutcome(
            index=task.index,
            values=task.values,
            valid=False,
            reason=reason(exc, "sample"),
            wall_s=time.perf_counter() - wall0,
        )
    unstable = static_instability(sc.satellite.derived()) is not None
    off = None
    if setup.avoidance is not None and setup.avoidance.compare_off:  # the same sample with the loop off
        from cubesat_res.analysis.simulate.avoidance import loop_off

        try:
            off = run_setup(
                loop_off(setup),
                keep_history=False,
                reduced=True,
                alpha_limit_rad=context.alpha_limit_rad,
                chunk_s=SAMPLE_CHUNK_S,
            )
        except CubesatResError as exc:
            return SampleOutcome(
                index=task.index,
                values=task.values,
                valid=False,
                reason=f"loop off: {reason(exc, 'sample')}",
                wall_s=time.perf_counter() - wall0,
            )
    out = reduce_result(result, task, context.alpha_limit_rad, time.perf_counter() - wall0)
    if off is not None:
        out = replace(
            out,
            violated_off=unstable or not math.isnan(off.stats.t_exceed_s),
            alpha_max_off_rad=off.alpha_max_rad,
        )
    return replace(out, violated=True) if unstable else out


def reduce_result(result, task: SampleTask, alpha_limit_rad: float, wall_s: float) -> SampleOutcome:
    """The :class:`SampleOutcome` of a :class:`~cubesat_res.analysis.simulate.types.SimulationResult`: the first
    exceedance from the kept history, else from ``stats.t_exceed_s`` (a run made with ``alpha_limit_rad``)."""
    if result.history is not None:
        over = np.nonzero(result.alpha_rad > alpha_limit_rad)[0]
        t_exceed = float(result.t_s[over[0]]) if over.size else math.nan
    else:
        t_exceed = result.stats.t_exceed_s
    events = result.detection.events
    first = events[0] if events else None
    return SampleOutcome(
        index=task.index,
        values=task.values,
        valid=True,
        alpha_max_rad=result.alpha_max_rad,
        t_exceed_s=t_exceed,
        violated=not math.isnan(t_exceed),
        precession_start=result.precession_start,
        resonances=tuple((e.label, e.precession) for e in events),
        resonance_t_s=first.t_s if first else math.nan,
        resonance_altitude_m=first.altitude_m if first else math.nan,
        end_altitude_m=float(result.stats.end_altitude_m) if result.stats.n_samples else math.nan,
        wall_s=wall_s,
    )


def run_montecarlo(
    plan: MonteCarloPlan,
    *,
    workers: Optional[int] = None,
    scheduler: Optional[str] = None,
    batch_size: Optional[int] = None,
    done: Iterable[int] = (),
    on_batch: Optional[Callable[[Sequence[Any]], None]] = None,
    keep: bool = True,
) -> list[SampleOutcome]:
    """Run the samples of ``plan`` not in ``done`` on the ensemble engine
    (:func:`~cubesat_res.ensemble.engine.run_collected`).

    ``on_batch(outcomes)`` is called with each finished batch (in completion order), e.g. to
    append it to ``samples.csv`` and advance a progress bar. Returns the new outcomes sorted by
    sample index (one small record per sample); with ``keep=False`` none are held (``[]``: the caller
    keeps what ``on_batch`` receives, e.g. the command's table, so that memory stays flat over 10⁶ samples).
    KeyboardInterrupt propagates after the workers are stopped; every batch passed to ``on_batch`` before
    it is complete.
    """
    from cubesat_res.ensemble.engine import run_collected, run_ensemble

    tasks = plan.tasks(0, plan.samples, skip=done)
    if not keep:
        for batch in run_ensemble(
            tasks, evaluate_sample, plan.context, workers=workers, scheduler=scheduler, batch_size=batch_size
        ):
            if on_batch is not None:
                on_batch(batch.outcomes)
        return []
    return run_collected(
        tasks,
        evaluate_sample,
        plan.context,
        workers=workers,
        scheduler=scheduler,
        batch_size=batch_size,
        on_batch=on_batch,
    )


def critical_rates_at_start(plan: MonteCarloPlan, scenario) -> list[tuple[str, str, float]]:
    """Eq. (29) critical rates of the excitable ratios at the start altitude: (label, precession, ω_kr [rad/s])
    (Barinova et al. 2021, eq. (29))."""

    atm = scenario.environment.atmosphere
    res = critical_curves(
        scenario.satellite.derived(), atm.density_function(), np.array([plan.start_altitude_m]), atm.describe()
    )
    return [
        (c.ratio.label, c.precession, float(c.rate_rad_s[0]))
        for c in res.curves
        if c.excitable and math.isfinite(float(c.rate_rad_s[0]))
    ]


def montecarlo(
    scenario,
    *,
    samples: Optional[int] = None,
    seed: Optional[int] = None,
    workers: Optional[int] = None,
    scheduler: Optional[str] = None,
    batch_size: Optional[int] = None,
    on_batch: Optional[Callable[[Sequence[Any]], None]] = None,
):
    """The Monte Carlo study in memory (:func:`cubesat_res.montecarlo`): :func:`plan_montecarlo` of the scenario with
    the overrides, its samples run on the ensemble engine, :func:`~cubesat_res.analysis.montecarlo.summary.montecarlo_result`.
    The command runs the same plan into a folder (resumable) and makes its result with the same function."""
    from cubesat_res.analysis.montecarlo.summary import montecarlo_result

    plan = plan_montecarlo(scenario, scenario.name, samples=samples, seed=seed)
    outcomes = run_montecarlo(plan, workers=workers, scheduler=scheduler, batch_size=batch_size, on_batch=on_batch)
    return montecarlo_result(plan, outcomes)
