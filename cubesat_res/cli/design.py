"""Design commands: ``critical`` (and its alias), ``check``, ``inspect``, ``schema``."""

from __future__ import annotations

from enum import Enum
from pathlib import Path
from typing import Optional

import typer

from cubesat_res.cli.core import PrecessionChoice, ReportFormat, TableFormat, _domain_errors, _emit, _load, _spin_band, app


def _altitude_grid_m(scenario, text: str, flag: str, default_step_km: float):
    from cubesat_res.analysis.critical import altitude_grid_m
    from cubesat_res.cli.parsing import parse_range

    lo, hi, *rest = parse_range(text, flag, allow_step=True)
    return altitude_grid_m(scenario, lo, hi, rest[0] if rest else default_step_km)  # errors name --alt (cli.core)


# --------------------------------------------------------------------------------------------
# critical
# --------------------------------------------------------------------------------------------
def _critical(file, alt, fmt, plot, spin, output, activity_band=False):
    from cubesat_res.analysis.critical import critical_curves
    from cubesat_res.cli.parsing import output_file
    from cubesat_res.outputs.reports import tables

    plot, output = output_file(plot, "--plot", figure=True), output_file(output, "--output")
    scenario = _load(file)
    sat = scenario.satellite.derived()
    if activity_band:
        from cubesat_res.analysis.activity import scenario_with_activity

        scenario = scenario_with_activity(scenario, "moderate")
    atm = scenario.environment.atmosphere
    if alt is None:
        req = scenario.requirements
        alt = f"{req.altitude_km[0]:g}:{req.altitude_km[1]:g}" if req is not None else "200:400"
    grid = _altitude_grid_m(scenario, alt, "--alt", 10.0 if fmt == "text" else 1.0)
    band = _spin_band(spin)
    act = None
    if activity_band:
        from cubesat_res.analysis.activity import critical_band

        act = critical_band(sat, atm, grid)
        result = act.moderate
    else:
        result = critical_curves(sat, atm.density_function(), grid, atm.describe())
    if fmt == "text":
        text = tables.critical_text(result, band)
    else:
        text = {"csv": tables.critical_csv, "json": tables.critical_json}[fmt](result, band, act)
    if plot is not None:
        import numpy as np

        from cubesat_res.outputs.charts.figures import save_figure
        from cubesat_res.outputs.charts.critical import critical_figure

        lo, hi = grid[0], grid[-1]
        fine = np.linspace(lo, hi, max(2, min(2001, int((hi - lo) / 250.0) + 1))) if hi > lo else grid
        if activity_band:
            fine_band = critical_band(sat, atm, fine)
            save_figure(critical_figure(fine_band.moderate, band, band=fine_band), plot)
        else:
            fine_result = critical_curves(sat, atm.density_function(), fine, atm.describe())
            save_figure(critical_figure(fine_result, band), plot)
        typer.echo(f"wrote {plot}", err=True)
    _emit(text, output)


_ALT_HELP = "altitude range LO:HI[:STEP] [km] (LO = HI for one altitude); default step 10 km (text) or 1 km (csv/json)"


@app.command("critical")
@app.command("critical-speeds", help="Alias of `critical`.")
@_domain_errors
def critical(
    file: Optional[Path] = typer.Argument(None, metavar="FILE",
                                          help="satellite config or scenario (default: embedded SamSat-218D)"),
    alt: Optional[str] = typer.Option(None, "--alt", metavar="LO:HI[:STEP]",
                                      help=_ALT_HELP + "; default 200:400 or the file's requirements"),
    fmt: TableFormat = typer.Option(TableFormat.text, "--format", "-f", help="output format"),
    plot: Optional[Path] = typer.Option(None, "--plot", help="also draw the critical curves to this file (.png, .pdf or .svg)"),
    spin: Optional[str] = typer.Option(None, "--spin", metavar="LO:HI",
                                       help="spin band LO:HI [°/s]: shaded on the plot; in the text table rates "
                                       "inside the band are marked '!', in csv/json the rows get in_spin_band"),
    output: Optional[Path] = typer.Option(None, "--output", "-o", help="write the table to this file"),
    activity_band: bool = typer.Option(False, "--activity-band", help="NRLMSIS at low/moderate/high solar activity "
                                       "(ECSS-E-ST-10-04C): moderate in the table, low/high edges in JSON/CSV and "
                                       "as bands on the plot"),
) -> None:
    """Critical longitudinal spin rates against altitude for every resonant ratio (Barinova et al. 2021, eq. (29))."""
    _critical(file, alt, fmt.value, plot, spin, output, activity_band)


