"""Cold-start wall time of the cubesat-res CLI.

Each measurement is a fresh process of the installed console script (so every import is paid), output
discarded. Prints best-of-N and median next to the targets (README, Benchmarks); nothing is asserted.

    python benchmarks/bench_cli.py [--repeat 5] [--ensemble]

``--ensemble``: the start-up of a Monte Carlo (issue 27's targets): ``montecarlo`` of SamSat-218D's one-day
deployer dispersions with 2, 200 and 1000 samples on the default workers (``--no-plots -q``, a fresh output folder
each run), against ``cubesat-res --version``: the 2-sample run's wall above it (target 1.0 s), the marginal cost of a
sample from 1000 against 200, and the 200-sample run against twice its marginal cost plus that start-up.
"""

from __future__ import annotations

import argparse
import os
import shutil
import statistics
import subprocess
import sys
import time
from pathlib import Path

CASES = [
    ("cubesat-res --help", ["--help"], 0.3),
    ("cubesat-res critical --alt 200:400", ["critical", "--alt", "200:400"], 1.0),
]


def _executable() -> list[str]:
    exe = shutil.which("cubesat-res") or str(Path(sys.executable).with_name("cubesat-res"))
    if not Path(exe).exists():
        sys.exit("bench_cli: the cubesat-res console script is not installed (pip install -e '.[dev]')")
    return [exe]


def _time_once(cmd: list[str]) -> float:
    t0 = time.perf_counter()
    proc = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, env=os.environ.copy())
    dt = time.perf_counter() - t0
    if proc.returncode != 0:
        sys.exit(f"bench_cli: {' '.join(cmd)} exited {proc.returncode}: {proc.stderr.decode()[-500:]}")
    return dt


MC_SCENARIO = Path(__file__).resolve().parents[1] / "scenarios" / "montecarlo-samsat-218d.yaml"


def _montecarlo(exe: list[str], n: int, repeat: int) -> list[float]:
    import tempfile

    times = []
    for _ in range(repeat):
        with tempfile.TemporaryDirectory() as tmp:
            out = ["montecarlo", str(MC_SCENARIO), "--samples", str(n), "--no-plots", "-q", "--out", f"{tmp}/mc"]
            times.append(_time_once(exe + out))
    return times


def ensemble_start(exe: list[str], repeat: int) -> None:
    """The ``--ensemble`` report (module docstring)."""
    version = min(_time_once(exe + ["--version"]) for _ in range(repeat))
    w2 = _montecarlo(exe, 2, repeat)
    w200 = _montecarlo(exe, 200, max(1, repeat // 2))
    w1000 = _montecarlo(exe, 1000, 1)
    start = min(w2) - version
    marginal = (w1000[0] - min(w200)) / 800.0
    target200 = 2.0 * 200 * marginal + start
    print(f"montecarlo start-up ({os.cpu_count()} CPUs, load average {os.getloadavg()[0]:.2f}; {MC_SCENARIO.name})")
    print(f"  cubesat-res --version          {version:7.3f} s (best of {repeat})")
    print(
        f"  2 samples                      {min(w2):7.3f} s best, {statistics.median(w2):.3f} s median: "
        f"{start:.3f} s above --version (target 1.0 s: {'ok' if start <= 1.0 else 'OVER'})"
    )
    print(f"  200 samples                    {min(w200):7.3f} s best; 1000 samples {w1000[0]:.3f} s")
    print(
        f"  marginal sample (1000 vs 200)  {marginal * 1e3:7.2f} ms of wall ({marginal * 1e3 * (os.cpu_count() or 1):.1f} ms per core)"
    )
    print(
        f"  200 samples against 2 x marginal + start-up = {target200:.3f} s: "
        f"{'ok' if min(w200) <= target200 else 'OVER'}"
    )


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=5, help="fresh processes per command (default 5)")
    parser.add_argument("--ensemble", action="store_true", help="also the Monte Carlo start-up (module docstring)")
    args = parser.parse_args(argv)
    exe = _executable()
    if args.ensemble:
        ensemble_start(exe, max(1, args.repeat))
    rows = []
    for label, cli_args, target in CASES:
        times = [_time_once(exe + cli_args) for _ in range(max(1, args.repeat))]
        rows.append((label, min(times), statistics.median(times), target))
    width = max(len(r[0]) for r in rows)
    print(f"cold-process wall time, {args.repeat} runs each ({os.cpu_count()} CPUs, Python {sys.version.split()[0]})")
    print(f"{'command':<{width}}  {'best [s]':>8}  {'median [s]':>10}  {'target [s]':>10}  status")
    for label, best, med, target in rows:
        status = "ok" if med < target else ("best ok, median over" if best < target else "OVER")
        print(f"{label:<{width}}  {best:8.3f}  {med:10.3f}  {'< ' + format(target, 'g'):>10}  {status}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
