"""Speed of a sample and of the ensemble, measured paired against a plain C loop in the same run.

Run from the repository root:  python benchmarks/bench_ensemble_speed.py [--quick] [--samples-1e4]
(``--big N --only-big``: only [6], with N samples)

Timings on a shared machine are noisy, so every time is given against a reference measured in the
same minutes: ``benchmarks/rk4_day.c``, a fixed-step (0.5 s) RK4 loop of the same spatial model,
built here with gcc (or $CC). Counts (RHS evaluations, rejected steps) are deterministic.

1. One Fig. 7 day (scenarios/fig07-reverse-3-4*.yaml) with the compiled DOP853 loop, kinks located
   (the default) and integrated across (``locate_kinks=False``): RHS evaluations, accepted and
   rejected steps, kink restarts, CPU time against the C day (interleaved, best of N each).
2. Accuracy: α over the first 5 000 s against an rtol 1e-12 reference (both paths).
3. Per-sample cost of the dispersed SamSat-218D case (scenarios/montecarlo-samsat-218d.yaml with a
   transverse-rate dispersion on z as well), 1-day samples, decay on: CPU per sample-day against
   the C day, split into integration, derived angles, detection, validation and setup, and the rest.
4. Same answers: the same samples with kinks integrated across (the former path) and at rtol 1e-11;
   α max differences against the spread of the tolerance, and P(α > limit) of each.
5. Scaling: 2 workers against 1 (wall, start-up included and removed), against the two-process
   scaling of the C loop measured in the same run.
6. (--samples-1e4) 10⁴ one-day samples on 2 workers through the CLI: wall time, samples/s and peak
   RSS of parent and workers, with a 10³ run for the linearity of the cost.
7. (with 6) The files at 10⁵ finished rows: ``montecarlo --resume`` with summary and charts.
8. A cluster started with Dask's own CLIs (``dask scheduler``, two ``dask worker``): ``montecarlo
   --scheduler tcp://…`` against the local 2-worker pool on the same samples, rows compared.
9. (``--along-orbit``, or ``--only-along-orbit``) The Fig. 7 day in NRLMSIS along the orbit
   (scenarios/fig07-along-orbit-nrlmsis.yaml for a day): the table's set-up cost (cold, cached) and the day's CPU
   against the C day, interleaved with the 1-D Fig. 7 day.
10. (``--magnetic``, or ``--only-magnetic``) The Fig. 7 day with a 0.01 A·m² residual dipole along body z, the field
   IGRF-14 tabulated along the orbit (the default) and the tilted dipole, against the C day and the day without
   magnetic elements, interleaved (issue 25: with a dipole ≤ 0.5× the C day).
"""

from __future__ import annotations

import argparse
import functools
import json
import math
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
FIG07 = sorted((ROOT / "scenarios").glob("fig07-reverse-3-4*.yaml"))
MC = ROOT / "scenarios" / "montecarlo-samsat-218d.yaml"
C_SRC = Path(__file__).with_name("rk4_day.c")
DAY_S = 86400.0


# ----------------------------------------------------------------------------------------------
# the C reference
# ----------------------------------------------------------------------------------------------
class CDay:
    """The C RK4 loop on one setup: build once, run as a subprocess, read its CPU time."""

    def __init__(self, tmp: Path, params, y0):
        cc = os.environ.get("CC") or shutil.which("gcc") or shutil.which("cc")
        if cc is None:
            raise SystemExit("no C compiler (gcc/cc or $CC): the C reference cannot be built")
        self.exe = tmp / "rk4_day"
        subprocess.run([cc, "-O2", "-o", str(self.exe), str(C_SRC), "-lm"], check=True)
        self.p, self.y0 = tmp / "p.bin", tmp / "y0.bin"
        np.ascontiguousarray(params, dtype=float).tofile(self.p)
        np.ascontiguousarray(y0, dtype=float).tofile(self.y0)

    def popen(self, duration_s=DAY_S, repeats=1):
        return subprocess.Popen(
            [str(self.exe), str(self.p), str(self.y0), repr(duration_s), "0.5", str(repeats)],
            stdout=subprocess.PIPE,
            text=True,
        )

    @staticmethod
    def parse(proc):
        out = proc.communicate()[0].split("\n")
        y = np.array([float(v) for v in out[:9]])
        cpu = float(next(ln for ln in out if ln.startswith("cpu_s_per_run")).split()[1])
        return y, cpu

    def run(self, duration_s=DAY_S, repeats=1):
        """(final state, CPU seconds per run: the best of ``repeats``)."""
        return self.parse(self.popen(duration_s, repeats))


