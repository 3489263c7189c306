"""The largest initial spin ω_x at which a planned program, flown on the spatial model, still lands in the
target box (``reorient --fly spatial --scan-spin``).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from cubesat_res.analysis.reorient.flight import SpatialSetup, fly_method
from cubesat_res.analysis.reorient.problem import MethodResult, ReorientProblem

if TYPE_CHECKING:
    pass


@dataclass(frozen=True)
class SpinScan:
    """Largest initial spin ω_x [rad/s] for which ``method`` still lands in the box.

    ``largest_spin_rad_s`` is None when even zero spin misses; ``grid_rad_s``/``reached`` are the coarse
    grid and its outcomes, ``bracket_rad_s`` the final bisection interval (reached, missed) — None
    when the whole grid is reached.
    """

    method: str
    largest_spin_rad_s: float | None
    bracket_rad_s: tuple[float, float] | None
    grid_rad_s: tuple[float, ...]
    reached: tuple[bool, ...]
    final_alpha_error_rad: tuple[float, ...]


def largest_spin(
    setup: SpatialSetup,
    p: ReorientProblem,
    r: MethodResult,
    *,
    max_spin_rad_s: float,
    grid_points: int = 11,
    tolerance_rad_s: float | None = None,
) -> SpinScan:
    """Largest ω_x ∈ [0, max_spin_rad_s] for which ``r`` flown spatially still lands in the target box.

    A coarse uniform grid of ``grid_points`` spins (from 0), then bisection between the last reached grid
    point below the first miss and that miss, to ``tolerance_rad_s`` (default 0.1 % of the bracket's upper
    end). The
    arrival need not be monotonic in ω_x: the answer is the edge of the first reached interval from zero.
    """
    grid = np.linspace(0.0, max_spin_rad_s, grid_points)
    ok, errs = [], []
    for w in grid:
        f = fly_method(setup, p, r, spin_rad_s=float(w), samples=200)
        ok.append(f.reached)
        errs.append(f.final_alpha_error_rad)
        if not f.reached:
            break
    n = len(ok)
    if not ok[0]:
        return SpinScan(r.method, None, None, tuple(grid[:n]), tuple(ok), tuple(errs))
    if all(ok) and n == grid.size:
        return SpinScan(r.method, float(grid[-1]), None, tuple(grid), tuple(ok), tuple(errs))
    lo, hi = float(grid[n - 2]), float(grid[n - 1])
    while hi - lo > (tolerance_rad_s if tolerance_rad_s is not None else 1e-3 * hi):
        mid = 0.5 * (lo + hi)
        if fly_method(setup, p, r, spin_rad_s=mid, samples=200).reached:
            lo = mid
        else:
            hi = mid
    return SpinScan(r.method, lo, (lo, hi), tuple(grid[:n]), tuple(ok), tuple(errs))
