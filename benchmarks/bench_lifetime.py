"""Speed benchmark of `lifetime`: the decays at p05/p50/p95 and the crossing timeline of a design, from a warm
start (the imports done and the compiled density evaluation cached: one run first, not timed). Prints numbers;
asserts nothing.

Run from the repository root:  python benchmarks/bench_lifetime.py [--repeat N]

The design is scenarios/timeline-samsat-218d-400km.yaml (SamSat-218D from 400 km on 2026-06-01, NRLMSIS along the
orbit with the solar-cycle table, spin 2 °/s, margin 5 %). Reported: the best and the median wall time of the study
(three NRLMSIS tables a year at a time, three decays, the timeline), of its parts, and of the USSA76 profile case.
"""

from __future__ import annotations

import argparse
import statistics
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SCENARIO = ROOT / "scenarios" / "timeline-samsat-218d-400km.yaml"


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeat", type=int, default=5)
    args = ap.parse_args()

    from cubesat_res.analysis.lifetime import lifetime_study
    from cubesat_res.analysis.timeline import LifetimeOptions, lifetime_and_timeline
    from cubesat_res.config import load_scenario
    from cubesat_res.config.overrides import with_overrides

    sc = load_scenario(SCENARIO)
    profile = with_overrides(sc, {"environment.atmosphere": {"model": "ussa76"}})
    lifetime_and_timeline(sc, LifetimeOptions())  # warm start
    lifetime_and_timeline(profile, LifetimeOptions())
    for name, scenario in (("nrlmsis solar cycle, 3 levels", sc), ("ussa76 profile, 1 run", profile)):
        total, decay = [], []
        for _ in range(args.repeat):
            t0 = time.perf_counter()
            lifetime_study(scenario)
            t1 = time.perf_counter()
            res, tl = lifetime_and_timeline(scenario, LifetimeOptions())
            t2 = time.perf_counter()
            decay.append(t1 - t0)
            total.append(t2 - t1)
        lives = ", ".join(f"{r.level} {r.lifetime_s / 86400.0:.1f} d" for r in res.runs)
        print(
            f"{name}: decay + timeline best {min(total):.3f} s, median {statistics.median(total):.3f} s "
            f"(decays alone best {min(decay):.3f} s; {len(tl.curves)} curve runs; {lives})"
        )


if __name__ == "__main__":
    main()
