"""The ``cubesat-res`` command line. The only module that imports typer.

Each command: load (config) -> analyse (analysis) -> write (outputs). Domain errors become
one-line messages and exit codes: 0 success, 1 analysis verdict/failure (a margin violated,
an infeasible design), 2 bad input, 130 interrupted. Heavy libraries are imported inside the
commands so that ``cubesat-res --help`` stays fast.
"""

from __future__ import annotations

import functools
import sys
from pathlib import Path
from typing import Optional

from enum import Enum
import typer

app = typer.Typer(
    name="cubesat-res",
    help="Resonance analysis, simulation, damping and reorientation of aerodynamically stabilised CubeSats "
    "in low orbit (200–500 km). Units at the edges: km, degrees, °/s; SI inside.",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
    context_settings={"help_option_names": ["-h", "--help"]},
)



class TableFormat(str, Enum):
    text = "text"
    csv = "csv"
    json = "json"


class ReportFormat(str, Enum):
    text = "text"
    json = "json"


class PrecessionChoice(str, Enum):
    direct = "direct"
    reverse = "reverse"
    both = "both"


def _fail(message: str, code: int) -> None:
    typer.echo(f"cubesat-res: error: {message}", err=True)
    raise typer.Exit(code)


def _domain_errors(fn):
    """Turn domain errors into one-line messages and exit codes (no traceback)."""

    @functools.wraps(fn)
    def wrapper(*args, **kwargs):
        from cubesat_res.errors import CubesatResError

        try:
            return fn(*args, **kwargs)
        except CubesatResError as exc:
            _fail(str(exc), exc.exit_code)
        except KeyboardInterrupt:
            typer.echo("cubesat-res: interrupted", err=True)
            raise typer.Exit(130)

    return wrapper


def _emit(text: str, output: Optional[Path]) -> None:
    """Print ``text`` or write it atomically to ``output``."""
    if output is None:
        sys.stdout.write(text if text.endswith("\n") else text + "\n")
        return
    from cubesat_res.outputs.files import write_text_atomic

    write_text_atomic(output, text if text.endswith("\n") else text + "\n")


def _load(file: Optional[Path], *, allow_satellite: bool = True):
    from cubesat_res.config import default_satellite_path, load_scenario

    return load_scenario(file if file is not None else default_satellite_path(), allow_satellite=allow_satellite)


def _altitude_grid_m(scenario, text: str, flag: str, default_step_km: float):
    import numpy as np

    from cubesat_res.config import parse_range
    from cubesat_res.errors import ScenarioError

    lo, hi, *rest = parse_range(text, flag, allow_step=True)
    step = rest[0] if rest else default_step_km
    a, b = scenario.environment.atmosphere.altitude_range_m()
    if lo * 1e3 < a or hi * 1e3 > b:
        raise ScenarioError(f"{flag}: {lo:g}:{hi:g} km is outside the {scenario.environment.atmosphere.model} "
                            f"range {a / 1e3:g}..{b / 1e3:g} km")
    n = int(np.floor((hi - lo) / step + 1e-9)) + 1
    if n > 200_001:
        raise ScenarioError(f"{flag}: {n} altitudes is too many (at most 200001); use a larger STEP")
    grid = lo + step * np.arange(n)
    if grid[-1] < hi - 1e-9:
        grid = np.append(grid, hi)
    return grid * 1e3


def _spin_band(text: Optional[str], flag: str = "--spin"):
    if text is None:
        return None
    from cubesat_res.config import parse_range

    lo, hi = parse_range(text, flag)
    if lo < 0:
        from cubesat_res.errors import ScenarioError

        raise ScenarioError(f"{flag}: spin rates must be >= 0 °/s, got {lo:g}")
    return (lo, hi)


