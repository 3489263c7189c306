"""A statically unstable design (centre of mass aft of the geometric centre, Δx ≤ 0) has no ω_a and so
no critical rate: every ``check`` method must FAIL it (exit 1) with the reason, and the ``montecarlo``
and ``atlas`` summaries must say so. Regression case: tests/data/check-3u-aft.yaml (Δx = −2 cm)."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from cubesat_res.models.satellite import SatelliteParams

STATIC_INSTABILITY = "statically unstable: Δx ≤ 0, the aerodynamic torque does not restore"
AFT = Path(__file__).resolve().parents[1] / "data" / "check-3u-aft.yaml"


def _cli(args):
    from typer.testing import CliRunner

    from cubesat_res.cli import app

    return CliRunner().invoke(app, [str(a) for a in args])


def _sat(dx_m: float) -> SatelliteParams:
    return SatelliteParams("s", 4.0, 0.34, 0.01, 3.4, 2.2, np.diag([0.0067, 0.041, 0.041]), np.array([dx_m, 0, 0]))


def test_static_instability_is_the_sign_of_delta_x():
    from cubesat_res.models.resonance import static_instability

    assert static_instability(_sat(0.01)) is None
    assert static_instability(_sat(0.0)).startswith(STATIC_INSTABILITY)
    assert static_instability(_sat(-0.02)).startswith(STATIC_INSTABILITY)


@pytest.mark.parametrize("method", ["formula", "monte-carlo", "atlas"])
def test_every_check_method_fails_the_aft_3u(method):
    # Regression: the formula check printed PASS (exit 0, empty table, passed: true): no ω_a, no curve, no violation.
    text = _cli(["check", AFT, "--method", method])
    assert text.exit_code == 1, text.output
    assert "FAIL: statically unstable: Δx ≤ 0, the aerodynamic torque does not restore" in text.output
    assert "PASS" not in text.output
    doc = _cli(["check", AFT, "--method", method, "--format", "json"])
    assert doc.exit_code == 1, doc.output
    d = json.loads(doc.output)
    assert d["passed"] is False and d["reason"].startswith(STATIC_INSTABILITY)


def test_check_with_activity_levels_fails_the_aft_3u(tmp_path):
    text = AFT.read_text().replace("model: ussa76", "model: nrlmsis, activity: moderate")
    path = tmp_path / "aft-msis.yaml"
    path.write_text(text)
    r = _cli(["check", path, "--activity", "low:high"])
    assert r.exit_code == 1, r.output
    assert STATIC_INSTABILITY in r.output


def test_atlas_summary_says_unstable_and_has_no_clear_window(tmp_path):
    r = _cli(
        [
            "atlas",
            AFT,
            "-o",
            tmp_path / "at",
            "-q",
            "--no-plots",
            "-j",
            "1",
            "--spin",
            "0.5:1.0:0.5",
            "--alt",
            "320:320:10",
            "--duration",
            "500",
        ]
    )
    assert r.exit_code == 0, r.output
    assert f"design {STATIC_INSTABILITY}" in r.output
    d = json.loads((tmp_path / "at" / "atlas.json").read_text())
    assert d["statically_unstable"].startswith(STATIC_INSTABILITY)
    assert d["clear_spin_windows_deg_s"] == []


def test_montecarlo_summary_says_unstable_and_counts_every_sample_violated(tmp_path):
    # 500 s: far too short for α to pass 90° from ≤ 20°; the samples violate because they are unstable.
    r = _cli(["montecarlo", AFT, "-o", tmp_path / "mc", "-q", "--no-plots", "-j", "1", "--samples", "2"])
    assert r.exit_code == 0, r.output
    assert f"nominal design {STATIC_INSTABILITY}" in r.output
    d = json.loads((tmp_path / "mc" / "summary.json").read_text())
    assert d["statically_unstable"].startswith(STATIC_INSTABILITY)
    assert d["counts"]["violated"] == d["counts"]["valid"] == 2