# ----------------------------------------------------------------------------------------------
def _alpha(y):
    from cubesat_res.models.frames import euler_from_quat

    return euler_from_quat(y[:, :4])[1]


def _cpu(fn):
    c = time.process_time()
    out = fn()
    return time.process_time() - c, out


def fig07_day(cday, setup, repeats):
    """[1]: counts and CPU of one day, kinks located and not, interleaved with the C day."""
    from cubesat_res.numerics.integrate import integrate_dopri853

    kw = dict(
        rtol=setup.rtol,
        atol=setup.atol,
        output_step_s=setup.output_step_s,
        floor_altitude_m=setup.floor_altitude_m,
        chunk_s=20000.0,
    )
    runs = {True: [], False: []}
    c_cpu = []
    res = {}
    for _ in range(repeats):
        c_cpu.append(cday.run()[1])
        for loc in (True, False):
            cpu, r = _cpu(lambda: integrate_dopri853(setup.params, setup.y0, 0.0, DAY_S, locate_kinks=loc, **kw))
            runs[loc].append(cpu)
            res[loc] = r
    c_best = min(c_cpu)
    print(
        f"[1] C RK4 day (0.5 s, {int(4 * DAY_S / 0.5)} RHS): CPU {c_best * 1e3:.1f} ms (best of {repeats}; "
        f"median {statistics.median(c_cpu) * 1e3:.1f} ms)"
    )
    for loc in (True, False):
        r = res[loc]
        trial = r.n_steps + r.n_rejected
        best = min(runs[loc])
        print(
            f"    {setup.name} day, DOP853 rtol {setup.rtol:g}, kinks {'located' if loc else 'crossed'}: "
            f"{r.n_rhs / 1e3:.1f} k RHS, {r.n_steps} steps, {r.n_rejected} rejected "
            f"({r.n_rejected / trial:.1%} of trial steps), {r.n_kinks} kink restarts; CPU {best * 1e3:.1f} ms "
            f"= {best / c_best:.2f}x the C day (median ratio "
            f"{statistics.median(runs[loc]) / statistics.median(c_cpu):.2f})"
        )
    return res


def _interleaved_days(cday, cases, repeats):
    """One day of each set-up in ``cases`` ({name: SimulationSetup}) and the C day, interleaved ``repeats`` times:
    the C day's CPU times, each case's CPU times and its last integration result."""
    from cubesat_res.numerics.integrate import integrate_dopri853

    def kw(s):
        return dict(rtol=s.rtol, atol=s.atol, output_step_s=s.output_step_s, floor_altitude_m=s.floor_altitude_m)

    for s in cases.values():
        integrate_dopri853(s.params, s.y0, 0.0, 100.0)  # JIT cache load
    c_cpu, cpu, res = [], {k: [] for k in cases}, {}
    for _ in range(repeats):
        c_cpu.append(cday.run()[1])
        for name, s in cases.items():
            c, r = _cpu(lambda s=s: integrate_dopri853(s.params, s.y0, 0.0, DAY_S, chunk_s=20000.0, **kw(s)))
            cpu[name].append(c)
            res[name] = r
    return c_cpu, cpu, res


def fig07_along_orbit_day(cday, setup_1d, repeats):
    """[9]: the Fig. 7 day with NRLMSIS along the orbit against the C day and the 1-D day, interleaved."""
    from cubesat_res.analysis.simulate import run as sm
    from cubesat_res.config import load_scenario, with_overrides
    from cubesat_res.models.dynamics import P_RHO_ORBIT

    sc = with_overrides(
        load_scenario(ROOT / "scenarios" / "fig07-along-orbit-nrlmsis.yaml"), {"simulation.duration_s": DAY_S}, "day"
    )
    from cubesat_res.analysis.simulate import inputs as sm_inputs

    sm_inputs._ORBIT_TABLES.clear()
    t = time.perf_counter()
    along = sm.build_setup(sc)
    cold = time.perf_counter() - t
    t = time.perf_counter()
    sm.build_setup(with_overrides(sc, {"environment.atmosphere.density_scale": 1.1}, "scaled"))
    cached = time.perf_counter() - t
    k = int(along.params[P_RHO_ORBIT])
    n_t, n_h, n_u = (int(v) for v in along.params[k + 5 : k + 8])
    print(
        f"[9] along the orbit: table {n_t} x {n_h} x {n_u} nodes; set-up {cold * 1e3:.0f} ms cold (with the table), "
        f"{cached * 1e3:.0f} ms with the table cached (another density scale)"
    )

    c_cpu, cpu, res = _interleaved_days(cday, {"1-D": setup_1d, "along": along}, repeats)
    c_best = min(c_cpu)
    print(
        f"    C RK4 day: CPU {c_best * 1e3:.1f} ms (best of {repeats}; median {statistics.median(c_cpu) * 1e3:.1f} ms)"
    )
    for name, r in res.items():
        best = min(cpu[name])
        print(
            f"    {name} day: {r.n_rhs / 1e3:.1f} k RHS, {r.n_steps} steps, {r.n_rejected} rejected; CPU "
            f"{best * 1e3:.1f} ms = {best / c_best:.2f}x the C day (median ratio "
            f"{statistics.median(cpu[name]) / statistics.median(c_cpu):.2f})"
        )


