"""A detected event ends when its ratio stays unresolved for more than ``MAX_UNRESOLVED_WINDOWS`` windows in a
row or when the precession type changes; ``summary.json`` windows carry the precession type, σ and whether
the ratio was resolved, so "unresolved" differs from "no ratio near"."""

from __future__ import annotations

import math

import pytest

from cubesat_res.detection.flagging import IncrementalFlagger
from cubesat_res.detection.windows import WindowStats

DEG = math.pi / 180.0
W = 1000.0  # window length [s]


def _w(i, alpha_max_deg, label="3/4", precession="reverse", resolved=True):
    return WindowStats(
        t_start_s=i * W,
        t_end_s=(i + 1) * W,
        altitude_m=320e3,
        precession=precession,
        lambda_rad_s=0.0,
        omega_rad_s=0.01,
        ratio=0.75 if label else 0.9,
        nearest_label="3/4",
        nearest_value=0.75,
        critical_rate_rad_s=math.nan,
        omega_x_rad_s=0.0,
        alpha_max_rad=alpha_max_deg * DEG,
        alpha_min_rad=0.0,
        alpha_growth_rad=0.0,
        ratio_sigma=0.01 if resolved else 0.3,
        ratio_tol=0.03 if resolved else math.nan,
        matched_label=label if resolved else None,
        excitable=True if (label and resolved) else None,
    )


def _events(windows):
    f = IncrementalFlagger(30 * DEG, growth_threshold_rad=3 * DEG)
    for w in windows:
        f.add(w)
    return f.finish()


def test_a_long_unresolved_stretch_ends_the_event():
    # baseline, 3 locked windows growing 30 -> 40°, then 40 unresolved windows creeping up to 48°:
    # the old rule let the unresolved windows extend the event to the end of the run (t = 44 000 s).
    windows = [_w(0, 30), _w(1, 34), _w(2, 37), _w(3, 40)]
    windows += [_w(4 + k, 40 + 0.2 * k, resolved=False) for k in range(40)]
    (ev,) = _events(windows)
    assert ev.t_s == 1 * W
    assert ev.t_end_s == 4 * W  # ends at the last locked window
    assert ev.alpha_max_peak_rad == pytest.approx(40 * DEG)


def test_a_short_unresolved_gap_does_not_end_the_event():
    from cubesat_res.detection.flagging import MAX_UNRESOLVED_WINDOWS

    gap = MAX_UNRESOLVED_WINDOWS
    windows = [_w(0, 30), _w(1, 34)] + [_w(2 + k, 35, resolved=False) for k in range(gap)] + [_w(2 + gap, 45)]
    (ev,) = _events(windows)
    assert ev.t_s == 1 * W and ev.t_end_s == (3 + gap) * W


def test_a_change_of_precession_type_ends_the_event():
    windows = [
        _w(0, 30),
        _w(1, 34),
        _w(2, 38),
        _w(3, 39, precession="direct", resolved=False),
        _w(4, 40, precession="direct", resolved=False),
    ]
    (ev,) = _events(windows)
    assert ev.t_end_s == 3 * W and ev.precession == "reverse"


def test_summary_windows_carry_precession_sigma_and_resolved(tmp_path):
    import json
    from pathlib import Path

    from typer.testing import CliRunner

    from cubesat_res.cli import app

    scen = Path(__file__).resolve().parents[2] / "scenarios" / "fig07-reverse-3-4-fixed.yaml"
    r = CliRunner().invoke(
        app, ["simulate", str(scen), "--out", str(tmp_path / "o"), "--duration", "3000", "--summary-only"]
    )
    assert r.exit_code in (0, 1), r.output
    doc = json.loads((tmp_path / "o" / "summary.json").read_text())
    assert doc["windows"]
    for w in doc["windows"]:
        assert w["precession"] in ("direct", "reverse")
        assert "ratio_sigma" in w and isinstance(w["resolved"], bool)
        if not w["resolved"]:
            assert w["nearest_ratio"] is None and w["ratio_tolerance"] is None
