"""What the pipelines of the resumable ensembles (``montecarlo``, ``atlas``) share, over the run store
(:mod:`cubesat_res.pipelines.run_store`): the check of an earlier run for ``--resume``, one run of the missing
tasks into the folder's outcome table, and the end of the command (the report on stdout, the note of the files
written, an interrupt re-raised after them).
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable, Optional, Protocol, Sequence, TypeVar

from cubesat_res.choices import Format
from cubesat_res.errors import ScenarioError
from cubesat_res.outputs.files import json_safe
from cubesat_res.pipelines.console import CommandReport, Console
from cubesat_res.pipelines.run_budget import budget_dict, budget_lines
from cubesat_res.pipelines.run_set import INDEX as RUN_INDEX
from cubesat_res.pipelines.run_set import RunSet
from cubesat_res.pipelines.run_store import open_table, read_manifest, run_appending
from cubesat_res.provenance import with_provenance

T = TypeVar("T")

#: ``progress(total)`` returns ``(update, stop)``: ``update(outcomes)`` after each batch, ``stop()`` at the end.
Progress = Callable[[int], tuple[Callable[[list], None], Callable[[], None]]]


def no_progress(total: int) -> tuple[Callable[[list], None], Callable[[], None]]:
    """The :data:`Progress` that shows nothing (a quiet run, the Python API)."""
    return (lambda outcomes: None), (lambda: None)


@dataclass(frozen=True)
class EnsembleRun:
    """What a run of an ensemble command produced (the fields of ``montecarlo``'s and ``atlas``'s runs): its
    folder, the interrupt that stopped it (None: it ran to the end) and its files in the folder (the caller
    commits the charts it adds)."""

    folder: Path
    interrupt: Optional[BaseException]
    files: RunSet


@dataclass(frozen=True)
class EngineSettings:
    """How an ensemble's tasks run (:func:`cubesat_res.ensemble.engine.run_ensemble`): ``workers`` (None: all
    local cores), ``scheduler`` (None: local processes; "local" or a Dask address), ``batch_size`` (None: auto)."""

    workers: Optional[int] = None
    scheduler: Optional[str] = None
    batch_size: Optional[int] = None


@dataclass(frozen=True)
class EnsembleOptions:
    """What every ensemble command takes: ``workers``, ``scheduler`` and ``batch_size`` go to the engine
    (:attr:`engine`); ``out`` the folder (None: the command's default under ``runs/``); ``resume``/``overwrite``
    what to do with an earlier run there; ``plots`` draw the PNGs; ``fmt`` text | json; ``dry_run`` print the
    estimate (:mod:`cubesat_res.pipelines.run_budget`) and run and write nothing; ``max_tasks`` the most tasks
    accepted (``--max-samples``, ``--max-cells``; None: this machine's limit)."""

    workers: Optional[int] = None
    scheduler: Optional[str] = None
    out: Optional[Path] = None
    resume: bool = False
    overwrite: bool = False
    plots: bool = True
    batch_size: Optional[int] = None
    fmt: Format = Format.TEXT
    dry_run: bool = False
    max_tasks: Optional[int] = None

    @property
    def engine(self) -> EngineSettings:
        return EngineSettings(self.workers, self.scheduler, self.batch_size)

    def __post_init__(self) -> None:
        object.__setattr__(self, "fmt", Format(self.fmt))  # a name given as text (the Python API) becomes the type


class EnsembleFiles(Protocol):
    """An ensemble's file formats as the run store uses them (its module in ``outputs/reports/``)."""

    def outcome_table(self, folder: Path, plan: Any) -> Any:
        """The run's outcome table in ``folder`` (an :class:`~cubesat_res.outputs.reports.outcome_csv.OutcomeCsv`)."""

    def read_outcomes(self, table: Any, plan: Any) -> Sequence[Any]:
        """The complete rows of ``table`` as outcomes, a list or a read-only sequence such as columns (ValueError
        on a foreign header)."""

    def write_manifest(self, folder: Path, plan: Any) -> Path:
        """Write ``manifest.json``: what a resume must find unchanged."""

    def manifest_mismatch(self, manifest: dict, plan: Any) -> Optional[str]:
        """What differs between an earlier run's manifest and ``plan`` (None: a run of this plan)."""


@dataclass(frozen=True)
class Ensemble:
    """An ensemble command's part in the run store: ``command`` (its name in the run index), ``noun`` (what a run
    is called in the ``--resume`` messages), ``runner(plan, workers=, scheduler=, batch_size=, done=, on_batch=)``
    (runs the plan's tasks not in ``done``), ``files`` (its formats); with ``manifest_on_resume`` a resume
    rewrites the manifest too."""

    command: str
    noun: str
    runner: Callable[..., object]
    files: EnsembleFiles
    manifest_on_resume: bool = False


def previous_outcomes(ensemble: Ensemble, plan: Any, folder: Path, table: Any = None) -> Sequence[Any]:
    """The finished outcomes of an earlier run of the same plan in ``folder`` (for ``--resume``), read from
    ``table`` (default: a new :meth:`EnsembleFiles.outcome_table` of the folder; pass the run's own to keep
    what the read learnt, e.g. whether the rows were in task order).

    Raises
    ------
    ScenarioError
        No earlier run there, one of another plan, or a table that does not read.
    """
    manifest = read_manifest(folder)
    table = table if table is not None else ensemble.files.outcome_table(folder, plan)
    if manifest is None or not table.path.exists():
        raise ScenarioError(
            f"--resume: {folder} holds no earlier {ensemble.noun} (manifest.json and {table.path.name})"
        )
    different = ensemble.files.manifest_mismatch(manifest, plan)
    if different is not None:
        raise ScenarioError(f"--resume: {folder} was run with {different}")
    try:
        return ensemble.files.read_outcomes(table, plan)
    except ValueError as exc:
        raise ScenarioError(f"--resume: {exc}") from None


@dataclass(frozen=True)
class TableRun:
    """One run of an ensemble into its folder: the outcome table, the run's files, the outcomes already there
    (a resume), the interrupt that stopped it (None: it ran to the end) and ``time.perf_counter()`` when its
    tasks started."""

    table: Any
    files: RunSet
    old: Sequence[Any]
    interrupt: Optional[BaseException]
    started: float
    appended: int = 0  # outcomes this run appended to the table

    def outcomes(self, read: Callable[[], Sequence[Any]]) -> Sequence[Any]:
        """The outcomes the table holds now: those read at the resume when this run appended none (the same
        rows, not read twice; a list copied, a read-only sequence such as columns as it is), else ``read()``."""
        if self.appended:
            return read()
        return list(self.old) if isinstance(self.old, list) else self.old

    def needs_rewrite(self, kept: int) -> bool:
        """Whether the table must be rewritten in task order to hold exactly the ``kept`` outcomes of a
        complete run (not when nothing was appended to a table read in order)."""
        return self.appended > 0 or not self.table.in_task_order or kept != len(self.old)


def run_into_table(
    ensemble: Ensemble,
    folder: Path,
    plan: Any,
    *,
    engine: EngineSettings,
    resume: bool,
    progress: Optional[Callable[[list], None]] = None,
    previous: Optional[tuple[Sequence[Any], Any]] = None,
) -> TableRun:
    """Open (or, with ``resume``, reopen: :func:`previous_outcomes`) ``folder``'s outcome table and run the missing
    tasks of ``plan`` with :attr:`Ensemble.runner` on ``engine``, every finished batch appended to the table
    (:func:`~cubesat_res.pipelines.run_store.run_appending`), then passed to ``progress(outcomes)``.

    A failure before the first batch of a fresh run leaves no half-made run. ``previous``: the outcomes of
    the resume and the table they were read from, if the caller has read them already (not read again).
    """
    csv_file = previous[1] if previous is not None else ensemble.files.outcome_table(folder, plan)
    created = not folder.exists()
    files = RunSet(folder, ensemble.command, resume=resume, scenario=getattr(plan, "name", None))
    old = open_table(
        folder,
        csv_file,
        resume=resume,
        previous=(lambda: previous[0])
        if previous is not None
        else (lambda: previous_outcomes(ensemble, plan, folder, csv_file)),
        write_manifest=lambda: files.commit(ensemble.files.write_manifest(folder, plan)),
    )
    if resume and ensemble.manifest_on_resume:
        ensemble.files.write_manifest(folder, plan)
    files.commit(csv_file.path)
    started = time.perf_counter()
    appended = [0]

    def on_appended(outcomes: list) -> None:
        appended[0] += len(outcomes)
        if progress is not None:
            progress(outcomes)

    interrupt = run_appending(
        lambda done, on_batch: ensemble.runner(
            plan,
            workers=engine.workers,
            scheduler=engine.scheduler,
            batch_size=engine.batch_size,
            done=done,
            on_batch=on_batch,
        ),
        csv_file,
        old,
        progress=on_appended,
        fresh_files=() if resume else (csv_file.path, folder / "manifest.json", folder / RUN_INDEX),
        fresh_folder=folder if created else None,
    )
    return TableRun(table=csv_file, files=files, old=old, interrupt=interrupt, started=started, appended=appended[0])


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
    fmt: Format,
    document: Callable[[], dict],
    text: Callable[[], str],
    wrote: str,
    interrupt: Optional[BaseException],
    kept: str,
    files: list,
    result: Any,
    provenance: Optional[dict] = None,
) -> CommandReport:
    """The end of an ensemble command: the report (``fmt`` "json": ``document()`` with its ``provenance``
    block, else ``text()``), the note ``wrote``; after an interrupt the note of what is ``kept`` and the
    interrupt re-raised, else the command's report of ``files`` and ``result``."""
    import json

    if fmt is Format.JSON:
        console.emit(json.dumps(json_safe(with_provenance(document(), provenance)), indent=1, ensure_ascii=False))
    else:
        console.emit(text())
    console.note(wrote)
    if interrupt is not None:
        console.note(f"cubesat-res: interrupted; {kept} (continue with --resume)")
        raise interrupt
    return console.report(files=files, result=result)


def dry_run_report(
    console: Console, *, heading: str, budget: Any, folder: Path, folder_check: Callable[[], None], fmt: Format
) -> CommandReport:
    """``--dry-run``: the estimate of the run (:func:`~cubesat_res.pipelines.run_budget.budget_lines`) and whether
    its folder would be accepted (``folder_check()`` raises the refusal), printed; nothing run, nothing written."""

    try:
        folder_check()
        state = "new folder" if not folder.exists() else "accepted"
        refusal = None
    except ScenarioError as exc:
        state, refusal = "refused", str(exc)
    if fmt is Format.JSON:
        import json

        from cubesat_res.outputs.files import json_safe

        doc = dict(dry_run=True, **budget_dict(budget), out=str(folder), out_state=state, out_refusal=refusal)
        console.emit(json.dumps(json_safe(doc), indent=1, ensure_ascii=False))
    else:
        lines = [f"{heading}: dry run, nothing run and nothing written", *budget_lines(budget)]
        lines.append(f"out: {folder} ({state}" + (f": {refusal})" if refusal else ")"))
        console.emit("\n".join(lines))
    return console.report(result=budget)