def fig07_magnetic_day(cday, setup_plain, repeats):
    """[10]: the Fig. 7 day with a residual dipole (IGRF and dipole field) against the C day, interleaved."""
    from cubesat_res.analysis.simulate import run as sm
    from cubesat_res.config import load_scenario, with_overrides

    base = load_scenario(ROOT / "scenarios" / "fig07-reverse-3-4.yaml")
    dipole = {"satellite.magnetic": {"residual_dipole_Am2": {"x": 0.0, "y": 0.0, "z": 0.01}}}
    cases = {
        "no magnetic elements": setup_plain,
        "dipole, IGRF-14 tabulated": sm.build_setup(with_overrides(base, dipole, "igrf"), duration_s=DAY_S),
        "dipole, dipole field": sm.build_setup(
            with_overrides(base, {**dipole, "environment.magnetic_field": {"model": "dipole"}}, "dip"), duration_s=DAY_S
        ),
    }

    c_cpu, cpu, res = _interleaved_days(cday, cases, repeats)
    c_best = min(c_cpu)
    print(
        f"[10] magnetic torques: C RK4 day CPU {c_best * 1e3:.1f} ms (best of {repeats}; "
        f"median {statistics.median(c_cpu) * 1e3:.1f} ms)"
    )
    for name, r in res.items():
        best = min(cpu[name])
        ratios = [a / b for a, b in zip(cpu[name], c_cpu)]
        print(
            f"    {name}: {r.n_rhs / 1e3:.1f} k RHS, {r.n_steps} steps; CPU {best * 1e3:.1f} ms = "
            f"{best / c_best:.2f}x the C day (paired median ratio {statistics.median(ratios):.2f})"
        )


def fig07_counts_other(paths):
    from cubesat_res.analysis.simulate.run import build_setup
    from cubesat_res.config import load_scenario
    from cubesat_res.numerics.integrate import integrate_dopri853

    for path in paths:
        st = build_setup(load_scenario(path), duration_s=DAY_S)
        line = []
        for loc in (True, False):
            r = integrate_dopri853(
                st.params,
                st.y0,
                0.0,
                DAY_S,
                rtol=st.rtol,
                atol=st.atol,
                output_step_s=st.output_step_s,
                floor_altitude_m=st.floor_altitude_m,
                locate_kinks=loc,
            )
            line.append(
                f"{'located' if loc else 'crossed'} {r.n_rhs / 1e3:.1f} k RHS, "
                f"{r.n_rejected / (r.n_steps + r.n_rejected):.1%} rejected"
            )
        print(f"    {path.name}: " + "; ".join(line))


def accuracy(setup, cday):
    """[2]: α over 0…5000 s against rtol 1e-12 references (both paths), and the C loop's α there."""
    from cubesat_res.numerics.integrate import integrate_dopri853

    kw = dict(output_step_s=setup.output_step_s)
    refs = {
        loc: _alpha(
            integrate_dopri853(setup.params, setup.y0, 0.0, 5000.0, rtol=1e-12, atol=1e-15, locate_kinks=loc, **kw).y
        )
        for loc in (True, False)
    }
    print(
        f"[2] rtol 1e-12 references, located vs crossed: max |Δα| {math.degrees(np.max(np.abs(refs[True] - refs[False]))):.2e} deg"
    )
    for loc in (True, False):
        a = _alpha(
            integrate_dopri853(
                setup.params, setup.y0, 0.0, 5000.0, rtol=setup.rtol, atol=setup.atol, locate_kinks=loc, **kw
            ).y
        )
        errs = [math.degrees(float(np.max(np.abs(a - refs[k])))) for k in (True, False)]
        print(
            f"    rtol {setup.rtol:g}, kinks {'located' if loc else 'crossed'}: max |α − α_ref| over 5000 s "
            f"{errs[0]:.2e} deg (located ref), {errs[1]:.2e} deg (crossed ref)   target <= 1.4e-4 deg"
        )
    y_c, _ = cday.run(5000.0)
    print(
        f"    C RK4 (0.5 s) α(5000 s) − reference: {math.degrees(float(_alpha(y_c[None, :])[0] - refs[True][-1])):.2e} deg "
        "(the same model)"
    )


