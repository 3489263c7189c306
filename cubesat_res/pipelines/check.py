"""``check --method formula``: the eq. (29) gate -> the verdict report, its CI outputs and the chart.

The monte-carlo and atlas methods are in :mod:`cubesat_res.pipelines.check_ensemble`; the CI outputs all
three share (``--junit-xml``, ``--format github``) are :func:`ci_outputs`.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Optional

from cubesat_res.pipelines.console import CommandReport, Console, from_source


@dataclass(frozen=True)
class CheckOptions:
    """The overrides of the design's requirements and the outputs of ``check``.

    ``spin_deg_s``/``altitude_km``: (lo, hi) [°/s], [km]; ``margin_pct`` [%]; ``precession``: direct |
    reverse | both; ``activity``: the ``LO:HI`` solar-activity levels (formula only); ``fmt``: text | json |
    github; ``junit_xml``/``plot``: the files to write (None: not written).
    """

    spin_deg_s: Optional[tuple[float, float]] = None
    altitude_km: Optional[tuple[float, float]] = None
    margin_pct: Optional[float] = None
    precession: Optional[str] = None
    activity: Optional[str] = None
    fmt: str = "text"
    junit_xml: Optional[Path] = None
    plot: Optional[Path] = None


def ci_outputs(
    design: Path, fmt: str, junit: Optional[Path], suite: str, cases, report: str, *, time_s: float = 0.0, properties=()
) -> str:
    """Write the JUnit XML of ``cases`` to ``junit`` (atomically) when given; return ``report`` with the
    GitHub annotations before it for ``fmt == "github"``."""
    from cubesat_res.config.lines import field_lines
    from cubesat_res.outputs.reports.check_ci import github_annotations, junit_xml

    lines = field_lines(design, *{c.requirement for c in cases})
    if junit is not None:
        from cubesat_res.outputs.files import write_text_atomic

        write_text_atomic(
            junit,
            junit_xml(
                suite,
                cases,
                file=str(design),
                lines=lines,
                time_s=time_s,
                properties=[("design", str(design)), *properties],
            ),
        )
    if fmt == "github":
        return github_annotations(cases, file=str(design), lines=lines) + "\n" + report
    return report


def _with_keys(report: str, **keys) -> str:
    import json

    from cubesat_res.outputs.files import dumps_json

    return dumps_json(dict(json.loads(report), **keys))


@from_source
def run_check_formula(scenario, design: Path, opts: CheckOptions, console: Optional[Console] = None) -> CommandReport:
    """``check`` by the formula: exit status 1 when an excitable curve comes within the margin of the band
    (at any level of ``opts.activity``)."""
    from cubesat_res.analysis.check import check_scenario, merge_requirements
    from cubesat_res.outputs.reports import tables

    console = console if console is not None else Console()
    json_out = opts.fmt == "json"
    settings = merge_requirements(
        scenario.requirements,
        str(design),
        spin_deg_s=opts.spin_deg_s,
        altitude_km=opts.altitude_km,
        margin_pct=opts.margin_pct,
        precession=opts.precession,
    )
    levels = failing = per_level = None
    if opts.activity is not None:
        from cubesat_res.analysis.activity import check_over_activity, parse_activity_range, scenario_with_activity

        levels = parse_activity_range(opts.activity)
        per_level = check_over_activity(scenario, settings, levels)
        failing = [x for x in per_level if not x[2].passed]
        _, curves, result = failing[0] if failing else per_level[-1]  # the report of the lowest failing level
        scenario = scenario_with_activity(scenario, levels[-1])
    else:
        curves, result = check_scenario(scenario, settings)
    report = tables.check_json(result) if json_out else tables.check_text(result)
    if per_level is not None:  # set with levels
        if json_out:
            report = _with_keys(
                report,
                passed=not failing,
                activity_levels=[
                    {"activity": lv, "passed": r.passed, "violations": tables.findings_list(r.violations)}
                    for lv, _, r in per_level
                ],
            )
        else:
            report = "\n".join(
                [
                    f"solar activity {opts.activity} (NRLMSIS, ECSS-E-ST-10-04C presets): "
                    + ", ".join(
                        f"{lv} {'clear' if r.passed else f'FAIL ({len(r.violations)})'}" for lv, _, r in per_level
                    )
                    + ("" if not failing else f"; report for {failing[0][0]} activity:"),
                    report,
                ]
            )
    if not result.passed and result.unstable is None:  # say what would pass
        from cubesat_res.analysis.check_advice import advise
        from cubesat_res.outputs.reports.check_advice import advice_dict, advice_text

        advice = advise(curves, result.spin_rad_s, result.precessions, result.margin)
        if json_out:
            report = _with_keys(report, would_pass=advice_dict(advice))
        else:
            report += advice_text(result, advice)
    from cubesat_res.outputs.reports.check_ci import formula_cases

    cases = (
        [c for lv, _, r in per_level for c in formula_cases(r, lv)] if per_level is not None else formula_cases(result)
    )
    report = ci_outputs(
        design,
        opts.fmt,
        opts.junit_xml,
        f"check formula: {scenario.name}",
        cases,
        report,
        properties=[("margin_pct", f"{settings.margin_pct:g}")],
    )
    console.emit(report)
    if opts.plot is not None:
        from cubesat_res.outputs.charts.critical import critical_figure
        from cubesat_res.outputs.charts.figures import save_figure

        violating = {(f.ratio_label, f.precession) for f in result.violations}
        if per_level is not None:
            from cubesat_res.analysis.activity import critical_band

            act = critical_band(scenario.satellite.derived(), scenario.environment.atmosphere, curves.altitudes_m)
            level = failing[0][0] if failing else per_level[-1][0]  # the curves of the report: the failing level
            save_figure(
                critical_figure(
                    curves, settings.spin_deg_s, band=act, margin=result.margin, violations=violating, line_level=level
                ),
                opts.plot,
            )
        else:
            save_figure(
                critical_figure(curves, settings.spin_deg_s, margin=result.margin, violations=violating), opts.plot
            )
        console.note(f"wrote {opts.plot}")
    passed = result.passed and (levels is None or not failing)
    return console.report(exit_code=0 if passed else 1, files=(opts.junit_xml, opts.plot), result=result)
