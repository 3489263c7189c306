"""Atomic file writing: write to a temporary name in the target folder, then rename.

A reader never sees a half-written file, and an interrupted run leaves no partial output.
"""

from __future__ import annotations

import errno
import json
import math
import os
import tempfile
from pathlib import Path
from typing import Any


def _default_mode() -> int:
    """The mode a plain ``open(..., "w")`` would give (0o666 less the umask); mkstemp's 0o600 is too private."""
    mask = os.umask(0)
    os.umask(mask)
    return 0o666 & ~mask


def write_bytes_atomic(path: str | Path, data: bytes) -> Path:
    """Write ``data`` to ``path`` atomically (temporary file in the same folder + os.replace)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        os.fchmod(fd, _default_mode())
        with os.fdopen(fd, "wb") as fh:
            fh.write(data)
        replace_into(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise
    return path


def replace_into(tmp: str | Path, path: str | Path) -> None:
    """``os.replace(tmp, path)``; a ``path`` that is a directory is reported by its own name, not the temporary's."""
    if Path(path).is_dir():
        raise IsADirectoryError(errno.EISDIR, "is a directory, expected a file name", str(path))
    os.replace(tmp, path)


def write_text_atomic(path: str | Path, text: str) -> Path:
    """Write UTF-8 ``text`` to ``path`` atomically."""
    return write_bytes_atomic(path, text.encode("utf-8"))


def nan_to_none(x: Any) -> float | None:
    """A float, or None where it is NaN or infinite (JSON has no NaN); the one place this rule lives."""
    x = float(x)
    return x if math.isfinite(x) else None


def clean_float(x: float) -> float:
    """``x`` without the binary noise of decimal arithmetic: its 12-significant-digit value when that lies
    within 1e-13 relative of ``x`` (``100 * 0.07`` = 7.000000000000001 is written 7.0, ``0.22 - 0.2`` =
    0.02000000000000005 is written 0.02), else ``x`` itself (1/3 keeps all its digits, reads back bit for bit)."""
    c = float(f"{x:.12g}")
    return c if abs(c - x) <= 1e-13 * abs(x) else x


def json_safe(obj: Any) -> Any:
    """JSON-safe copy: NaN/inf -> None, floats without binary noise (:func:`clean_float`), numpy scalars and
    arrays -> Python, tuples -> lists, paths -> str."""
    if isinstance(obj, dict):
        return {str(k): json_safe(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [json_safe(v) for v in obj]
    if hasattr(obj, "tolist") and not isinstance(obj, (str, bytes)):  # numpy arrays and scalars
        return json_safe(obj.tolist())
    if isinstance(obj, float):
        x = nan_to_none(obj)
        return None if x is None else clean_float(x)
    if isinstance(obj, Path):
        return str(obj)
    return obj


def dumps_json(obj: Any, *, indent: int = 1) -> str:
    """``obj`` as JSON text for the console or a file: :func:`json_safe` first, so every JSON output shares its
    rules (null for NaN, no float noise)."""
    return json.dumps(json_safe(obj), indent=indent, ensure_ascii=False, allow_nan=False)


def write_json_atomic(path: str | Path, obj: Any, *, indent: int = 2) -> Path:
    """Write ``obj`` as UTF-8 JSON to ``path`` atomically; NaN and infinities become null, numpy values Python."""
    text = json.dumps(json_safe(obj), indent=indent, ensure_ascii=False, allow_nan=False)
    return write_text_atomic(path, text + "\n")


def temporary_sibling(path: str | Path) -> Path:
    """A unique temporary name next to ``path`` (for writers that stream, e.g. MCAP); rename when done."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    os.fchmod(fd, _default_mode())
    os.close(fd)
    return Path(tmp)


def trim_torn_line(path: str | Path) -> None:
    """Cut a torn last line off an append-only text file (a write cut short by a kill), so that rows
    appended next start on a line of their own. A file that ends with a newline is left as it is."""
    with open(path, "rb+") as fh:
        data = fh.read()
        if data and not data.endswith(b"\n"):
            fh.truncate(data.rfind(b"\n") + 1)
