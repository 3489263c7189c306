"""The command modules only parse flags, load, call one pipeline and map the result to an exit code: they
import neither analyses nor models nor writers."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

CLI = Path(__file__).resolve().parents[2] / "cubesat_res" / "cli"


def _imports(path: Path) -> set[str]:
    out: set[str] = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.ImportFrom) and node.module:
            out.add(node.module)
        elif isinstance(node, ast.Import):
            out.update(a.name for a in node.names)
    return out


@pytest.mark.parametrize("module", ["design.py", "simulate.py", "control.py", "monitor.py", "ensemble.py"])
def test_command_modules_reach_analyses_and_outputs_only_through_pipelines(module):
    bad = sorted(
        m
        for m in _imports(CLI / module)
        if m.startswith(("cubesat_res.analysis", "cubesat_res.outputs", "cubesat_res.models"))
    )
    assert not bad, f"cli/{module} orchestrates: imports {bad}"
