"""Control commands: ``damp`` and ``reorient`` (with its ``--fly spatial`` flight)."""

from __future__ import annotations

from enum import Enum
from pathlib import Path
from typing import Optional

import typer

from cubesat_res.cli.core import ReportFormat, _domain_errors, _emit, _load, _staged_outputs, _stop_cleanly, app


# --------------------------------------------------------------------------------------------
# damp
@app.command("damp")
@_domain_errors
def damp_cmd(
    scenario_file: Path = typer.Argument(..., metavar="SCENARIO", help="scenario YAML with control.mode passive | bdot | relay"),
    design: bool = typer.Option(False, "--design", help="design k_d (passive) or the gain k (bdot) from control.target"),
    out: Optional[Path] = typer.Option(None, "--out", "-o", help="output directory (default runs/<scenario name>/)"),
    no_plots: bool = typer.Option(False, "--no-plots", help="skip the PNG charts"),
) -> None:
    """Damping and stabilisation: passive k_d design (T 2.8–2.14), B-dot detumbling (T 3.1–3.5), relay law (T 3.6–3.9)."""
    from cubesat_res.analysis.damp import analyse_damp, damp_verdict
    from cubesat_res.errors import InfeasibleError
    from cubesat_res.outputs.reports import tables
    from cubesat_res.outputs.mcap.control import damp_topics
    from cubesat_res.outputs.mcap.writer import write_topics
    from cubesat_res.outputs.mcap.provenance import mcap_provenance
    from cubesat_res.outputs.reports.control import summary as damp_summary

    from cubesat_res.cli.parsing import output_folder
    from cubesat_res.pipelines.run_set import check_out_folder

    out = output_folder(out)
    scenario = _load(scenario_file, allow_satellite=False)
    folder = out if out is not None else Path("runs") / scenario.name
    check_out_folder(folder, "damp")
    staged = _staged_outputs(folder, {"command": "damp", "scenario": scenario.name, "mode": scenario.control.mode})
    with _stop_cleanly(staged):
        staged.enter("analysis")
        result = analyse_damp(scenario, design=design, on_phase=lambda name: staged.enter(f"analysis: {name}"))
        summary = damp_summary(result)
        staged.write_summary(summary)
        mode = summary["mode"]
        staged.output("mcap", lambda: write_topics(folder / f"{scenario.name}.mcap", damp_topics(result, mode, sat=scenario.satellite.derived(),
                                                                                  epoch_ns=scenario.epoch_ns),
                                                   provenance=mcap_provenance(scenario, scenario_file)))
        if not no_plots:
            from cubesat_res.outputs.charts import planar as pp

            fig = {"passive": pp.passive_figure, "relay": pp.relay_figure, "bdot": pp.bdot_figure}[mode]
            staged.chart(mode, lambda: fig(result), folder / f"{scenario.name}-{mode}.png")
        staged.finish()
    typer.echo(tables.damp_text(summary))
    typer.echo(f"wrote {folder}", err=True)
    message = damp_verdict(result)
    if message is not None:
        raise InfeasibleError(message)


# --------------------------------------------------------------------------------------------
# reorient
class ReorientMethod(str, Enum):
    inverse = "inverse"
    time_optimal = "time-optimal"
    min_energy = "min-energy"
    all = "all"


class FlyModel(str, Enum):
    planar = "planar"
    spatial = "spatial"