# ----------------------------------------------------------------------------------------------
# the dispersed montecarlo case
# ----------------------------------------------------------------------------------------------
def dispersed_plan(tmp: Path, samples: int, duration_s: float = DAY_S, rtol=None):
    """SamSat-218D with the deployer's dispersions, transverse rates on y and z (σ 0.1 °/s)."""
    from cubesat_res.analysis.montecarlo.run import plan_montecarlo
    from cubesat_res.config import load_scenario

    text = MC.read_text().replace("../configs/", str(ROOT / "configs") + "/")
    extra = "  initial_state.rates_deg_s.z: {normal: {mean: 0.0, sd: 0.1}}\n"
    text = text.replace(
        "dispersions:                  # dotted paths into this scenario -> distribution\n", "dispersions:\n" + extra
    )
    text = text.replace("duration_s: 86400           # default", f"duration_s: {duration_s:g}  # default")
    if rtol is not None:
        text = text.replace(
            "simulation: {duration_s: 86400, output_step_s: 5}",
            f"simulation: {{duration_s: 86400, output_step_s: 5, rtol: {rtol:g}}}",
        )
    path = tmp / f"mc-{samples}-{duration_s:g}-{rtol}.yaml"
    path.write_text(text)
    return plan_montecarlo(load_scenario(path), str(path), samples=samples), path


class _Counting:
    """The integrator wrapped to count RHS evaluations and to take ``locate_kinks``."""

    def __init__(self, locate=True):
        from cubesat_res.numerics import integrate

        self.fn = functools.partial(integrate.integrate_dopri853, locate_kinks=locate)
        self.n_rhs = self.n_rej = self.n_trial = 0
        self.wall = 0.0

    def __call__(self, *a, **kw):
        r = self.fn(*a, **kw)
        self.n_rhs += r.n_rhs
        self.n_rej += r.n_rejected
        self.n_trial += r.n_steps + r.n_rejected
        self.wall += r.wall_s
        return r

    def __enter__(self):
        from cubesat_res.numerics import integrate

        self.saved = integrate.INTEGRATORS["dopri853"]
        integrate.INTEGRATORS["dopri853"] = self
        return self

    def __exit__(self, *exc):
        from cubesat_res.numerics import integrate

        integrate.INTEGRATORS["dopri853"] = self.saved


class _CpuSplit:
    """CPU time spent in the compiled loop, the derived angles, the detector and the sample's validation and
    setup (functions wrapped)."""

    def __enter__(self):
        from cubesat_res import config
        from cubesat_res.analysis.simulate import reduction as simulate_reduction
        from cubesat_res.analysis.simulate import run as simulate
        from cubesat_res.detection import stream as stream_detect
        from cubesat_res.numerics import integrate

        self.cpu = {"integration": 0.0, "derived angles": 0.0, "detection": 0.0, "validation and setup": 0.0}
        self.saved = []
        for owner, name, key in (
            (integrate, "_dop853_chunk", "integration"),
            (simulate_reduction, "derive_block", "derived angles"),
            (stream_detect.StreamingDetector, "feed", "detection"),
            (stream_detect.StreamingDetector, "finish", "detection"),
            (config, "validate_scenario", "validation and setup"),
            (simulate, "build_setup", "validation and setup"),
        ):
            fn = getattr(owner, name)
            self.saved.append((owner, name, fn))
            setattr(owner, name, self._timed(fn, key))
        return self

    def _timed(self, fn, key):
        def timed(*a, **kw):
            c = time.process_time()
            try:
                return fn(*a, **kw)
            finally:
                self.cpu[key] += time.process_time() - c

        return timed

    def __exit__(self, *exc):
        for owner, name, fn in self.saved:
            setattr(owner, name, fn)


