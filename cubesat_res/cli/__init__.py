"""The ``cubesat-res`` command line. This package is the only place that imports typer.

Each command: parse flags -> load (config) -> one pipeline (pipelines) -> print -> exit code. Domain errors become
one-line messages and exit codes: 0 success, 1 analysis verdict/failure (a margin violated,
an infeasible design), 2 bad input, 130 interrupted. Heavy libraries are imported inside the
commands so that ``cubesat-res --help`` stays fast.

Modules: ``core`` (the Typer app, shared choices and helpers, :func:`main`; not named ``app``,
which would shadow the re-exported ``app`` object), ``parsing`` (``LO:HI[:STEP]`` flags), and the
commands by concern: ``design`` (critical, check, inspect, schema), ``simulate`` (simulate,
planar), ``control`` (damp, reorient), ``monitor``, ``ensemble`` (montecarlo, atlas). Importing
this package registers every command; the import order below is their order in
``cubesat-res --help``.
"""

from __future__ import annotations

from cubesat_res.cli import control, design, ensemble, monitor, simulate  # noqa: F401 - registers the commands
from cubesat_res.cli.core import app, main

__all__ = ["app", "main"]