# --------------------------------------------------------------------------------------------
# check
# --------------------------------------------------------------------------------------------
class CheckMethod(str, Enum):
    formula = "formula"
    monte_carlo = "monte-carlo"
    atlas = "atlas"


class CheckFormat(str, Enum):
    text = "text"
    json = "json"
    github = "github"


@app.command("check")
@_domain_errors
def check(
    design: Path = typer.Argument(..., metavar="DESIGN", help="design file: a satellite plus `requirements:`"),
    spin: Optional[str] = typer.Option(None, "--spin", metavar="LO:HI",
                                       help="override requirements.spin_deg_s, LO:HI [°/s]"),
    alt: Optional[str] = typer.Option(None, "--alt", metavar="LO:HI",
                                      help="override requirements.altitude_km, LO:HI [km]"),
    margin: Optional[float] = typer.Option(None, "--margin", metavar="PCT",
                                           help="override requirements.margin_pct [%]"),
    precession: Optional[PrecessionChoice] = typer.Option(None, "--precession", help="override requirements.precession"),
    fmt: CheckFormat = typer.Option(CheckFormat.text, "--format", "-f", help="output format; github: the text "
                                    "report after GitHub Actions ::error annotations at the requirement's line"),
    junit_xml: Optional[Path] = typer.Option(None, "--junit-xml", metavar="PATH", help="also write the verdict as "
                                             "JUnit XML (a test case per requirement, a failure per violation)"),
    plot: Optional[Path] = typer.Option(None, "--plot", help="also draw the curves and the spin band to this file (.png, .pdf or .svg)"),
    activity: Optional[str] = typer.Option(None, "--activity", metavar="LO:HI", help="LO:HI solar-activity levels (low | moderate | "
                                           "high, NRLMSIS presets of ECSS-E-ST-10-04C); passes only when clear at "
                                           "every level in the range"),
    method: CheckMethod = typer.Option(CheckMethod.formula, "--method", help="formula: eq. (29) margins; "
                                       "monte-carlo: P(violation) of the design's dispersions; atlas: no resonant "
                                       "cell of the full model over the altitudes x the widened spin band"),
) -> None:
    """CI gate: exit 0 when no excitable critical curve comes within the margin of the spin band, 1 when one does."""
    from cubesat_res.cli.ensemble import _check_atlas, _check_monte_carlo  # here: the ensemble commands follow in --help
    from cubesat_res.cli.parsing import output_file

    plot = output_file(plot, "--plot", figure=True)
    if method is CheckMethod.monte_carlo:
        return _check_monte_carlo(design, fmt.value, junit_xml)
    if method is CheckMethod.atlas:
        return _check_atlas(design, fmt.value, spin, alt, margin, junit_xml)
    from cubesat_res.analysis.check import check_scenario, merge_requirements
    from cubesat_res.cli.parsing import parse_range
    from cubesat_res.outputs.reports import tables

    scenario = _load(design)
    settings = merge_requirements(
        scenario.requirements, str(design), spin_deg_s=_spin_band(spin) if spin is not None else None,
        altitude_km=parse_range(alt, "--alt") if alt is not None else None, margin_pct=margin,
        precession=precession.value if precession is not None else None)
    levels = None
    if activity is not None:
        from cubesat_res.analysis.activity import check_over_activity, parse_activity_range, scenario_with_activity

        levels = parse_activity_range(activity)
        per_level = check_over_activity(scenario, settings, levels)
        failing = [x for x in per_level if not x[2].passed]
        _, curves, result = failing[0] if failing else per_level[-1]  # the report of the lowest failing level
        scenario = scenario_with_activity(scenario, levels[-1])
    else:
        curves, result = check_scenario(scenario, settings)
    report = tables.check_json(result) if fmt.value == "json" else tables.check_text(result)
    if levels is not None:
        if fmt.value == "json":
            import json

            from cubesat_res.outputs.files import dumps_json

            report = dumps_json(dict(json.loads(report), passed=not failing, activity_levels=[
                {"activity": lv, "passed": r.passed, "violations": tables.findings_list(r.violations)}
                for lv, _, r in per_level]))
        else:
            report = "\n".join([f"solar activity {activity} (NRLMSIS, ECSS-E-ST-10-04C presets): "
                                 + ", ".join(f"{lv} {'clear' if r.passed else f'FAIL ({len(r.violations)})'}"
                                             for lv, _, r in per_level)
                                 + ("" if not failing else f"; report for {failing[0][0]} activity:"), report])
    if not result.passed and result.unstable is None:  # say what would pass
        from cubesat_res.analysis.check_advice import advise
        from cubesat_res.outputs.reports.check_advice import advice_dict, advice_text

        advice = advise(curves, result.spin_rad_s, result.precessions, result.margin)
        if fmt.value == "json":
            import json

            from cubesat_res.outputs.files import dumps_json

            report = dumps_json(dict(json.loads(report), would_pass=advice_dict(advice)))
        else:
            report += advice_text(result, advice)
    from cubesat_res.cli.ci_report import ci_outputs
    from cubesat_res.outputs.reports.check_ci import formula_cases

    cases = ([c for lv, _, r in per_level for c in formula_cases(r, lv)] if levels is not None
             else formula_cases(result))
    report = ci_outputs(design, fmt.value, junit_xml, f"check formula: {scenario.name}", cases, report,
                        properties=[("margin_pct", f"{settings.margin_pct:g}")])
    _emit(report, None)
    if plot is not None:
        from cubesat_res.outputs.charts.figures import save_figure
        from cubesat_res.outputs.charts.critical import critical_figure

        violating = {(f.ratio_label, f.precession) for f in result.violations}
        if levels is not None:
            from cubesat_res.analysis.activity import critical_band

            act = critical_band(scenario.satellite.derived(), scenario.environment.atmosphere, curves.altitudes_m)
            level = failing[0][0] if failing else per_level[-1][0]  # the curves of the report: the failing level
            save_figure(critical_figure(curves, settings.spin_deg_s, band=act, margin=result.margin,
                                        violations=violating, line_level=level), plot)
        else:
            save_figure(critical_figure(curves, settings.spin_deg_s, margin=result.margin, violations=violating),
                        plot)
        typer.echo(f"wrote {plot}", err=True)
    raise typer.Exit(0 if result.passed and (levels is None or not failing) else 1)