def per_sample(plan, cday, c_day_cpu, locate=True):
    """[3]: CPU per sample-day in this process, interleaved C days; where it goes."""
    from cubesat_res.analysis.montecarlo.run import evaluate_sample

    tasks = plan.tasks(0, plan.samples)
    evaluate_sample(plan.context, tasks[0])  # JIT cache load
    outs = []
    c_cpu = [c_day_cpu]
    with _Counting(locate) as cnt, _CpuSplit() as split:
        cpu = 0.0
        for i, tk in enumerate(tasks):
            c, o = _cpu(lambda: evaluate_sample(plan.context, tk))
            cpu += c
            outs.append(o)
            if i % 10 == 9:
                c_cpu.append(cday.run()[1])
    days = plan.samples * plan.duration_s / DAY_S
    c_ref = statistics.median(c_cpu)
    per = cpu / days
    parts = ", ".join(f"{k} {v / days * 1e3:.1f} ms" for k, v in split.cpu.items())
    rest = per - sum(split.cpu.values()) / days
    print(
        f"[3] dispersed SamSat-218D, {plan.samples} one-day samples, kinks {'located' if locate else 'crossed'}: "
        f"CPU {per * 1e3:.1f} ms per sample-day = {per / c_ref:.2f}x the C day (median of {len(c_cpu)} C days "
        f"{c_ref * 1e3:.1f} ms) = {1 / per:.1f} sample-days/s/core"
    )
    print(
        f"    per sample-day: {parts}, the rest (the integrator's Python side, reductions) {rest * 1e3:.1f} ms; "
        f"integration alone {split.cpu['integration'] / days / c_ref:.2f}x the C day; "
        f"{cnt.n_rhs / days / 1e3:.1f} k RHS per sample-day, {cnt.n_rej / max(cnt.n_trial, 1):.1%} rejected"
    )
    return outs


def same_answers(tmp, n, limit_rad):
    """[4]: α max of the same samples on the new path, the former path and at rtol 1e-11."""
    from cubesat_res.analysis.montecarlo.run import evaluate_sample

    def run(plan, locate):
        with _Counting(locate):
            return [evaluate_sample(plan.context, tk) for tk in plan.tasks(0, n)]

    plan, _ = dispersed_plan(tmp, n)
    tight, _ = dispersed_plan(tmp, n, rtol=1e-11)
    new, old, ref = run(plan, True), run(plan, False), run(tight, True)
    ok = [i for i in range(n) if new[i].valid and old[i].valid and ref[i].valid]
    a_new, a_old, a_ref = (np.array([o[i].alpha_max_rad for i in ok]) for o in (new, old, ref))
    d_new, d_old = np.degrees(np.abs(a_new - a_ref)), np.degrees(np.abs(a_old - a_ref))
    spread = np.maximum(d_old, 1e-4)  # the former path's distance from the tight run, at least 1e-4 deg
    worse = int(np.count_nonzero(d_new > 10 * spread))
    p = [sum(o[i].violated for i in ok) for o in (new, old, ref)]
    print(
        f"[4] same {len(ok)} samples, |α max − α max(rtol 1e-11)|: kinks located median {np.median(d_new):.1e} deg, "
        f"95 % {np.quantile(d_new, 0.95):.1e}, max {d_new.max():.2e}; kinks crossed (former path) median "
        f"{np.median(d_old):.1e}, 95 % {np.quantile(d_old, 0.95):.1e}, max {d_old.max():.2e}; samples with the "
        f"located path > 10x the former path's distance (and > 1e-3 deg): {worse}; violations (α > "
        f"{math.degrees(limit_rad):g} deg) located/crossed/rtol 1e-11: {p[0]}/{p[1]}/{p[2]} of {len(ok)}"
    )


# ----------------------------------------------------------------------------------------------
def cpu_timed_evaluate(context, task):
    """``evaluate_sample`` and the CPU time it took in its worker."""
    from cubesat_res.analysis.montecarlo.run import evaluate_sample

    c = time.process_time()
    out = evaluate_sample(context, task)
    return out, time.process_time() - c


