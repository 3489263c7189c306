"""The ``check`` study: a design and the command's options -> the verdict of one method, with what it rests on.

One function, :func:`check`, behind the command (which renders the outcome: text, JSON, CSV, JUnit, annotations,
the chart) and the Python API (:func:`cubesat_res.check`, which returns it). The options are one type,
:class:`CheckOptions`, from the command line down.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field, replace
from datetime import datetime
from pathlib import Path
from typing import Any, Callable, Optional, Sequence

import numpy as np

from cubesat_res.analysis.check.advice import CheckAdvice, advise
from cubesat_res.analysis.check.gate import (
    CheckResult,
    CheckSettings,
    ProbabilityCheck,
    alpha_limit_deg,
    check_probability,
    check_scenario,
    merge_requirements,
)
from cubesat_res.analysis.check.verdict import (
    atlas_verdict,
    dominance_case,
    formula_verdict,
    probability_verdict,
    timeline_verdict,
    unstable_verdict,
)
from cubesat_res.analysis.critical import CriticalResult
from cubesat_res.analysis.results import compact_repr
from cubesat_res.analysis.timeline_atlas import atlas_map
from cubesat_res.analysis.torque_budget import TorqueBudget, budget_over
from cubesat_res.analysis.verdict import Failure, Verdict
from cubesat_res.choices import CheckMethod, Format
from cubesat_res.errors import ScenarioError
from cubesat_res.units import deg_to_rad


@dataclass(frozen=True)
class CheckOptions:
    """The options of ``check``, from the command line down: the method, the overrides of the design's requirements
    and the outputs.

    ``method``: formula | monte-carlo | atlas; ``spin_deg_s``/``altitude_km``: (lo, hi) [°/s], [km];
    ``margin_pct`` [%]; ``precession``: direct | reverse | both; ``alpha_limit_deg``: the α limit [deg] (default:
    the design's); ``activity``: the ``LO:HI`` solar-activity levels (formula only); ``fmt``: text | json | csv |
    github; ``junit_xml``/``plot``: the files to write (None: not written; the study ignores them); ``suggest``: on a
    failing verdict, the nearest passing design from a small exploration
    (:func:`cubesat_res.analysis.explore.suggest.suggest`), carried in the failures' messages; ``until`` (a UTC
    time) / ``lifetime``: the formula method gates on the crossing timeline of the orbit's decay instead of the
    altitude range alone — no excitable curve within the margin before that date / before re-entry
    (:mod:`cubesat_res.analysis.timeline`, the p50 solar cycle judged); ``atlas``: with those, a finished atlas of
    the design (:class:`cubesat_res.atlas_file.AtlasFile`) whose bands the timeline judges beside eq. (29).
    """

    method: CheckMethod = CheckMethod.FORMULA
    spin_deg_s: Optional[tuple[float, float]] = None
    altitude_km: Optional[tuple[float, float]] = None
    margin_pct: Optional[float] = None
    precession: Optional[str] = None
    alpha_limit_deg: Optional[float] = None
    activity: Optional[str] = None
    fmt: Format = Format.TEXT
    junit_xml: Optional[Path] = None
    plot: Optional[Path] = None
    suggest: bool = False
    until: Optional[datetime] = None
    lifetime: bool = False
    atlas: Any = None

    def __post_init__(self) -> None:  # names given as text (the Python API) become the types
        object.__setattr__(self, "method", CheckMethod(self.method))
        object.__setattr__(self, "fmt", Format(self.fmt))


@dataclass(frozen=True)
class FormulaCheck:
    """The formula method's findings: the settings, the curves and result of the level reported (the lowest failing
    solar-activity level, else the last), every level's result with ``--activity``, and what would pass.

    ``scenario`` is the design at the reported curves' atmosphere (the highest level with ``--activity``)."""

    settings: CheckSettings
    curves: CriticalResult
    result: CheckResult
    level: Optional[str] = None
    levels: Optional[tuple[tuple[str, CheckResult], ...]] = None
    advice: Optional[CheckAdvice] = None
    scenario: Any = None
    timeline: Any = None
    horizon: Optional[str] = None


@dataclass(frozen=True)
class AtlasGate:
    """The grid ``check --method atlas`` judged: the requirement's altitudes [km] and spin band [°/s] (as given) and
    the margin it was widened by [-]."""

    altitude_km: tuple[float, float]
    spin_deg_s: tuple[float, float]
    margin: float


