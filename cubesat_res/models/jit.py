"""numba's ``njit`` for this package's compiled code, with its on-disk cache kept per state of the sources.

numba checks a cached function against the time stamp of its own file only, not against the files of the
functions it calls or inlines: after an edit of a callee (or a ``git pull`` into an editable install) a caller's
cached machine code is stale, and it runs the old callee or fails. So, unless ``NUMBA_CACHE_DIR`` is set (then
numba's own rule applies), the cache lives in a folder named by a digest of the numba and Python versions and the
size and modification time of every source file of the package: ``$XDG_CACHE_HOME/cubesat-res/numba/<digest>/``
(``XDG_CACHE_HOME`` defaults to ``~/.cache``). Any change to a source file gives a new folder and one compile
(≈ 1 min); old folders can be deleted at any time. Where that folder cannot be written, numba falls back to the
``__pycache__`` folders beside the sources.

The digest costs one ``stat`` per source file (≈ 1 ms), once, when the first compiled module is imported.
"""

from __future__ import annotations

import hashlib
import os
import sys
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING, Any, TypeVar

_F = TypeVar("_F", bound=Callable[..., Any])

#: The package's folder (its source files are digested).
PACKAGE_DIR = Path(__file__).resolve().parents[1]


def sources_digest(package_dir: Path = PACKAGE_DIR, numba_version: str = "") -> str:
    """A 16-hex-digit digest of the Python and numba versions and every ``.py`` file's relative path, size and
    modification time under ``package_dir`` (an install or an upgrade writes new files: a new digest)."""
    h = hashlib.sha256(f"{sys.version}|{numba_version}".encode())
    for path in sorted(package_dir.rglob("*.py")):
        try:
            st = path.stat()
        except OSError:
            continue
        h.update(f"{path.relative_to(package_dir).as_posix()}|{st.st_size}|{st.st_mtime_ns}\n".encode())
    return h.hexdigest()[:16]


def cache_dir(numba_version: str = "") -> Path:
    """The folder of this state's compiled code (see the module's text)."""
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "cubesat-res" / "numba" / sources_digest(numba_version=numba_version)


if TYPE_CHECKING:  # numba ships no annotations: to mypy a compiled function keeps its Python signature

    def njit(*args: Any, **kwargs: Any) -> Callable[[_F], _F]: ...
else:
    try:  # numba is a hard dependency; the guard only keeps this module importable without it
        import numba
        from numba import njit

        if not os.environ.get("NUMBA_CACHE_DIR"):  # set before any function of the package is decorated
            numba.config.CACHE_DIR = str(cache_dir(numba.__version__))
    except ImportError:  # pragma: no cover

        def njit(*args, **kwargs):
            if args and callable(args[0]):
                return args[0]
            return lambda f: f
