"""The reduction of a Monte Carlo ensemble (:mod:`cubesat_res.analysis.montecarlo.run`): P(violation) with its Wilson
interval, the probability of each resonant ratio, α_max quantiles and a rank-correlation sensitivity table
(:class:`MonteCarloSummary`), and the API's :class:`MonteCarloResult`.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence
from dataclasses import dataclass, field, replace
from typing import Any, Optional

import numpy as np

from cubesat_res.analysis.labelled import montecarlo_frame, summary_series
from cubesat_res.analysis.montecarlo.columns import SampleColumns
from cubesat_res.analysis.montecarlo.run import MonteCarloPlan, SampleOutcome
from cubesat_res.analysis.results import compact_repr
from cubesat_res.ensemble.statistics import quartile_rates, ranks, spearman_rho, value_rates, wilson_interval

#: α_max quantiles reported [-].
ALPHA_QUANTILES = (0.05, 0.5, 0.95, 0.99)


@dataclass(frozen=True)
class Sensitivity:
    """Rank correlation of one dispersed field with α_max and P(violation) per quartile of the field (per value
    when the field is drawn from a list, ``by_value``)."""

    path: str
    spearman_alpha_max: float
    quartiles: list
    by_value: bool = False


@compact_repr
@dataclass(frozen=True)
class MonteCarloSummary:
    """Reduced ensemble (SI units, radians)."""

    name: str
    samples_planned: int
    samples: int
    valid: int
    invalid: int
    violated: int
    p_violation: float
    p_violation_ci95: tuple[float, float]
    partial: bool
    alpha_limit_rad: float
    alpha_max_quantiles_rad: dict
    resonance_probability: dict  # "label precession" -> fraction of valid samples with that event
    sensitivity: tuple[Sensitivity, ...]
    invalid_reasons: dict
    seed: int
    sampling: str
    fingerprint: str
    duration_s: float
    start_altitude_m: float = math.nan  # the base scenario's (a dispersed altitude varies per sample)
    wall_s: float = 0.0
    extra: dict = field(default_factory=dict)
    unstable: Optional[str] = None  # why the nominal design is statically unstable (None: it is stable)
    # the resonance-avoidance loop's twins (every valid sample also run with the loop off); NaN: not run
    violated_off: int = 0
    p_violation_off: float = math.nan
    p_violation_off_ci95: tuple[float, float] = (math.nan, math.nan)

    @property
    def top_drivers(self) -> tuple[Sensitivity, ...]:
        """The three fields with the largest |Spearman ρ| with α_max."""
        ok = [s for s in self.sensitivity if math.isfinite(s.spearman_alpha_max)]
        return tuple(sorted(ok, key=lambda s: -abs(s.spearman_alpha_max))[:3])


@compact_repr
@dataclass(frozen=True)
class MonteCarloResult:
    """An ensemble run (the Python API's ``montecarlo``): the summary and one outcome per sample, by index (as
    :class:`~cubesat_res.analysis.montecarlo.columns.SampleColumns`: a sequence of the outcomes, whose columns are
    arrays, ``outcomes.alpha_max_rad`` and so on)."""

    summary: MonteCarloSummary
    outcomes: SampleColumns
    paths: tuple[str, ...]  # the dispersed fields, in file order

    _repr_properties = ("p_violation",)

    @property
    def p_violation(self) -> float:
        """Fraction of valid samples whose α exceeded the limit [-]."""
        return self.summary.p_violation

    def to_pandas(self) -> Any:
        """The samples as a ``pandas.DataFrame`` (index ``sample``; the dispersed fields in file units, then the
        outcome in SI), the summary's scalars in ``frame.attrs["summary"]`` (needs the ``notebook`` extra)."""

        frame = montecarlo_frame(self.outcomes, self.paths)
        frame.attrs["summary"] = summary_series(self.summary).to_dict()
        return frame


