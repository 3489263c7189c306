"""Ensembles at scale: the files, the reading back and the planning of 10⁶–10⁸ samples, and a sample's cost on
a Dask cluster. Prints numbers; asserts nothing. About 3 minutes on 2 cores.

Run from the repository root:  python benchmarks/bench_scale.py [--rows N] [--dask-samples N] [--skip-dask]
[--skip-cli-resume] [--parquet] [--rewrite]

1. ``samples.csv`` at N rows (default 10⁶): N synthetic outcomes of scenarios/montecarlo-samsat-218d.yaml's
   plan (its 7 dispersed fields; values, α max, wall times drawn at random; 2 % with a resonance, 0.5 %
   invalid) written through the real writer (``SamplesCsv.append``, blocks of 10⁴ rows): size, bytes a row,
   write time.
2. ``--resume``'s read of that table (``SamplesCsv.read``, what ``montecarlo --resume`` calls) and the summary
   of its rows (``summarise``: quantiles, P(violation) and its Wilson interval, ratio probabilities,
   sensitivity), each in a fresh process: wall time and peak RSS (and its growth over the process before the
   read); with ``--rewrite`` the rewrite in sample order (``SamplesCsv.rewrite``, what a resume that appended
   does at the end). With ``--parquet`` (needs pyarrow, not a dependency): the same columns as a Parquet file,
   size and read.
3. The whole ``montecarlo --resume`` of the 10⁶ finished rows (nothing left to run: read, summary, charts,
   summary.json), wall time and peak RSS (``--skip-cli-resume`` leaves it out).
4. Planning: peak RSS of ``montecarlo --samples N --dry-run`` for N = 10², 10⁸ (and 10¹¹), of the plan object
   with its task sequence and first batch (in process), a real run of 10² and 10⁸ samples with the limit lifted
   stopped after its first batch (peak RSS), and the refusal of a real start of 10⁸ and 10¹¹ samples (exit
   code, the message, whether a file was made, peak RSS).
5. A dask.distributed LocalCluster of 2 single-threaded worker processes (started here), ``montecarlo
   --scheduler tcp://…`` of 1-day samples of SamSat-218D through the CLI: wall time of a small and a larger
   run on the warm cluster, their difference per sample (the marginal cost, the CLI's start removed), the
   samples' own ``wall_s`` (time inside a worker), peak RSS of each worker, and what that gives for 10⁶
   samples on N cores; the C RK4 day of bench_ensemble_speed.py before and after, to place the cost against
   this host's speed in the same minutes.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import resource
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SCENARIO = ROOT / "scenarios" / "montecarlo-samsat-218d.yaml"
CLI = [sys.executable, "-m", "cubesat_res.cli"]


def _env() -> dict:
    return dict(os.environ, PYTHONPATH=os.pathsep.join([str(ROOT), os.environ.get("PYTHONPATH", "")]))


def _rss_now_mb() -> float:
    with open("/proc/self/status", encoding="ascii") as fh:
        for line in fh:
            if line.startswith("VmRSS:"):
                return float(line.split()[1]) / 1e3
    return math.nan


def _peak_mb() -> float:
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1e3


def _plan(samples: int):
    from cubesat_res.analysis.montecarlo.run import plan_montecarlo
    from cubesat_res.config import load_scenario

    return plan_montecarlo(load_scenario(SCENARIO), str(SCENARIO), samples=samples)


def _timed_subprocess(argv) -> tuple[float, int, str, str]:
    """(wall [s], exit code, stdout, stderr)."""
    t = time.perf_counter()
    p = subprocess.run(argv, capture_output=True, text=True, env=_env())
    return time.perf_counter() - t, p.returncode, p.stdout, p.stderr


def _measured(argv) -> dict:
    """Run ``argv`` under this script's ``--child rusage`` wrapper: wall, exit code, peak RSS, output."""
    wall, rc, out, err = _timed_subprocess([sys.executable, __file__, "--child", "rusage", "--", *argv])
    lines = err.rstrip("\n").split("\n")
    stats = json.loads(lines[-1])
    return dict(wall_s=wall, rc=stats["rc"], peak_mb=stats["peak_mb"], stdout=out, stderr="\n".join(lines[:-1]))


