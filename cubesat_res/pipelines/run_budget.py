"""How long an ensemble will take and how much memory and disk it needs, before anything runs or is written.

``montecarlo`` and ``atlas`` (and the ``check --method monte-carlo | atlas`` gates) estimate their run from
the constants below and refuse one that is over this machine's limit (exit 2, one line with the estimate,
the limit and how to lift it), before any file is written: a typo such as ``--samples 100000000000`` is a
message, not a run the kernel kills hours later. ``--dry-run`` prints the same estimate and exits.

The estimate (:class:`EnsembleBudget`), per task (a sample, an atlas cell):

- **time** on one worker: a fixed part plus a part per simulated day (:data:`COSTS`), measured on the
  reference machine of ``docs/benchmarks.md`` (2 vCPUs); the run's wall time is that times the tasks left
  to run over the workers (local: ``--workers`` or every core; a remote Dask cluster: not known before
  connecting, so not bounded);
- **memory** at the end of the run, when every outcome is read back for the summary and the charts:
  :data:`BASE_BYTES` plus a size per task (a sample's grows with its dispersed fields); the planning and the
  batches in flight stay flat whatever the count;
- **output**: the outcome table's rows (``samples.csv``, ``atlas.csv``) and the fixed files.

The limit is the smaller of the tasks whose time fits in :data:`TIME_LIMIT_S` on the workers and those
whose memory fits in :data:`MEMORY_SHARE` of the memory available now (``MemAvailable``, or the cgroup's
limit when lower). ``--max-samples N`` / ``--max-cells N`` (or the environment variables of
:data:`LIMIT_ENV`, also read by ``check``) replace it with N: a run the user accepts knowingly.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass
from typing import Any, Optional

from cubesat_res.errors import ScenarioError


@dataclass(frozen=True)
class TaskCost:
    """What one task of an ensemble costs: ``fixed_s`` + ``per_day_s`` × simulated days on one worker [s];
    ``bytes`` + ``bytes_per_field`` × dispersed fields held at the end [B]; ``row_bytes`` +
    ``row_bytes_per_field`` × fields in the outcome table [B]; ``noun`` what a task is called."""

    noun: str
    fixed_s: float
    per_day_s: float
    bytes: float
    bytes_per_field: float
    row_bytes: float
    row_bytes_per_field: float
    table: str
    fixed_output_bytes: float


#: Per-task costs. montecarlo: 13.6 ms for a 1-day sample of scenarios/montecarlo-samsat-218d.yaml in process,
#: 20 ms per sample and worker over 10⁴ samples on 2 workers (docs/benchmarks.md); the outcomes read back as
#: numpy columns: 0.36 kB per sample read, 0.70 kB with the summary and the charts (10⁶ rows of 7 dispersed
#: fields, ``benchmarks/bench_scale.py``: peak 857 MB from 155 MB; 206 B a row of samples.csv). atlas:
#: 15 ms for a 30 000 s cell of scenarios/atlas-fig07-map.yaml (45 ms per cell-day); 0.73-0.80 kB per
#: cell assembled and drawn; 111 B a row of atlas.csv. The sizes carry a margin of about 1.5 for a
#: resumed run, which holds its finished outcomes twice at the end.
COSTS = {
    "montecarlo": TaskCost(
        noun="samples",
        fixed_s=0.005,
        per_day_s=0.020,
        bytes=700.0,
        bytes_per_field=50.0,
        row_bytes=60.0,
        row_bytes_per_field=20.0,
        table="samples.csv",
        fixed_output_bytes=2e6,  # summary.json, manifest.json, 4 PNGs
    ),
    "atlas": TaskCost(
        noun="cells",
        fixed_s=0.005,
        per_day_s=0.045,
        bytes=1000.0,
        bytes_per_field=0.0,
        row_bytes=115.0,
        row_bytes_per_field=0.0,
        table="atlas.csv",
        fixed_output_bytes=1e6,  # atlas.json, bands.csv, manifest.json, atlas.png
    ),
    # explore: a Monte Carlo sample at a design point (the same cost); it keeps each valid sample's α max (8 B in an
    # array, with the point's counts) and writes a row of points.csv (≈ 160 B) per point of ≥ 32 samples
    "explore": TaskCost(
        noun="samples",
        fixed_s=0.005,
        per_day_s=0.020,
        bytes=16.0,
        bytes_per_field=0.0,
        row_bytes=5.0,
        row_bytes_per_field=0.0,
        table="points.csv",
        fixed_output_bytes=1e6,  # summary.json, contours.json/.csv, explore-state.json, explore.png
    ),
}

#: Memory of the process before the outcomes: interpreter, numpy, numba, matplotlib (170-310 MB measured) [B].
BASE_BYTES = 400e6
#: The longest run allowed without --max-samples / --max-cells [s].
TIME_LIMIT_S = 24 * 3600.0
#: The share of the available memory a run may fill [-].
MEMORY_SHARE = 0.5
#: The environment variable that lifts the limit, per command (read when the flag is not given).
LIMIT_ENV = {
    "montecarlo": "CUBESAT_RES_MAX_SAMPLES",
    "atlas": "CUBESAT_RES_MAX_CELLS",
    "explore": "CUBESAT_RES_MAX_SAMPLES",
}
#: The flag that lifts the limit (explore has none: only the environment variable).
LIMIT_FLAG = {"montecarlo": "--max-samples", "atlas": "--max-cells"}

_DAY_S = 86400.0


def available_memory_bytes() -> Optional[float]:
    """The memory this process may still take [B]: ``MemAvailable`` of /proc/meminfo, the cgroup v2 limit less
    its usage when that is lower, else ``os.sysconf``'s available pages; None where none is known."""
    found: list[float] = []
    try:
        with open("/proc/meminfo", encoding="ascii") as fh:
            for line in fh:
                if line.startswith("MemAvailable:"):
                    found.append(float(line.split()[1]) * 1024.0)
                    break
    except (OSError, ValueError, IndexError):
        pass
    try:
        with open("/sys/fs/cgroup/memory.max", encoding="ascii") as fh:
            limit = fh.read().strip()
        if limit != "max":
            with open("/sys/fs/cgroup/memory.current", encoding="ascii") as fh:
                found.append(max(0.0, float(limit) - float(fh.read().strip())))
    except (OSError, ValueError):
        pass
    if not found:
        try:
            found.append(float(os.sysconf("SC_AVPHYS_PAGES")) * float(os.sysconf("SC_PAGE_SIZE")))
        except (AttributeError, OSError, ValueError):
            return None
    return min(found)


