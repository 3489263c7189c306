"""``lifetime``: the orbit-only decays and the crossing timeline -> a table (stdout or a file) and a chart."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Optional

from cubesat_res.analysis.timeline import LifetimeOptions, lifetime_and_timeline
from cubesat_res.choices import Format
from cubesat_res.outputs.reports.lifetime import lifetime_csv, lifetime_json, lifetime_text
from cubesat_res.pipelines.console import CommandReport, Console, from_source

__all__ = ["LifetimeCommand", "LifetimeOptions", "run_lifetime"]


@dataclass(frozen=True)
class LifetimeCommand:
    """``study``: the :class:`~cubesat_res.analysis.timeline.LifetimeOptions`; ``fmt`` text | csv | json;
    ``plot``/``output``: the chart and the table file (None: no chart, the table on stdout)."""

    study: LifetimeOptions = field(default_factory=LifetimeOptions)
    fmt: Format = Format.TEXT
    plot: Optional[Path] = None
    output: Optional[Path] = None

    def __post_init__(self) -> None:
        object.__setattr__(self, "fmt", Format(self.fmt))


@from_source
def run_lifetime(
    scenario, source: Optional[Path], opts: LifetimeCommand, console: Optional[Console] = None
) -> CommandReport:
    """The decays of ``scenario`` (and its timeline when a spin band is known); the chart, then the table."""

    console = console if console is not None else Console()
    res, tl = lifetime_and_timeline(scenario, opts.study)
    render = {Format.TEXT: lifetime_text, Format.CSV: lifetime_csv, Format.JSON: lifetime_json}[opts.fmt]
    text = render(res, tl)
    files = []
    if opts.plot is not None:
        from cubesat_res.outputs.charts.figures import save_figure
        from cubesat_res.outputs.charts.lifetime import lifetime_figure

        save_figure(lifetime_figure(res, tl), opts.plot)
        files.append(opts.plot)
        console.note(f"wrote {opts.plot}")
    if opts.output is None:
        console.emit(text)
    else:
        from cubesat_res.outputs.files import write_text_atomic

        write_text_atomic(opts.output, text if text.endswith("\n") else text + "\n")
        files.append(opts.output)
    return console.report(files=files, result=(res, tl))