def _child(args) -> None:
    what = args.child
    if what == "rusage":  # run a command, report its exit code and peak RSS (os.wait4: that child only)
        argv = args.rest[1:] if args.rest and args.rest[0] == "--" else args.rest
        p = subprocess.Popen(argv, env=_env())
        _, status, usage = os.wait4(p.pid, 0)
        rc = os.waitstatus_to_exitcode(status)
        print(json.dumps(dict(rc=rc, peak_mb=usage.ru_maxrss / 1e3)), file=sys.stderr)
        return
    folder = Path(args.folder)
    if what == "write":
        print(json.dumps(_write_rows(folder, args.rows)))
    elif what == "read":
        print(json.dumps(_read_rows(folder, args.rows)))
    elif what == "rewrite":
        print(json.dumps(_rewrite(folder, args.rows)))
    elif what == "parquet":
        print(json.dumps(_parquet(folder, args.rows)))
    elif what == "plan":
        print(json.dumps(_plan_memory(args.rows)))


def _write_rows(folder: Path, n: int) -> dict:
    """[1] n synthetic outcomes through SamplesCsv.append; the file's size."""
    import numpy as np

    from cubesat_res.analysis.montecarlo.run import SampleOutcome
    from cubesat_res.outputs.reports import montecarlo as mcf

    plan = _plan(n)
    folder.mkdir(parents=True, exist_ok=True)
    table = mcf.outcome_table(folder, plan)
    mcf.write_manifest(folder, plan)
    table.start()
    rng = np.random.default_rng(27)
    block = 10_000
    t_make = t_write = 0.0
    for a in range(0, n, block):
        t0 = time.perf_counter()
        m = min(block, n - a)
        vals = np.column_stack(
            [
                rng.uniform(0.2, 1.5, m),
                rng.normal(0.0, 0.1, m),
                rng.uniform(0.0, 40.0, m),
                rng.uniform(0.0, 360.0, m),
                rng.uniform(0.03, 0.05, m),
                rng.lognormal(0.0, 0.15, m),
                rng.choice([300.0, 320.0, 340.0], m),
            ]
        ).tolist()
        amax = np.radians(rng.uniform(10.0, 120.0, m)).tolist()
        u = rng.random(m).tolist()
        wall = rng.uniform(0.015, 0.04, m).tolist()
        end = (rng.uniform(295.0, 339.0, m) * 1e3).tolist()
        outs = []
        for k in range(m):
            values = dict(zip(plan.paths, vals[k]))
            if u[k] < 0.005:
                outs.append(
                    SampleOutcome(a + k, values, False, reason="orbit.altitude_km: below the floor", wall_s=wall[k])
                )
                continue
            res = (("1:1", "forward"),) if u[k] > 0.98 else ()
            violated = amax[k] > math.radians(90.0)
            outs.append(
                SampleOutcome(
                    index=a + k,
                    values=values,
                    valid=True,
                    alpha_max_rad=amax[k],
                    t_exceed_s=u[k] * 86400.0 if violated else math.nan,
                    violated=violated,
                    precession_start="reverse" if u[k] < 0.6 else "forward",
                    resonances=res,
                    resonance_t_s=u[k] * 1e4 if res else math.nan,
                    resonance_altitude_m=end[k] if res else math.nan,
                    end_altitude_m=end[k],
                    wall_s=wall[k],
                )
            )
        t1 = time.perf_counter()
        table.append(outs)
        t_write += time.perf_counter() - t1
        t_make += t1 - t0
    size = table.path.stat().st_size
    return dict(rows=n, bytes=size, bytes_per_row=size / n, write_s=t_write, make_s=t_make)


def _read_rows(folder: Path, n: int) -> dict:
    """[2] SamplesCsv.read of the table (wall, peak RSS, growth), then the summary of the rows read back
    (montecarlo_result, what the command makes: wall, and the peak it adds)."""
    from cubesat_res.analysis.montecarlo.summary import montecarlo_result
    from cubesat_res.outputs.reports import montecarlo as mcf
    from cubesat_res.units import DEG_PER_RAD

    plan = _plan(n)
    table = mcf.outcome_table(folder, plan)
    before = _rss_now_mb()
    t = time.perf_counter()
    out = table.read()
    wall = time.perf_counter() - t
    peak_read, held = _peak_mb(), _rss_now_mb()
    t = time.perf_counter()
    s = montecarlo_result(plan, out).summary
    wall_summary = time.perf_counter() - t
    return dict(
        rows=len(out),
        read_s=wall,
        peak_mb=peak_read,
        rss_before_mb=before,
        rss_held_mb=held,
        in_order=table.in_task_order,
        summary_s=wall_summary,
        summary_peak_mb=_peak_mb(),
        p_violation=s.p_violation,
        ci95=list(s.p_violation_ci95),
        quantiles_deg={k: v * DEG_PER_RAD for k, v in s.alpha_max_quantiles_rad.items()},
    )


