"""Ensemble commands: ``montecarlo`` (alias ``mc``) and ``atlas``, the ``check --method monte-carlo`` and
``check --method atlas`` gates, and the progress bar they share."""

from __future__ import annotations

from pathlib import Path
from typing import Optional

import typer

from cubesat_res.cli.core import ReportFormat, _domain_errors, _emit, _load, _spin_band, app


# --------------------------------------------------------------------------------------------
# montecarlo
# --------------------------------------------------------------------------------------------
def _ensemble_progress(label: str, total: int, quiet: bool, counter: str, count):
    """A rich progress bar (tasks done, ``counter`` so far, ETA) fed with finished batches of an ensemble;
    ``count(outcomes)`` says how many of a batch to add to the counter."""
    state: dict = {"n": 0}

    def update(outcomes) -> None:
        if quiet:
            return
        if "bar" not in state:
            from rich.console import Console
            from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeRemainingColumn

            bar = Progress(TextColumn(label), BarColumn(), MofNCompleteColumn(),
                           TextColumn(f"{counter} {{task.fields[n]}}"), TimeRemainingColumn(),
                           console=Console(stderr=True), transient=True)
            bar.start()
            state.update(bar=bar, task=bar.add_task("run", total=total, n=0))
        state["n"] += count(outcomes)
        state["bar"].update(state["task"], advance=len(outcomes), n=state["n"])

    def stop() -> None:
        if "bar" in state:
            state["bar"].stop()

    return update, stop


def _mc_progress(total: int, quiet: bool):
    """The montecarlo bar: samples done, violations so far, ETA."""
    return _ensemble_progress("montecarlo", total, quiet, "violations", lambda outs: sum(o.violated for o in outs))


def _check_engine_flags(workers, batch_size, scheduler, out=None) -> None:
    """The ensemble engine's flags and ``--out``, shared by montecarlo and atlas: one-line errors (exit 2)."""
    from cubesat_res.cli.parsing import output_folder
    from cubesat_res.errors import ScenarioError

    output_folder(out)
    if workers is not None and workers < 1:
        raise ScenarioError(f"--workers: must be >= 1, got {workers}")
    if batch_size is not None and batch_size < 1:
        raise ScenarioError(f"--batch-size: must be >= 1, got {batch_size}")
    if scheduler is not None and scheduler != "local" and ":" not in scheduler:
        raise ScenarioError(f"--scheduler: 'local' or a dask scheduler address such as tcp://HOST:8786, got {scheduler!r}")
    from cubesat_res.ensemble.engine import check_scheduler

    check_scheduler(scheduler)


