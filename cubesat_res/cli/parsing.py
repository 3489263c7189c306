"""Parsing of CLI flag values (``LO:HI[:STEP]``); imported by the cli package only."""

from __future__ import annotations

import math

from cubesat_res.errors import ScenarioError


def parse_range(text: str, flag: str, *, allow_step: bool = False) -> tuple[float, ...]:
    """Parse ``LO:HI[:STEP]`` (or a single value ``X`` = ``X:X``) from a CLI flag. Raises ScenarioError."""
    parts = text.split(":")
    try:
        vals = tuple(float(p) for p in parts)
    except ValueError:
        raise ScenarioError(f"{flag}: expected LO:HI{'[:STEP]' if allow_step else ''} numbers, got {text!r}") from None
    if len(vals) == 1:
        vals = (vals[0], vals[0])
    if len(vals) not in ((2, 3) if allow_step else (2,)) or not all(math.isfinite(v) for v in vals):
        raise ScenarioError(f"{flag}: expected LO:HI{'[:STEP]' if allow_step else ''}, got {text!r}")
    if vals[0] > vals[1]:
        raise ScenarioError(f"{flag}: LO ({vals[0]:g}) > HI ({vals[1]:g})")
    if len(vals) == 3 and vals[2] <= 0:
        raise ScenarioError(f"{flag}: STEP must be > 0, got {vals[2]:g}")
    return vals


def parse_pair(text: str, flag: str) -> tuple[float, float]:
    """Parse ``LO:HI`` (or ``X`` = ``X:X``) from a CLI flag as a pair (:func:`parse_range` without a step)."""
    lo, hi = parse_range(text, flag)
    return lo, hi


def output_file(path, flag: str, *, figure: bool = False):
    """Check an output file flag (``--plot``, ``--output``) before any work: not a directory, and for a figure
    a name ending in .png, .pdf or .svg. Returns ``path``. Raises ScenarioError."""
    if path is None:
        return None
    from pathlib import Path

    path = Path(path)
    kinds = ".png, .pdf or .svg"
    if path.is_dir():
        raise ScenarioError(f"{flag}: {path} is a directory; give a file name" + (f" ({kinds})" if figure else ""))
    if figure:
        from cubesat_res.outputs.charts.figures import FIGURE_FORMATS

        if path.suffix.lower() not in FIGURE_FORMATS:
            raise ScenarioError(
                f"{flag}: {path}: the figure format is taken from the name; allowed endings "
                f"{kinds}, got {path.suffix or 'none'!r}"
            )
    return path


def output_folder(path, flag: str = "--out"):
    """Check an output folder flag before any work: an existing file there is refused. Returns ``path``."""
    if path is not None and path.exists() and not path.is_dir():
        raise ScenarioError(
            f"{flag}: {path} is an existing file, not a directory (the run's files go into a "
            "folder: give a new or existing directory)"
        )
    return path