def _rewrite(folder: Path, n: int) -> dict:
    """[2] SamplesCsv.rewrite of the rows read back (a copy of the table, in sample order)."""
    from cubesat_res.outputs.reports import montecarlo as mcf

    plan = _plan(n)
    out = mcf.outcome_table(folder, plan).read()
    copy = mcf.SamplesCsv(folder / "rewritten.csv", plan.paths, plan.loop_off)
    before = _rss_now_mb()
    t = time.perf_counter()
    copy.rewrite(out)
    wall = time.perf_counter() - t
    import filecmp

    same = filecmp.cmp(copy.path, folder / "samples.csv", shallow=False)
    copy.path.unlink()
    return dict(rewrite_s=wall, peak_mb=_peak_mb(), rss_before_mb=before, identical=same)


def _parquet(folder: Path, n: int) -> dict:
    """[2] the columns as Parquet (pyarrow): size, write and read times, read's peak RSS, equal columns."""
    import numpy as np
    import pyarrow as pa
    import pyarrow.parquet as pq

    from cubesat_res.outputs.reports import montecarlo as mcf

    plan = _plan(n)
    cols = mcf.outcome_table(folder, plan).read()
    table = pa.table(
        {
            "sample": cols.indices,
            **{p: cols.values[:, j] for j, p in enumerate(cols.paths)},
            "valid": cols.valid,
            "alpha_max_rad": cols.alpha_max_rad,
            "t_exceed_s": cols.t_exceed_s,
            "violated": cols.violated,
            "precession_start": pa.array(cols.precession_start).dictionary_encode(),
            "resonances": pa.array([";".join(f"{a} {b}" for a, b in r) for r in cols.resonances]).dictionary_encode(),
            "resonance_t_s": cols.resonance_t_s,
            "resonance_altitude_m": cols.resonance_altitude_m,
            "end_altitude_m": cols.end_altitude_m,
            "wall_s": cols.wall_s,
            "invalid_reason": pa.array(cols.reason).dictionary_encode(),
        }
    )
    path = folder / "samples.parquet"
    t = time.perf_counter()
    pq.write_table(table, path)
    t_write = time.perf_counter() - t
    del table
    before = _rss_now_mb()
    t = time.perf_counter()
    back = pq.read_table(path)
    amax = back.column("alpha_max_rad").to_numpy()
    t_read = time.perf_counter() - t
    size = path.stat().st_size
    path.unlink()
    return dict(
        bytes=size,
        write_s=t_write,
        read_s=t_read,
        peak_mb=_peak_mb(),
        rss_before_mb=before,
        equal=bool(np.array_equal(amax, cols.alpha_max_rad, equal_nan=True)),
        pyarrow=pa.__version__,
    )


def _plan_memory(n: int) -> dict:
    """[4] the plan of n samples, its task sequence and first batch, in this process."""
    before = _rss_now_mb()
    t = time.perf_counter()
    plan = _plan(n)
    tasks = plan.tasks(0, plan.samples)
    first = tasks[0:32]
    wall = time.perf_counter() - t
    return dict(
        samples=plan.samples,
        tasks=len(tasks),
        first_batch=len(first),
        plan_s=wall,
        rss_before_mb=before,
        rss_after_mb=_rss_now_mb(),
        peak_mb=_peak_mb(),
    )


def _child_json(what: str, folder: Path, rows: int, extra=()) -> dict:
    argv = [sys.executable, __file__, "--child", what, "--folder", str(folder), "--rows", str(rows), *extra]
    p = subprocess.run(argv, capture_output=True, text=True, env=_env())
    if p.returncode != 0:
        raise SystemExit(f"child {what} failed:\n{p.stderr}")
    return json.loads(p.stdout.strip().splitlines()[-1])


