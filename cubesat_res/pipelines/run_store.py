"""The resumable part of an ensemble run (``montecarlo``, ``atlas``): set up or reopen the outcome table,
run the missing tasks appending each finished batch, keep everything finished on an interrupt.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any, Callable, Optional, Sequence


def open_table(
    folder: Path, csv_file, *, resume: bool, previous: Callable[[], Sequence], write_manifest: Callable[[], object]
) -> Sequence:
    """The outcomes already in ``folder`` (``resume``: checked by ``previous``, a row torn by a kill cut
    off) or a fresh folder with its manifest and an empty table (``[]``)."""
    if resume:
        old = previous()
        csv_file.trim()  # a row torn by a kill would swallow the first appended one
        return old
    Path(folder).mkdir(parents=True, exist_ok=True)
    write_manifest()
    csv_file.start()
    return []


def run_appending(
    run: Callable[[set, Callable[[Sequence[Any]], None]], object],
    csv_file,
    old: Sequence,
    *,
    fresh_files=(),
    progress: Optional[Callable[[list], None]] = None,
    fresh_folder: Optional[Path] = None,
) -> Optional[BaseException]:
    """``run(done, on_batch)`` with every finished batch appended to ``csv_file`` (then ``progress``).

    Returns the interrupt (Ctrl-C, SIGTERM) that stopped the run, or None. Any other error is raised; if it
    came before the first batch of a fresh run, ``fresh_files`` are removed, and ``fresh_folder`` (the
    folder this run created) when it is left empty: no half-made run is left, e.g. when a Dask scheduler
    fails after connecting.
    """
    written = []

    def on_batch(outcomes) -> None:
        csv_file.append(outcomes)
        written.append(len(outcomes))
        if progress is not None:
            progress(list(outcomes))

    try:
        indices = getattr(old, "indices", None)  # columns read back: their index column, no object per outcome
        run(set(indices.tolist()) if indices is not None else {o.index for o in old}, on_batch)
    except KeyboardInterrupt as exc:
        return exc
    except BaseException:
        if not written:
            for f in fresh_files:
                Path(f).unlink(missing_ok=True)
            if fresh_folder is not None and Path(fresh_folder).is_dir() and not any(Path(fresh_folder).iterdir()):
                Path(fresh_folder).rmdir()
        raise
    return None


def read_manifest(folder: Path) -> dict | None:
    """The ``manifest.json`` of an ensemble run in ``folder`` (montecarlo, atlas), or ``None`` if absent or unreadable."""
    path = Path(folder) / "manifest.json"
    if not path.exists():
        return None
    try:
        return json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
