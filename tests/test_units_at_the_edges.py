"""Units at the edges (issue 24): degrees and radians change only through ``cubesat_res/units.py``.

An AST scan of the package: no module but ``units.py`` writes 180/π or π/180 or calls ``math.radians``,
``math.degrees``, ``np.radians``, ``np.degrees``, ``np.deg2rad``, ``np.rad2deg``; and the conversions of
``units.py`` are used only at the edges — ``config/`` (file units in), ``cli/`` (flags in), ``outputs/`` and
``pipelines/`` (reports out) — or in a module listed in :data:`ALLOWED` with the reason it converts.
"""

from __future__ import annotations

import ast
from pathlib import Path

PKG = Path(__file__).resolve().parents[1] / "cubesat_res"
EDGES = ("config", "cli", "outputs", "pipelines")
CONVERSIONS = {"deg_to_rad", "rad_to_deg", "DEG_PER_RAD"}
FORBIDDEN_CALLS = {
    ("math", "radians"),
    ("math", "degrees"),
    ("np", "radians"),
    ("np", "degrees"),
    ("np", "deg2rad"),
    ("np", "rad2deg"),
    ("numpy", "radians"),
    ("numpy", "degrees"),
}

#: Modules below the edges that convert, and why (each a user-facing text or a value given in degrees by its source).
ALLOWED = {
    "analysis/check/verdict.py": "the verdict's messages (°/s, degrees: what every renderer prints)",
    "analysis/monitor/verdict.py": "the verdict's messages",
    "analysis/check/advice.py": "the advice is rounded to the 0.001 °/s it is printed with",
    "analysis/labelled.py": "xarray coordinates in file units beside the SI ones, for labelling",
    "detection/flagging.py": "the 3° growth threshold of the detector's rule, stated in degrees",
    "detection/stream.py": "the same threshold",
    "detection/batch.py": "the same threshold",
    "models/igrf.py": "GMST: the published formula (IAU 1982) is in degrees",
    "models/atmosphere/nrlmsis.py": "NRLMSIS takes latitude and longitude in degrees (pymsis's interface)",
    "telemetry.py": "telemetry files are in file units (km, °/s)",
    "atlas_file.py": "atlas.json is in file units (km, °/s): it is read back into SI once",
    "models/atmosphere/orbit_density.py": "pymsis takes latitude and longitude in degrees",
    "analysis/atlas/cells.py": "the grid is given in file units (the atlas section, the flags); a cell overrides them",
    "analysis/check/gate.py": "the requirements and their flags are in file units: the check converts them once",
    "analysis/timeline.py": "the timeline's spin band as given in °/s (its options and the design's requirements)",
    "analysis/check/study.py": "the same: the α limit and the spin band as given",
    "analysis/damping/bdot.py": "the textbook's example (10 °/s to 0.005 °/s) and the verdict's message",
    "analysis/damping/bdot_runs.py": "the milestone rates of the report (1, 0.5, 0.1 °/s)",
    "analysis/damping/passive.py": "the verdict's message",
    "analysis/reorient/flight.py": "the target box (1°, 0.01 °/s) and the MISSED lines",
    "analysis/reorient/plan.py": "the plan's verdict message",
    "analysis/simulate/reduction.py": "the charts' series are binned in the units they are drawn in",
    "analysis/simulate/avoidance.py": "the loop's report for summary.json, in the units of the other summary fields (°/s)",
    "analysis/simulate/types.py": "simulate's α gate: the limit as given, and its message",
}


def _is_pi(node: ast.AST) -> bool:
    return isinstance(node, ast.Attribute) and node.attr == "pi" and isinstance(node.value, ast.Name)


def _is_180(node: ast.AST) -> bool:
    return isinstance(node, ast.Constant) and node.value in (180, 180.0)


def _violations(path: Path) -> list[str]:
    tree = ast.parse(path.read_text(encoding="utf-8"))
    out = []
    for node in ast.walk(tree):
        if isinstance(node, ast.BinOp) and isinstance(node.op, ast.Div):
            if (_is_180(node.left) and _is_pi(node.right)) or (_is_pi(node.left) and _is_180(node.right)):
                out.append(f"line {node.lineno}: 180/π written out")
        if (
            isinstance(node, ast.Call)
            and isinstance(node.func, ast.Attribute)
            and isinstance(node.func.value, ast.Name)
        ):
            if (node.func.value.id, node.func.attr) in FORBIDDEN_CALLS:
                out.append(f"line {node.lineno}: {node.func.value.id}.{node.func.attr}()")
    return out


def _uses_conversions(path: Path) -> bool:
    tree = ast.parse(path.read_text(encoding="utf-8"))
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom) and node.module == "cubesat_res.units":
            if {a.name for a in node.names} & CONVERSIONS:
                return True
    return False


def test_no_module_but_units_converts_by_hand():
    bad = {}
    for path in sorted(PKG.rglob("*.py")):
        rel = path.relative_to(PKG).as_posix()
        if rel == "units.py":
            continue
        found = _violations(path)
        if found:
            bad[rel] = found
    assert not bad, bad


def test_conversions_are_used_at_the_edges_or_for_a_stated_reason():
    inner = []
    for path in sorted(PKG.rglob("*.py")):
        rel = path.relative_to(PKG).as_posix()
        if rel == "units.py" or rel.split("/")[0] in EDGES or rel in ALLOWED:
            continue
        if _uses_conversions(path):
            inner.append(rel)
    assert not inner, inner
    stale = [rel for rel in ALLOWED if not (PKG / rel).is_file() or not _uses_conversions(PKG / rel)]
    assert not stale, f"allowed but not converting (remove from ALLOWED): {stale}"


def test_the_scan_finds_what_it_forbids(tmp_path):
    p = tmp_path / "m.py"
    p.write_text("import math\nimport numpy as np\nx = 180.0 / math.pi\ny = np.degrees(1.0)\nz = math.radians(2)\n")
    assert len(_violations(p)) == 3
