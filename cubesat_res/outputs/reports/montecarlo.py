"""Files of a ``montecarlo`` run: ``samples.csv`` (appended per batch), ``manifest.json``, ``summary.json``, text report.

``samples.csv`` has one row per sample: ``sample``, every dispersed value (column named by its
path, file units), ``valid``, ``alpha_max_deg``, ``t_exceed_s``, ``violated``,
``precession_start``, ``resonance_ratio``, ``resonance_precession``, ``resonance_t_s``,
``resonance_altitude_km``, ``end_altitude_km``, ``wall_s``, then ``resonances`` (every detected
event, ``label precession`` joined by ``;``) and ``invalid_reason``; with the resonance-avoidance loop's twins
(``control.compare_off``) also ``alpha_max_off_deg`` and ``violated_off``, the same sample with the loop off. Floats are written with
``repr`` so a row reads back bit for bit. Rows are appended as batches finish (completion
order); a complete run rewrites the file in sample order. ``manifest.json`` (written before the
first sample) holds what ``--resume`` checks: the plan's fingerprint and seed.
"""

from __future__ import annotations

import itertools
import math
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from cubesat_res.outputs.charts.style import format_probability
from cubesat_res.outputs.files import write_json_atomic
from cubesat_res.outputs.reports.outcome_csv import NotPlain, OutcomeCsv, PlainBlock, csv_number, plain_blocks
from cubesat_res.units import DEG_PER_RAD

if TYPE_CHECKING:
    from cubesat_res.analysis.montecarlo.columns import SampleColumns

RESULT_COLUMNS = (
    "valid",
    "alpha_max_deg",
    "t_exceed_s",
    "violated",
    "precession_start",
    "resonance_ratio",
    "resonance_precession",
    "resonance_t_s",
    "resonance_altitude_km",
    "end_altitude_km",
    "wall_s",
    "resonances",
    "invalid_reason",
)


#: The columns of the loop-off twins (a plan whose samples also run with the resonance-avoidance loop off).
LOOP_OFF_COLUMNS = ("alpha_max_off_deg", "violated_off")


def columns(paths, loop_off: bool = False) -> list[str]:
    """Header of ``samples.csv`` for the dispersed ``paths`` (and the loop-off twins' columns)."""
    return ["sample", *paths, *RESULT_COLUMNS, *(LOOP_OFF_COLUMNS if loop_off else ())]


