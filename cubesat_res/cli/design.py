"""Design commands: ``critical`` (and its alias), ``budget``, ``check``, ``inspect``, ``schema``."""

from __future__ import annotations

from enum import Enum
from pathlib import Path
from typing import Optional

import typer

from cubesat_res.choices import CheckMethod, Format
from cubesat_res.cli.core import (
    TLE_HELP,
    PrecessionChoice,
    ReportFormat,
    TableFormat,
    _console,
    _domain_errors,
    _emit,
    _exit,
    _load,
    _source,
    _spin_band,
    app,
)

_ALT_HELP = "altitude range LO:HI[:STEP] [km] (LO = HI for one altitude); default step 10 km (text) or 1 km (csv/json)"


ATLAS_HELP = (
    "a finished atlas of this design (its output folder or atlas.json): its resonant bands join the crossing "
    "timeline beside eq. (29), carried along the decay by the aerodynamic frequency"
)


@app.command("critical")
@app.command("critical-speeds", help="Alias of `critical`.")
@_domain_errors
def critical(
    file: Optional[Path] = typer.Argument(
        None, metavar="FILE", help="satellite config or scenario (default: embedded SamSat-218D)"
    ),
    alt: Optional[str] = typer.Option(
        None, "--alt", metavar="LO:HI[:STEP]", help=_ALT_HELP + "; default 200:400 or the file's requirements"
    ),
    fmt: TableFormat = typer.Option(TableFormat.text, "--format", "-f", help="output format"),
    plot: Optional[Path] = typer.Option(
        None, "--plot", help="also draw the critical curves to this file (.png, .pdf or .svg)"
    ),
    spin: Optional[str] = typer.Option(
        None,
        "--spin",
        metavar="LO:HI",
        help="spin band LO:HI [°/s]: shaded on the plot; in the text table rates "
        "inside the band are marked '!', in csv/json the rows get in_spin_band",
    ),
    output: Optional[Path] = typer.Option(None, "--output", "-o", help="write the table to this file"),
    activity_band: bool = typer.Option(
        False,
        "--activity-band",
        help="NRLMSIS at low/moderate/high solar activity "
        "(ECSS-E-ST-10-04C): moderate in the table, low/high edges in JSON/CSV and "
        "as bands on the plot",
    ),
) -> None:
    """Critical longitudinal spin rates against altitude for every resonant ratio (Barinova et al. 2021, eq. (29))."""
    from cubesat_res.cli.parsing import output_file, parse_range
    from cubesat_res.pipelines.critical import CriticalOptions, run_critical

    plot, output = output_file(plot, "--plot", figure=True), output_file(output, "--output")
    scenario = _load(file)
    opts = CriticalOptions(
        altitude_km=parse_range(alt, "--alt", allow_step=True) if alt is not None else None,
        fmt=Format(fmt.value),
        plot=plot,
        spin_deg_s=_spin_band(spin),
        output=output,
        activity_band=activity_band,
    )
    _exit(run_critical(scenario, _source(file), opts, _console()))


@app.command("budget")
@_domain_errors
def budget(
    file: Optional[Path] = typer.Argument(
        None, metavar="FILE", help="satellite config or scenario (default: embedded SamSat-218D)"
    ),
    alt: Optional[str] = typer.Option(
        None, "--alt", metavar="LO:HI[:STEP]", help=_ALT_HELP + "; default 200:500 or the file's requirements"
    ),
    fmt: TableFormat = typer.Option(TableFormat.text, "--format", "-f", help="output format"),
    plot: Optional[Path] = typer.Option(
        None, "--plot", help="also draw the budget (log scale, the crossover marked) to this file (.png, .pdf or .svg)"
    ),
    output: Optional[Path] = typer.Option(None, "--output", "-o", help="write the table to this file"),
    reflectivity: float = typer.Option(
        1.6, "--cr", metavar="C_R", help="solar-pressure coefficient c_r = 1 + reflectance, in [1, 2] (default 1.6)"
    ),
) -> None:
    """Torque budget against altitude: aerodynamic, gravity-gradient, solar-pressure and magnetic torques (worst case,
    peak and orbit mean), and the altitude where aerodynamics stops dominating."""
    from cubesat_res.cli.parsing import output_file, parse_range
    from cubesat_res.pipelines.budget import BudgetOptions, run_budget

    plot, output = output_file(plot, "--plot", figure=True), output_file(output, "--output")
    scenario = _load(file)
    opts = BudgetOptions(
        altitude_km=parse_range(alt, "--alt", allow_step=True) if alt is not None else None,
        fmt=Format(fmt.value),
        reflectivity=reflectivity,
        plot=plot,
        output=output,
    )
    _exit(run_budget(scenario, _source(file), opts, _console()))


