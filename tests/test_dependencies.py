"""Every third-party import of the package is a declared dependency (a fresh install must run every command).

The package is walked with :mod:`ast` (imports inside functions included); each top-level import name is
mapped to the distribution that provides it (``importlib.metadata.packages_distributions``). A name from the
core dependencies may be imported anywhere. A name that only an optional extra provides must be imported
inside ``try: ... except ImportError`` (or ``ModuleNotFoundError``) whose handler names the extra to install
(``cubesat-res[<extra>]``), so that a missing optional package gives one line, not a traceback.
"""

from __future__ import annotations

import ast
import re
import sys
import tomllib
from importlib import metadata
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = ROOT / "cubesat_res"


def _norm(name: str) -> str:
    return re.sub(r"[-_.]+", "-", name).lower()


def _requirement_name(req: str) -> str:
    return _norm(re.split(r"[<>=!~;\[ ]", req.strip(), maxsplit=1)[0])


def _declared() -> tuple[set[str], dict[str, set[str]]]:
    project = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))["project"]
    core = {_requirement_name(r) for r in project["dependencies"]}
    extras: dict[str, set[str]] = {}
    for extra, reqs in project.get("optional-dependencies", {}).items():
        for r in reqs:
            extras.setdefault(_requirement_name(r), set()).add(extra)
    return core, extras


def _imports(tree: ast.AST):
    """(top-level name, node, enclosing Try nodes) of every absolute import."""

    def walk(node, tries):
        for child in ast.iter_child_nodes(node):
            inner = tries + [child] if isinstance(child, ast.Try) else tries
            if isinstance(child, ast.Import):
                for alias in child.names:
                    yield alias.name.split(".")[0], child, tries
            elif isinstance(child, ast.ImportFrom) and child.level == 0 and child.module:
                yield child.module.split(".")[0], child, tries
            yield from walk(child, inner)

    yield from walk(tree, [])


def _guarded(node: ast.AST, tries: list[ast.Try], extras: set[str], source: str) -> bool:
    for t in tries:
        if not any(node is n for stmt in t.body for n in ast.walk(stmt)):
            continue
        for handler in t.handlers:
            names = {getattr(n, "id", None) for n in ast.walk(handler.type)} if handler.type else set()
            if names & {"ImportError", "ModuleNotFoundError"}:
                text = ast.get_source_segment(source, handler) or ""
                if any(f"cubesat-res[{e}]" in text for e in extras):
                    return True
    return False


def _third_party_imports(package: Path = PACKAGE):
    mapping = metadata.packages_distributions()
    for path in sorted(package.rglob("*.py")):
        source = path.read_text(encoding="utf-8")
        for top, node, tries in _imports(ast.parse(source)):
            if top in sys.stdlib_module_names or top in ("cubesat_res", "__future__"):
                continue
            dists = {_norm(d) for d in mapping.get(top, [])} or {_norm(top)}
            yield path.relative_to(package.parent), node.lineno, top, dists, tries, source, node


def test_the_walk_sees_the_known_imports():
    """Guard against a walk that finds nothing (and so passes vacuously)."""
    found = {top for _, _, top, *_ in _third_party_imports()}
    assert {"numpy", "scipy", "typer", "pydantic", "yaml", "matplotlib", "mcap", "numba", "orjson"} <= found


def _problems(package: Path = PACKAGE) -> list[str]:
    core, extras = _declared()
    problems = []
    for where, line, top, dists, tries, source, node in _third_party_imports(package):
        if dists & core:
            continue
        optional = set().union(*(extras.get(d, set()) for d in dists))
        optional.discard("dev")  # the test tools are not an extra a user installs to run a command
        if not optional:
            problems.append(f"{where}:{line}: imports {top!r} ({', '.join(sorted(dists))}), not a declared dependency")
        elif not _guarded(node, tries, optional, source):
            problems.append(
                f"{where}:{line}: imports {top!r} from the optional extra(s) {sorted(optional)} "
                "outside a try/except ImportError that names the extra"
            )
    return problems


def test_every_third_party_import_is_declared():
    problems = _problems()
    assert not problems, "\n".join(problems)


def test_the_check_catches_undeclared_and_unguarded_imports(tmp_path):
    """Self-test: the walk flags an undeclared import inside a function and an optional one without a guard."""
    fake = tmp_path / "cubesat_res"
    fake.mkdir()
    (fake / "m.py").write_text(
        "import numpy\n"
        "def f():\n    import some_package_nobody_declared\n"
        "def g():\n    import dask\n"
        "def h():\n    try:\n        import dask\n    except ImportError:\n"
        "        raise SystemExit('pip install cubesat-res[distributed]')\n",
        encoding="utf-8",
    )
    problems = _problems(fake)
    assert len(problems) == 2, problems
    assert "some_package_nobody_declared" in problems[0] and "m.py:3" in problems[0]
    assert "optional extra" in problems[1] and "m.py:5" in problems[1]


def test_missing_optional_extra_names_the_extra(monkeypatch):
    """Without dask.distributed, a --scheduler run says which extra to install (one line, exit 2)."""
    import builtins

    from typer.testing import CliRunner

    from cubesat_res.cli import app

    real_import = builtins.__import__

    def no_dask(name, *args, **kwargs):
        if name == "dask" or name.startswith("dask.") or name == "distributed":
            raise ModuleNotFoundError(f"No module named {name!r}")
        return real_import(name, *args, **kwargs)

    monkeypatch.setattr(builtins, "__import__", no_dask)
    for mod in [m for m in sys.modules if m == "dask" or m.startswith(("dask.", "distributed"))]:
        monkeypatch.delitem(sys.modules, mod)
    res = CliRunner().invoke(
        app,
        [
            "montecarlo",
            str(ROOT / "scenarios" / "montecarlo-fig07-omega-x.yaml"),
            "--scheduler",
            "local",
            "-n",
            "2",
            "--out",
            "/nonexistent-dir-never-made/x",
            "-q",
        ],
    )
    assert res.exit_code == 2, res.output
    assert "cubesat-res[distributed]" in res.stderr and res.stderr.count("\n") == 1