def scaling(cday, plan_small, plan_large, repeats):
    """[5]: 2 workers against 1, against two C loops side by side; CPU per sample in the pool; start-up."""
    from cubesat_res.analysis.montecarlo.run import run_montecarlo
    from cubesat_res.ensemble.engine import run_ensemble

    def wall(fn):
        t = time.perf_counter()
        out = fn()
        return time.perf_counter() - t, out

    c_days = 3.0 if repeats == 1 else 20.0  # the C pair long enough (≈ 1 s) to be timed on this host
    c1, c2, m1, m2s, m2l, paired = [], [], [], [], [], []
    same = True
    for _ in range(repeats):
        c1.append(wall(lambda: cday.run(c_days * DAY_S))[0])
        c2.append(wall(lambda: [cday.parse(pr) for pr in [cday.popen(c_days * DAY_S) for _ in range(2)]])[0])
        w, a = wall(lambda: run_montecarlo(plan_small, workers=1))
        m1.append(w)
        w, b = wall(lambda: run_montecarlo(plan_small, workers=2))
        m2s.append(w)
        m2l.append(wall(lambda: run_montecarlo(plan_large, workers=2))[0])
        same = same and all(x.alpha_max_rad == y.alpha_max_rad for x, y in zip(a, b))
        # this repeat's own ratio: the workers' scaling against the C pair's, measured in the same minute
        if m2l[-1] > m2s[-1]:
            paired.append((m1[-1] / (m2l[-1] - m2s[-1])) / (2 * c1[-1] / c2[-1]))
    c_scale = 2 * min(c1) / min(c2)
    n = plan_small.samples
    s_incl = min(m1) / min(m2s)
    steady = min(m2l) - min(m2s)  # the extra n samples of a 2n run: start-up removed
    s_steady = min(m1) / steady if steady > 0 else math.nan
    print(f"[5] two C loops side by side: {c_scale:.2f}x one (best of {repeats}; the machine's own scaling)")
    print(
        f"    montecarlo {n} samples: 1 worker {min(m1):.2f} s, 2 workers {min(m2s):.2f} s incl. start-up -> "
        f"{s_incl:.2f}x ({s_incl / c_scale:.2f} of the machine's); extra {n} of a {2 * n}-sample run {steady:.2f} s "
        f"-> {s_steady:.2f}x ({s_steady / c_scale:.2f} of the machine's); identical α max on 1 and 2 workers: {same}"
    )
    if paired:
        print(
            f"    the same, paired within each of {len(paired)} repeats (start-up removed): "
            f"{', '.join(f'{r:.2f}' for r in paired)} of the machine's -> median {statistics.median(paired):.2f}"
        )
    cpu = {}
    for w in (1, 2):
        per = [
            o[1]
            for bt in run_ensemble(plan_small.tasks(0, n), cpu_timed_evaluate, plan_small.context, workers=w)
            for o in bt.outcomes
        ]
        cpu[w] = statistics.median(per)  # the median: each worker's first sample also loads the JIT cache
    one = plan_small.tasks(0, 2)
    t_pool = wall(lambda: list(run_ensemble(one, cpu_timed_evaluate, plan_small.context, workers=2, batch_size=1)))[0]
    print(
        f"    CPU per sample (median): in-process {cpu[1] * 1e3:.1f} ms, in the 2 pool workers {cpu[2] * 1e3:.1f} ms -> "
        f"parallel efficiency {cpu[1] / cpu[2]:.2f}; start-up of a 2-worker pool with one sample each "
        f"{t_pool:.1f} s wall (once per run: spawn, imports, JIT cache load)"
    )


def big_run(tmp: Path, n: int):
    """[6]: n one-day samples on 2 workers through the CLI, time and peak RSS."""
    _, path = dispersed_plan(tmp, n)
    code = (
        "import resource, sys; from cubesat_res.cli import main; sys.argv = ['cubesat-res'] + sys.argv[1:]\n"
        "try:\n    main()\nexcept SystemExit:\n    pass\n"
        "print('RSS', resource.getrusage(resource.RUSAGE_SELF).ru_maxrss, "
        "resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss, file=sys.stderr)"
    )
    out = tmp / f"big-{n}"
    t = time.perf_counter()
    p = subprocess.run(
        [
            sys.executable,
            "-c",
            code,
            "montecarlo",
            str(path),
            "-n",
            str(n),
            "-j",
            "2",
            "--out",
            str(out),
            "--no-plots",
            "-q",
        ],
        capture_output=True,
        text=True,
        env=dict(os.environ, PYTHONPATH=str(ROOT)),
    )
    wall = time.perf_counter() - t
    rss = [ln for ln in p.stderr.splitlines() if ln.startswith("RSS")]
    parent, child = (int(x) / 1024 for x in rss[0].split()[1:]) if rss else (math.nan,) * 2
    print(
        f"[6] {n} one-day samples on 2 workers (CLI, no plots): {wall:.0f} s wall = {n / wall:.2f} samples/s "
        f"(-> 1e5 in {1e5 / (n / wall) / 3600:.2f} h); peak RSS parent {parent:.0f} MB, largest worker "
        f"{child:.0f} MB; exit {p.returncode}"
    )
    return wall