# --------------------------------------------------------------------------------------------
# critical
# --------------------------------------------------------------------------------------------
def _critical(file, alt, fmt, plot, spin, output):
    from cubesat_res.analysis.critical import critical_curves
    from cubesat_res.outputs import tables

    scenario = _load(file)
    sat = scenario.satellite.derived()
    atm = scenario.environment.atmosphere
    if alt is None:
        req = scenario.requirements
        alt = f"{req.altitude_km[0]:g}:{req.altitude_km[1]:g}" if req is not None else "200:400"
    grid = _altitude_grid_m(scenario, alt, "--alt", 10.0 if fmt == "text" else 1.0)
    band = _spin_band(spin)
    result = critical_curves(sat, atm.density_function(), grid, atm.describe())
    text = {"text": tables.critical_text, "csv": tables.critical_csv, "json": tables.critical_json}[fmt](result)
    _emit(text, output)
    if plot is not None:
        import numpy as np

        from cubesat_res.outputs.plots_critical import critical_figure, save_figure

        lo, hi = grid[0], grid[-1]
        fine = np.linspace(lo, hi, max(2, min(2001, int((hi - lo) / 250.0) + 1))) if hi > lo else grid
        fine_result = critical_curves(sat, atm.density_function(), fine, atm.describe())
        save_figure(critical_figure(fine_result, band), plot)
        typer.echo(f"wrote {plot}", err=True)


_ALT_HELP = "altitude range LO:HI[:STEP] [km] (LO = HI for one altitude); default step 10 km (text) or 1 km (csv/json)"


@app.command("critical")
@_domain_errors
def critical(
    file: Optional[Path] = typer.Argument(None, help="satellite config or scenario (default: embedded SamSat-218D)"),
    alt: Optional[str] = typer.Option(None, "--alt", help=_ALT_HELP + "; default 200:400 or the file's requirements"),
    fmt: TableFormat = typer.Option(TableFormat.text, "--format", "-f", help="output format"),
    plot: Optional[Path] = typer.Option(None, "--plot", help="also draw the critical curves to this PNG"),
    spin: Optional[str] = typer.Option(None, "--spin", help="spin band LO:HI [°/s] shaded on the plot"),
    output: Optional[Path] = typer.Option(None, "--output", "-o", help="write the table to this file"),
) -> None:
    """Critical longitudinal spin rates against altitude for every resonant ratio (Barinova et al. 2021, eq. (29))."""
    _critical(file, alt, fmt.value, plot, spin, output)


@app.command("critical-speeds")
@_domain_errors
def critical_speeds(
    file: Optional[Path] = typer.Argument(None, help="satellite config or scenario (default: embedded SamSat-218D)"),
    alt: Optional[str] = typer.Option(None, "--alt", help=_ALT_HELP + "; default 200:400 or the file's requirements"),
    fmt: TableFormat = typer.Option(TableFormat.text, "--format", "-f", help="output format"),
    plot: Optional[Path] = typer.Option(None, "--plot", help="also draw the critical curves to this PNG"),
    spin: Optional[str] = typer.Option(None, "--spin", help="spin band LO:HI [°/s] shaded on the plot"),
    output: Optional[Path] = typer.Option(None, "--output", "-o", help="write the table to this file"),
) -> None:
    """Alias of `critical`."""
    _critical(file, alt, fmt.value, plot, spin, output)


