"""The :class:`~cubesat_res.analysis.verdict.Verdict` of each ``check`` method, from its findings.

Every method judges, in this order: the **static stability** (Δx > 0; without it nothing else is judged), the
**attitude held** within the α limit (formula: the estimated release swing of
:mod:`cubesat_res.analysis.check.hold`; atlas: each cell's α max; monte-carlo: the probability that α exceeds
the limit), and the **resonance** (formula: the eq. (29) margins of Barinova et al. 2021 per precession type;
atlas: resonant cells per altitude row). A case per requirement, a failure per violation; the messages are
what every renderer prints.

The formula method also judges its own **premise**: eq. (29) is the resonance of a satellite whose restoring
torque is aerodynamic, so over the requirement's altitudes the aerodynamic torque must dominate the torques the
formula has no term for — the magnetic ones (residual dipole, magnet, rods) and solar pressure
(:mod:`cubesat_res.analysis.torque_budget`; the gravity gradient the model has, and the attitude-hold case judges
it by its stiffness). Where one of them reaches the aerodynamic worst case the case FAILs: a PASS of the margins
would rest on a model of the wrong satellite. The case is listed for a design with magnetic elements, and for any
other when solar pressure reaches aerodynamics in the band (it does only near 500 km at a solar minimum).
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Optional, Sequence

from cubesat_res.analysis.torque_budget import UNMODELLED
from cubesat_res.analysis.verdict import Failure, FindingKind, GateCase, Verdict
from cubesat_res.choices import CheckMethod
from cubesat_res.units import rad_to_deg

if TYPE_CHECKING:  # the result types import this module (their ``verdict`` properties)
    from cubesat_res.analysis.atlas.bands import AtlasResult
    from cubesat_res.analysis.check.gate import CheckResult, ProbabilityCheck
    from cubesat_res.analysis.timeline import TimelineResult
    from cubesat_res.analysis.torque_budget import TorqueBudget

#: Requirement fields the cases point at (for the line of an annotation).
STATIC_FIELD = "satellite.com_offset_m"
ALPHA_FIELD = "requirements.alpha_max_deg"
SPIN_FIELD = "requirements.spin_deg_s"
PROBABILITY_FIELD = "requirements.max_violation_probability"
MAGNETIC_FIELD = "satellite.magnetic"
ALTITUDE_FIELD = "requirements.altitude_km"

NOT_JUDGED_UNSTABLE = "not judged: the design is statically unstable"


def _pct(x: float) -> str:
    return f"{x * 100:.3g} %"


def _km(intervals_m: Sequence[tuple[float, float]]) -> str:
    return ", ".join(f"{a / 1e3:.1f}–{b / 1e3:.1f} km" for a, b in intervals_m)


def static_case(unstable: Optional[str]) -> GateCase:
    """The static-stability case: a failure with ``unstable`` (the reason) when the design is not stable."""
    failures: tuple[Failure, ...] = ()
    if unstable is not None:
        failures = (
            Failure(
                unstable,
                "the aerodynamic torque turns the front face away from the flow: the satellite tumbles whatever "
                "its spin (Barinova et al. 2021, eq. (10): no ω_a, hence no critical rate)",
            ),
        )
    return GateCase(
        "static stability: centre of mass ahead of the geometric centre (Δx > 0)",
        STATIC_FIELD,
        FindingKind.STATIC_STABILITY,
        failures,
    )


def _hold_case(result: CheckResult, at: str) -> GateCase | None:
    """The attitude-hold case; None when the result has no hold estimate (margins checked alone)."""
    a, b = (x / 1e3 for x in result.altitude_m)
    hold = result.hold
    if hold is None:
        if result.unstable is None:
            return None
        return GateCase(
            f"attitude held over {a:g}–{b:g} km{at}",
            ALPHA_FIELD,
            FindingKind.ATTITUDE_HOLD,
            skipped=NOT_JUDGED_UNSTABLE,
        )
    lim = rad_to_deg(hold.alpha_limit_rad)
    spin = rad_to_deg(hold.spin_rad_s)
    name = f"attitude held: α ≤ {lim:g}° over {a:g}–{b:g} km at spins up to {spin:g} °/s{at}"
    failures: tuple[Failure, ...] = ()
    if hold.violated:
        why = (
            "the spin's gyroscopic stiffness keeps the axis from following the turning flow"
            if hold.worst_mechanism == "spin"
            else "the gravity gradient exceeds the aerodynamic stiffness (k_a < |k_g|)"
        )
        message = (
            f"attitude not held: α swings to ≈ {rad_to_deg(hold.worst_swing_rad):.0f}° > {lim:g}° at "
            f"{hold.worst_altitude_m / 1e3:.1f} km with {spin:g} °/s ({why}); over {_km(hold.exceeded_m)}"
        )
        details = (
            "estimated swing after a release along the flow (no resonance needed): the larger of twice the "
            "forced cone angle of the spin and the planar swing of gravity gradient over aerodynamics "
            "(docs/model.md#attitude-hold)\n"
            f"α limit: {lim:g}°; exceeded over: {_km(hold.exceeded_m)}\n"
            f"flow direction unstable in the orbit plane (k_a < |k_g|) over: {_km(hold.pitch_unstable_m) or '-'}"
        )
        failures = (Failure(message, details),)
    return GateCase(name, ALPHA_FIELD, FindingKind.ATTITUDE_HOLD, failures)


def _margin_cases(result: CheckResult, at: str) -> list[GateCase]:
    lo, hi = (rad_to_deg(x) for x in result.spin_rad_s)
    band = f"spin band {lo:g}–{hi:g} °/s"
    cases = []
    for prec in result.precessions:
        name = f"{band} x {prec} precession{at}"
        if result.unstable is not None:
            cases.append(GateCase(name, SPIN_FIELD, FindingKind.RESONANCE_MARGIN, skipped=NOT_JUDGED_UNSTABLE))
            continue
        failures = []
        for f in result.violations:
            if f.precession != prec:
                continue
            where = "inside the spin band" if f.inside_band else f"{_pct(f.closest_distance)} from the spin band"
            message = (
                f"ratio {f.ratio_label} ({f.precession} precession) comes within the {_pct(result.margin)} "
                f"margin: {where} at {f.closest_altitude_m / 1e3:.1f} km "
                f"(critical rate {rad_to_deg(f.closest_rate_rad_s):.4g} °/s, eq. (29))"
            )
            details = (
                f"curve: ratio {f.ratio_label}, {f.precession} precession, causes {', '.join(f.causes) or '-'}\n"
                f"margin required: {_pct(result.margin)}; closest distance: {_pct(f.closest_distance)}\n"
                f"violated over: {_km(f.intervals_m)}"
            )
            failures.append(Failure(message, details))
        cases.append(GateCase(name, SPIN_FIELD, FindingKind.RESONANCE_MARGIN, tuple(failures)))
    return cases


def dominance_case(
    budget: Optional[TorqueBudget], altitude_m: tuple[float, float], unstable: Optional[str]
) -> GateCase | None:
    """The premise of the formula method: the aerodynamic torque dominates the torques eq. (29) leaves out over the
    band (module docstring). ``budget`` is the design's :class:`~cubesat_res.analysis.torque_budget.TorqueBudget`
    over the band (None: not judged, no case); no case either for a design without magnetic elements whose solar
    pressure stays below aerodynamics."""
    if budget is None:
        return None
    a, b = (x / 1e3 for x in altitude_m)
    magnetic = [x.key for x in budget.lines if x.key in UNMODELLED and x.key != "solar_pressure"]
    over = budget.exceeding(UNMODELLED)
    if not magnetic and not over:
        return None
    name = f"aerodynamic torque dominates the torques eq. (29) leaves out over {a:g}–{b:g} km"
    field = MAGNETIC_FIELD if magnetic else ALTITUDE_FIELD
    if unstable is not None:
        return GateCase(name, field, FindingKind.TORQUE_DOMINANCE, skipped=NOT_JUDGED_UNSTABLE)
    failures: tuple[Failure, ...] = ()
    if over:
        key, h, peak, aero = max(over, key=lambda x: x[2] / x[3])
        cross = budget.crossover_m
        if not math.isfinite(cross):
            where = ""
        elif cross <= budget.altitudes_m[0]:
            where = f"; it dominates nowhere in {a:g}–{b:g} km"
        else:
            where = f"; aerodynamics stops dominating at {cross / 1e3:.1f} km"
        label = next(x.label for x in budget.lines if x.key == key)
        message = (
            f"premise of eq. (29) does not hold: the {label} torque (≤ {peak:.2g} N·m) exceeds the aerodynamic "
            f"restoring torque ({aero:.2g} N·m) at {h / 1e3:.1f} km{where}; the margins assume aerodynamics "
            "dominates — judge with --method monte-carlo or atlas, which fly the magnetic torques"
        )
        details = (
            "worst-case torques over the attitude (cubesat-res budget, docs/model.md#torque-budget)\n"
            + "\n".join(
                f"{next(x.label for x in budget.lines if x.key == k)}: up to {p:.3g} N·m against aerodynamic {q:.3g} N·m "
                f"at {hh / 1e3:.1f} km"
                for k, hh, p, q in over
            )
        )
        failures = (Failure(message, details),)
    return GateCase(name, field, FindingKind.TORQUE_DOMINANCE, failures)


def formula_verdict(
    subject: str, levels: Sequence[tuple[Optional[str], CheckResult]], dominance: Optional[GateCase] = None
) -> Verdict:
    """The formula method's verdict over one or more solar-activity levels (``None``: the scenario's atmosphere),
    with the case of its premise (:func:`dominance_case`) after the static stability."""
    cases = [static_case(levels[0][1].unstable)]
    if dominance is not None:
        cases.append(dominance)
    for level, result in levels:
        at = f" at {level} solar activity" if level else ""
        hold = _hold_case(result, at)
        if hold is not None:
            cases.append(hold)
        cases.extend(_margin_cases(result, at))
    return Verdict("check", CheckMethod.FORMULA, subject, tuple(cases))


def unstable_verdict(subject: str, method: CheckMethod, unstable: str) -> Verdict:
    """An ensemble method's verdict on a statically unstable design: FAIL before any run, the rest not judged."""
    mc = method is CheckMethod.MONTE_CARLO
    rest = GateCase(
        "the attitude held and no resonance (the ensemble run)",
        ALPHA_FIELD if mc else SPIN_FIELD,
        FindingKind.PROBABILITY if mc else FindingKind.ATLAS_CELLS,
        skipped=NOT_JUDGED_UNSTABLE + " (no run needed: it tumbles whatever the spin)",
    )
    return Verdict("check", method, subject, (static_case(unstable), rest))


