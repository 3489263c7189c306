"""Monte Carlo outcomes as columns: ``samples.csv`` read back into numpy columns (the block reader of unquoted
rows and the ``csv`` reader give the same columns bit for bit, each outcome the row that was written), the summary of the
columns equal to that of the outcome objects, the rank helper equal to its reference loop."""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np
import pytest

from cubesat_res.analysis.montecarlo.columns import SampleColumns, first_samples, sample_indices
from cubesat_res.analysis.montecarlo.run import SampleOutcome
from cubesat_res.analysis.montecarlo.summary import summarise
from cubesat_res.ensemble.statistics import ranks
from cubesat_res.outputs.reports import outcome_csv
from cubesat_res.outputs.reports.montecarlo import SamplesCsv

PATHS = ("initial_state.rates_deg_s.x", "initial_state.alpha_deg", "orbit.altitude_km")


def _outcomes(n: int, seed: int = 3, loop_off: bool = False) -> list[SampleOutcome]:
    """Outcomes with every kind of cell: NaNs, two resonances, reasons with spaces and non-ASCII text."""
    rng = np.random.default_rng(seed)
    out = []
    for i in range(n):
        values = {
            PATHS[0]: float(rng.uniform(0.2, 1.5)),
            PATHS[1]: float(rng.normal(20.0, 9.0)),
            PATHS[2]: float(rng.choice([300.0, 320.0, 340.0])),
        }
        u = float(rng.random())
        if u < 0.1:
            out.append(SampleOutcome(i, values, False, reason=f"orbit.altitude_km: below 200 km (≥ {i % 3})"))
            continue
        amax = float(rng.uniform(0.1, 2.2))
        events = (("1:1", "forward"), ("2:1", "reverse")) if u > 0.9 else ((("1:1", "forward"),) if u > 0.8 else ())
        out.append(
            SampleOutcome(
                index=i,
                values=values,
                valid=True,
                alpha_max_rad=amax,
                t_exceed_s=float(rng.uniform(0, 86400)) if amax > 1.5 else math.nan,
                violated=amax > 1.5,
                precession_start="reverse" if u < 0.5 else "forward",
                resonances=events,
                resonance_t_s=float(rng.uniform(0, 9e4)) if events else math.nan,
                resonance_altitude_m=float(rng.uniform(3e5, 3.4e5)) if events else math.nan,
                end_altitude_m=float(rng.uniform(2.9e5, 3.4e5)),
                wall_s=float(rng.uniform(0.01, 0.05)),
                violated_off=(amax > 1.0) if loop_off else None,
                alpha_max_off_rad=amax * 1.1 if loop_off else math.nan,
            )
        )
    return out


def _same(a: SampleOutcome, b: SampleOutcome, loop_off: bool = False) -> bool:
    """The same row of samples.csv (what a table keeps of an outcome: its floats as repr, so a row read back
    writes the same text; α in degrees, wall_s to 6 decimals)."""
    table = SamplesCsv("unused.csv", PATHS, loop_off)
    return table.row(a) == table.row(b) and a.index == b.index


@pytest.mark.parametrize("loop_off", [False, True])
def test_both_readers_give_the_outcomes_written_bit_for_bit(tmp_path, monkeypatch, loop_off):
    written = _outcomes(300, loop_off=loop_off)
    table = SamplesCsv(tmp_path / "samples.csv", PATHS, loop_off)
    table.start()
    table.append(written[150:])  # completion order: the second half first
    table.append(written[:150])
    monkeypatch.setattr(outcome_csv, "PLAIN_BLOCK_BYTES", 4096)  # many blocks, rows cut across reads
    plain = table.read()
    assert isinstance(plain, SampleColumns) and len(plain) == 300 and not table.in_task_order
    monkeypatch.setattr(SamplesCsv, "_plain_part", lambda self, b, memo: (_ for _ in ()).throw(outcome_csv.NotPlain()))
    by_csv = table.read()
    for k, o in enumerate(written):
        assert _same(plain[k], o, loop_off), k
        assert _same(by_csv[k], o, loop_off), k
    for name in ("indices", "values", "valid", "alpha_max_rad", "t_exceed_s", "wall_s", "violated_off"):
        assert getattr(plain, name).tobytes() == getattr(by_csv, name).tobytes(), name
    assert plain.reason == by_csv.reason and plain.resonances == by_csv.resonances


def test_a_quoted_cell_a_torn_row_and_a_repeated_sample_read_as_before(tmp_path):
    written = _outcomes(40)
    written[5] = SampleOutcome(5, written[5].values, False, reason='a reason, with a comma and "quotes"')
    table = SamplesCsv(tmp_path / "samples.csv", PATHS)
    table.start()
    table.append(written)
    again = SampleOutcome(7, written[7].values, False, reason="run again")
    table.append([again])  # sample 7 twice: the last row read wins
    with open(table.path, "a", encoding="utf-8") as fh:
        fh.write("41,0.5,1")  # a row torn by a kill: dropped
    with pytest.raises(outcome_csv.NotPlain):  # the block reader leaves this table to csv
        list(outcome_csv.plain_blocks(table.path, table.header))
    got = table.read()
    assert len(got) == 40 and _same(got[5], written[5]) and _same(got[7], again) and _same(got[39], written[39])
    clean = SamplesCsv(tmp_path / "clean.csv", PATHS)
    clean.start()
    clean.append([o for o in written if o.index != 5] + [again])
    with open(clean.path, "a", encoding="utf-8") as fh:
        fh.write("41,0.5,1")
    got = clean.read()  # the block reader: the same rules
    assert len(got) == 39 and _same(got[6], again) and sample_indices(got).tolist() == [i for i in range(40) if i != 5]