def _cli_run(argv, out: Path):
    """A ``cubesat-res`` run in a subprocess: (wall [s], exit code, its samples.csv rows but the wall column)."""
    import csv

    t = time.perf_counter()
    p = subprocess.run(
        [sys.executable, "-m", "cubesat_res.cli", *argv, "--out", str(out), "--no-plots", "-q"],
        capture_output=True,
        text=True,
        env=dict(os.environ, PYTHONPATH=str(ROOT)),
    )
    wall = time.perf_counter() - t
    rows = []
    if (out / "samples.csv").exists():
        with (out / "samples.csv").open(newline="", encoding="utf-8") as fh:
            rows = [{k: v for k, v in r.items() if k != "wall_s"} for r in csv.DictReader(fh)]
    return wall, p.returncode, rows


def dask_cli_cluster(tmp: Path, n: int):
    """[8]: a cluster started with Dask's own command-line tools (``dask scheduler`` and two ``dask worker``
    processes, one thread each, on 127.0.0.1: the topology of several hosts on one), ``montecarlo --scheduler
    tcp://…`` on it against the local 2-worker pool on the same samples: wall times and identical rows."""
    import socket

    dask_cli = shutil.which("dask", path=str(Path(sys.executable).parent)) or shutil.which("dask")
    if dask_cli is None:
        print("[8] skipped: the dask command-line tool is not installed (pip install 'cubesat-res[dask]')")
        return
    _, path = dispersed_plan(tmp, n)
    with socket.socket() as so:
        so.bind(("127.0.0.1", 0))
        port = so.getsockname()[1]
    address = f"tcp://127.0.0.1:{port}"
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    quiet = dict(stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=env)
    t_up = time.perf_counter()
    procs = [
        subprocess.Popen([dask_cli, "scheduler", "--host", "127.0.0.1", "--port", str(port), "--no-dashboard"], **quiet)
    ]
    try:
        for _ in range(2):
            worker = [dask_cli, "worker", address, "--nthreads", "1", "--nworkers", "1", "--no-dashboard"]
            procs.append(subprocess.Popen([*worker, "--memory-limit", "0"], **quiet))
        from distributed import Client

        deadline = time.monotonic() + 120.0
        while True:
            try:
                with Client(address, timeout="5s") as client:
                    client.wait_for_workers(2, timeout=max(1.0, deadline - time.monotonic()))
                break
            except (OSError, TimeoutError):
                if time.monotonic() > deadline:
                    print("[8] the Dask cluster did not come up within 120 s")
                    return
                time.sleep(1.0)
        t_up = time.perf_counter() - t_up
        w_cluster, rc_c, rows_c = _cli_run(
            ["montecarlo", str(path), "-n", str(n), "--scheduler", address], tmp / "dask-cli"
        )
    finally:
        for pr in reversed(procs):
            pr.terminate()
        for pr in procs:
            pr.wait(timeout=30)
    w_local, rc_l, rows_l = _cli_run(["montecarlo", str(path), "-n", str(n), "-j", "2"], tmp / "dask-local")
    print(
        f"[8] Dask CLI cluster (dask scheduler + 2 dask worker processes, 1 thread each), {n} one-day samples: "
        f"montecarlo --scheduler tcp://… {w_cluster:.1f} s wall (exit {rc_c}; cluster start {t_up:.1f} s, "
        f"not included), local 2-worker pool {w_local:.1f} s (exit {rc_l}); rows identical: "
        f"{bool(rows_c) and rows_c == rows_l} ({len(rows_c)} rows)"
    )


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true", help="fewer repeats and samples")
    ap.add_argument("--samples-1e4", action="store_true", help="also [6]: 10^4 one-day samples (long)")
    ap.add_argument("--big", type=int, default=None, help="[6] with this many samples instead of 10^4")
    ap.add_argument("--only-big", action="store_true", help="only [6]")
    ap.add_argument("--same-answers", type=int, default=None, help="samples in [4] (default 40, quick 10)")
    ap.add_argument("--along-orbit", action="store_true", help="also [9]: the Fig. 7 day in NRLMSIS along the orbit")
    ap.add_argument("--only-along-orbit", action="store_true", help="only [9]")
    ap.add_argument("--magnetic", action="store_true", help="also [10]: the Fig. 7 day with a residual dipole")
    ap.add_argument("--only-magnetic", action="store_true", help="only [10]")
    args = ap.parse_args()
    q = args.quick
    from cubesat_res.analysis.simulate.run import build_setup
    from cubesat_res.config import load_scenario

    print(f"machine: {os.cpu_count()} cores; load average {os.getloadavg()[0]:.2f}")
    setup = build_setup(load_scenario(FIG07[FIG07.index(ROOT / "scenarios" / "fig07-reverse-3-4.yaml")]))
    with tempfile.TemporaryDirectory() as tmpd:
        tmp = Path(tmpd)
        cday = CDay(tmp, setup.params, setup.y0)
        n_big = args.big or (10_000 if args.samples_1e4 else 0)
        if args.only_big:
            _big(tmp, n_big or 10_000)
            return
        from cubesat_res.numerics.integrate import integrate_dopri853

        integrate_dopri853(setup.params, setup.y0, 0.0, 100.0)  # JIT cache load
        if args.only_along_orbit:
            fig07_along_orbit_day(cday, setup, 3 if q else 7)
            return
        if args.only_magnetic:
            fig07_magnetic_day(cday, setup, 3 if q else 10)
            return
        fig07_day(cday, setup, 3 if q else 5)
        fig07_counts_other([p for p in FIG07 if p.name != "fig07-reverse-3-4.yaml"])
        accuracy(setup, cday)
        c_day = cday.run(repeats=3)[1]
        plan, _ = dispersed_plan(tmp, 10 if q else 40)
        per_sample(plan, cday, c_day, True)
        per_sample(plan, cday, c_day, False)
        same_answers(tmp, args.same_answers or (10 if q else 40), plan.alpha_limit_rad)
        small, _ = dispersed_plan(tmp, 20 if q else 200)  # 200: the wall difference must dwarf the noise
        large, _ = dispersed_plan(tmp, 40 if q else 400)
        scaling(cday, small, large, 1 if q else 3)  # the 2-worker target: its paired, same-minutes measure
        dask_cli_cluster(tmp, 40 if q else 200)
        if n_big:
            _big(tmp, n_big)
        if args.along_orbit:
            fig07_along_orbit_day(cday, setup, 3 if q else 7)
        if args.magnetic:
            fig07_magnetic_day(cday, setup, 3 if q else 10)


