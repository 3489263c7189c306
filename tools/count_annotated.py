"""Count the fully annotated public functions of the package, per subpackage.

Public: the name (and that of every enclosing class) does not start with ``_``; module-level functions and
methods, not nested functions. Fully annotated: the return and every parameter except ``self``/``cls``.
``@overload`` stubs and the ``if TYPE_CHECKING:`` branch (signatures for mypy only) are not counted.

Usage: python tools/count_annotated.py [PACKAGE_DIR] [--missing]
"""

from __future__ import annotations

import ast
import collections
import sys
from pathlib import Path


def _is_overload(fn: ast.FunctionDef | ast.AsyncFunctionDef) -> bool:
    return any(
        (isinstance(d, ast.Name) and d.id == "overload") or (isinstance(d, ast.Attribute) and d.attr == "overload")
        for d in fn.decorator_list
    )


def _fully_annotated(fn: ast.FunctionDef | ast.AsyncFunctionDef, method: bool) -> bool:
    a = fn.args
    params = a.posonlyargs + a.args + a.kwonlyargs
    if method and params and params[0].arg in ("self", "cls"):
        params = params[1:]
    params += [x for x in (a.vararg, a.kwarg) if x is not None]
    return fn.returns is not None and all(p.annotation is not None for p in params)


def _functions(body: list[ast.stmt], method: bool = False):
    """(name, fully annotated) of the public functions in ``body`` (through classes, if and try blocks)."""
    for node in body:
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
            if not node.name.startswith("_") and not _is_overload(node):
                yield node.name, _fully_annotated(node, method)
        elif isinstance(node, ast.ClassDef):
            if not node.name.startswith("_"):
                yield from ((f"{node.name}.{n}", ok) for n, ok in _functions(node.body, method=True))
        elif isinstance(node, ast.If):
            if isinstance(node.test, ast.Name) and node.test.id == "TYPE_CHECKING":
                yield from _functions(node.orelse, method)
            else:
                yield from _functions(node.body + node.orelse, method)
        elif isinstance(node, ast.Try):
            yield from _functions(node.body + [h for x in node.handlers for h in x.body] + node.orelse, method)


def main(argv: list[str]) -> None:
    missing = "--missing" in argv
    args = [a for a in argv if a != "--missing"]
    root = Path(args[0] if args else "cubesat_res")
    total: collections.Counter[str] = collections.Counter()
    done: collections.Counter[str] = collections.Counter()
    for path in sorted(root.rglob("*.py")):
        parts = path.relative_to(root).parts
        package = f"{root.name}/{parts[0]}" if len(parts) > 1 else f"{root.name} (top level)"
        for name, ok in _functions(ast.parse(path.read_text(encoding="utf-8")).body):
            total[package] += 1
            done[package] += ok
            if missing and not ok:
                print(f"  not fully annotated: {path}: {name}")
    for package in sorted(total):
        print(f"{package:32s} {done[package]:4d} / {total[package]:4d}")
    print(f"{'total':32s} {sum(done.values()):4d} / {sum(total.values()):4d}")


if __name__ == "__main__":
    main(sys.argv[1:])