@compact_repr
@dataclass(frozen=True)
class CheckOutcome:
    """What ``check`` found, by method: the :class:`~cubesat_res.analysis.verdict.Verdict` every output is made from,
    and what it rests on (``formula``; ``probability``; ``atlas`` with its grid) — or ``unstable``, the reason a
    statically unstable design failed before any ensemble run. ``alpha_limit_deg``: the α limit judged [deg];
    ``wall_s`` the ensemble's run time [s]."""

    method: CheckMethod
    verdict: Verdict
    subject: str
    alpha_limit_deg: float
    formula: Optional[FormulaCheck] = None
    probability: Optional[ProbabilityCheck] = None
    atlas: Any = None
    atlas_gate: Optional[AtlasGate] = None
    plan: Any = None
    unstable: Optional[str] = None
    wall_s: float = 0.0
    extra: dict = field(default_factory=dict)
    suggestion: Any = None  # cubesat_res.analysis.explore.suggest.Suggestion (check --suggest on a failing design)

    _repr_properties = ("passed",)

    @property
    def passed(self) -> bool:
        return self.verdict.passed

    @property
    def result(self) -> Any:
        """The method's own result: the formula's :class:`~cubesat_res.analysis.check.gate.CheckResult`, the
        :class:`~cubesat_res.analysis.check.gate.ProbabilityCheck` or the atlas map (None after an unstable design)."""
        if self.formula is not None:
            return self.formula.result
        return self.probability if self.probability is not None else self.atlas

    @property
    def violations(self) -> tuple:
        """The formula method's curves within the margin (empty for the other methods: see ``verdict``)."""
        return self.formula.result.violations if self.formula is not None else ()

    @property
    def findings(self) -> tuple:
        """The formula method's excitable curves and their closest approach (empty for the other methods)."""
        return self.formula.result.findings if self.formula is not None else ()


#: ``progress(kind, total)`` returns ``(update(outcomes), stop())`` around an ensemble run (the CLI's bar).
Progress = Callable[[str, int], tuple[Callable[[Sequence[Any]], None], Callable[[], None]]]


def _no_progress(kind: str, total: int):  # noqa: ARG001 - the signature of a progress factory
    return (lambda outcomes: None), (lambda: None)


def settings_for(scenario, options: CheckOptions, where: str) -> CheckSettings:
    """The :class:`~cubesat_res.analysis.check.gate.CheckSettings` of the design's requirements and ``options``."""
    return merge_requirements(
        scenario.requirements,
        where,
        spin_deg_s=options.spin_deg_s,
        altitude_km=options.altitude_km,
        margin_pct=options.margin_pct,
        precession=options.precession,
        alpha_limit_deg=alpha_limit_deg(scenario, options.alpha_limit_deg),
    )


#: Altitude step of the torque budget ``check`` judges its premise on [m].
BUDGET_STEP_M = 5e3


def band_budget(scenario, altitude_m: tuple[float, float]) -> TorqueBudget:
    """The design's torque budget over the check's altitudes (every :data:`BUDGET_STEP_M` and both ends), at the
    design's own atmosphere."""
    lo, hi = (float(x) for x in altitude_m)
    n = max(2, math.ceil((hi - lo) / BUDGET_STEP_M) + 1) if hi > lo else 1
    return budget_over(scenario, np.linspace(lo, hi, n))


def formula_check(scenario, options: CheckOptions, where: str) -> CheckOutcome:
    """The formula method: static stability, the attitude hold and the eq. (29) margins (at every level of
    ``options.activity``), the verdict, and what would pass when it fails."""
    settings = settings_for(scenario, options, where)
    levels = None
    level = None
    design = scenario
    if options.activity is not None:
        from cubesat_res.analysis.activity import check_over_activity, parse_activity_range, scenario_with_activity

        names = parse_activity_range(options.activity)
        per_level = check_over_activity(scenario, settings, names)
        failing = [x for x in per_level if not x[2].passed]
        level, curves, result = failing[0] if failing else per_level[-1]  # the report of the lowest failing level
        scenario = scenario_with_activity(scenario, names[-1])
        levels = tuple((lv, r) for lv, _, r in per_level)
        dominance = dominance_case(band_budget(design, result.altitude_m), result.altitude_m, result.unstable)
        verdict = formula_verdict(result.satellite, list(levels), dominance)
    else:
        curves, result = check_scenario(scenario, settings)
        dominance = dominance_case(band_budget(design, result.altitude_m), result.altitude_m, result.unstable)
        verdict = formula_verdict(result.satellite, [(None, result)], dominance)
    if options.until is not None or options.lifetime:
        return _timeline_check(scenario, options, settings, curves, result, verdict, where)
    advice = None
    if not verdict.passed and result.unstable is None:  # say what would pass
        held = result.hold.max_held_spin_rad_s if result.hold is not None else math.inf
        advice = advise(curves, result.spin_rad_s, result.precessions, result.margin, max_held_spin_rad_s=held)
    return CheckOutcome(
        method=CheckMethod.FORMULA,
        verdict=verdict,
        subject=result.satellite,
        alpha_limit_deg=settings.alpha_limit_deg,
        formula=FormulaCheck(settings, curves, result, level, levels, advice, scenario),
    )