@app.command("montecarlo")
@app.command("mc", help="Alias of `montecarlo`.")
@_domain_errors
def montecarlo_cmd(
    scenario: Path = typer.Argument(..., help="scenario YAML with monte_carlo and dispersions sections"),
    samples: Optional[int] = typer.Option(None, "--samples", "-n", help="override monte_carlo.samples"),
    seed: Optional[int] = typer.Option(None, "--seed", help="override monte_carlo.seed"),
    workers: Optional[int] = typer.Option(None, "--workers", "-j", help="local worker processes (default: all cores); "
                                          "with --scheduler local the LocalCluster's workers"),
    scheduler: Optional[str] = typer.Option(None, "--scheduler", help="dask.distributed: 'local' (a LocalCluster) "
                                            "or a scheduler address tcp://HOST:PORT"),
    out: Optional[Path] = typer.Option(None, "--out", "-o", help="output directory (default runs/<name>-mc/)"),
    resume: bool = typer.Option(False, "--resume", help="continue the run in --out (same scenario and seed; "
                                "keeps every finished sample, extends to --samples or the run's count)"),
    overwrite: bool = typer.Option(False, "--overwrite", help="replace an earlier run in --out (without it, "
                                   "an earlier run there is refused)"),
    no_plots: bool = typer.Option(False, "--no-plots", help="do not draw the PNG charts"),
    batch_size: Optional[int] = typer.Option(None, "--batch-size", help="samples per task (default: automatic)"),
    fmt: ReportFormat = typer.Option(ReportFormat.text, "--format", "-f", help="report format"),
    quiet: bool = typer.Option(False, "--quiet", "-q", help="no progress bar"),
    export_sample: Optional[int] = typer.Option(None, "--export-sample", metavar="I", help="write sample I as a "
                                                "scenario YAML (<out>/<name>-sample-I.yaml) for simulate, run "
                                                "nothing"),
) -> None:
    """Probability of resonance over dispersed initial conditions and parameters: samples.csv, summary.json, PNGs."""
    import json

    from cubesat_res.analysis.montecarlo import critical_rates_at_start, plan_montecarlo
    from cubesat_res.pipelines.montecarlo import execute, resumed_plan
    from cubesat_res.pipelines.run_set import check_out_folder
    from cubesat_res.errors import ScenarioError
    from cubesat_res.outputs.files import json_safe
    from cubesat_res.outputs.reports.montecarlo import summary_dict, summary_text

    _check_engine_flags(workers, batch_size, scheduler, out)
    sc = _load(scenario, allow_satellite=False)
    plan = plan_montecarlo(sc, str(scenario), samples=samples, seed=seed)
    folder = out if out is not None else Path("runs") / f"{sc.name}-mc"
    if export_sample is not None:  # writes one scenario YAML and runs nothing: no run set to guard
        return _export_sample(plan, export_sample, folder, scenario)
    check_out_folder(folder, "montecarlo", resume=resume, overwrite=overwrite)
    if resume:
        plan = resumed_plan(plan, folder, samples_given=samples is not None)
    update, stop = _mc_progress(plan.samples, quiet)
    try:
        run = execute(plan, folder, workers=workers, scheduler=scheduler, resume=resume, batch_size=batch_size,
                      progress=update)
    finally:
        stop()
    pngs = []
    if not no_plots and run.interrupt is None:
        from cubesat_res.outputs.charts.montecarlo import write_montecarlo_plots

        path = "initial_state.rates_deg_s.x"
        base_wx = plan.context.base.get("initial_state", {}).get("rates_deg_s", {}).get("x", 0.0)
        wx = [o.values.get(path, base_wx) for o in run.outcomes]
        pngs = [run.files.commit(p) for p in
                write_montecarlo_plots(run.outcomes, run.summary, folder, sc.name, wx, critical_rates_at_start(plan, sc))]
    if fmt.value == "json":
        from cubesat_res.provenance import with_provenance

        _emit(json.dumps(json_safe(with_provenance(summary_dict(run.summary))), indent=1, ensure_ascii=False), None)
    else:
        _emit(summary_text(run.summary), None)
    typer.echo(f"wrote {folder / 'samples.csv'}, {folder / 'summary.json'}"
               + (f" and {len(pngs)} PNGs" if pngs else ""), err=True)
    if run.interrupt is not None:
        typer.echo("cubesat-res: interrupted; samples.csv keeps the finished samples, summary.json is partial "
                   "(continue with --resume)", err=True)
        raise run.interrupt


def _export_sample(plan, index: int, folder: Path, source: Path) -> None:
    """``montecarlo --export-sample I``: sample I as a scenario YAML in ``folder``."""
    from cubesat_res.analysis.montecarlo import sample_scenario
    from cubesat_res.errors import ScenarioError
    from cubesat_res.outputs.files import write_text_atomic
    from cubesat_res.outputs.reports.montecarlo import sample_yaml

    try:
        mapping, values = sample_scenario(plan, index)
    except ScenarioError:
        raise ScenarioError(f"{source}: --export-sample: must be in [0, {plan.samples - 1}] (the samples of the "
                            f"plan; see --samples), got {index}") from None
    path = write_text_atomic(folder / f"{plan.name}-sample-{index}.yaml", sample_yaml(
        mapping, values, source=source.name, seed=plan.seed, sampling=plan.sampling, index=index))
    typer.echo(f"wrote {path}", err=True)