class SamplesCsv(OutcomeCsv):
    """``samples.csv`` in an output folder: append batches, read back, rewrite sorted."""

    foreign_header_message = "the columns do not match this scenario's dispersions"

    def __init__(self, path: str | Path, paths, loop_off: bool = False):
        self.paths = tuple(paths)
        self.loop_off = bool(loop_off)
        super().__init__(path, columns(self.paths, self.loop_off))

    def row(self, o) -> list[str]:
        n = csv_number
        return [
            str(o.index),
            *(n(o.values[p]) for p in self.paths),
            "true" if o.valid else "false",
            n(o.alpha_max_rad * DEG_PER_RAD),
            n(o.t_exceed_s),
            "true" if o.violated else "false",
            o.precession_start,
            o.resonance_ratio,
            o.resonance_precession,
            n(o.resonance_t_s),
            n(o.resonance_altitude_m / 1e3),
            n(o.end_altitude_m / 1e3),
            f"{o.wall_s:.6f}",
            ";".join(f"{a} {b}" for a, b in o.resonances),
            o.reason,
            *(
                (n(o.alpha_max_off_rad * DEG_PER_RAD), "" if o.violated_off is None else str(o.violated_off).lower())
                if self.loop_off
                else ()
            ),
        ]

    def read(self) -> SampleColumns:
        """The complete rows as :class:`~cubesat_res.analysis.montecarlo.columns.SampleColumns` (a sequence of
        :class:`~cubesat_res.analysis.montecarlo.run.SampleOutcome` in sample order, the last row of a repeated
        sample kept; a torn last line dropped); raises ValueError when the header does not match the plan's
        dispersions. The table is parsed in blocks into numpy columns (a table of unquoted cells split at once,
        :func:`~cubesat_res.outputs.reports.outcome_csv.plain_blocks`; one with a quoted cell by ``csv``, to the
        same columns; numbers by ``float``, exact), so that 10⁶ rows are never 10⁶ objects."""
        from cubesat_res.analysis.montecarlo.columns import SampleColumns

        try:
            memo: dict = {}
            parts = [self._plain_part(b, memo) for b in plain_blocks(self.path, self.header)]
        except NotPlain:
            parts = self._csv_parts()
        out = SampleColumns.concatenate(self.paths, parts)
        file_order = np.concatenate([p["indices"] for p in parts]) if parts else np.empty(0, dtype=np.int64)
        self.in_task_order = len(out) == file_order.size and bool(np.all(file_order[1:] > file_order[:-1]))
        return out

    def _plain_part(self, b: PlainBlock, memo: dict) -> dict:
        """The columns of one block of unquoted rows (the same as :meth:`_csv_parts` gives)."""
        n_p, r = len(self.paths), 1 + len(self.paths)  # r: the first result column
        n = b.rows
        index = b.numbers(0, empty_nan=False, kind=int)
        events: dict = {"": ()}
        return dict(
            indices=index,
            values=np.column_stack([b.numbers(1 + j) for j in range(n_p)]).reshape(n, n_p),
            valid=b.is_text(r, "true"),
            reason=b.texts(r + 12, memo),
            alpha_max_rad=b.numbers(r + 1) / DEG_PER_RAD,
            t_exceed_s=b.numbers(r + 2),
            violated=b.is_text(r + 3, "true"),
            precession_start=b.texts(r + 4, memo),
            resonances=[_events(x, events) for x in b.texts(r + 11, memo)],
            resonance_t_s=b.numbers(r + 7),
            resonance_altitude_m=b.numbers(r + 8) * 1e3,
            end_altitude_m=b.numbers(r + 9) * 1e3,
            wall_s=b.numbers(r + 10, empty_nan=False),  # as float(): an empty one is refused
            violated_off=(
                np.where(b.is_text(r + 14, ""), -1, b.is_text(r + 14, "true")).astype(np.int8)
                if self.loop_off
                else np.full(n, -1, dtype=np.int8)
            ),
            alpha_max_off_rad=b.numbers(r + 13) / DEG_PER_RAD if self.loop_off else np.full(n, math.nan),
        )

    def _csv_parts(self) -> list[dict]:
        """The columns of the table read with ``csv`` (any table :meth:`rows` reads), blocks of rows at a time."""
        n_p = len(self.paths)
        parts: list[dict] = []
        memo: dict = {}  # equal strings (reasons, precessions) share one object
        events: dict = {"": ()}
        rows = self.rows()
        while True:
            block = list(itertools.islice(rows, _ROWS_PER_BLOCK))
            if not block:
                return parts
            cols = list(zip(*block))
            del block
            (valid, amax, tex, viol, prec, _rr, _rp, rt, ralt, endalt, wall, allres, reason) = cols[
                1 + n_p : 1 + n_p + len(RESULT_COLUMNS)
            ]
            amax_off, viol_off = cols[1 + n_p + len(RESULT_COLUMNS) :] if self.loop_off else ((), ())
            n = len(cols[0])
            parts.append(
                dict(
                    indices=np.fromiter(map(int, cols[0]), dtype=np.int64, count=n),
                    values=np.array([_floats(cols[1 + j], n) for j in range(n_p)], dtype=float).T.reshape(n, n_p),
                    valid=np.array(valid) == "true",
                    reason=[memo.setdefault(x, x) for x in reason],
                    alpha_max_rad=_floats(amax, n) / DEG_PER_RAD,
                    t_exceed_s=_floats(tex, n),
                    violated=np.array(viol) == "true",
                    precession_start=[memo.setdefault(x, x) for x in prec],
                    resonances=[_events(x, events) for x in allres],
                    resonance_t_s=_floats(rt, n),
                    resonance_altitude_m=_floats(ralt, n) * 1e3,
                    end_altitude_m=_floats(endalt, n) * 1e3,
                    wall_s=np.fromiter(map(float, wall), dtype=float, count=n),
                    violated_off=np.fromiter((-1 if x == "" else x == "true" for x in viol_off), dtype=np.int8, count=n)
                    if self.loop_off
                    else np.full(n, -1, dtype=np.int8),
                    alpha_max_off_rad=_floats(amax_off, n) / DEG_PER_RAD if self.loop_off else np.full(n, math.nan),
                )
            )


#: Rows parsed per block by :meth:`SamplesCsv.read` (≈ 25 MB of row strings at a time).
_ROWS_PER_BLOCK = 20_000


def _floats(cells, n: int) -> np.ndarray:
    """Cells written by :func:`csv_number` as floats (empty -> NaN); ``float`` of the shortest repr is exact."""
    nan = math.nan
    return np.array([float(c) if c else nan for c in cells], dtype=float).reshape(n)


def _events(text: str, seen: dict) -> tuple:
    """The ``resonances`` cell as ``((label, precession), ...)``, one tuple per distinct cell."""
    got = seen.get(text)
    if got is None:
        got = seen[text] = tuple(tuple(e.split(" ", 1)) for e in text.split(";") if e)
    return got


def write_manifest(folder: Path, plan) -> Path:
    """``manifest.json``: what ``--resume`` must find unchanged, and the sample count it extends to."""
    return write_json_atomic(
        Path(folder) / "manifest.json",
        dict(
            scenario=plan.name,
            fingerprint=plan.fingerprint,
            seed=plan.seed,
            sampling=plan.sampling,
            dispersions=list(plan.paths),
            samples=plan.samples,
        ),
    )


def outcome_table(folder: Path, plan) -> SamplesCsv:
    """The run's ``samples.csv`` in ``folder`` (one column per dispersed field of ``plan``)."""
    return SamplesCsv(Path(folder) / "samples.csv", plan.paths, plan.loop_off)


def read_outcomes(table: SamplesCsv, plan) -> SampleColumns:
    """The samples of ``table`` (:meth:`SamplesCsv.read`)."""
    return table.read()