def _timeline_check(scenario, options: CheckOptions, settings, curves, result, verdict, where: str) -> CheckOutcome:
    """``--until`` / ``--lifetime``: the formula's static and hold cases, and the crossing timeline's instead of the
    altitude-range margins (judged while the orbit is within the requirement's altitudes)."""
    from cubesat_res.analysis.lifetime import lifetime_study, posix_s
    from cubesat_res.analysis.timeline import timeline

    if options.activity is not None:
        raise ScenarioError("--activity: not with --until / --lifetime (they follow the solar cycle)", source=where)
    if options.until is not None and options.lifetime:
        raise ScenarioError("--until and --lifetime: give one", source=where)
    scenario.require("orbit")
    max_years = None
    until_s = None
    if options.until is not None:
        until_s = posix_s(options.until) - posix_s(scenario.epoch)
        if until_s <= 0.0:
            raise ScenarioError(
                f"--until: {options.until:%Y-%m-%d} is not after the scenario's epoch {scenario.epoch:%Y-%m-%d}",
                source=where,
            )
        max_years = until_s / (365.25 * 86400.0)
    life = lifetime_study(scenario, max_years=max_years)
    spin = result.spin_rad_s
    alt = (settings.altitude_km[0] * 1e3, settings.altitude_km[1] * 1e3)
    # an unstable design has no aerodynamic frequency to carry bands by: its timeline cases are not judged
    amap = atlas_map(options.atlas, scenario) if options.atlas is not None and result.unstable is None else None
    tl = timeline(
        life,
        scenario,
        spin,
        settings.margin_pct / 100.0,
        settings.precessions,
        altitude_m=alt,
        until_s=until_s,
        atlas=amap,
    )
    horizon = f"{options.until:%Y-%m-%d}" if options.until is not None else "re-entry"
    verdict = timeline_verdict(verdict, tl, horizon, result.unstable)
    return CheckOutcome(
        method=CheckMethod.FORMULA,
        verdict=verdict,
        subject=result.satellite,
        alpha_limit_deg=settings.alpha_limit_deg,
        formula=FormulaCheck(settings, curves, result, None, None, None, scenario, tl, horizon),
    )


def probability_check(
    scenario, options: CheckOptions, where: str, *, progress: Progress = _no_progress, before_run=None
) -> CheckOutcome:
    """``--method monte-carlo``: P(α > limit) over the design's dispersions against
    ``requirements.max_violation_probability`` (the α limit: the design's requirement, as the formula method uses
    it; it replaces ``monte_carlo.alpha_limit_deg``). ``before_run(plan)`` may refuse the run (a size bound)."""
    from cubesat_res.analysis.montecarlo.run import plan_montecarlo, run_montecarlo
    from cubesat_res.analysis.montecarlo.summary import summarise

    req = scenario.requirements
    if req is None or req.max_violation_probability is None:
        raise ScenarioError(
            "requirements.max_violation_probability: needed by --method monte-carlo (a probability in [0, 1])",
            source=where,
        )
    limit_deg = alpha_limit_deg(scenario, options.alpha_limit_deg)
    mc = scenario.monte_carlo
    if mc is not None and mc.alpha_limit_deg != limit_deg:
        scenario = scenario.model_copy(update={"monte_carlo": mc.model_copy(update={"alpha_limit_deg": limit_deg})})
    plan = plan_montecarlo(scenario, where)
    if plan.unstable is not None:
        return CheckOutcome(
            method=CheckMethod.MONTE_CARLO,
            verdict=unstable_verdict(scenario.name, CheckMethod.MONTE_CARLO, plan.unstable),
            subject=scenario.name,
            alpha_limit_deg=limit_deg,
            plan=plan,
            unstable=plan.unstable,
        )
    if before_run is not None:
        before_run(plan)
    update, stop = progress("montecarlo", plan.samples)
    try:
        outcomes = run_montecarlo(plan, on_batch=update)
    finally:
        stop()
    summary = summarise(plan, outcomes)
    probability = check_probability(summary, req.max_violation_probability)
    return CheckOutcome(
        method=CheckMethod.MONTE_CARLO,
        verdict=probability_verdict(scenario.name, probability, deg_to_rad(limit_deg)),
        subject=scenario.name,
        alpha_limit_deg=limit_deg,
        probability=probability,
        plan=plan,
        wall_s=summary.wall_s,
    )