def _fail_unstable(name: str, method: str, reason: str, fmt: str) -> None:
    """The verdict of a ``check`` method on a statically unstable design: FAIL (exit 1) before any run."""
    import json

    if fmt == "json":
        _emit(json.dumps(dict(passed=False, method=method, reason=reason), ensure_ascii=False), None)
    else:
        _emit(f"{name}: FAIL: {reason} (no {method} run needed: it tumbles whatever the spin)", None)
    raise typer.Exit(1)


def _check_monte_carlo(design: Path, fmt: str, junit: Optional[Path] = None) -> None:
    """``check --method monte-carlo``: exit 1 when the upper 95 % bound of P(violation) exceeds the requirement."""
    import json

    from cubesat_res.analysis.check import check_probability
    from cubesat_res.analysis.montecarlo import plan_montecarlo, run_montecarlo, summarise
    from cubesat_res.errors import ScenarioError

    sc = _load(design, allow_satellite=False)
    req = sc.requirements
    if req is None or req.max_violation_probability is None:
        raise ScenarioError(f"{design}: requirements.max_violation_probability: needed by --method monte-carlo "
                            "(a probability in [0, 1])")
    plan = plan_montecarlo(sc, str(design))
    if plan.unstable is not None:
        _fail_unstable(sc.name, "monte-carlo", plan.unstable, fmt)
    update, stop = _mc_progress(plan.samples, False)
    try:
        outcomes = run_montecarlo(plan, on_batch=update)
    finally:
        stop()
    summary = summarise(plan, outcomes)
    verdict = check_probability(summary, req.max_violation_probability)
    lo, hi = verdict.ci95
    invalid = verdict.samples - verdict.valid
    if fmt == "json":
        from cubesat_res.outputs.files import dumps_json

        report = dumps_json(dict(passed=verdict.passed, method="monte-carlo", p_violation=verdict.p_violation,
                                 p_violation_ci95=[lo, hi], max_violation_probability=verdict.max_probability,
                                 counts=dict(samples=verdict.samples, valid=verdict.valid, invalid=invalid,
                                             violated=verdict.violated)))
    else:
        from cubesat_res.outputs.charts.style import format_probability

        report = (f"{sc.name}: {'PASS' if verdict.passed else 'FAIL'}: P(violation) = "
                  f"{format_probability(verdict.p_violation, 4)}, 95 % interval [{lo:.4f}, {hi:.4f}] (Wilson, "
                  f"{verdict.violated}/{verdict.valid} valid samples, {invalid} invalid); "
                  f"required upper bound <= {verdict.max_probability:g}")
    from cubesat_res.cli.ci_report import ci_outputs
    from cubesat_res.outputs.reports.check_ci import probability_case

    _emit(ci_outputs(design, fmt, junit, f"check monte-carlo: {sc.name}", [probability_case(verdict, sc.name)],
                     report, time_s=summary.wall_s, properties=[("samples", str(plan.samples)),
                                                                ("seed", str(plan.seed))]), None)
    raise typer.Exit(0 if verdict.passed else 1)


# --------------------------------------------------------------------------------------------
# atlas
# --------------------------------------------------------------------------------------------
def _grid_flag(text: Optional[str], flag: str, default_step: float):
    """``LO:HI[:STEP]`` of an atlas flag as (lo, hi, step) in file units, or None."""
    if text is None:
        return None
    from cubesat_res.cli.parsing import parse_range
    from cubesat_res.errors import ScenarioError

    lo, hi, *rest = parse_range(text, flag, allow_step=True)
    if lo < 0:
        raise ScenarioError(f"{flag}: must be >= 0, got {lo:g}")
    return (lo, hi, rest[0] if rest else default_step)


def _atlas_progress(total: int, quiet: bool):
    return _ensemble_progress("atlas", total, quiet, "resonant", lambda outs: sum(o.valid and o.resonant for o in outs))