def summarise(
    plan: MonteCarloPlan, outcomes: Sequence[SampleOutcome], *, partial: bool = False, wall_s: float = 0.0
) -> MonteCarloSummary:
    """Counts, P(violation) with its 95 % Wilson interval, ratio probabilities, quantiles, sensitivity.

    ``outcomes``: any sequence of :class:`SampleOutcome` (the ratio and reason tables list their ties in its
    order), or the :class:`~cubesat_res.analysis.montecarlo.columns.SampleColumns` a table is read into (reduced
    column by column, without an object per sample). The quantiles are exact (``numpy.quantile`` of every
    valid α max)."""
    cols = (
        outcomes
        if isinstance(outcomes, SampleColumns) and outcomes.paths == plan.paths
        else SampleColumns.from_outcomes(plan.paths, outcomes, keep_order=True)
    )
    valid_mask = cols.valid
    n_valid = int(np.count_nonzero(valid_mask))
    k = int(np.count_nonzero(cols.violated & valid_mask))
    lo, hi = wilson_interval(k, n_valid)
    amax = cols.alpha_max_rad[valid_mask]
    viol = cols.violated[valid_mask]
    quant = {f"p{int(round(q * 100))}": (float(np.quantile(amax, q)) if n_valid else math.nan) for q in ALPHA_QUANTILES}
    ratios: dict[str, int] = {}
    for res in itertools.compress(cols.resonances, valid_mask):
        if res:
            for key in sorted({f"{lab} {prec}" for lab, prec in res}):
                ratios[key] = ratios.get(key, 0) + 1
    reasons: dict[str, int] = {}
    for why in itertools.compress(cols.reason, ~valid_mask):
        reasons[why] = reasons.get(why, 0) + 1
    sens = []
    amax_ranks = ranks(amax) if n_valid >= 3 else None  # the same for every field
    for path, disp in plan.dispersions:
        x = cols.column(path)[valid_mask]
        by_value = getattr(disp, "kind", None) == "choice"  # a list of values: a bin per value, not quartiles
        sens.append(
            Sensitivity(
                path=path,
                spearman_alpha_max=spearman_rho(x, amax, y_ranks=amax_ranks) if n_valid else math.nan,
                quartiles=(value_rates if by_value else quartile_rates)(x, viol),
                by_value=by_value,
            )
        )
    return MonteCarloSummary(
        name=plan.name,
        samples_planned=plan.samples,
        samples=len(outcomes),
        valid=n_valid,
        invalid=len(outcomes) - n_valid,
        violated=int(k),
        p_violation=(k / n_valid if n_valid else math.nan),
        p_violation_ci95=(lo, hi),
        partial=partial,
        alpha_limit_rad=plan.alpha_limit_rad,
        alpha_max_quantiles_rad=quant,
        resonance_probability={r: c / n_valid for r, c in sorted(ratios.items(), key=lambda kv: -kv[1])},
        sensitivity=tuple(sens),
        invalid_reasons=reasons,
        seed=plan.seed,
        sampling=plan.sampling,
        fingerprint=plan.fingerprint,
        duration_s=plan.duration_s,
        start_altitude_m=plan.start_altitude_m,
        wall_s=wall_s,
        unstable=plan.unstable,
        **_loop_off(plan, cols),
    )


def _loop_off(plan: MonteCarloPlan, cols: SampleColumns) -> dict:
    """P(violation) of the loop-off twins with its Wilson interval (empty when the plan runs none)."""
    if not plan.loop_off:
        return {}
    k = int(np.count_nonzero(cols.valid & (cols.violated_off == 1)))
    n = int(np.count_nonzero(cols.valid))
    return dict(
        violated_off=int(k), p_violation_off=k / n if n else math.nan, p_violation_off_ci95=wilson_interval(k, n)
    )


def montecarlo_result(
    plan: MonteCarloPlan,
    outcomes: Sequence[SampleOutcome],
    *,
    partial: bool = False,
    wall_s: float = 0.0,
    extra: dict | None = None,
) -> MonteCarloResult:
    """The result of a Monte Carlo run of ``plan`` — the one place it is made, for the command (its run in a folder)
    and the Python API (a run in memory): the :func:`summarise` of the outcomes (``extra`` the engine's metadata), the
    outcomes by index and the dispersed fields."""
    summary = summarise(plan, outcomes, partial=partial, wall_s=wall_s)
    if extra:
        summary = replace(summary, extra=dict(extra))
    by_index = (
        outcomes
        if isinstance(outcomes, SampleColumns) and outcomes.paths == plan.paths
        else SampleColumns.from_outcomes(plan.paths, outcomes)
    )
    return MonteCarloResult(summary=summary, outcomes=by_index, paths=plan.paths)
