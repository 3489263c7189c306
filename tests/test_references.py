"""Every dotted ``cubesat_res.…`` reference in the docs, docstrings and comments names code that exists, so a
module split or a rename cannot leave a stale pointer (the MCAP schema names ``cubesat_res.State`` etc. are
message types, not code, and are told apart by their capital)."""

from __future__ import annotations

import importlib
import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
REF = re.compile(r"cubesat_res(?:\.[A-Za-z_][A-Za-z0-9_]*)+")
SCHEMA_NAME = re.compile(r"cubesat_res\.[A-Z]\w*$")
#: references that are meant not to resolve (a test of the error for an unknown name)
ON_PURPOSE = {"cubesat_res.no_such_thing"}


def _resolves(ref: str) -> bool:
    parts = ref.split(".")
    for i in range(len(parts), 0, -1):
        try:
            obj = importlib.import_module(".".join(parts[:i]))
        except ImportError:
            continue
        for name in parts[i:]:
            if not hasattr(obj, name):
                return False
            obj = getattr(obj, name)
        return True
    return False


def _files():
    for pattern in ("cubesat_res/**/*.py", "tests/**/*.py", "benchmarks/*.py", "docs/**/*.md", "*.md"):
        yield from (p for p in ROOT.glob(pattern) if "site" not in p.relative_to(ROOT).parts[:1])


def test_every_dotted_reference_resolves():
    stale = sorted(
        {
            f"{ref} ({path.relative_to(ROOT)})"
            for path in _files()
            if path.name != "CHANGELOG.md"
            for ref in set(REF.findall(path.read_text(encoding="utf-8")))
            if ref not in ON_PURPOSE and not SCHEMA_NAME.match(ref) and not _resolves(ref)
        }
    )
    assert not stale, stale