# --------------------------------------------------------------------------------------------
# check
# --------------------------------------------------------------------------------------------
class CheckFormat(str, Enum):
    text = "text"
    json = "json"
    csv = "csv"
    github = "github"


@app.command("check")
@_domain_errors
def check(
    design: Path = typer.Argument(..., metavar="DESIGN", help="design file: a satellite plus `requirements:`"),
    spin: Optional[str] = typer.Option(
        None, "--spin", metavar="LO:HI", help="override requirements.spin_deg_s, LO:HI [°/s]"
    ),
    alt: Optional[str] = typer.Option(
        None, "--alt", metavar="LO:HI", help="override requirements.altitude_km, LO:HI [km]"
    ),
    margin: Optional[float] = typer.Option(
        None, "--margin", metavar="PCT", help="override requirements.margin_pct [%]"
    ),
    precession: Optional[PrecessionChoice] = typer.Option(
        None, "--precession", help="override requirements.precession"
    ),
    alpha_limit: Optional[float] = typer.Option(
        None,
        "--alpha-limit",
        metavar="DEG",
        help="the α limit the attitude must hold [deg]; default requirements.alpha_max_deg, else "
        "monte_carlo.alpha_limit_deg, else 90",
    ),
    fmt: CheckFormat = typer.Option(
        CheckFormat.text,
        "--format",
        "-f",
        help="output format; csv: a row per requirement case and failure; github: the text "
        "report after GitHub Actions ::error annotations at the requirement's line",
    ),
    junit_xml: Optional[Path] = typer.Option(
        None,
        "--junit-xml",
        metavar="PATH",
        help="also write the verdict as JUnit XML (a test case per requirement, a failure per violation)",
    ),
    plot: Optional[Path] = typer.Option(
        None, "--plot", help="also draw the curves and the spin band to this file (.png, .pdf or .svg)"
    ),
    activity: Optional[str] = typer.Option(
        None,
        "--activity",
        metavar="LO:HI",
        help="LO:HI solar-activity levels (low | moderate | "
        "high, NRLMSIS presets of ECSS-E-ST-10-04C); passes only when clear at "
        "every level in the range",
    ),
    suggest: bool = typer.Option(
        False,
        "--suggest",
        help="on a failing design, the nearest passing design from a small exploration (the explore section, "
        "else the spin initial_state.rates_deg_s.x over requirements.spin_deg_s; at most 4000 samples)",
    ),
    method: CheckMethod = typer.Option(
        CheckMethod.FORMULA,
        "--method",
        help="formula: eq. (29) margins; "
        "monte-carlo: P(violation) of the design's dispersions; atlas: no resonant "
        "cell of the full model over the altitudes x the widened spin band",
    ),
    until: Optional[str] = typer.Option(
        None,
        "--until",
        metavar="DATE",
        help="formula: gate on the orbit's decay instead — no excitable curve within the margin before DATE "
        "(YYYY-MM-DD, UTC) at the p50 solar cycle (the orbit and epoch of the file or --tle)",
    ),
    lifetime: bool = typer.Option(
        False, "--lifetime", help="formula: as --until, to re-entry (the decay's floor, 120 km)"
    ),
    atlas: Optional[Path] = typer.Option(
        None, "--atlas", metavar="PATH", help=ATLAS_HELP + " (with --until / --lifetime)"
    ),
    tle: Optional[Path] = typer.Option(None, "--tle", metavar="FILE", help=TLE_HELP),
) -> None:
    """CI gate: exit 0 when the design is statically stable, holds the α limit and no excitable critical curve comes
    within the margin of the spin band; 1 when any of them fails."""
    from cubesat_res.cli.ensemble import _progress  # here: the ensemble commands follow in --help
    from cubesat_res.cli.parsing import output_file, parse_pair
    from cubesat_res.pipelines.check import CheckOptions, run_check

    plot = output_file(plot, "--plot", figure=True)
    formula = method is CheckMethod.FORMULA
    scenario = _load(design, allow_satellite=formula and not suggest, tle=tle)
    bands = method is not CheckMethod.MONTE_CARLO  # monte-carlo takes its ranges from the dispersions
    opts = CheckOptions(
        method=method,
        spin_deg_s=_spin_band(spin) if bands else None,
        altitude_km=parse_pair(alt, "--alt") if bands and alt is not None else None,
        margin_pct=margin,
        precession=precession.value if precession is not None else None,
        alpha_limit_deg=alpha_limit,
        activity=activity if formula else None,
        fmt=Format(fmt.value),
        junit_xml=junit_xml,
        plot=plot if formula else None,
        suggest=suggest,
        until=_date(until, "--until") if until is not None else None,
        lifetime=lifetime,
        atlas=_atlas(atlas),
    )
    if (until is not None or lifetime) and not formula:
        from cubesat_res.errors import ScenarioError

        raise ScenarioError("--until / --lifetime: only with --method formula")
    if atlas is not None and until is None and not lifetime:
        from cubesat_res.errors import ScenarioError

        raise ScenarioError("--atlas: only with --until or --lifetime (the crossing timeline)")
    _exit(run_check(scenario, design, opts, _console(), progress=_progress))


