"""Run an :class:`~cubesat_res.analysis.atlas.AtlasPlan` into an output folder, resumably.

Same contract as :mod:`cubesat_res.pipelines.montecarlo`: ``atlas.csv`` grows batch by batch;
an interrupt (Ctrl-C, SIGTERM) keeps every finished cell, and the bands, ``atlas.json`` (marked
partial) and the map are made from them; ``resume=True`` checks ``manifest.json`` (same
fingerprint: same scenario, grid, duration and growth threshold) and runs only the missing cells.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from pathlib import Path
from typing import Callable, Optional

from cubesat_res.analysis.atlas import AtlasPlan, AtlasResult, assemble, run_atlas
from cubesat_res.errors import ScenarioError
from cubesat_res.outputs.reports import atlas as af
from cubesat_res.outputs.files import write_json_atomic, write_text_atomic
from cubesat_res.provenance import with_provenance
from cubesat_res.outputs.reports.montecarlo import read_manifest
from cubesat_res.pipelines.run_store import open_table, run_appending
from cubesat_res.pipelines.run_set import INDEX as RUN_INDEX, RunSet


@dataclass(frozen=True)
class AtlasRun:
    """What a run produced: the map, its folder, the cells resumed and the interrupt that stopped it (if any)."""

    result: AtlasResult
    folder: Path
    resumed_cells: int
    interrupt: Optional[BaseException]
    files: Optional[RunSet] = None  # the run's files in ``folder`` (the caller commits the map it adds)


def previous_cells(plan: AtlasPlan, folder: Path) -> list:
    """The finished cells of an earlier run of the same plan in ``folder`` (for ``--resume``).

    Raises
    ------
    ScenarioError
        No earlier run there, or one of a different scenario, grid, duration or threshold.
    """
    manifest = read_manifest(folder)
    csv_path = folder / "atlas.csv"
    if manifest is None or not csv_path.exists():
        raise ScenarioError(f"--resume: {folder} holds no earlier atlas (manifest.json and atlas.csv)")
    if manifest.get("fingerprint") != plan.fingerprint:
        raise ScenarioError(f"--resume: {folder} was run with a different scenario, grid, duration or growth "
                            "threshold; refusing to mix the cells")
    try:
        return af.AtlasCsv(csv_path).read(plan)
    except ValueError as exc:
        raise ScenarioError(f"--resume: {exc}") from None


def execute_atlas(plan: AtlasPlan, scenario, folder: Path, *, workers: Optional[int] = None,
                  scheduler: Optional[str] = None, resume: bool = False, batch_size: Optional[int] = None,
                  progress: Optional[Callable[[list], None]] = None) -> AtlasRun:
    """Run the plan's missing cells into ``folder``; write ``bands.csv`` and ``atlas.json``.

    ``progress(outcomes)`` is called with each finished batch (after it is on disk). An interrupt
    is caught, the partial files written, and returned in :attr:`AtlasRun.interrupt` for the
    caller to turn into its exit code.
    """
    folder = Path(folder)
    created = not folder.exists()
    files = RunSet(folder, "atlas", resume=resume)
    csv_file = af.AtlasCsv(folder / "atlas.csv")
    old = open_table(folder, csv_file, resume=resume, previous=lambda: previous_cells(plan, folder),
                     write_manifest=lambda: files.commit(af.write_manifest(folder, plan)))
    files.commit(csv_file.path)
    wall0 = time.perf_counter()
    interrupt = run_appending(
        lambda done, on_batch: run_atlas(plan, workers=workers, scheduler=scheduler, batch_size=batch_size,
                                         done=done, on_batch=on_batch),
        csv_file, old, progress=progress,
        fresh_files=() if resume else (folder / "atlas.csv", folder / "manifest.json", folder / RUN_INDEX),
        fresh_folder=folder if created else None)
    outcomes = csv_file.read(plan)
    partial = interrupt is not None or len(outcomes) < plan.n_cells
    from cubesat_res.ensemble.engine import default_workers, executor_name

    n_workers = workers or default_workers()
    wall = time.perf_counter() - wall0
    ran = len(outcomes) - len(old)
    extra = dict(engine=dict(executor=executor_name(n_workers, scheduler), workers=n_workers,
                             scheduler=scheduler or "local-pool", batch_size=batch_size or "auto"),
                 resumed_cells=len(old), cells_run=ran, cells_per_s=ran / wall if wall > 0 else None)
    result = assemble(plan, outcomes, scenario, partial=partial, wall_s=wall, extra=extra)
    if not partial:
        csv_file.rewrite(outcomes)
    files.commit(write_text_atomic(folder / "bands.csv", af.bands_csv(result)))
    files.commit(write_json_atomic(folder / "atlas.json", with_provenance(af.atlas_dict(result))))
    return AtlasRun(result=result, folder=folder, resumed_cells=len(old), interrupt=interrupt, files=files)