def atlas_check(
    scenario, options: CheckOptions, where: str, *, progress: Progress = _no_progress, before_run=None
) -> CheckOutcome:
    """``--method atlas``: every cell of the full model over the altitudes × the spin band widened by the margin,
    neither resonant nor beyond the α limit. ``before_run(plan)`` may refuse the run (a size bound)."""
    from cubesat_res.analysis.atlas.bands import assemble
    from cubesat_res.analysis.atlas.cells import default_grid, plan_atlas, run_atlas

    req = scenario.requirements
    if req is None and (options.spin_deg_s is None or options.altitude_km is None):
        raise ScenarioError("requirements: section missing (or give --spin and --alt)", source=where)
    (_, _, alt_step), (_, _, spin_step) = default_grid(scenario)
    a_lo, a_hi = options.altitude_km if options.altitude_km is not None else tuple(req.altitude_km)
    s_lo, s_hi = options.spin_deg_s if options.spin_deg_s is not None else tuple(req.spin_deg_s)
    pct = options.margin_pct if options.margin_pct is not None else (req.margin_pct if req is not None else 10.0)
    m = pct / 100.0
    if not 0.0 <= m < 1.0:
        raise ScenarioError(f"must be in [0, 100) %, got {pct:g}", field="--margin")
    limit_deg = alpha_limit_deg(scenario, options.alpha_limit_deg)
    plan = plan_atlas(
        scenario, where, altitude_km=(a_lo, a_hi, alt_step), spin_deg_s=(s_lo * (1.0 - m), s_hi * (1.0 + m), spin_step)
    )
    gate = AtlasGate((a_lo, a_hi), (s_lo, s_hi), m)
    if plan.unstable is not None:
        return CheckOutcome(
            method=CheckMethod.ATLAS,
            verdict=unstable_verdict(scenario.name, CheckMethod.ATLAS, plan.unstable),
            subject=scenario.name,
            alpha_limit_deg=limit_deg,
            atlas_gate=gate,
            plan=plan,
            unstable=plan.unstable,
        )
    if before_run is not None:
        before_run(plan)
    update, stop = progress("atlas", plan.n_cells)
    wall0 = time.perf_counter()
    try:
        outcomes = run_atlas(plan, on_batch=update)
    finally:
        stop()
    result = assemble(plan, outcomes, scenario, partial=False, wall_s=time.perf_counter() - wall0)
    return CheckOutcome(
        method=CheckMethod.ATLAS,
        verdict=atlas_verdict(scenario.name, result, deg_to_rad(limit_deg)),
        subject=scenario.name,
        alpha_limit_deg=limit_deg,
        atlas=result,
        atlas_gate=gate,
        plan=plan,
        wall_s=result.wall_s,
    )


def check(
    scenario,
    options: CheckOptions = CheckOptions(),
    *,
    where: Optional[str] = None,
    progress: Progress = _no_progress,
    before_run: Optional[Callable[[Any], None]] = None,
) -> CheckOutcome:
    """``check`` by ``options.method``: the verdict of the design and what it rests on.

    Parameters
    ----------
    scenario : cubesat_res.config.Scenario
        The design (a satellite and ``requirements``).
    options : CheckOptions
    where : str, optional
        The design's file, for the errors (default the scenario's name).
    progress : callable
        ``progress(kind, total)`` -> ``(update, stop)`` around an ensemble run.
    before_run : callable, optional
        Called with an ensemble's plan before it runs (the command refuses a run too large for the machine).

    Raises
    ------
    ScenarioError
        Bad requirements or options; a design outside the model (Īx not in (0, 1)).
    """
    where = where if where is not None else scenario.name
    if options.method is CheckMethod.MONTE_CARLO:
        out = probability_check(scenario, options, where, progress=progress, before_run=before_run)
    elif options.method is CheckMethod.ATLAS:
        out = atlas_check(scenario, options, where, progress=progress, before_run=before_run)
    else:
        out = formula_check(scenario, options, where)
    return with_suggestion(out, scenario, options, where) if options.suggest and not out.passed else out


def with_suggestion(out: CheckOutcome, scenario, options: CheckOptions, where: str) -> CheckOutcome:
    """``out`` with the nearest passing design of a small exploration: in :attr:`CheckOutcome.suggestion`, and at
    the end of every failure's message (so the text, JSON, JUnit and GitHub outputs carry it)."""
    from cubesat_res.analysis.explore.suggest import suggest

    tip = suggest(scenario, where, alpha_limit_deg=alpha_limit_deg(scenario, options.alpha_limit_deg))
    cases = tuple(
        replace(c, failures=tuple(Failure(f"{f.message}; {tip.line}", f.details) for f in c.failures))
        for c in out.verdict.cases
    )
    return replace(out, verdict=replace(out.verdict, cases=cases), suggestion=tip)