def probability_verdict(subject: str, verdict: ProbabilityCheck, alpha_limit_rad: float) -> Verdict:
    """``check --method monte-carlo``: the P(α > limit) bound (a
    :class:`~cubesat_res.analysis.check.gate.ProbabilityCheck`)."""
    lo, hi = verdict.ci95
    lim = rad_to_deg(alpha_limit_rad)
    failures: tuple[Failure, ...] = ()
    if not verdict.passed:
        message = (
            f"P(α > {lim:g}°) = {verdict.p_violation:.4g}: the upper 95 % bound {hi:.4g} exceeds the limit "
            f"{verdict.max_probability:g}"
            if verdict.valid
            else "no valid sample: nothing was judged"
        )
        failures = (
            Failure(
                message,
                f"Wilson 95 % interval [{lo:.4g}, {hi:.4g}]; {verdict.violated} violated of "
                f"{verdict.valid} valid samples ({verdict.samples} run)",
            ),
        )
    case = GateCase(
        f"P(α > {lim:g}°) <= {verdict.max_probability:g}", PROBABILITY_FIELD, FindingKind.PROBABILITY, failures
    )
    return Verdict("check", CheckMethod.MONTE_CARLO, subject, (static_case(None), case))


def atlas_verdict(subject: str, result: AtlasResult, alpha_limit_rad: float) -> Verdict:
    """``check --method atlas``: per altitude row, no resonant cell and no cell whose α max exceeds the limit."""
    plan = result.plan
    s_lo, s_hi = plan.spins_deg_s[0], plan.spins_deg_s[-1]
    lim = rad_to_deg(alpha_limit_rad)
    n_spin = len(plan.spins_deg_s)
    by_row: dict[int, list] = {}
    for o in result.outcomes:
        by_row.setdefault(o.index // n_spin, []).append(o)
    cases = [static_case(None)]
    for i, (h_km, h_m) in enumerate(zip(plan.altitudes_km, plan.altitudes_m)):
        failures = []
        for b in result.bands:
            if not math.isclose(b.altitude_m, float(h_m), rel_tol=0.0, abs_tol=1e-6):
                continue
            curve = f"ratio {b.ratio} ({b.precession} precession)" if b.ratio else "no locked ratio"
            eq29 = (
                f", eq. (29) rate {rad_to_deg(b.eq29_rate_rad_s):.4g} °/s" if math.isfinite(b.eq29_rate_rad_s) else ""
            )
            failures.append(
                Failure(
                    f"{b.cells} resonant cell(s) at {h_km:g} km, spin {rad_to_deg(b.spin_lo_rad_s):.4g}–"
                    f"{rad_to_deg(b.spin_hi_rad_s):.4g} °/s: {curve}",
                    f"curve: {curve}{eq29}\npeak α growth {rad_to_deg(b.peak_growth_rad):.3g}° at "
                    f"{rad_to_deg(b.peak_spin_rad_s):.4g} °/s (resonant above {rad_to_deg(plan.growth_rad):g}°)",
                )
            )
        over = sorted(
            (o for o in by_row.get(i, []) if o.valid and o.alpha_max_rad > alpha_limit_rad),
            key=lambda o: o.index,
        )
        if over:
            worst = max(over, key=lambda o: o.alpha_max_rad)
            spins = [plan.spins_deg_s[o.index % n_spin] for o in over]
            failures.append(
                Failure(
                    f"attitude not held: α max {rad_to_deg(worst.alpha_max_rad):.0f}° > {lim:g}° at {h_km:g} km in "
                    f"{len(over)} cell(s), spin {min(spins):g}–{max(spins):g} °/s",
                    f"α max per cell above the limit {lim:g}°: "
                    + ", ".join(
                        f"{plan.spins_deg_s[o.index % n_spin]:g} °/s: {rad_to_deg(o.alpha_max_rad):.0f}°" for o in over
                    ),
                )
            )
        invalid = sum(not o.valid for o in by_row.get(i, []))
        unknown = f"{invalid} of {n_spin} cells failed to run" if invalid == n_spin else ""
        cases.append(
            GateCase(
                f"altitude {h_km:g} km x spin {s_lo:g}–{s_hi:g} °/s: α ≤ {lim:g}°, no resonant cell",
                SPIN_FIELD,
                FindingKind.ATLAS_CELLS,
                tuple(failures),
                unknown=unknown,
            )
        )
    return Verdict("check", CheckMethod.ATLAS, subject, tuple(cases))


def _date(epoch, t_s: float) -> str:
    import datetime as _dt

    return (epoch + _dt.timedelta(seconds=float(t_s))).strftime("%Y-%m-%d")


def timeline_cases(timeline: TimelineResult, horizon: str, unstable: Optional[str] = None) -> list[GateCase]:
    """``check --until`` / ``--lifetime``: per precession type, no excitable curve within the margin of the spin
    band on the gate level's decay (p50 of the solar cycle, or the one run) before ``horizon`` (the words of the
    date or "re-entry"); each failure names the curve, its date and altitude and what the other levels give."""
    res = timeline.lifetime
    gate = res.gate_run.level
    lo, hi = (rad_to_deg(x) for x in timeline.spin_rad_s)
    band = f"spin band {lo:g}–{hi:g} °/s"
    others = [r.level for r in res.runs if r.level != gate]
    by = {(c.ratio_label, c.precession, c.source, c.level): c for c in timeline.curves}
    level_words = f"{gate} solar cycle" if gate.startswith("p") else f"{gate} atmosphere"
    cases = []
    for prec in timeline.precessions:
        name = f"{band} x {prec} precession: no excitable curve within the margin before {horizon} ({level_words})"
        if unstable is not None:
            cases.append(GateCase(name, SPIN_FIELD, FindingKind.CROSSING, skipped=NOT_JUDGED_UNSTABLE))
            continue
        failures = []
        for w, c in timeline.first_crossings(gate):
            if c.precession != prec or not c.excitable:
                continue
            failures.append(_crossing_failure(timeline, c, w, by, others, level_words, horizon))
        cases.append(GateCase(name, SPIN_FIELD, FindingKind.CROSSING, tuple(failures)))
    unlocked = [(w, c) for w, c in timeline.first_crossings(gate) if c.source == "atlas" and not c.precession]
    if any(c.source == "atlas" and not c.precession for c in timeline.curves):
        name = f"{band} x the atlas's unlocked bands: none within the margin before {horizon} ({level_words})"
        if unstable is not None:
            cases.append(GateCase(name, SPIN_FIELD, FindingKind.CROSSING, skipped=NOT_JUDGED_UNSTABLE))
        else:
            failures = [_crossing_failure(timeline, c, w, by, others, level_words, horizon) for w, c in unlocked]
            cases.append(GateCase(name, SPIN_FIELD, FindingKind.CROSSING, tuple(failures)))
    return cases


def _crossing_failure(timeline: TimelineResult, c, w, by, others, level_words: str, horizon: str) -> Failure:
    """The failure of curve ``c`` entering the margin in window ``w``, with the other levels' first entries."""
    res = timeline.lifetime
    when = (
        f"at the start ({_date(res.epoch_utc, w.start_s)})" if w.at_start else f"on {_date(res.epoch_utc, w.start_s)}"
    )
    spread = []
    for lv in others:
        oc = by.get((c.ratio_label, c.precession, c.source, lv))
        ow = oc.first if oc is not None else None
        spread.append(f"{lv}: {_date(res.epoch_utc, ow.start_s) if ow is not None else 'not before ' + horizon}")
    tail = f" ({level_words}; {', '.join(spread)})" if spread else f" ({level_words})"
    if c.source == "atlas":
        what = (
            f"the atlas's {c.ratio_label} band"
            + (f" ({c.precession} precession)" if c.precession else "")
            + f" comes within the {_pct(timeline.margin)} margin {when} at {w.start_altitude_m / 1e3:.1f} km "
            f"(band edge {rad_to_deg(w.start_rate_rad_s):.4g} °/s, {timeline.atlas_source})"
        )
        curve = f"curve: the {c.ratio_label} bands of the atlas {timeline.atlas_source}"
    else:
        what = (
            f"ratio {c.ratio_label} ({c.precession} precession) comes within the {_pct(timeline.margin)} margin "
            f"{when} at {w.start_altitude_m / 1e3:.1f} km (critical rate {rad_to_deg(w.start_rate_rad_s):.4g} °/s, "
            f"eq. (29))"
        )
        curve = f"curve: ratio {c.ratio_label}, {c.precession} precession, causes {', '.join(c.causes) or '-'}"
    details = (
        f"{curve}\n"
        f"orbit-only decay from {res.initial_altitude_m / 1e3:.1f} km on {_date(res.epoch_utc, 0.0)}; "
        f"within the margin until {_date(res.epoch_utc, w.end_s)} ({w.end_altitude_m / 1e3:.1f} km)"
    )
    return Failure(what + tail, details)


def timeline_verdict(formula: Verdict, timeline: TimelineResult, horizon: str, unstable: Optional[str]) -> Verdict:
    """The formula verdict with its altitude-range margin cases replaced by the timeline's (:func:`timeline_cases`)."""
    kept = [c for c in formula.cases if c.kind is not FindingKind.RESONANCE_MARGIN]
    return Verdict(
        formula.command,
        formula.method,
        formula.subject,
        (*kept, *timeline_cases(timeline, horizon, unstable)),
    )
