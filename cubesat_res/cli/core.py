"""The Typer app and what every command shares: choice enums, error mapping, loading, output, the
pipelines' console and exit, the SIGTERM handler and the console entry point :func:`main`.

The commands live in the sibling modules and register themselves on :data:`app` when imported
(``cubesat_res.cli`` imports them all).
"""

from __future__ import annotations

import functools
import sys
from enum import Enum
from pathlib import Path
from typing import Optional

import typer

app = typer.Typer(
    name="cubesat-res",
    help="Resonance analysis, simulation, damping and reorientation of aerodynamically stabilised CubeSats "
    "in low orbit (200–500 km). Units at the edges: km, degrees, °/s; SI inside.",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
    rich_markup_mode=None,  # plain help: units in brackets ("[s]") stay text, flags show no "<bool>"
    context_settings={"help_option_names": ["-h", "--help"]},
)


def _print_version(value: bool) -> None:
    if value:
        from cubesat_res import __version__

        typer.echo(f"cubesat-res {__version__}")
        raise typer.Exit(0)


@app.callback()
def _root(
    version: bool = typer.Option(
        False, "--version", callback=_print_version, is_eager=True, help="print the version and exit"
    ),
) -> None:
    """Resonance analysis, simulation, damping and reorientation of aerodynamically stabilised CubeSats in low
    orbit (200–500 km). Units at the edges: km, degrees, °/s; SI inside."""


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


def _fail(message: str, code: int, label: str = "error") -> None:
    """One line on stderr (``cubesat-res: <label>: <message>``), then exit with ``code``."""
    typer.echo(f"cubesat-res: {label}: {message}", err=True)
    raise typer.Exit(code)


def _internal_error(exc: BaseException) -> None:
    """A bug: one line that says so and how to see the traceback, exit code 70 (EX_SOFTWARE)."""
    import os

    from cubesat_res.errors import EXIT_INTERNAL

    if os.environ.get("CUBESAT_RES_DEBUG"):
        raise exc
    message = " ".join(str(exc).split())
    typer.echo(
        f"cubesat-res: internal error (a bug in cubesat-res, not in your input): {type(exc).__name__}: "
        f"{message} (set CUBESAT_RES_DEBUG=1 for the traceback, and please report it)",
        err=True,
    )
    raise typer.Exit(EXIT_INTERNAL)


#: The flag that sets each analysis parameter (:class:`~cubesat_res.errors.ParameterError` names parameters).
PARAMETER_FLAGS = {
    "samples": "--samples",
    "seed": "--seed",
    "duration_s": "--duration",
    "altitude_km": "--alt",
    "spin_deg_s": "--spin",
    "method": "--method",
    "design": "--design",
    "margin_pct": "--margin",
    "growth_deg": "--growth-deg",
    "scheduler": "--scheduler",
    "activity": "--activity",
    "window_days": "--window",
    "horizon_days": "--horizon-days",
    "tle_history": "--tle-history",
    "plot": "--plot",
    "reflectivity": "--cr",
    "budget": "--budget",
    "resolution": "--resolution",
    "p_allowed": "--p-allowed",
    "alpha_limit_deg": "--alpha-limit",
    "floor_km": "--floor",
    "max_years": "--max-years",
    "attitude": "--attitude",
    "until": "--until",
    "atlas": "--atlas",
}

#: ``--tle FILE``, shared by the commands that start from an orbit.
TLE_HELP = (
    "a TLE file (two lines, or three with the name first) replacing the scenario's orbit start: SGP4 at the "
    "element set's epoch, as orbit: {tle: [...]} in the file"
)


def _message(exc) -> str:
    """A domain error as the CLI shows it: ``<file>: <field>: <message>``, parameters named by their flags."""
    return exc.render(PARAMETER_FLAGS)


def _domain_errors(fn):
    """Turn domain errors into one-line messages and exit codes (no traceback)."""

    @functools.wraps(fn)
    def wrapper(*args, **kwargs):
        from cubesat_res.errors import CubesatResError

        try:
            return fn(*args, **kwargs)
        except (typer.Exit, typer.Abort, typer.TyperException):  # exits and usage errors: main() handles them
            raise
        except CubesatResError as exc:
            _fail(_message(exc), exc.exit_code, exc.label)
        except OSError as exc:  # e.g. an output path that cannot be written
            where = f"{exc.filename}: " if exc.filename else ""
            _fail(f"{where}{exc.strerror or exc}", 2)
        except KeyboardInterrupt as exc:
            from cubesat_res.errors import Interrupted, interrupt_exit_code

            during = exc.stopped_during if isinstance(exc, Interrupted) else None  # where a pipeline stopped
            typer.echo("cubesat-res: interrupted" + (f" during {during}" if during else ""), err=True)
            raise typer.Exit(interrupt_exit_code(exc)) from None
        except Exception as exc:  # noqa: BLE001 - a bug, not bad input: exit 70
            _internal_error(exc)

    return wrapper