def files_at_scale(tmp: Path, n: int, parquet: bool, cli_resume: bool, rewrite: bool) -> None:
    folder = tmp / f"rows-{n}"
    w = _child_json("write", folder, n)
    print(
        f"[1] samples.csv at {n} rows (7 dispersed fields, synthetic outcomes, SamplesCsv.append in blocks of 10^4): "
        f"{w['bytes'] / 1e6:.1f} MB = {w['bytes_per_row']:.0f} B a row; writing {w['write_s']:.1f} s "
        f"({w['write_s'] / n * 1e6:.1f} us a row; making the outcomes {w['make_s']:.1f} s)"
    )
    r = _child_json("read", folder, n)
    print(
        f"[2] --resume's read (SamplesCsv.read, fresh process) of {r['rows']} rows: {r['read_s']:.2f} s, "
        f"peak RSS {r['peak_mb']:.0f} MB ({r['peak_mb'] - r['rss_before_mb']:.0f} MB over the "
        f"{r['rss_before_mb']:.0f} MB before the read; the columns held after it: "
        f"{r['rss_held_mb'] - r['rss_before_mb']:.0f} MB); in sample order: {r['in_order']}"
    )
    q = ", ".join(f"{k} {v:.4f}" for k, v in r["quantiles_deg"].items())
    print(
        f"[2] summary (montecarlo_result: exact quantiles, P(violation), Wilson interval, ratios, sensitivity of 7 "
        f"fields) of the {r['rows']} rows read: {r['summary_s']:.2f} s, peak RSS {r['summary_peak_mb']:.0f} MB "
        f"(+{max(0.0, r['summary_peak_mb'] - r['peak_mb']):.0f} MB over the read's peak); "
        f"P = {r['p_violation']:.6f} [{r['ci95'][0]:.6f}, {r['ci95'][1]:.6f}]; alpha max {q} deg"
    )
    if rewrite:
        rw = _child_json("rewrite", folder, n)
        print(
            f"[2] rewrite in sample order (SamplesCsv.rewrite of the rows read back): {rw['rewrite_s']:.1f} s, "
            f"peak RSS {rw['peak_mb']:.0f} MB; the bytes identical to the table: {rw['identical']}"
        )
    if parquet:
        try:
            pqr = _child_json("parquet", folder, n)
        except SystemExit as exc:
            print(f"[2] Parquet: not measured ({str(exc).strip().splitlines()[-1]})")
        else:
            print(
                f"[2] the same columns as Parquet (pyarrow {pqr['pyarrow']}, default snappy, dictionary-encoded "
                f"strings): {pqr['bytes'] / 1e6:.1f} MB, write {pqr['write_s']:.2f} s, read to numpy "
                f"{pqr['read_s']:.2f} s, peak RSS {pqr['peak_mb']:.0f} MB ({pqr['peak_mb'] - pqr['rss_before_mb']:.0f} "
                f"MB over the process before the read); alpha max equal: {pqr['equal']}"
            )
    if cli_resume:
        m = _measured(
            [
                *CLI,
                "montecarlo",
                str(SCENARIO),
                "-n",
                str(n),
                "--resume",
                "--out",
                str(folder),
                "-q",
                "--format",
                "json",
            ]
        )
        pngs = sorted(p.name for p in folder.glob("*.png"))
        ok = m["rc"] == 0
        doc = json.loads(m["stdout"]) if ok else {}
        print(
            f"[3] montecarlo --resume of the {n} finished rows (nothing to run; read, summary, {len(pngs)} PNGs, "
            f"summary.json): {m['wall_s']:.1f} s wall, exit {m['rc']}, peak RSS {m['peak_mb']:.0f} MB"
            + (f"; summary counts {doc.get('counts')}" if ok else f"; stderr: {m['stderr'][-300:]}")
        )
    shutil.rmtree(folder, ignore_errors=True)