def _atlas(path: Optional[Path]):
    """``--atlas``: the atlas file read (exit 2 naming it when it is not a finished atlas), or None."""
    if path is None:
        return None
    from cubesat_res.atlas_file import read_atlas_file

    return read_atlas_file(path)


def _date(text: str, flag: str):
    """``YYYY-MM-DD`` (or an ISO 8601 time) as a UTC datetime; exit 2 naming the flag otherwise."""
    import datetime as dt

    from cubesat_res.errors import ScenarioError

    try:
        value = dt.datetime.fromisoformat(text.replace("Z", "+00:00"))
    except ValueError:
        raise ScenarioError(f"{flag}: {text!r} is not a date: give YYYY-MM-DD (UTC) or an ISO 8601 time") from None
    return value.replace(tzinfo=dt.timezone.utc) if value.tzinfo is None else value.astimezone(dt.timezone.utc)


# --------------------------------------------------------------------------------------------
# lifetime
# --------------------------------------------------------------------------------------------
class AttitudeChoice(str, Enum):
    front = "front"
    tumbling = "tumbling"


@app.command("lifetime")
@_domain_errors
def lifetime_cmd(
    file: Path = typer.Argument(..., metavar="SCENARIO", help="scenario or design with an orbit (or give --tle)"),
    tle: Optional[Path] = typer.Option(None, "--tle", metavar="FILE", help=TLE_HELP),
    spin: Optional[str] = typer.Option(
        None,
        "--spin",
        metavar="LO:HI",
        help="spin band LO:HI [°/s] (LO = HI: a measured ω_x) of the crossing timeline; default "
        "requirements.spin_deg_s (neither: the decay alone)",
    ),
    margin: Optional[float] = typer.Option(
        None, "--margin", metavar="PCT", help="margin of the timeline [%]; default requirements.margin_pct, else 10"
    ),
    precession: Optional[PrecessionChoice] = typer.Option(
        None, "--precession", help="precession types of the timeline; default requirements.precession, else both"
    ),
    all_curves: bool = typer.Option(
        False, "--all-curves", help="every curve of eq. (29) in the timeline, not only the excitable ones"
    ),
    floor: Optional[float] = typer.Option(
        None, "--floor", metavar="KM", help="re-entry floor [km]; default 120 (or the atmosphere's lowest altitude)"
    ),
    max_years: Optional[float] = typer.Option(None, "--max-years", metavar="YEARS", help="horizon [years]; default 25"),
    attitude: AttitudeChoice = typer.Option(
        AttitudeChoice.front,
        "--attitude",
        help="attitude average of the projected area: front (stabilised, S̃ = 1) or tumbling (S̃ = (1 + 2 k_s)/2)",
    ),
    solar_cycle: bool = typer.Option(
        False,
        "--solar-cycle",
        help="NRLMSIS along the orbit with the bundled solar-cycle table (p05/p50/p95) whatever the scenario's "
        "atmosphere (default: an NRLMSIS atmosphere with activity: {cycle: ...} gives the three levels)",
    ),
    fmt: TableFormat = typer.Option(TableFormat.text, "--format", "-f", help="output format"),
    plot: Optional[Path] = typer.Option(
        None, "--plot", help="also draw altitude and the critical curves against the date (.png, .pdf or .svg)"
    ),
    output: Optional[Path] = typer.Option(None, "--output", "-o", help="write the table to this file"),
    atlas: Optional[Path] = typer.Option(None, "--atlas", metavar="PATH", help=ATLAS_HELP),
) -> None:
    """Orbit lifetime at the 5th/50th/95th percentile of the solar cycle and the crossing timeline: the dates the
    decaying orbit brings each excitable critical curve (eq. (29), and an atlas's bands with --atlas) within the
    margin of the spin band."""
    from cubesat_res.cli.parsing import output_file
    from cubesat_res.pipelines.lifetime import LifetimeCommand, LifetimeOptions, run_lifetime

    plot, output = output_file(plot, "--plot", figure=True), output_file(output, "--output")
    scenario = _load(file, tle=tle)
    study = LifetimeOptions(
        floor_km=floor,
        max_years=max_years,
        attitude=attitude.value,
        solar_cycle=solar_cycle,
        spin_deg_s=_spin_band(spin),
        margin_pct=margin,
        precession=precession.value if precession is not None else None,
        all_curves=all_curves,
        atlas=_atlas(atlas),
    )
    opts = LifetimeCommand(study=study, fmt=Format(fmt.value), plot=plot, output=output)
    _exit(run_lifetime(scenario, file, opts, _console()))


# --------------------------------------------------------------------------------------------
# inspect, schema
# --------------------------------------------------------------------------------------------
@app.command("inspect")
@_domain_errors
def inspect(
    file: Optional[Path] = typer.Argument(
        None, metavar="FILE", help="satellite config or scenario (default: embedded SamSat-218D)"
    ),
    fmt: ReportFormat = typer.Option(ReportFormat.text, "--format", "-f", help="output format"),
) -> None:
    """Derived properties: mass, centre of mass, principal moments, Īx, Δi, k_s, m_nk, ω_a(H), R, G, precession."""
    from cubesat_res.pipelines.inspect import run_inspect

    _exit(run_inspect(_load(file), _source(file), Format(fmt.value), _console()))


@app.command("schema")
@_domain_errors
def schema(output: Optional[Path] = typer.Option(None, "--output", "-o", help="write the schema to this file")) -> None:
    """Print the JSON Schema of the scenario file (for editor completion with yaml-language-server)."""
    import json

    from cubesat_res.cli.parsing import output_file
    from cubesat_res.config import scenario_json_schema

    output = output_file(output, "--output")

    _emit(json.dumps(scenario_json_schema(), indent=1, ensure_ascii=False), output)