@dataclass(frozen=True)
class EnsembleBudget:
    """The estimate of one ensemble run (:func:`ensemble_budget`).

    ``tasks`` planned, ``to_run`` of them not finished (a resume); ``task_s`` one worker's time per task [s];
    ``workers`` (None: a cluster of unknown size); ``memory_bytes`` at the end of the run [B];
    ``output_bytes`` written [B]; ``available_bytes`` the memory available now [B] (None: unknown);
    ``limit`` the most tasks allowed (None: no bound known) and ``limit_reason`` where it comes from.
    """

    command: str
    tasks: int
    to_run: int
    duration_s: float
    task_s: float
    workers: Optional[int]
    memory_bytes: float
    output_bytes: float
    available_bytes: Optional[float]
    limit: Optional[int]
    limit_reason: str
    lifted: bool

    @property
    def noun(self) -> str:
        return COSTS[self.command].noun

    @property
    def time_s(self) -> Optional[float]:
        """The run's wall time [s] (None: unknown workers)."""
        return None if self.workers is None else self.to_run * self.task_s / self.workers

    @property
    def over(self) -> bool:
        return self.limit is not None and self.tasks > self.limit

    @property
    def lift(self) -> str:
        """How to lift the limit: the flag and the environment variable."""
        env = f"{LIMIT_ENV[self.command]}=N"
        return f"{LIMIT_FLAG[self.command]} N or {env}" if self.command in LIMIT_FLAG else env


def _limit_override(command: str, given: Optional[int]) -> tuple[Optional[int], str]:
    if given is not None:
        if given < 1:
            raise ScenarioError(f"{LIMIT_FLAG[command]}: must be >= 1, got {given}")
        return int(given), LIMIT_FLAG[command]
    name = LIMIT_ENV[command]
    text = os.environ.get(name, "").strip()
    if not text:
        return None, ""
    try:
        value = int(float(text)) if float(text).is_integer() else -1
    except ValueError:
        value = -1
    if value < 1:
        raise ScenarioError(f"{name}: must be a whole number >= 1, got {text!r}")
    return value, name


