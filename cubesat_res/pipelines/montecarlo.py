"""Run a :class:`~cubesat_res.analysis.montecarlo.run.MonteCarloPlan` into an output folder, resumably.

``samples.csv`` grows batch by batch; an interrupt (Ctrl-C, SIGTERM) keeps every finished sample
and writes a summary marked partial; ``resume=True`` checks ``manifest.json`` (same fingerprint:
same scenario, dispersions, seed, sampling, limit and duration) and runs only the missing samples.
The run store's part is :mod:`cubesat_res.pipelines.ensemble_run` (shared with ``atlas``).
A resume never drops a finished sample: it extends the run to the requested count (by default the
count the run was started or last resumed with, ``manifest.json``'s ``samples``) and refuses a
count below the samples already finished.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, replace
from functools import partial
from pathlib import Path
from typing import Any, Callable, Optional, Sequence

import numpy as np

from cubesat_res.analysis.montecarlo.columns import SampleColumns, first_samples, sample_indices
from cubesat_res.analysis.montecarlo.run import (
    MonteCarloPlan,
    SampleOutcome,
    critical_rates_at_start,
    plan_montecarlo,
    run_montecarlo,
    sample_scenario,
)
from cubesat_res.analysis.montecarlo.summary import MonteCarloResult, MonteCarloSummary, montecarlo_result
from cubesat_res.config import MonteCarlo, with_overrides
from cubesat_res.ensemble.engine import default_workers, executor_name
from cubesat_res.errors import ScenarioError
from cubesat_res.outputs.files import write_json_atomic, write_text_atomic
from cubesat_res.outputs.reports import montecarlo as mcf
from cubesat_res.pipelines import ensemble_run
from cubesat_res.pipelines.console import CommandReport, Console
from cubesat_res.pipelines.ensemble_run import Progress, no_progress
from cubesat_res.pipelines.run_budget import montecarlo_budget, refuse_over
from cubesat_res.pipelines.run_set import check_out_folder, keep_file
from cubesat_res.pipelines.run_store import read_manifest
from cubesat_res.provenance import provenance, with_provenance


@dataclass(frozen=True)
class MonteCarloRun(ensemble_run.EnsembleRun):
    """What a run produced: the result (the one :func:`~cubesat_res.analysis.montecarlo.summary.montecarlo_result`
    the Python API makes too) and the samples resumed, beside the folder, interrupt and files."""

    result: MonteCarloResult
    resumed_from: int

    @property
    def summary(self) -> MonteCarloSummary:
        return self.result.summary

    @property
    def outcomes(self) -> list[SampleOutcome]:
        return list(self.result.outcomes)


#: Monte Carlo's part in the run store (a resume rewrites the manifest: the sample count it extends to). The
#: runner holds no outcome: each batch goes to samples.csv, which is read back as columns at the end.
MONTECARLO_RUNS = ensemble_run.Ensemble(
    command="montecarlo", noun="run", runner=partial(run_montecarlo, keep=False), files=mcf, manifest_on_resume=True
)


def resume_state(
    plan: MonteCarloPlan, folder: Path, *, samples_given: bool
) -> tuple[MonteCarloPlan, tuple[Sequence[SampleOutcome], mcf.SamplesCsv]]:
    """The plan of a ``--resume`` in ``folder`` — every finished sample kept, extended to the requested
    count — and the finished samples with the table they were read from (read once).

    ``samples_given``: ``plan.samples`` was asked for (``--samples``); otherwise the run keeps the count
    it was started (or last resumed) with, and never fewer than the samples it has finished.

    Raises
    ------
    ScenarioError
        A requested count below the finished samples (a resume never drops one), or no matching run.
    """
    table = mcf.outcome_table(folder, plan)
    old = ensemble_run.previous_outcomes(MONTECARLO_RUNS, plan, folder, table)
    indices = sample_indices(old)
    finished = int(indices.max()) + 1 if indices.size else 0
    if samples_given:
        if plan.samples < finished:
            raise ScenarioError(
                f"--samples: {plan.samples} is fewer than the {finished} samples {folder} has "
                f"finished; --resume keeps every finished sample (give --samples >= {finished}, "
                "or leave it out)"
            )
        return plan, (old, table)
    recorded = (read_manifest(folder) or {}).get("samples")
    target = max(finished, recorded if isinstance(recorded, int) and recorded > 0 else plan.samples)
    return replace(plan, samples=target), (old, table)


def execute(
    plan: MonteCarloPlan,
    folder: Path,
    *,
    engine: ensemble_run.EngineSettings = ensemble_run.EngineSettings(),
    resume: bool = False,
    progress: Optional[Callable[[list], None]] = None,
    samples_given: bool = True,
    resumed: Optional[tuple[MonteCarloPlan, tuple[Sequence[SampleOutcome], mcf.SamplesCsv]]] = None,
    provenance: Optional[dict] = None,
) -> MonteCarloRun:
    """Run the plan's missing samples into ``folder`` on ``engine`` and write ``summary.json``.

    ``progress(outcomes)`` is called with each finished batch (after it is on disk). An interrupt
    is caught, the partial summary written, and returned in :attr:`MonteCarloRun.interrupt` for
    the caller to turn into its exit code. With ``resume``, the count is that of :func:`resume_state`
    (``samples_given``: ``plan.samples`` was asked for explicitly), or ``resumed``, the
    :func:`resume_state` the caller has already read. ``provenance`` is the summary's block
    (:func:`cubesat_res.provenance.provenance` of the run's effective scenario; default one without a scenario).
    """
    folder = Path(folder)
    previous = None
    if resume:
        plan, previous = resumed if resumed is not None else resume_state(plan, folder, samples_given=samples_given)
    run = ensemble_run.run_into_table(
        MONTECARLO_RUNS, folder, plan, engine=engine, resume=resume, progress=progress, previous=previous
    )
    csv_file = run.table
    workers, scheduler = engine.workers, engine.scheduler
    old, interrupt, files = run.old, run.interrupt, run.files
    outcomes = first_samples(run.outcomes(csv_file.read), plan.samples)
    partial = interrupt is not None or len(outcomes) < plan.samples
    n_workers = workers if workers is not None else default_workers()
    result = montecarlo_result(
        plan,
        outcomes,
        partial=partial,
        wall_s=time.perf_counter() - run.started,
        extra=dict(
            workers=n_workers,
            executor=executor_name(n_workers, scheduler),
            scheduler=scheduler,
            resumed_samples=int(np.count_nonzero(sample_indices(old) < plan.samples)),
        ),
    )
    if not partial and run.needs_rewrite(len(outcomes)):
        csv_file.rewrite(outcomes)
    files.commit(
        write_json_atomic(folder / "summary.json", with_provenance(mcf.summary_dict(result.summary), provenance))
    )
    return MonteCarloRun(result=result, folder=folder, resumed_from=len(old), interrupt=interrupt, files=files)


@dataclass(frozen=True)
class MonteCarloOptions(ensemble_run.EnsembleOptions):
    """The ``montecarlo`` command: ``samples``/``seed`` override the file's; ``export_sample`` write that sample
    as a scenario YAML and run nothing; the ensemble options (``out`` None: ``runs/<name>-mc/``; ``max_tasks``
    the most samples accepted, ``--max-samples``)."""

    samples: Optional[int] = None
    seed: Optional[int] = None
    export_sample: Optional[int] = None


def run_montecarlo_command(
    sc: Any, source: Path, opts: MonteCarloOptions, console: Console, *, progress: Progress = no_progress
) -> CommandReport:
    """Plan, run (resumably) into the folder, draw the charts, report; an interrupt is re-raised after the
    report of the finished samples. ``progress(total)`` returns ``(update, stop)`` (the CLI's bar)."""

    plan = plan_montecarlo(sc, str(source), samples=opts.samples, seed=opts.seed)
    folder = opts.out if opts.out is not None else Path("runs") / f"{sc.name}-mc"
    if opts.export_sample is not None:  # writes one scenario YAML and runs nothing: no run set to guard
        return _export_sample(plan, opts.export_sample, folder, source, console)

    def folder_check() -> None:
        check_out_folder(
            folder, "montecarlo", scenario=sc.name, source=source, resume=opts.resume, overwrite=opts.overwrite
        )

    if not opts.dry_run:
        folder_check()
    resumed = resume_state(plan, folder, samples_given=opts.samples is not None) if opts.resume else None
    if resumed is not None:
        plan = resumed[0]
    record = provenance(effective_scenario(sc, plan, source))

    finished = 0
    if resumed is not None:
        done = sample_indices(resumed[1][0])
        finished = int(np.unique(done[done < plan.samples]).size)
    budget = montecarlo_budget(plan, opts.engine, finished=finished, max_samples=opts.max_tasks)
    if opts.dry_run:
        return ensemble_run.dry_run_report(
            console,
            heading=f"{sc.name}: montecarlo of {plan.sampling} samples, seed {plan.seed}",
            budget=budget,
            folder=folder,
            folder_check=folder_check,
            fmt=opts.fmt,
        )
    refuse_over(budget, "--samples" if opts.samples is not None else "monte_carlo.samples", str(source))
    run = ensemble_run.with_progress(
        progress,
        plan.samples,
        lambda update: execute(
            plan,
            folder,
            engine=opts.engine,
            resume=opts.resume,
            progress=update,
            resumed=resumed,
            provenance=record,
        ),
    )
    pngs = []
    if opts.plots and run.interrupt is None:
        from cubesat_res.outputs.charts.montecarlo import write_montecarlo_plots

        path = "initial_state.rates_deg_s.x"
        base_wx = plan.context.base.get("initial_state", {}).get("rates_deg_s", {}).get("x", 0.0)
        outcomes = run.result.outcomes  # the columns read back stay columns (no object per sample held)
        wx = (
            outcomes.column(path).tolist()
            if isinstance(outcomes, SampleColumns) and path in outcomes.paths
            else [o.values.get(path, base_wx) for o in outcomes]
        )
        pngs = [
            run.files.commit(p)
            for p in write_montecarlo_plots(
                outcomes, run.summary, folder, sc.name, wx, critical_rates_at_start(plan, sc)
            )
        ]
    return ensemble_run.finish_command(
        console,
        fmt=opts.fmt,
        document=lambda: mcf.summary_dict(run.summary),
        text=lambda: mcf.summary_text(run.summary),
        wrote=f"wrote {folder / 'samples.csv'}, {folder / 'summary.json'}" + (f" and {len(pngs)} PNGs" if pngs else ""),
        interrupt=run.interrupt,
        kept="samples.csv keeps the finished samples, summary.json is partial",
        files=[folder / "samples.csv", folder / "summary.json", *pngs],
        result=run.result,
        provenance=record,
    )


def effective_scenario(sc: Any, plan: MonteCarloPlan, source: Optional[Path] = None) -> Any:
    """The scenario a run of ``plan`` uses: the sample count and seed it runs (``--samples``, ``--seed``, or a
    ``--resume``'s count) written into ``monte_carlo`` where they differ from the file's."""

    mc = sc.monte_carlo or MonteCarlo()
    changes: dict = {}
    if plan.samples != mc.samples:
        changes["monte_carlo.samples"] = int(plan.samples)
    if plan.seed != mc.seed:
        changes["monte_carlo.seed"] = int(plan.seed)
    return with_overrides(sc, changes, source if source is not None else sc.name)


def _export_sample(plan: MonteCarloPlan, index: int, folder: Path, source: Path, console: Console) -> CommandReport:
    """``montecarlo --export-sample I``: sample I as a scenario YAML in ``folder``."""

    try:
        mapping, values = sample_scenario(plan, index)
    except ScenarioError:
        raise ScenarioError(
            f"--export-sample: must be in [0, {plan.samples - 1}] (the samples of the "
            f"plan; see --samples), got {index}",
            source=str(source),
        ) from None
    path = write_text_atomic(
        folder / f"{plan.name}-sample-{index}.yaml",
        mcf.sample_yaml(mapping, values, source=source.name, seed=plan.seed, sampling=plan.sampling, index=index),
    )

    keep_file(folder, path.name)  # not a run's file: kept by every run, not a file cubesat-res does not know
    console.note(f"wrote {path}")
    return console.report(files=[path])
