"""Run an :class:`~cubesat_res.analysis.atlas.AtlasPlan` into an output folder, resumably.

Same contract as :mod:`cubesat_res.pipelines.montecarlo` (both over :mod:`cubesat_res.pipelines.ensemble_run`):
``atlas.csv`` grows batch by batch; an interrupt (Ctrl-C, SIGTERM) keeps every finished cell, and the bands,
``atlas.json`` (marked partial) and the map are made from them; ``resume=True`` checks ``manifest.json`` (same
fingerprint: same scenario, grid, duration and growth threshold) and runs only the missing cells.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable, Optional

from cubesat_res.analysis.atlas import AtlasPlan, CellOutcome, run_atlas
from cubesat_res.analysis.atlas_map import AtlasResult, assemble
from cubesat_res.outputs.files import write_json_atomic, write_text_atomic
from cubesat_res.outputs.reports import atlas as af
from cubesat_res.pipelines.console import CommandReport, Console
from cubesat_res.pipelines.ensemble_run import (
    Progress,
    finish_command,
    no_progress,
    previous_outcomes,
    run_into_table,
    with_progress,
)
from cubesat_res.pipelines.run_set import RunSet
from cubesat_res.provenance import with_provenance


@dataclass(frozen=True)
class AtlasRun:
    """What a run produced: the map, its folder, the cells resumed and the interrupt that stopped it (if any)."""

    result: AtlasResult
    folder: Path
    resumed_cells: int
    interrupt: Optional[BaseException]
    files: Optional[RunSet] = None  # the run's files in ``folder`` (the caller commits the map it adds)


def previous_cells(plan: AtlasPlan, folder: Path) -> list[CellOutcome]:
    """The finished cells of an earlier run of the same plan in ``folder`` (for ``--resume``).

    Raises
    ------
    ScenarioError
        No earlier run there, or one of a different scenario, grid, duration or threshold.
    """
    return previous_outcomes(
        folder,
        "atlas.csv",
        "atlas",
        same_run=lambda manifest: manifest.get("fingerprint") == plan.fingerprint,
        different=lambda manifest: (
            "a different scenario, grid, duration or growth threshold; refusing to mix the cells"
        ),
        read=lambda path: af.AtlasCsv(path).read(plan),
    )


def execute_atlas(
    plan: AtlasPlan,
    scenario: Any,
    folder: Path,
    *,
    workers: Optional[int] = None,
    scheduler: Optional[str] = None,
    resume: bool = False,
    batch_size: Optional[int] = None,
    progress: Optional[Callable[[list], None]] = None,
) -> AtlasRun:
    """Run the plan's missing cells into ``folder``; write ``bands.csv`` and ``atlas.json``.

    ``progress(outcomes)`` is called with each finished batch (after it is on disk). An interrupt
    is caught, the partial files written, and returned in :attr:`AtlasRun.interrupt` for the
    caller to turn into its exit code.
    """
    folder = Path(folder)
    csv_file = af.AtlasCsv(folder / "atlas.csv")
    run = run_into_table(
        folder,
        "atlas",
        csv_file,
        resume=resume,
        previous=lambda: previous_cells(plan, folder),
        write_manifest=lambda: af.write_manifest(folder, plan),
        run=lambda done, on_batch: run_atlas(
            plan, workers=workers, scheduler=scheduler, batch_size=batch_size, done=done, on_batch=on_batch
        ),
        progress=progress,
    )
    old = run.old
    outcomes = csv_file.read(plan)
    partial = run.interrupt is not None or len(outcomes) < plan.n_cells
    from cubesat_res.ensemble.engine import default_workers, executor_name

    n_workers = workers or default_workers()
    wall = time.perf_counter() - run.started
    ran = len(outcomes) - len(old)
    extra = dict(
        engine=dict(
            executor=executor_name(n_workers, scheduler),
            workers=n_workers,
            scheduler=scheduler or "local-pool",
            batch_size=batch_size or "auto",
        ),
        resumed_cells=len(old),
        cells_run=ran,
        cells_per_s=ran / wall if wall > 0 else None,
    )
    result = assemble(plan, outcomes, scenario, partial=partial, wall_s=wall, extra=extra)
    if not partial:
        csv_file.rewrite(outcomes)
    run.files.commit(write_text_atomic(folder / "bands.csv", af.bands_csv(result)))
    run.files.commit(write_json_atomic(folder / "atlas.json", with_provenance(af.atlas_dict(result))))
    return AtlasRun(result=result, folder=folder, resumed_cells=len(old), interrupt=run.interrupt, files=run.files)


@dataclass(frozen=True)
class AtlasOptions:
    """The ``atlas`` command: ``altitude_km``/``spin_deg_s`` the grid (lo, hi, step) in km and °/s (None: the
    file's atlas section, else its requirements, else the defaults); ``duration_s``, ``growth_deg`` override
    the section; ``workers``, ``scheduler``, ``batch_size`` go to the engine; ``out`` the folder (None:
    ``runs/<name>-atlas/``); ``resume``/``overwrite``; ``plots`` draw atlas.png; ``fmt`` text | json."""

    altitude_km: Optional[tuple[float, float, float]] = None
    spin_deg_s: Optional[tuple[float, float, float]] = None
    duration_s: Optional[float] = None
    growth_deg: Optional[float] = None
    workers: Optional[int] = None
    scheduler: Optional[str] = None
    out: Optional[Path] = None
    resume: bool = False
    overwrite: bool = False
    plots: bool = True
    batch_size: Optional[int] = None
    fmt: str = "text"


def run_atlas_command(
    sc: Any, source: Path, opts: AtlasOptions, console: Console, *, progress: Progress = no_progress
) -> CommandReport:
    """Plan, run (resumably) into the folder, draw the map, report; an interrupt is re-raised after the report
    of the finished cells. ``progress(total)`` returns ``(update, stop)`` (the CLI's bar)."""
    from cubesat_res.analysis.atlas import plan_atlas
    from cubesat_res.pipelines.run_set import check_out_folder

    plan = plan_atlas(
        sc,
        str(source),
        altitude_km=opts.altitude_km,
        spin_deg_s=opts.spin_deg_s,
        duration_s=opts.duration_s,
        growth_deg=opts.growth_deg,
    )
    folder = opts.out if opts.out is not None else Path("runs") / f"{sc.name}-atlas"
    check_out_folder(folder, "atlas", resume=opts.resume, overwrite=opts.overwrite)
    run = with_progress(
        progress,
        plan.n_cells,
        lambda update: execute_atlas(
            plan,
            sc,
            folder,
            workers=opts.workers,
            scheduler=opts.scheduler,
            resume=opts.resume,
            batch_size=opts.batch_size,
            progress=update,
        ),
    )
    png = None
    if opts.plots and run.result.outcomes:
        from cubesat_res.outputs.charts.atlas import write_atlas_plot

        assert run.files is not None, "execute_atlas() always returns the run's files"
        png = run.files.commit(write_atlas_plot(run.result, folder))
    return finish_command(
        console,
        fmt=opts.fmt,
        document=lambda: af.atlas_dict(run.result),
        text=lambda: af.bands_text(run.result),
        wrote=f"wrote {folder / 'atlas.csv'}, {folder / 'bands.csv'}, {folder / 'atlas.json'}"
        + (f" and {png}" if png else ""),
        interrupt=run.interrupt,
        kept="atlas.csv keeps the finished cells, the map and atlas.json are partial",
        files=[folder / "atlas.csv", folder / "bands.csv", folder / "atlas.json", png],
        result=run.result,
    )