@app.command("reorient")
@_domain_errors
def reorient_cmd(
    scenario: Path = typer.Argument(..., metavar="SCENARIO", help="scenario YAML with orbit and control.mode: reorient"),
    method: ReorientMethod = typer.Option(..., "--method", "-m", help="program: inverse | time-optimal | min-energy | all"),
    out: Optional[Path] = typer.Option(None, "--out", "-o", help="output directory (default runs/<scenario name>/)"),
    fmt: ReportFormat = typer.Option(ReportFormat.text, "--format", "-f", help="console report format"),
    fly: Optional[FlyModel] = typer.Option(None, "--fly", help="planar | spatial: also fly the programs on the spatial "
                                      "model (default: control.verify)"),
    spin: Optional[float] = typer.Option(None, "--spin", metavar="DEG_S",
                                         help="initial spin w_x [deg/s] of the spatial flight "
                                         "(default: initial_state.rates_deg_s.x or 0)"),
    spin_scan: Optional[float] = typer.Option(None, "--spin-scan", metavar="MAX",
                                              help="with --fly spatial: largest w_x in [0, MAX] [deg/s] that "
                                              "still lands in the target box"),
) -> None:
    """Planned reorientation in the orbit plane: inverse dynamics, time-optimal, minimum energy (textbook §3.3–3.4)."""
    import json
    import math

    from cubesat_res.analysis.reorient_plan import analyse, problem_from_scenario, verdict
    from cubesat_res.errors import InfeasibleError
    from cubesat_res.outputs.mcap.writer import write_topics
    from cubesat_res.outputs.mcap.control import reorient_topics
    from cubesat_res.outputs.mcap.provenance import mcap_provenance
    from cubesat_res.outputs.charts.reorient_plan import phase_portrait_figure, torque_figure
    from cubesat_res.outputs.reports import tables
    from cubesat_res.outputs.reports.control import reorient_summary

    from cubesat_res.cli.parsing import output_folder
    from cubesat_res.errors import ScenarioError
    from cubesat_res.pipelines.run_set import check_out_folder

    out = output_folder(out)  # every flag is checked before any work
    if spin_scan is not None and not (spin_scan > 0 and math.isfinite(spin_scan)):
        raise ScenarioError(f"--spin-scan: must be > 0 deg/s, got {spin_scan:g}")
    if spin is not None and not math.isfinite(spin):
        raise ScenarioError(f"--spin: must be a finite rate [deg/s], got {spin:g}")
    sc = _load(scenario, allow_satellite=False)
    sc.require("orbit")
    problem = problem_from_scenario(sc)
    prov = mcap_provenance(sc, scenario)
    base_dir = out if out is not None else Path("runs") / sc.name
    out_dir = base_dir / method.value  # one folder per method: no method overwrites another's outputs
    check_out_folder(out_dir, "reorient")
    staged = _staged_outputs(out_dir, {"command": "reorient", "scenario": sc.name, "method": method.value})
    with _stop_cleanly(staged):
        staged.enter("analysis")
        result = analyse(problem, method.value)
        summary = reorient_summary(result)
        json_path = staged.write_summary(summary)
        mcap_path = staged.output("mcap", lambda: write_topics(out_dir / f"{sc.name}.mcap", reorient_topics(result, epoch_ns=sc.epoch_ns),
                                                          provenance=prov))
        pngs = [staged.chart(name, lambda fn=fn: fn(result), out_dir / f"{sc.name}-{name}.png")
                for name, fn in (("phase", phase_portrait_figure), ("torque", torque_figure))]
        staged.finish()
        if fmt.value == "json":
            _emit(json.dumps(summary, indent=1, ensure_ascii=False, default=str), None)
        else:
            lines = [tables.reorient_text(result, summary, method.value)]
            lines.append(f"wrote {json_path}, {mcap_path}, " + ", ".join(str(p) for p in pngs if p is not None))
            _emit("\n".join(lines), None)
    missed: list[str] = []
    if (fly.value if fly is not None else sc.control.verify) == "spatial":
        missed = _reorient_fly_spatial(sc, result, out_dir, spin, spin_scan, fmt.value == "text", method.value,
                                       prov, staged.files)
    message = verdict(result)
    if message is not None:
        raise InfeasibleError(message)
    if missed:
        typer.echo("\n".join(missed), err=True)
        raise typer.Exit(1)


def _reorient_fly_spatial(sc, result, out_dir: Path, spin_deg_s, scan_max_deg_s, echo: bool, method: str,
                          prov=None, files=None) -> list[str]:
    """reorient --fly spatial: fly every method on the spatial model; MCAP per method, chart, spatial-summary.json.
    Returns the ``MISSED:`` lines of a failed flight verdict (empty when it passes)."""
    import math

    from cubesat_res.analysis import reorient_flight as rs
    from cubesat_res.outputs.files import write_json_atomic
    from cubesat_res.provenance import with_provenance
    from cubesat_res.outputs.mcap.writer import write_topics
    from cubesat_res.outputs.mcap.reorient_flight import spatial_flight_topics
    from cubesat_res.outputs.charts.reorient_flight import write_spatial_plot
    from cubesat_res.outputs.reports.reorient_flight import spatial_lines, spatial_summary

    from cubesat_res.errors import ScenarioError

    if scan_max_deg_s is not None and not scan_max_deg_s > 0:
        raise ScenarioError(f"--spin-scan: must be > 0 deg/s, got {scan_max_deg_s:g}")
    setup = rs.setup_from_scenario(sc, None if spin_deg_s is None else math.radians(spin_deg_s))
    spatial = rs.fly(setup, result)
    scans = []
    if scan_max_deg_s is not None:
        scans = [rs.largest_spin(setup, result.problem, r, max_spin_rad_s=math.radians(scan_max_deg_s))
                 for r in result.methods.values()]
    sat = sc.satellite.derived()
    paths = [write_topics(out_dir / f"{sc.name}-spatial-{key}.mcap", spatial_flight_topics(f, sat, sc.epoch_ns),
                         provenance=prov)
             for key, f in spatial.flights.items()]
    paths.append(write_spatial_plot(spatial, out_dir, sc.name))
    paths.append(write_json_atomic(out_dir / "spatial-summary.json", with_provenance(spatial_summary(spatial, scans))))
    for p in paths if files is not None else ():
        files.commit(p)  # part of this run's set (a later run without --fly spatial removes them)
    if echo:
        _emit("\n".join(spatial_lines(spatial, scans) + ["wrote " + ", ".join(str(p) for p in paths)]), None)
    return rs.missed_lines(spatial, method)