def test_a_foreign_header_is_refused_by_the_block_reader_and_the_csv_reader(tmp_path):
    table = SamplesCsv(tmp_path / "samples.csv", PATHS)
    table.start()
    table.append(_outcomes(5))
    other = SamplesCsv(tmp_path / "samples.csv", PATHS[:2])
    with pytest.raises(ValueError, match="columns do not match"):
        other.read()


def test_a_non_number_in_a_number_column_is_an_error_as_before(tmp_path):
    table = SamplesCsv(tmp_path / "samples.csv", PATHS)
    table.start()
    table.append(_outcomes(5))
    text = table.path.read_text(encoding="utf-8").splitlines()
    cells = text[2].split(",")
    cells[1] = "fast"
    text[2] = ",".join(cells)
    table.path.write_text("\n".join(text) + "\n", encoding="utf-8")
    with pytest.raises(ValueError, match="fast"):
        table.read()


def test_columns_are_a_sequence_of_the_outcomes():
    written = _outcomes(50, loop_off=True)
    cols = SampleColumns.from_outcomes(PATHS, reversed(written))  # sorted by index
    assert [o.index for o in cols] == list(range(50)) and cols.in_index_order
    assert all(_same(a, b, True) and a.wall_s == b.wall_s for a, b in zip(cols, written))
    part = cols[10:20]
    assert isinstance(part, SampleColumns) and [o.index for o in part] == list(range(10, 20))
    assert _same(cols[-1], written[-1], True)
    assert len(first_samples(cols, 12)) == 12 and len(first_samples(written, 12)) == 12
    with pytest.raises(IndexError):
        cols[50]


def test_rewrite_of_columns_writes_the_table_in_sample_order(tmp_path):
    written = _outcomes(120)
    table = SamplesCsv(tmp_path / "a.csv", PATHS)
    table.start()
    table.append(written)
    cols = table.read()
    copy = SamplesCsv(tmp_path / "b.csv", PATHS)
    copy.rewrite(cols)
    assert copy.path.read_bytes() == table.path.read_bytes()


def _plan(loop_off: bool = False):
    disp = (
        (PATHS[0], SimpleNamespace(kind="uniform")),
        (PATHS[1], SimpleNamespace(kind="normal")),
        (PATHS[2], SimpleNamespace(kind="choice")),
    )
    return SimpleNamespace(
        name="mc",
        samples=300,
        dispersions=disp,
        paths=PATHS,
        alpha_limit_rad=1.5,
        seed=1,
        sampling="random",
        fingerprint="f",
        duration_s=86400.0,
        start_altitude_m=3.2e5,
        unstable=None,
        loop_off=loop_off,
    )


@pytest.mark.parametrize("loop_off", [False, True])
def test_the_summary_of_columns_is_the_summary_of_the_outcomes(tmp_path, loop_off):
    written = _outcomes(300, loop_off=loop_off)
    table = SamplesCsv(tmp_path / "samples.csv", PATHS, loop_off)
    table.start()
    table.append(written)
    plan = _plan(loop_off)
    from_columns = summarise(plan, table.read())
    from_objects = summarise(plan, written)
    assert from_columns == from_objects
    # and against the counts themselves (the summary's inputs, not its code)
    valid = [o for o in written if o.valid]
    assert from_objects.violated == sum(o.violated for o in valid) and from_objects.valid == len(valid)
    assert from_objects.alpha_max_quantiles_rad["p50"] == float(np.quantile([o.alpha_max_rad for o in valid], 0.5))
    assert from_objects.resonance_probability["2:1 reverse"] == sum(len(o.resonances) == 2 for o in valid) / len(valid)
    if loop_off:
        assert from_objects.violated_off == sum(bool(o.violated_off) for o in valid)


def _ranks_reference(x):
    """The former loop: ties given their mean rank."""
    x = np.asarray(x, dtype=float)
    order = np.argsort(x, kind="mergesort")
    xs = x[order]
    r = np.empty(x.size)
    i = 0
    while i < x.size:
        j = i
        while j + 1 < x.size and xs[j + 1] == xs[i]:
            j += 1
        r[order[i : j + 1]] = 0.5 * (i + j) + 1.0
        i = j + 1
    return r


def test_ranks_equal_the_reference_loop_with_ties_and_nans():
    rng = np.random.default_rng(0)
    for t in range(200):
        n = int(rng.integers(0, 120))
        x = rng.integers(0, int(rng.integers(1, 12)), n).astype(float)
        if t % 3 == 0:
            x[rng.random(n) < 0.2] = np.nan
        if t % 5 == 0:
            x = rng.random(n)
        assert ranks(x).tobytes() == _ranks_reference(x).tobytes(), x