# --------------------------------------------------------------------------------------------
# check
# --------------------------------------------------------------------------------------------
@app.command("check")
@_domain_errors
def check(
    design: Path = typer.Argument(..., help="design file: a satellite plus `requirements:`"),
    spin: Optional[str] = typer.Option(None, "--spin", help="override requirements.spin_deg_s, LO:HI [°/s]"),
    alt: Optional[str] = typer.Option(None, "--alt", help="override requirements.altitude_km, LO:HI [km]"),
    margin: Optional[float] = typer.Option(None, "--margin", help="override requirements.margin_pct [%]"),
    precession: Optional[PrecessionChoice] = typer.Option(None, "--precession", help="override requirements.precession"),
    fmt: ReportFormat = typer.Option(ReportFormat.text, "--format", "-f", help="output format"),
    plot: Optional[Path] = typer.Option(None, "--plot", help="also draw the curves and the spin band to this PNG"),
) -> None:
    """CI gate: exit 0 when no excitable critical curve comes within the margin of the spin band, 1 when one does."""
    import numpy as np

    from cubesat_res.analysis.check import check_margins
    from cubesat_res.analysis.critical import critical_curves
    from cubesat_res.config import parse_range
    from cubesat_res.constants import DEG
    from cubesat_res.errors import ScenarioError
    from cubesat_res.outputs import tables

    scenario = _load(design)
    req = scenario.requirements
    if req is None and (spin is None or alt is None):
        raise ScenarioError(f"{design}: requirements: section missing (or give --spin and --alt)")
    spin_band = _spin_band(spin) if spin is not None else tuple(req.spin_deg_s)
    alt_text = alt if alt is not None else f"{req.altitude_km[0]!r}:{req.altitude_km[1]!r}"
    lo, hi = parse_range(alt_text, "--alt")
    margin_pct = margin if margin is not None else (req.margin_pct if req is not None else 10.0)
    if not 0.0 <= margin_pct < 100.0:
        raise ScenarioError(f"--margin: must be in [0, 100) %, got {margin_pct:g}")
    prec = precession.value if precession is not None else (req.precession if req is not None else "both")
    precs = ("direct", "reverse") if prec == "both" else (prec,)
    step_km = min(0.1, (hi - lo) / 1000.0) if hi > lo else 1.0
    grid = _altitude_grid_m(scenario, f"{lo!r}:{hi!r}:{step_km!r}", "--alt", step_km)
    atm = scenario.environment.atmosphere
    curves = critical_curves(scenario.satellite.derived(), atm.density_function(), grid, atm.describe())
    result = check_margins(curves, (spin_band[0] * DEG, spin_band[1] * DEG), precs, margin_pct / 100.0)
    _emit(tables.check_json(result) if fmt.value == "json" else tables.check_text(result), None)
    if plot is not None:
        from cubesat_res.outputs.plots_critical import critical_figure, save_figure

        save_figure(critical_figure(curves, spin_band), plot)
    raise typer.Exit(0 if result.passed else 1)


# --------------------------------------------------------------------------------------------
# inspect, schema
# --------------------------------------------------------------------------------------------
@app.command("inspect")
@_domain_errors
def inspect(
    file: Optional[Path] = typer.Argument(None, help="satellite config or scenario (default: embedded SamSat-218D)"),
    fmt: ReportFormat = typer.Option(ReportFormat.text, "--format", "-f", help="output format"),
) -> None:
    """Derived properties: mass, centre of mass, principal moments, Īx, Δi, k_s, m_nk, ω_a(H), R, G, precession."""
    from cubesat_res.analysis.inspect import inspect_scenario
    from cubesat_res.outputs.inspect_report import inspection_json, inspection_text

    result = inspect_scenario(_load(file))
    _emit(inspection_json(result) if fmt.value == "json" else inspection_text(result), None)


@app.command("schema")
@_domain_errors
def schema(output: Optional[Path] = typer.Option(None, "--output", "-o", help="write the schema to this file")) -> None:
    """Print the JSON Schema of the scenario file (for editor completion with yaml-language-server)."""
    import json

    from cubesat_res.config import scenario_json_schema

    _emit(json.dumps(scenario_json_schema(), indent=1, ensure_ascii=False), output)


# === simulate command (helper) ===
# === end simulate command ===

# === planar command (helper) ===
# === end planar command ===

# === damp command (helper) ===
# === end damp command ===

# === reorient command (helper) ===
# === end reorient command ===


def main() -> None:  # pragma: no cover - console entry point is `app`
    app()


if __name__ == "__main__":  # pragma: no cover
    main()