def ensemble_budget(
    command: str,
    tasks: int,
    *,
    duration_s: float,
    fields: int = 0,
    finished: int = 0,
    workers: Optional[int] = None,
    scheduler: Optional[str] = None,
    max_tasks: Optional[int] = None,
    available_bytes: Optional[float] = -1.0,
) -> EnsembleBudget:
    """The estimate and the limit of ``tasks`` tasks of ``command`` (``"montecarlo"`` | ``"atlas"``).

    Parameters
    ----------
    duration_s : float
        Simulated time per task [s].
    fields : int
        Dispersed fields per sample [-].
    finished : int
        Tasks already finished (a resume): not run again, but held at the end.
    workers, scheduler
        The engine's settings (None: every local core; a scheduler other than ``"local"``: unknown).
    max_tasks : int, optional
        The limit given by the user (``--max-samples``); else the environment's, else this machine's.
    available_bytes : float or None
        The memory available [B] (default: :func:`available_memory_bytes`; None: unknown).
    """
    from cubesat_res.ensemble.engine import default_workers

    cost = COSTS[command]
    n = int(tasks)
    to_run = max(0, n - int(finished))
    task_s = cost.fixed_s + cost.per_day_s * float(duration_s) / _DAY_S
    if scheduler is not None and scheduler != "local":
        n_workers: Optional[int] = None
    else:
        n_workers = int(workers) if workers is not None else default_workers()
    per_task = cost.bytes + cost.bytes_per_field * fields
    memory = BASE_BYTES + n * per_task
    output = cost.fixed_output_bytes + n * (cost.row_bytes + cost.row_bytes_per_field * fields)
    avail = available_memory_bytes() if available_bytes == -1.0 else available_bytes
    override, source = _limit_override(command, max_tasks)
    if override is not None:
        limit: Optional[int] = override
        reason = f"set by {source}"
    else:
        bounds = []
        if avail is not None:
            fits = max(0, math.floor((MEMORY_SHARE * avail - BASE_BYTES) / per_task))
            bounds.append((fits, f"what {MEMORY_SHARE:.0%} of the available memory, {format_bytes(avail)}, holds"))
        if n_workers is not None:
            fits = int(finished) + math.floor(TIME_LIMIT_S * n_workers / task_s)
            bounds.append((fits, f"what runs in {format_duration(TIME_LIMIT_S)} on {_workers(n_workers)}"))
        limit, reason = min(bounds) if bounds else (None, "no bound known")
    return EnsembleBudget(
        command=command,
        tasks=n,
        to_run=to_run,
        duration_s=float(duration_s),
        task_s=task_s,
        workers=n_workers,
        memory_bytes=memory,
        output_bytes=output,
        available_bytes=avail,
        limit=limit,
        limit_reason=reason,
        lifted=override is not None,
    )


def montecarlo_budget(plan: Any, engine: Any = None, *, finished: int = 0, max_samples: Optional[int] = None):
    """:func:`ensemble_budget` of a :class:`~cubesat_res.analysis.montecarlo.run.MonteCarloPlan` on ``engine``
    (an :class:`~cubesat_res.pipelines.ensemble_run.EngineSettings`; None: the local defaults)."""
    return ensemble_budget(
        "montecarlo",
        plan.samples,
        duration_s=plan.duration_s,
        fields=len(plan.dispersions),
        finished=finished,
        workers=getattr(engine, "workers", None),
        scheduler=getattr(engine, "scheduler", None),
        max_tasks=max_samples,
    )


def atlas_budget(plan: Any, engine: Any = None, *, finished: int = 0, max_cells: Optional[int] = None):
    """:func:`ensemble_budget` of an :class:`~cubesat_res.analysis.atlas.cells.AtlasPlan` on ``engine``."""
    return ensemble_budget(
        "atlas",
        plan.n_cells,
        duration_s=plan.duration_s,
        finished=finished,
        workers=getattr(engine, "workers", None),
        scheduler=getattr(engine, "scheduler", None),
        max_tasks=max_cells,
    )