def planning(tmp: Path) -> None:
    for n in (100, 10**8, 10**11):
        m = _measured([*CLI, "montecarlo", str(SCENARIO), "-n", str(n), "--dry-run", "--out", str(tmp / "dry")])
        lines = [ln for ln in m["stdout"].splitlines() if ln.startswith(("time:", "memory:", "output:", "limit:"))]
        print(
            f"[4] montecarlo -n {n:.0e} --dry-run: {m['wall_s']:.2f} s, exit {m['rc']}, peak RSS {m['peak_mb']:.0f} MB"
        )
        for ln in lines:
            print(f"      {ln}")
    for n in (100, 10**8):
        p = _child_json("plan", tmp, n)
        print(
            f"[4] the plan of {n:.0e} samples in process (plan_montecarlo, plan.tasks(0, N), its first batch of "
            f"{p['first_batch']}): {p['plan_s']:.2f} s, RSS {p['rss_before_mb']:.0f} -> {p['rss_after_mb']:.0f} MB, "
            f"peak {p['peak_mb']:.0f} MB"
        )
    for n in (100, 10**8):
        f = first_batch(tmp, n)
        print(
            f"[4] a real run of {n:.0e} samples, --max-samples {n:.0e} -j 1, stopped by SIGTERM once its first batch "
            f"({f['rows']} rows) was in samples.csv ({f['wall_s']:.1f} s): exit {f['rc']}, peak RSS {f['peak_mb']:.0f} MB"
        )
    for n in (10**8, 10**11):
        out = tmp / f"start-{n}"
        m = _measured([*CLI, "montecarlo", str(SCENARIO), "-n", str(n), "--out", str(out), "-q", "--no-plots"])
        msg = m["stderr"].strip().splitlines()
        print(
            f"[4] a real start of {n:.0e} samples: exit {m['rc']} after {m['wall_s']:.2f} s, peak RSS "
            f"{m['peak_mb']:.0f} MB, --out made: {out.exists()}; {len(msg)} line(s) on stderr:"
        )
        for ln in msg[-2:]:
            print(f"      {ln}")


def _c_day(tmp: Path):
    """The C RK4 day of benchmarks/bench_ensemble_speed.py (the Fig. 7 satellite), built here; None without a
    C compiler. Its CPU time anchors a sample's cost to this host's speed in the same minutes."""
    sys.path.insert(0, str(Path(__file__).parent))
    try:
        from bench_ensemble_speed import CDay

        from cubesat_res.analysis.simulate.run import build_setup
        from cubesat_res.config import load_scenario

        setup = build_setup(load_scenario(ROOT / "scenarios" / "fig07-reverse-3-4.yaml"))
        return CDay(tmp, setup.params, setup.y0)
    except (SystemExit, OSError, subprocess.CalledProcessError) as exc:
        print(f"[5] the C RK4 day is not built ({exc}): no anchor")
        return None