def manifest_mismatch(manifest: dict, plan) -> str | None:
    """What differs between an earlier run's ``manifest.json`` and ``plan`` (None: a run of this plan)."""
    if manifest.get("fingerprint") != plan.fingerprint or manifest.get("seed") != plan.seed:
        return f"a different scenario, dispersions or seed (seed {manifest.get('seed')}); refusing to mix the samples"
    return None


def summary_dict(s) -> dict:
    """``summary.json`` of a :class:`~cubesat_res.analysis.montecarlo.summary.MonteCarloSummary` (degrees at the edge)."""
    return dict(
        scenario=s.name,
        partial=s.partial,
        seed=s.seed,
        sampling=s.sampling,
        fingerprint=s.fingerprint,
        duration_s=s.duration_s,
        start_altitude_km=s.start_altitude_m / 1e3,
        alpha_limit_deg=float(f"{s.alpha_limit_rad * DEG_PER_RAD:.12g}"),
        samples_planned=s.samples_planned,
        counts=dict(samples=s.samples, valid=s.valid, invalid=s.invalid, violated=s.violated),
        p_violation=s.p_violation,
        p_violation_ci95=list(s.p_violation_ci95),
        resonance_probability=s.resonance_probability,
        alpha_max_quantiles_deg={k: v * DEG_PER_RAD for k, v in s.alpha_max_quantiles_rad.items()},
        sensitivity=[
            dict(
                path=x.path,
                spearman_alpha_max=x.spearman_alpha_max,
                **{"p_violation_by_value" if x.by_value else "p_violation_by_quartile": x.quartiles},
            )
            for x in s.sensitivity
        ],
        invalid_reasons=s.invalid_reasons,
        statically_unstable=s.unstable,
        wall_s=s.wall_s,
        **(
            dict(
                loop_off=dict(
                    violated=s.violated_off,
                    p_violation=s.p_violation_off,
                    p_violation_ci95=list(s.p_violation_off_ci95),
                )
            )
            if math.isfinite(s.p_violation_off)
            else {}
        ),
        **s.extra,
    )


def summary_text(s) -> str:
    """Console report; ends with the probability, its interval and the top three drivers."""
    q = {k: v * DEG_PER_RAD for k, v in s.alpha_max_quantiles_rad.items()}
    p_off = getattr(s, "p_violation_off", math.nan)  # NaN: no loop-off twins
    lines = [
        f"{s.name}: {s.samples} of {s.samples_planned} samples"
        + (" (PARTIAL: interrupted)" if s.partial else "")
        + f", {s.valid} valid, {s.invalid} invalid; {s.sampling} sampling, seed {s.seed}, "
        f"{s.duration_s:g} s each, alpha limit {s.alpha_limit_rad * DEG_PER_RAD:g} deg"
    ]
    if s.unstable is not None:
        lines.append(
            f"nominal design {s.unstable}: it tumbles whatever the dispersions "
            "(a sample with Δx ≤ 0 counts as a violation)"
        )
    if s.valid:
        lines.append("alpha max quantiles [deg]: " + ", ".join(f"{k} {v:.1f}" for k, v in q.items()))
    for r, p in list(s.resonance_probability.items())[:6]:
        lines.append(f"resonance {r}: P = {format_probability(p)}")
    for reason, c in list(s.invalid_reasons.items())[:3]:
        lines.append(f"invalid ({c}): {reason}")
    lo, hi = s.p_violation_ci95
    p = format_probability(s.p_violation, 4)
    lines.append(
        f"P(violation: alpha > {s.alpha_limit_rad * DEG_PER_RAD:g} deg) = {p}, 95 % interval "
        f"[{lo:.4f}, {hi:.4f}] (Wilson), {s.violated}/{s.valid}"
        + (" with the resonance-avoidance loop" if math.isfinite(p_off) else "")
    )
    if math.isfinite(p_off):
        lo, hi = s.p_violation_off_ci95
        lines.append(
            f"P(violation) with the loop off (the same samples) = {format_probability(p_off, 4)}, "
            f"95 % interval [{lo:.4f}, {hi:.4f}] (Wilson), {s.violated_off}/{s.valid}"
        )
    drivers = s.top_drivers
    if drivers:
        lines.append(
            "top drivers (Spearman rho with alpha max): "
            + ", ".join(f"{d.path} {d.spearman_alpha_max:+.2f}" for d in drivers)
        )
    return "\n".join(lines)


def sample_yaml(mapping: dict, values: dict, *, source: str, seed: int, sampling: str, index: int) -> str:
    """Sample ``index`` as a scenario YAML: a header naming the ensemble and the dispersed values, then the
    scenario (``mapping``, file units), ready for ``simulate``."""
    import yaml

    head = [
        f"# Sample {index} of the Monte Carlo ensemble {source} ({sampling} sampling, seed {seed}),",
        "# written as a scenario of its own: `cubesat-res simulate` of this file reruns the sample.",
        "# Dispersed values:",
    ]
    head += [f"#   {path}: {value!r}" for path, value in values.items()]
    return "\n".join(head) + "\n" + yaml.safe_dump(mapping, sort_keys=False, allow_unicode=True)
