"""A finished ``atlas`` run read back: its altitude grid, spin spacing, resonant bands and the scenario it ran
(``lifetime --atlas`` and ``check --until/--lifetime --atlas``).

The input is the ``atlas.json`` an ``atlas`` run writes (or the folder holding it). The file must be a complete
atlas (not ``partial``), have at least two altitudes, and carry its provenance's ``effective_scenario`` (every atlas
this tool writes does): the bands are mapped onto a decay through that scenario's atmosphere. Every error is a
one-line :class:`~cubesat_res.errors.ScenarioError` naming the file (exit 2).
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from cubesat_res.errors import ScenarioError
from cubesat_res.units import deg_to_rad

ATLAS_JSON = "atlas.json"


@dataclass(frozen=True)
class AtlasFileBand:
    """One resonant band of the file: its altitude [m], spin interval [rad/s] and the ratio it locks to ("" =
    unlocked) with its precession type ("" without a ratio)."""

    altitude_m: float
    spin_lo_rad_s: float
    spin_hi_rad_s: float
    ratio: str
    precession: str


@dataclass(frozen=True)
class AtlasFile:
    """``path``: the file read; ``altitudes_m``: the grid's altitudes [m], increasing; ``spin_step_rad_s``: the
    spin grid's spacing [rad/s] (0 for one spin); ``bands``; ``scenario``: the scenario the atlas ran
    (:class:`cubesat_res.config.Scenario`)."""

    path: Path
    altitudes_m: tuple[float, ...]
    spin_step_rad_s: float
    bands: tuple[AtlasFileBand, ...]
    scenario: Any


def _fail(path: Path, message: str) -> ScenarioError:
    return ScenarioError(f"{path}: {message}", source=str(path))


def _number(path: Path, row: dict, key: str, index: int) -> float:
    value = row.get(key)
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise _fail(path, f"bands[{index}].{key}: a finite number expected, got {value!r}")
    return float(value)


def read_atlas_file(path: str | Path) -> AtlasFile:
    """Read ``atlas.json`` (or the ``atlas`` output folder holding it).

    Raises
    ------
    ScenarioError
        Missing or unreadable file, not an atlas, a partial atlas, fewer than two altitudes, no effective
        scenario, or a band outside the grid.
    """
    from cubesat_res.config.loader import validate_scenario

    p = Path(path)
    if p.is_dir():
        p = p / ATLAS_JSON
    if not p.is_file():
        raise _fail(p, "no such file (give an atlas run's folder or its atlas.json)")
    try:
        doc = json.loads(p.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise _fail(p, f"not readable as JSON ({exc})") from None
    if not isinstance(doc, dict) or not isinstance(doc.get("grid"), dict) or not isinstance(doc.get("bands"), list):
        raise _fail(p, "not an atlas.json (no grid and bands): make one with `cubesat-res atlas`")
    if doc.get("partial"):
        raise _fail(p, "a partial atlas (interrupted): finish it with `cubesat-res atlas --resume` first")
    alts = doc["grid"].get("altitude_km")
    if not isinstance(alts, list) or len(alts) < 2 or not all(isinstance(a, (int, float)) for a in alts):
        raise _fail(p, "grid.altitude_km: at least two altitudes needed to map bands onto a decay")
    alts_m = tuple(sorted(float(a) * 1e3 for a in alts))
    step = doc.get("spin_step_deg_s")
    step_rad = deg_to_rad(float(step)) if isinstance(step, (int, float)) else 0.0
    effective = (doc.get("provenance") or {}).get("effective_scenario")
    if not isinstance(effective, dict):
        raise _fail(p, "provenance.effective_scenario: missing (the atlas must come from cubesat-res atlas)")
    scenario = validate_scenario(effective, f"{p} (provenance.effective_scenario)")
    bands = []
    for i, row in enumerate(doc["bands"]):
        if not isinstance(row, dict):
            raise _fail(p, f"bands[{i}]: a mapping expected")
        h = _number(p, row, "altitude_km", i) * 1e3
        if not any(abs(h - a) <= 1e-3 for a in alts_m):
            raise _fail(p, f"bands[{i}].altitude_km: {h / 1e3:g} is not an altitude of the grid")
        lo, hi = _number(p, row, "spin_lo_deg_s", i), _number(p, row, "spin_hi_deg_s", i)
        if hi < lo:
            raise _fail(p, f"bands[{i}]: spin_hi_deg_s {hi:g} below spin_lo_deg_s {lo:g}")
        ratio = row.get("locked_ratio") or ""
        prec = row.get("precession") or ""
        bands.append(AtlasFileBand(h, deg_to_rad(lo), deg_to_rad(hi), str(ratio), str(prec) if ratio else ""))
    return AtlasFile(p, alts_m, step_rad, tuple(bands), scenario)