def _big(tmp, n):
    w_small = big_run(tmp, n // 10)
    w = big_run(tmp, n)
    print(f"    linearity: wall({n}) / wall({n // 10}) = {w / w_small:.2f} (10 = linear; start-up counts once)")
    files_at_scale(tmp, n, 100_000)


def files_at_scale(tmp: Path, n_run: int, n_rows: int):
    """[7]: the run folder of [6] grown to ``n_rows`` finished rows (its rows repeated under new sample
    indices: the outcomes are copies, the file sizes and shapes real), then ``montecarlo --resume`` on it
    with charts: it integrates nothing (every sample is finished) and reads the table (torn-row check
    included), summarises and draws the charts; wall time of the whole command and of reading the table."""
    import csv

    plan, path = dispersed_plan(tmp, n_run)  # the scenario of [6]; its dispersed paths name the columns
    src, out = tmp / f"big-{n_run}", tmp / f"rows-{n_rows}"
    shutil.copytree(src, out)
    with (src / "samples.csv").open(newline="", encoding="utf-8") as fh:
        rows = list(csv.reader(fh))
    header, body = rows[0], rows[1:]
    with (out / "samples.csv").open("w", newline="", encoding="utf-8") as fh:
        w = csv.writer(fh, lineterminator="\n")
        w.writerow(header)
        for i in range(n_rows):
            w.writerow([str(i), *body[i % len(body)][1:]])
    size_mb = (out / "samples.csv").stat().st_size / 1e6
    argv = [sys.executable, "-m", "cubesat_res.cli", "montecarlo", str(path), "-n", str(n_rows), "--resume"]
    t = time.perf_counter()
    p = subprocess.run(
        [*argv, "--out", str(out), "-q"], capture_output=True, text=True, env=dict(os.environ, PYTHONPATH=str(ROOT))
    )
    wall = time.perf_counter() - t
    pngs = sorted(f.name for f in out.glob("*.png"))
    summary = json.loads((out / "summary.json").read_text(encoding="utf-8")) if (out / "summary.json").exists() else {}
    from cubesat_res.outputs.reports import montecarlo as mcf

    t = time.perf_counter()
    n_read = len(mcf.SamplesCsv(out / "samples.csv", plan.paths).read())
    t_read = time.perf_counter() - t
    print(
        f"[7] {n_rows} finished rows ({size_mb:.1f} MB samples.csv, rows of [6] repeated): montecarlo --resume "
        f"with charts {wall:.1f} s wall (exit {p.returncode}; summary of {summary.get('counts', {}).get('samples', '?')} samples, "
        f"{len(pngs)} PNGs); reading the table alone {t_read:.2f} s ({n_read} rows)"
    )


if __name__ == "__main__":
    main()
