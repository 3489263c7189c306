"""Operations command: ``monitor`` (a telemetry track against the excitable critical curves)."""

from __future__ import annotations

from pathlib import Path
from typing import Optional

import typer

from cubesat_res.cli.core import ReportFormat, _domain_errors, _emit, _load, app


# --------------------------------------------------------------------------------------------
# monitor
@app.command("monitor")
@_domain_errors
def monitor_cmd(
    telemetry: Path = typer.Argument(..., metavar="TELEMETRY", help="telemetry CSV (time|t_s, altitude_km, omega_x_deg_s, ...) or a simulate MCAP"),
    satellite: Optional[Path] = typer.Option(None, "--satellite", help="satellite config or scenario (default: for a simulate MCAP the scenario attached to it; "
                                             "for a CSV the embedded SamSat-218D)"),
    margin: float = typer.Option(10.0, "--margin", help="warning margin [%] (as `check` defines the distance)"),
    window: float = typer.Option(1.0, "--window", help="trend window over the latest samples [days]"),
    horizon: float = typer.Option(30.0, "--horizon-days", help="how far ahead the trend is extrapolated [days]"),
    fmt: ReportFormat = typer.Option(ReportFormat.text, "--format", "-f", help="output format"),
    plot: Optional[Path] = typer.Option(None, "--plot", help="also draw the track over the critical curves to this file (.png, .pdf or .svg)"),
) -> None:
    """Operations: telemetry against the excitable critical curves; exit 1 when inside the margin or a crossing is near."""
    from cubesat_res.analysis.monitor import DAY_S, check_monitor_parameters, monitor_track
    from cubesat_res.outputs.reports.monitor import monitor_json, monitor_text
    from cubesat_res.telemetry import read_telemetry

    from cubesat_res.cli.parsing import output_file

    plot = output_file(plot, "--plot", figure=True)
    check_monitor_parameters(margin, window, horizon)
    scenario = _monitor_scenario(telemetry, satellite)
    atm = scenario.environment.atmosphere
    tel = read_telemetry(telemetry, atm.altitude_range_m())
    result = monitor_track(tel, scenario.satellite.derived(), atm.density_function(), atm.altitude_range_m(),
                           margin / 100.0, window * DAY_S, horizon * DAY_S)
    _emit(monitor_json(result) if fmt.value == "json" else monitor_text(result), None)
    if plot is not None:
        from cubesat_res.outputs.charts.figures import save_figure
        from cubesat_res.outputs.charts.monitor import monitor_figure

        save_figure(monitor_figure(result, scenario.satellite.derived(), atm.density_function(),
                                   *atm.altitude_range_m()), plot)
        typer.echo(f"wrote {plot}", err=True)
    raise typer.Exit(1 if result.warning else 0)


def _monitor_scenario(telemetry: Path, satellite: Optional[Path]):
    """``--satellite``, else the scenario attached to an MCAP (an MCAP without one is an error), else the default."""
    if satellite is not None or telemetry.suffix.lower() != ".mcap":
        return _load(satellite)
    from cubesat_res.errors import ScenarioError
    from cubesat_res.telemetry import mcap_scenario

    scenario = mcap_scenario(telemetry)
    if scenario is None:
        raise ScenarioError(f"{telemetry}: no scenario attached to this MCAP (not written by cubesat-res simulate, "
                            "or by an older version): pass --satellite")
    return scenario
