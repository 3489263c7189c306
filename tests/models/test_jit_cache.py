"""The compiled code's cache folder (cubesat_res/models/jit.py): one per state of the sources."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

from cubesat_res.models.jit import sources_digest


def test_the_digest_changes_with_any_source_file(tmp_path):
    pkg = tmp_path / "pkg"
    (pkg / "sub").mkdir(parents=True)
    (pkg / "a.py").write_text("x = 1\n")
    (pkg / "sub" / "b.py").write_text("y = 2\n")
    first = sources_digest(pkg, "0.60")
    assert sources_digest(pkg, "0.60") == first  # stable
    assert sources_digest(pkg, "0.61") != first  # another numba
    st = (pkg / "sub" / "b.py").stat()
    os.utime(pkg / "sub" / "b.py", ns=(st.st_atime_ns, st.st_mtime_ns + 1_000_000))  # a callee's file edited
    assert sources_digest(pkg, "0.60") != first
    (pkg / "sub" / "b.py").write_text("y = 2\n")
    (pkg / "c.txt").write_text("not a source\n")
    second = sources_digest(pkg, "0.60")
    (pkg / "c.txt").write_text("changed, not a source\n")
    assert sources_digest(pkg, "0.60") == second


def _cache_dir_in_child(env: dict) -> str:
    code = "import cubesat_res.models.frames, numba; print(numba.config.CACHE_DIR)"
    root = Path(__file__).resolve().parents[2]
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True, env=env, cwd=root
    ).stdout
    return out.strip()


def test_numba_caches_in_the_digest_folder_unless_told_otherwise(tmp_path):
    env = {k: v for k, v in os.environ.items() if k != "NUMBA_CACHE_DIR"}
    env["XDG_CACHE_HOME"] = str(tmp_path / "cache")
    got = Path(_cache_dir_in_child(env))
    assert got.parent == tmp_path / "cache" / "cubesat-res" / "numba" and len(got.name) == 16
    env["NUMBA_CACHE_DIR"] = str(tmp_path / "mine")
    assert _cache_dir_in_child(env) == str(tmp_path / "mine")  # the user's setting wins