def _emit(text: str, output: Optional[Path]) -> None:
    """Print ``text`` or write it atomically to ``output``."""
    if output is None:
        sys.stdout.write(text if text.endswith("\n") else text + "\n")
        return
    from cubesat_res.outputs.files import write_text_atomic

    write_text_atomic(output, text if text.endswith("\n") else text + "\n")


def _source(file: Optional[Path]) -> Path:
    """The file a command loads: ``file``, else the embedded default satellite."""
    from cubesat_res.config import default_satellite_path

    return file if file is not None else default_satellite_path()


def _load(file: Optional[Path], *, allow_satellite: bool = True, tle: Optional[Path] = None):
    """The scenario of ``file`` (the default satellite when None); ``tle``: a TLE file replacing its orbit start
    (``--tle FILE``)."""
    from cubesat_res.config import load_scenario

    path = _source(file)
    scenario = load_scenario(path, allow_satellite=allow_satellite)  # it records the files it reads
    if tle is not None:
        from cubesat_res.config.overrides import with_tle_file

        scenario = with_tle_file(scenario, tle)
    if scenario.satellite.allow_nonphysical:
        from cubesat_res.provenance import NONPHYSICAL_NOTE

        typer.echo(f"cubesat-res: note: {path}: {NONPHYSICAL_NOTE}", err=True)
    return scenario


def _spin_band(text: Optional[str], flag: str = "--spin"):
    if text is None:
        return None
    from cubesat_res.cli.parsing import parse_range

    lo, hi = parse_range(text, flag)
    if lo < 0:
        from cubesat_res.errors import ScenarioError

        raise ScenarioError(f"{flag}: spin rates must be >= 0 °/s, got {lo:g}")
    return (lo, hi)


def _console():
    """A pipeline's console that prints as the pipeline goes: reports on stdout, lines on stderr."""
    from cubesat_res.pipelines.console import Console

    return Console(stdout=sys.stdout.write, stderr=lambda line: typer.echo(line, err=True))


def _exit(report) -> None:
    """A pipeline's verdict as the exit: its ``failure`` as one line (exit 1), else its exit code."""
    if report.failure is not None:
        raise report.failure
    raise typer.Exit(report.exit_code)


def _install_sigterm_handler() -> None:
    import signal

    from cubesat_res.errors import Terminated

    def _on_sigterm(signum, frame):  # noqa: ARG001 - signal handler signature
        raise Terminated()

    signal.signal(signal.SIGTERM, _on_sigterm)


def main() -> None:
    """Console entry point: typer's usage errors become one line and exit code 2.

    SIGTERM is turned into :class:`~cubesat_res.errors.Terminated` (a ``KeyboardInterrupt``), so every
    command stops on it as cleanly as on Ctrl-C and exits 143.
    """
    _install_sigterm_handler()
    try:
        code = app(standalone_mode=False)
    except typer.Exit as exc:
        sys.exit(exc.exit_code)
    except typer.Abort:
        typer.echo("cubesat-res: interrupted", err=True)
        sys.exit(130)
    except typer.TyperException as exc:  # usage errors: bad option, bad choice, missing argument
        ctx = getattr(exc, "ctx", None)
        hint = f" (see `{ctx.command_path} --help`)" if ctx is not None else ""
        fmt = getattr(exc, "format_message", None)
        message = " ".join((fmt() if fmt else str(exc)).split())
        message = message.replace("Value error, ", "")
        if message:  # an empty message follows the help printed for a bare `cubesat-res`
            typer.echo(f"cubesat-res: error: {message}{hint}", err=True)
        sys.exit(getattr(exc, "exit_code", 2) or 2)
    except KeyboardInterrupt as exc:
        from cubesat_res.errors import interrupt_exit_code

        typer.echo("cubesat-res: interrupted", err=True)
        sys.exit(interrupt_exit_code(exc))
    except Exception as exc:  # noqa: BLE001 - a bug outside a command (option parsing, start-up): exit 70
        try:
            _internal_error(exc)
        except typer.Exit as done:
            sys.exit(done.exit_code)
    sys.exit(code if isinstance(code, int) else 0)