def first_batch(tmp: Path, n: int) -> dict:
    """[4] a real run of ``n`` samples with the limit lifted (``--max-samples n``, one worker), stopped by SIGTERM
    once its first batch is in samples.csv: wall to that batch, exit code, peak RSS (os.wait4: that process)."""
    import signal

    out = tmp / f"first-{n}"
    argv = [*CLI, "montecarlo", str(SCENARIO), "-n", str(n), "--max-samples", str(n), "-j", "1"]
    t = time.perf_counter()
    p = subprocess.Popen(
        [*argv, "--out", str(out), "-q", "--no-plots"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=_env()
    )
    table = out / "samples.csv"
    while p.poll() is None:
        if table.exists() and table.read_bytes().count(b"\n") > 1:
            break
        time.sleep(0.05)
    wall = time.perf_counter() - t
    if p.poll() is None:
        os.kill(p.pid, signal.SIGTERM)
    _, status, usage = os.wait4(p.pid, 0)
    p.returncode = os.waitstatus_to_exitcode(status)
    rows = table.read_bytes().count(b"\n") - 1 if table.exists() else 0
    shutil.rmtree(out, ignore_errors=True)
    return dict(wall_s=wall, rc=p.returncode, peak_mb=usage.ru_maxrss / 1e3, rows=rows)


def dask_cluster(tmp: Path, n_small: int, n_large: int) -> None:
    import logging

    from distributed import Client, LocalCluster

    cday = _c_day(tmp)
    c_before = cday.run(repeats=3)[1] if cday is not None else math.nan

    t = time.perf_counter()
    cluster = LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None, silence_logs=logging.ERROR
    )
    client = Client(cluster)
    t_start = time.perf_counter() - t
    address = cluster.scheduler_address
    try:
        runs = {}
        for n in (n_small, n_small, n_large):  # the first run warms the workers (numba's cache loaded once each)
            out = tmp / f"dask-{n}-{len(runs)}"
            t = time.perf_counter()
            p = subprocess.run(
                [*CLI, "montecarlo", str(SCENARIO), "-n", str(n), "--scheduler", address, "--out", str(out)]
                + ["-q", "--no-plots"],
                capture_output=True,
                text=True,
                env=_env(),
            )
            wall = time.perf_counter() - t
            if p.returncode != 0:
                print(f"[5] montecarlo --scheduler {address} -n {n}: exit {p.returncode}: {p.stderr[-400:]}")
                return
            import csv

            with open(out / "samples.csv", newline="", encoding="utf-8") as fh:
                walls = [float(r["wall_s"]) for r in csv.DictReader(fh)]
            runs[len(runs)] = (n, wall, walls)
            shutil.rmtree(out, ignore_errors=True)
        peaks = client.run(lambda: resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1e3)
        rss = client.run(_rss_now_mb)
    finally:
        client.close()
        cluster.close()
    c_after = cday.run(repeats=3)[1] if cday is not None else math.nan
    (n0, w0, _), (n1, w1, _), (n2, w2, walls2) = runs[0], runs[1], runs[2]
    marginal = (w2 - w1) / (n2 - n1)  # wall per sample on 2 workers
    per_worker = 2 * marginal
    inside = sum(walls2) / len(walls2)
    print(
        f"[5] LocalCluster of 2 single-threaded worker processes (started in {t_start:.1f} s) at {address}, "
        f"montecarlo --scheduler tcp://… of 1-day SamSat-218D samples through the CLI: {n0} samples {w0:.1f} s "
        f"(cold workers), {n1} samples {w1:.1f} s, {n2} samples {w2:.1f} s (warm)"
    )
    print(
        f"[5] marginal cost ({n2} against {n1}, the CLI's start removed): {marginal * 1e3:.1f} ms wall a sample "
        f"on 2 workers = {per_worker * 1e3:.1f} ms of one worker; inside a worker (samples.csv wall_s, mean of "
        f"{len(walls2)}): {inside * 1e3:.1f} ms"
    )
    c_day = 0.5 * (c_before + c_after)
    print(
        f"[5] the C RK4 day (benchmarks/rk4_day.c, best of 3) before and after: {c_before * 1e3:.1f} and "
        f"{c_after * 1e3:.1f} ms CPU; a sample on a worker = {per_worker / c_day:.2f}x the C day "
        f"(with the two C loops' mean)"
    )
    print(
        "[5] memory per worker: peak RSS "
        + ", ".join(f"{v:.0f}" for v in peaks.values())
        + " MB, now "
        + ", ".join(f"{v:.0f}" for v in rss.values())
        + " MB"
    )
    for cores in (2, 16, 64, 256):
        print(
            f"      10^6 samples on {cores} worker processes at {per_worker * 1e3:.1f} ms each: "
            f"{1e6 * per_worker / cores / 3600:.2f} h"
        )


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--rows", type=int, default=10**6, help="rows of the table of [1]-[3] (default 10^6)")
    ap.add_argument("--dask-samples", type=int, default=300, help="samples of the larger Dask run (default 300)")
    ap.add_argument("--skip-dask", action="store_true")
    ap.add_argument("--skip-files", action="store_true")
    ap.add_argument("--skip-planning", action="store_true")
    ap.add_argument("--skip-cli-resume", action="store_true")
    ap.add_argument("--parquet", action="store_true", help="measure the table as Parquet too (needs pyarrow)")
    ap.add_argument("--rewrite", action="store_true", help="time the rewrite of the table in sample order (≈ 1 min)")
    ap.add_argument("--child", help=argparse.SUPPRESS)
    ap.add_argument("--folder", help=argparse.SUPPRESS)
    ap.add_argument("rest", nargs=argparse.REMAINDER, help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.child:
        _child(args)
        return
    load = os.getloadavg()[0]
    print(f"bench_scale: {time.strftime('%Y-%m-%d %H:%M')}, {os.cpu_count()} cores, load average {load:.2f}")
    with tempfile.TemporaryDirectory(prefix="bench-scale-") as d:
        tmp = Path(d)
        if not args.skip_files:
            files_at_scale(tmp, args.rows, args.parquet, not args.skip_cli_resume, args.rewrite)
        if not args.skip_planning:
            planning(tmp)
        if not args.skip_dask:
            dask_cluster(tmp, max(20, args.dask_samples // 3), args.dask_samples)


if __name__ == "__main__":
    main()
