"""What the pipelines of the resumable ensembles (``montecarlo``, ``atlas``) share, over the run store
(:mod:`cubesat_res.pipelines.run_store`): the check of an earlier run for ``--resume``, one run of the missing
tasks into the folder's outcome table, and the end of the command (the report on stdout, the note of the files
written, an interrupt re-raised after them).
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable, Optional, Sequence, TypeVar

from cubesat_res.errors import ScenarioError
from cubesat_res.pipelines.console import CommandReport, Console
from cubesat_res.pipelines.run_set import INDEX as RUN_INDEX
from cubesat_res.pipelines.run_set import RunSet
from cubesat_res.pipelines.run_store import open_table, read_manifest, run_appending

T = TypeVar("T")

#: ``progress(total)`` returns ``(update, stop)``: ``update(outcomes)`` after each batch, ``stop()`` at the end.
Progress = Callable[[int], tuple[Callable[[list], None], Callable[[], None]]]


def no_progress(total: int) -> tuple[Callable[[list], None], Callable[[], None]]:
    """The :data:`Progress` that shows nothing (a quiet run, the Python API)."""
    return (lambda outcomes: None), (lambda: None)


def previous_outcomes(
    folder: Path,
    table: str,
    what: str,
    *,
    same_run: Callable[[dict], bool],
    different: Callable[[dict], str],
    read: Callable[[Path], list],
) -> list:
    """The finished outcomes of an earlier run of the same plan in ``folder`` (for ``--resume``).

    ``table`` is the outcome table's file name, ``what`` the run's name in the message; ``same_run(manifest)``
    tells whether the earlier run's ``manifest.json`` is of this plan, ``different(manifest)`` what differs
    (for the message); ``read(path)`` reads the table.

    Raises
    ------
    ScenarioError
        No earlier run there, one of another plan, or a table that does not read.
    """
    manifest = read_manifest(folder)
    csv_path = folder / table
    if manifest is None or not csv_path.exists():
        raise ScenarioError(f"--resume: {folder} holds no earlier {what} (manifest.json and {table})")
    if not same_run(manifest):
        raise ScenarioError(f"--resume: {folder} was run with {different(manifest)}")
    try:
        return read(csv_path)
    except ValueError as exc:
        raise ScenarioError(f"--resume: {exc}") from None


@dataclass(frozen=True)
class TableRun:
    """One run of an ensemble into its folder: the run's files, the outcomes already there (a resume), the
    interrupt that stopped it (None: it ran to the end) and ``time.perf_counter()`` when its tasks started."""

    files: RunSet
    old: list
    interrupt: Optional[BaseException]
    started: float


def run_into_table(
    folder: Path,
    command: str,
    csv_file: Any,
    *,
    resume: bool,
    previous: Callable[[], list],
    write_manifest: Callable[[], Path],
    run: Callable[[set, Callable[[Sequence[Any]], None]], object],
    progress: Optional[Callable[[list], None]] = None,
    manifest_on_resume: bool = False,
) -> TableRun:
    """Open (or, with ``resume``, reopen) ``folder``'s outcome table ``csv_file`` and run ``run(done, on_batch)``
    with every finished batch appended to it (:func:`~cubesat_res.pipelines.run_store.run_appending`).

    ``previous()`` gives the outcomes of the earlier run (resume), ``write_manifest()`` writes ``manifest.json``
    (a fresh run; with ``manifest_on_resume`` a resume rewrites it too). A failure before the first batch of a
    fresh run leaves no half-made run.
    """
    created = not folder.exists()
    files = RunSet(folder, command, resume=resume)
    old = open_table(
        folder, csv_file, resume=resume, previous=previous, write_manifest=lambda: files.commit(write_manifest())
    )
    if resume and manifest_on_resume:
        write_manifest()
    files.commit(csv_file.path)
    started = time.perf_counter()
    interrupt = run_appending(
        run,
        csv_file,
        old,
        progress=progress,
        fresh_files=() if resume else (csv_file.path, folder / "manifest.json", folder / RUN_INDEX),
        fresh_folder=folder if created else None,
    )
    return TableRun(files=files, old=old, interrupt=interrupt, started=started)


def with_progress(progress: Progress, total: int, run: Callable[[Callable[[list], None]], T]) -> T:
    """``run(update)`` between ``progress(total)`` and its ``stop()`` (called however the run ends)."""
    update, stop = progress(total)
    try:
        return run(update)
    finally:
        stop()


def finish_command(
    console: Console,
    *,
    fmt: str,
    document: Callable[[], dict],
    text: Callable[[], str],
    wrote: str,
    interrupt: Optional[BaseException],
    kept: str,
    files: list,
    result: Any,
) -> CommandReport:
    """The end of an ensemble command: the report (``fmt`` "json": ``document()`` with its provenance, else
    ``text()``), the note ``wrote``; after an interrupt the note of what is ``kept`` and the interrupt re-raised,
    else the command's report of ``files`` and ``result``."""
    import json

    from cubesat_res.outputs.files import json_safe
    from cubesat_res.provenance import with_provenance

    if fmt == "json":
        console.emit(json.dumps(json_safe(with_provenance(document())), indent=1, ensure_ascii=False))
    else:
        console.emit(text())
    console.note(wrote)
    if interrupt is not None:
        console.note(f"cubesat-res: interrupted; {kept} (continue with --resume)")
        raise interrupt
    return console.report(files=files, result=result)
