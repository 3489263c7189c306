"""Simulation commands: ``simulate`` (the spatial model) and ``planar`` (the planar model)."""

from __future__ import annotations

from enum import Enum
from pathlib import Path
from typing import Optional

import typer

from cubesat_res.cli.core import ReportFormat, _console, _domain_errors, _exit, _load, app


# --------------------------------------------------------------------------------------------
# simulate
class IntegratorChoice(str, Enum):
    dopri853 = "dopri853"
    scipy = "scipy"


@app.command("simulate")
@_domain_errors
def simulate_cmd(
    scenario: Path = typer.Argument(..., metavar="SCENARIO", help="scenario YAML (needs orbit, initial_state, simulation)"),
    out: Optional[Path] = typer.Option(None, "--out", "-o", help="output directory (default runs/<scenario name>/)"),
    duration: Optional[float] = typer.Option(None, "--duration", help="simulated time [s], overrides the scenario"),
    log_step: Optional[float] = typer.Option(None, "--log-step", help="MCAP sampling step [s], a multiple of "
                                             "simulation.output_step_s (default: that step)"),
    no_plots: bool = typer.Option(False, "--no-plots", help="do not draw the PNG charts"),
    summary_only: bool = typer.Option(False, "--summary-only", help="only summary.json: no MCAP, no PNGs"),
    fail_above_alpha: Optional[float] = typer.Option(None, "--fail-above-alpha", help="exit 1 when alpha max "
                                                     "exceeds this angle [deg] (overrides requirements.alpha_max_deg)"),
    quiet: bool = typer.Option(False, "--quiet", "-q", help="no progress bar, no console report"),
    integrator: Optional[IntegratorChoice] = typer.Option(None, "--integrator", help="override simulation.integrator"),
    csv: bool = typer.Option(False, "--csv", help="also write the time history as <name>.csv beside the MCAP "
                             "(the /state fields, at the --log-step)"),
    worker_processes: bool = typer.Option(False, "--worker-processes", help="Linux only: write the MCAP and draw "
                                          "the charts in two forked helper processes (same files; about 5-8% "
                                          "faster where measured)"),
) -> None:
    """Spatial attitude motion with orbital decay: MCAP log (Foxglove), PNG charts, summary.json, resonances."""
    import math
    import time

    from cubesat_res.units import rad_to_deg

    from cubesat_res.analysis.simulate import build_setup
    from cubesat_res.errors import AnalysisError, ScenarioError, attach_source, interrupt_exit_code
    from cubesat_res.outputs.mcap.provenance import mcap_provenance
    from cubesat_res.pipelines.simulate import SimulateOptions, log_every, run_simulation

    from cubesat_res.cli.parsing import output_folder

    out = output_folder(out)
    sc = _load(scenario, allow_satellite=False)
    with attach_source(sc.name, scenario):  # errors about the scenario name its file
        setup = build_setup(sc, duration_s=duration, integrator=integrator.value if integrator else None)
        if fail_above_alpha is not None and not (fail_above_alpha > 0 and math.isfinite(fail_above_alpha)):
            raise ScenarioError(f"must be a positive angle [deg], got {fail_above_alpha:g}", source=str(scenario),
                                field="--fail-above-alpha")
        limit = fail_above_alpha if fail_above_alpha is not None else (
            sc.requirements.alpha_max_deg if sc.requirements is not None else None)
        log_every(setup, log_step)  # its error names the scenario: attributed to the file below
        out_dir = out if out is not None else Path("runs") / sc.name
        from cubesat_res.pipelines.run_set import check_out_folder

        check_out_folder(out_dir, "simulate")
        opts = SimulateOptions(out_dir=out_dir, name=sc.name, epoch_ns=sc.epoch_ns,
                               epoch_iso=sc.epoch.strftime("%Y-%m-%dT%H:%M:%S.%fZ").replace(".000000Z", "Z"),
                               log_step_s=log_step, summary_only=summary_only, plots=not no_plots,
                               alpha_limit_deg=limit, mcap_provenance=mcap_provenance(sc, scenario),
                               csv=csv and not summary_only, worker_processes=worker_processes)
        progress_state: dict = {}
        wall0 = time.perf_counter()

        def progress(t_s: float) -> None:
            if quiet:
                return
            bar = progress_state.get("bar")
            if bar is None:
                if time.perf_counter() - wall0 < 1.0:
                    return
                from rich.console import Console
                from rich.progress import BarColumn, Progress, TextColumn, TimeRemainingColumn

                bar = Progress(TextColumn("simulate"), BarColumn(), TextColumn("{task.completed:.0f}/{task.total:.0f} s"),
                               TimeRemainingColumn(), console=Console(stderr=True), transient=True)
                bar.start()
                progress_state["bar"] = bar
                progress_state["task"] = bar.add_task("run", total=setup.duration_s)
            bar.update(progress_state["task"], completed=min(t_s, setup.duration_s))

        try:
            rep = run_simulation(setup, opts, progress=progress)
        finally:
            if "bar" in progress_state:
                progress_state["bar"].stop()
        result = rep.result
        if worker_processes and not rep.worker_processes:
            typer.echo("cubesat-res: note: --worker-processes needs Linux (fork); ran in one process", err=True)
        for chart, message in rep.charts_failed:
            typer.echo(f"cubesat-res: warning: chart {chart!r} not drawn: {message}", err=True)
        if result is not None and not quiet:
            st = result.stats
            typer.echo(f"{sc.name}: {result.t_end_s:.0f} s simulated ({result.integrator}, {result.n_steps} steps, "
                       f"{result.n_rhs} RHS evaluations, integration {result.integration_wall_s:.3f} s); "
                       f"altitude {st.start_altitude_m / 1e3:.3f} -> {st.end_altitude_m / 1e3:.3f} km; "
                       f"alpha max {rad_to_deg(result.alpha_max_rad):.2f} deg; precession at start: {result.precession_start}")
            if result.stop_reason == "altitude_floor":
                typer.echo(f"stopped: altitude floor {result.floor_altitude_m / 1e3:g} km reached at t = "
                           f"{result.t_end_s:.1f} s")
            for e in result.detection.events:
                typer.echo(f"resonance: lambda/omega ~ {e.label} ({e.precession}) from t = {e.t_s:.0f} s at "
                           f"{e.altitude_m / 1e3:.2f} km, alpha max {rad_to_deg(e.alpha_max_start_rad):.1f} -> "
                           f"{rad_to_deg(e.alpha_max_peak_rad):.1f} deg"
                           + ("" if e.excitable is not False else " (ratio not excitable for this design)"))
            if not result.detection.events:
                typer.echo("resonance: none detected")
            written = [str(p) for p in (rep.mcap_path, rep.csv_path, rep.summary_path) if p is not None]
            typer.echo(f"wrote {', '.join(written)}" + (f" and {len(rep.charts)} PNGs" if rep.charts else ""))
        if rep.interrupt is not None:
            typer.echo(f"cubesat-res: interrupted during {rep.interrupted_phase}; the outputs written so far are "
                       f"complete and summary.json says where it stopped", err=True)
            raise typer.Exit(interrupt_exit_code(rep.interrupt))
        if rep.gate is not None and not rep.gate["passed"]:
            raise AnalysisError(rep.gate["reason"], source=str(scenario))


# --------------------------------------------------------------------------------------------
# planar
@app.command("planar")
@_domain_errors
def planar_cmd(
    scenario_file: Path = typer.Argument(..., metavar="SCENARIO",
                                         help="scenario YAML (orbit; initial_state.alpha_deg/alpha_rate_deg_s optional)"),
    out: Optional[Path] = typer.Option(None, "--out", "-o", help="output directory for the PNG (default runs/<scenario name>/)"),
    fmt: ReportFormat = typer.Option(ReportFormat.text, "--format", "-f", help="report format"),
    no_plots: bool = typer.Option(False, "--no-plots", help="skip the phase-portrait PNG"),
) -> None:
    """Planar model: k_a, |k_g|, equilibria with stability and frequency, phase portrait (Belokonov & Kramlikh 2022, ch. 2)."""
    from cubesat_res.cli.parsing import output_folder
    from cubesat_res.pipelines.planar import PlanarOptions, run_planar

    opts = PlanarOptions(out=output_folder(out), fmt=fmt.value, plots=not no_plots)
    _exit(run_planar(_load(scenario_file, allow_satellite=False), scenario_file, opts, _console()))
