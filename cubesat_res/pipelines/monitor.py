"""``monitor``: a telemetry track against the excitable critical curves -> the verdict, its report, CI files and chart.

Every output is rendered from the one :class:`~cubesat_res.analysis.verdict.Verdict` of the run
(``result.verdict``): the text or JSON report, ``--format csv`` (:func:`verdict_csv`), ``--format github``
(annotations before the text), ``--junit-xml``, the chart's title and the exit code (0 clear, 1 warning,
3 unknown).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Optional

from cubesat_res.analysis.monitor.decay import TleMonitorResult, monitor_tle_history, tle_decay, with_decay
from cubesat_res.analysis.monitor.track import check_monitor_parameters, monitor_telemetry
from cubesat_res.choices import Format
from cubesat_res.errors import ParameterError, param
from cubesat_res.outputs.files import write_text_atomic
from cubesat_res.outputs.reports.monitor import (
    monitor_json,
    monitor_text,
    sorted_note,
    tle_monitor_json,
    tle_monitor_text,
    tle_sorted_note,
)
from cubesat_res.outputs.reports.verdict import github_annotations, junit_xml, verdict_csv
from cubesat_res.pipelines.console import CommandReport, Console, from_source
from cubesat_res.tle_history import read_tle_history


@dataclass(frozen=True)
class MonitorOptions:
    """``margin_pct`` [%], ``window_days`` and ``horizon_days`` [days] (checked when the options are made:
    a :class:`~cubesat_res.errors.ParameterError`), ``fmt`` text | json | csv | github, ``plot`` the chart and
    ``junit_xml`` the JUnit file (None: not written), ``tle_history`` a TLE history file whose decay is compared
    with the predicted one (None: none)."""

    margin_pct: float = 10.0
    window_days: float = 1.0
    horizon_days: float = 30.0
    fmt: Format = Format.TEXT
    plot: Optional[Path] = None
    junit_xml: Optional[Path] = None
    tle_history: Optional[Path] = None

    def __post_init__(self) -> None:

        check_monitor_parameters(self.margin_pct, self.window_days, self.horizon_days)
        object.__setattr__(self, "fmt", Format(self.fmt))  # a name given as text (the Python API) becomes the type


def monitor_report(result, telemetry: Path, fmt: Format) -> str:
    """The report of ``result`` in ``fmt``: text, json, csv (the verdict's rows) or github (annotations at the
    telemetry file's lines, then the text)."""

    if fmt is Format.JSON:
        return monitor_json(result)
    if fmt is Format.CSV:
        return verdict_csv(result.verdict)
    if fmt is Format.GITHUB:
        return github_annotations(result.verdict, file=str(telemetry), lines=result.lines) + "\n" + monitor_text(result)
    return monitor_text(result)


def tle_monitor_report(result: TleMonitorResult, fmt: Format) -> str:
    """The report of a TLE history alone in ``fmt`` (github: annotations at the history's first set)."""
    if fmt is Format.JSON:
        return tle_monitor_json(result)
    if fmt is Format.CSV:
        return verdict_csv(result.verdict)
    text = tle_monitor_text(result)
    if fmt is Format.GITHUB:
        return github_annotations(result.verdict, file=result.decay.source, lines=result.lines) + "\n" + text
    return text


@from_source
def run_monitor(
    scenario,
    source: Optional[Path],
    telemetry: Optional[Path],
    opts: MonitorOptions,
    console: Optional[Console] = None,
) -> CommandReport:
    """Read ``telemetry`` and judge the track, and/or compare ``opts.tle_history``'s decay with the predicted
    one; the exit status is the verdict's (1 warning, 3 unknown)."""

    console = console if console is not None else Console()
    if telemetry is None:
        if opts.tle_history is None:
            raise ParameterError(f"give a telemetry file, {param('tle_history')}, or both")
        return _run_tle_history(scenario, opts, console)
    result = monitor_telemetry(scenario, telemetry, opts.margin_pct, opts.window_days, opts.horizon_days)
    if result.time_order == "decreasing":
        console.note(sorted_note(result))
    if opts.tle_history is not None:
        result = with_decay(result, tle_decay(scenario, read_tle_history(opts.tle_history)))
        if result.decay.time_order == "decreasing":
            console.note(tle_sorted_note(result.decay))
    console.emit(monitor_report(result, telemetry, opts.fmt))
    if opts.junit_xml is not None:
        _write_junit(opts.junit_xml, result, str(telemetry), "telemetry", console)
    if opts.plot is not None:
        from cubesat_res.outputs.charts.figures import save_figure
        from cubesat_res.outputs.charts.monitor import monitor_figure

        atm = scenario.environment.atmosphere
        save_figure(monitor_figure(result, scenario.satellite.derived(), atm.density_function()), opts.plot)
        console.note(f"wrote {opts.plot}")
    return console.report(exit_code=result.exit_code, files=(opts.junit_xml, opts.plot), result=result)


def _run_tle_history(scenario, opts: MonitorOptions, console: Console) -> CommandReport:
    assert opts.tle_history is not None
    if opts.plot is not None:
        raise ParameterError(f"{param('plot')} draws the telemetry track: give a telemetry file with it")
    result = monitor_tle_history(scenario, opts.tle_history)
    if result.time_order == "decreasing":
        console.note(tle_sorted_note(result.decay))
    console.emit(tle_monitor_report(result, opts.fmt))
    if opts.junit_xml is not None:
        _write_junit(opts.junit_xml, result, result.decay.source, "tle_history", console)
    return console.report(exit_code=result.exit_code, files=(opts.junit_xml,), result=result)


def _write_junit(path: Path, result, source: str, role: str, console: Console) -> None:
    """The verdict of ``result`` as JUnit XML at ``path``: one suite per satellite, the input file ``source`` (a
    telemetry file or a TLE history, ``role``) named in it."""
    write_text_atomic(
        path,
        junit_xml(
            result.verdict,
            suite=f"monitor {result.satellite}",
            classname="cubesat-res.monitor",
            file=source,
            lines=result.lines,
            properties=[(role, source), ("satellite", result.satellite)],
        ),
    )
    console.note(f"wrote {path}")