@app.command("atlas")
@_domain_errors
def atlas_cmd(
    scenario: Path = typer.Argument(..., help="scenario YAML: satellite, environment, orbit, initial_state template"),
    alt: Optional[str] = typer.Option(None, "--alt", help="altitudes LO:HI[:STEP] in km (default: atlas section, "
                                      "else requirements.altitude_km at 10 km, else 200:400:10)"),
    spin: Optional[str] = typer.Option(None, "--spin", help="spins ω_x LO:HI[:STEP] [°/s] (default: atlas section, "
                                       "else requirements.spin_deg_s at 0.01, else 0.1:3.0:0.01)"),
    duration: Optional[float] = typer.Option(None, "--duration", help="simulated time per cell in s (default 30000)"),
    growth_deg: Optional[float] = typer.Option(None, "--growth-deg", help="resonant when α max grows more than "
                                               "this above the first period's, in deg (default 20)"),
    workers: Optional[int] = typer.Option(None, "--workers", "-j", help="local worker processes (default: all cores)"),
    scheduler: Optional[str] = typer.Option(None, "--scheduler", help="dask.distributed: 'local' or tcp://HOST:PORT"),
    out: Optional[Path] = typer.Option(None, "--out", "-o", help="output directory (default runs/<name>-atlas/)"),
    resume: bool = typer.Option(False, "--resume", help="continue the atlas in --out (same scenario and grid)"),
    overwrite: bool = typer.Option(False, "--overwrite", help="replace an earlier atlas in --out (without it, "
                                   "an earlier run there is refused)"),
    no_plots: bool = typer.Option(False, "--no-plots", help="do not draw atlas.png"),
    batch_size: Optional[int] = typer.Option(None, "--batch-size", help="cells per task (default: automatic)"),
    fmt: ReportFormat = typer.Option(ReportFormat.text, "--format", "-f", help="report format"),
    quiet: bool = typer.Option(False, "--quiet", "-q", help="no progress bar"),
) -> None:
    """The full model's resonance map over altitude x spin: atlas.csv, bands.csv, atlas.json, atlas.png."""
    import json

    from cubesat_res.analysis.atlas import plan_atlas
    from cubesat_res.pipelines.atlas import execute_atlas
    from cubesat_res.pipelines.run_set import check_out_folder
    from cubesat_res.errors import ScenarioError
    from cubesat_res.outputs.reports.atlas import atlas_dict, bands_text
    from cubesat_res.outputs.files import json_safe

    _check_engine_flags(workers, batch_size, scheduler, out)
    sc = _load(scenario, allow_satellite=False)
    plan = plan_atlas(sc, str(scenario), altitude_km=_grid_flag(alt, "--alt", 10.0),
                      spin_deg_s=_grid_flag(spin, "--spin", 0.01), duration_s=duration, growth_deg=growth_deg)
    folder = out if out is not None else Path("runs") / f"{sc.name}-atlas"
    check_out_folder(folder, "atlas", resume=resume, overwrite=overwrite)
    update, stop = _atlas_progress(plan.n_cells, quiet)
    try:
        run = execute_atlas(plan, sc, folder, workers=workers, scheduler=scheduler, resume=resume,
                            batch_size=batch_size, progress=update)
    finally:
        stop()
    png = None
    if not no_plots and run.result.outcomes:
        from cubesat_res.outputs.charts.atlas import write_atlas_plot

        png = run.files.commit(write_atlas_plot(run.result, folder))
    if fmt.value == "json":
        from cubesat_res.provenance import with_provenance

        _emit(json.dumps(json_safe(with_provenance(atlas_dict(run.result))), indent=1, ensure_ascii=False), None)
    else:
        _emit(bands_text(run.result), None)
    typer.echo(f"wrote {folder / 'atlas.csv'}, {folder / 'bands.csv'}, {folder / 'atlas.json'}"
               + (f" and {png}" if png else ""), err=True)
    if run.interrupt is not None:
        typer.echo("cubesat-res: interrupted; atlas.csv keeps the finished cells, the map and atlas.json are "
                   "partial (continue with --resume)", err=True)
        raise run.interrupt