# --------------------------------------------------------------------------------------------
# inspect, schema
# --------------------------------------------------------------------------------------------
@app.command("inspect")
@_domain_errors
def inspect(
    file: Optional[Path] = typer.Argument(None, metavar="FILE",
                                          help="satellite config or scenario (default: embedded SamSat-218D)"),
    fmt: ReportFormat = typer.Option(ReportFormat.text, "--format", "-f", help="output format"),
) -> None:
    """Derived properties: mass, centre of mass, principal moments, Īx, Δi, k_s, m_nk, ω_a(H), R, G, precession."""
    from cubesat_res.analysis.inspect import inspect_scenario
    from cubesat_res.outputs.reports.inspect import inspection_json, inspection_text

    result = inspect_scenario(_load(file))
    _emit(inspection_json(result) if fmt.value == "json" else inspection_text(result), None)


@app.command("schema")
@_domain_errors
def schema(output: Optional[Path] = typer.Option(None, "--output", "-o", help="write the schema to this file")) -> None:
    """Print the JSON Schema of the scenario file (for editor completion with yaml-language-server)."""
    import json

    from cubesat_res.cli.parsing import output_file
    from cubesat_res.config import scenario_json_schema

    output = output_file(output, "--output")

    _emit(json.dumps(scenario_json_schema(), indent=1, ensure_ascii=False), output)