def refuse_over(budget: EnsembleBudget, what: str, source: Optional[str] = None, *, flag: bool = True) -> None:
    """Raise ScenarioError (exit 2: one line with the estimate, the limit and how to lift it) when ``budget``
    is over its limit. ``what`` names the input that set the count (``--samples``, ``monte_carlo.samples``);
    ``flag``: the command has the lifting flag (``check`` has only the environment variable)."""
    if not budget.over:
        return
    n, noun = budget.tasks, budget.noun
    time_s = budget.time_s
    took = f"≈ {format_duration(time_s)} on {_workers(budget.workers)}" if time_s is not None else "an unknown time"
    if budget.lifted:
        lift = f"raise {budget.limit_reason.split()[-1]}"
    else:
        lift = f"lift it with {budget.lift if flag else LIMIT_ENV[budget.command] + '=N'}"
    raise ScenarioError(
        f"{what}: {n} {noun} are over the limit of {budget.limit} here ({budget.limit_reason}): they would take "
        f"{took} (≈ {format_seconds(budget.task_s)} a {noun[:-1]} on one worker) and ≈ "
        f"{format_bytes(budget.memory_bytes)} of memory at the end (available: {_available(budget)}); "
        f"give fewer {noun}, or {lift}",
        source=source,
    )


def budget_lines(budget: EnsembleBudget) -> list[str]:
    """The estimate as ``--dry-run`` prints it: one ``key: value`` line each."""
    cost = COSTS[budget.command]
    time_s = budget.time_s
    lines = [
        f"{budget.noun}: {budget.tasks}"
        + (
            f" ({budget.tasks - budget.to_run} finished, {budget.to_run} to run)"
            if budget.to_run < budget.tasks
            else ""
        )
        + f", {format_duration(budget.duration_s)} simulated each",
        "time: "
        + (
            f"≈ {format_duration(time_s)} on {_workers(budget.workers)}"
            if time_s is not None
            else f"≈ {format_duration(budget.to_run * budget.task_s)} of one worker (the cluster's size is not known)"
        )
        + f" (≈ {format_seconds(budget.task_s)} a {budget.noun[:-1]} on one worker of the reference machine)",
        f"memory: ≈ {format_bytes(budget.memory_bytes)} at the end of the run (available now: {_available(budget)})",
        f"output: ≈ {format_bytes(budget.output_bytes)} ({cost.table} ≈ "
        f"{format_bytes(budget.output_bytes - cost.fixed_output_bytes)})",
    ]
    if budget.limit is None:
        lines.append(f"limit: none known ({budget.limit_reason})")
    else:
        verdict = (
            f"over it: the run would be refused (give fewer {budget.noun}, or lift it with {budget.lift})"
            if budget.over
            else "within it"
        )
        lines.append(f"limit: {budget.limit} {budget.noun} ({budget.limit_reason}); {verdict}")
    return lines


def budget_dict(budget: EnsembleBudget) -> dict:
    """The estimate as ``--dry-run --format json`` prints it (SI units: seconds, bytes)."""
    return dict(
        command=budget.command,
        tasks=budget.tasks,
        to_run=budget.to_run,
        duration_s=budget.duration_s,
        task_s=budget.task_s,
        workers=budget.workers,
        time_s=budget.time_s,
        memory_bytes=budget.memory_bytes,
        available_bytes=budget.available_bytes,
        output_bytes=budget.output_bytes,
        limit=budget.limit,
        limit_reason=budget.limit_reason,
        over_limit=budget.over,
    )


def _workers(n: Optional[int]) -> str:
    return "a cluster" if n is None else f"{n} worker" + ("s" if n != 1 else "")


def _available(budget: EnsembleBudget) -> str:
    return format_bytes(budget.available_bytes) if budget.available_bytes is not None else "unknown"


def format_bytes(n: float) -> str:
    """``1.2 GB`` (decimal units)."""
    for unit, size in (("TB", 1e12), ("GB", 1e9), ("MB", 1e6), ("kB", 1e3)):
        if abs(n) >= size:
            return f"{n / size:.3g} {unit}"
    return f"{n:.0f} B"


def format_seconds(s: float) -> str:
    """``25 ms`` / ``1.4 s``."""
    return f"{s * 1e3:.3g} ms" if s < 1.0 else f"{s:.3g} s"


def format_duration(s: float) -> str:
    """``40 s``, ``12 min``, ``3.5 h``, ``1 day``, ``9.2 days``, ``37 years``."""
    for unit, size in (("year", 365.25 * _DAY_S), ("day", _DAY_S), ("h", 3600.0), ("min", 60.0)):
        if s >= size:
            value = f"{s / size:.3g}"
            return f"{value} {unit}" + ("s" if unit in ("year", "day") and value != "1" else "")
    return f"{s:.3g} s"