def _check_atlas(design: Path, fmt: str, spin: Optional[str], alt: Optional[str], margin: Optional[float],
                 junit: Optional[Path] = None) -> None:
    """``check --method atlas``: exit 1 when any cell over the altitudes x the widened spin band is resonant."""
    import json
    import time

    from cubesat_res.analysis.atlas import assemble, default_grid, plan_atlas, run_atlas
    from cubesat_res.cli.parsing import parse_range
    from cubesat_res.errors import ScenarioError
    from cubesat_res.outputs.reports.atlas import band_row, bands_text, window_row

    sc = _load(design, allow_satellite=False)
    req = sc.requirements
    if req is None and (spin is None or alt is None):
        raise ScenarioError(f"{design}: requirements: section missing (or give --spin and --alt)")
    (_, _, alt_step), (_, _, spin_step) = default_grid(sc)
    a_lo, a_hi = parse_range(alt, "--alt") if alt is not None else tuple(req.altitude_km)
    s_lo, s_hi = _spin_band(spin) if spin is not None else tuple(req.spin_deg_s)
    m = (margin if margin is not None else (req.margin_pct if req is not None else 10.0)) / 100.0
    if not 0.0 <= m < 1.0:
        raise ScenarioError(f"--margin: must be in [0, 100) %, got {m * 100:g}")
    plan = plan_atlas(sc, str(design), altitude_km=(a_lo, a_hi, alt_step),
                      spin_deg_s=(s_lo * (1.0 - m), s_hi * (1.0 + m), spin_step))
    if plan.unstable is not None:
        _fail_unstable(sc.name, "atlas", plan.unstable, fmt)
    update, stop = _atlas_progress(plan.n_cells, False)
    wall0 = time.perf_counter()
    try:
        outcomes = run_atlas(plan, on_batch=update)
    finally:
        stop()
    result = assemble(plan, outcomes, sc, partial=False, wall_s=time.perf_counter() - wall0)
    passed = result.resonant_cells == 0
    if fmt == "json":
        from cubesat_res.outputs.files import json_safe

        deg = 180.0 / 3.141592653589793
        report = (json.dumps(json_safe(dict(
            passed=passed, method="atlas", cells=plan.n_cells, resonant_cells=result.resonant_cells,
            altitude_km=[a_lo, a_hi], spin_deg_s=[plan.spins_deg_s[0], plan.spins_deg_s[-1]],
            margin_pct=m * 100, duration_s=plan.duration_s, growth_deg=plan.growth_rad * deg,
            bands=[band_row(b, json=True) for b in result.bands],
            clear_spin_windows_deg_s=[[lo * deg, hi * deg] for lo, hi in result.clear_windows_rad_s],
            clear_windows=[window_row(plan, lo, hi) for lo, hi in result.clear_windows_rad_s]))))
    else:
        report = (f"{sc.name}: {'PASS' if passed else 'FAIL'}: {result.resonant_cells} of {plan.n_cells} atlas "
                  f"cells resonant over {a_lo:g}–{a_hi:g} km x spin {s_lo:g}–{s_hi:g} °/s widened by {m * 100:g} % "
                  f"({plan.spins_deg_s[0]:g}–{plan.spins_deg_s[-1]:g} °/s); {result.wall_s:.0f} s\n"
                  + bands_text(result))
    from cubesat_res.cli.ci_report import ci_outputs
    from cubesat_res.outputs.reports.check_ci import atlas_cases

    _emit(ci_outputs(design, fmt, junit, f"check atlas: {sc.name}", atlas_cases(result), report,
                     time_s=result.wall_s, properties=[("margin_pct", f"{m * 100:g}"),
                                                       ("duration_s", f"{plan.duration_s:g}")]), None)
    raise typer.Exit(0 if passed else 1)
