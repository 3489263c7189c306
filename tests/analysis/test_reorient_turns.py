"""``reorient`` treats α modulo 360°: every method plans to the equivalent target the time-optimal program
reaches first (``control.target_turns: nearest``, the default), a spatial flight that misses its box
exits 1 with ``MISSED:`` lines, and the energy comparison says "more"/"less" with a positive number."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]


def _scenario(tmp_path, alpha0, rate0, u_max="5.0e-6", extra="", aero="true", name="r"):
    path = tmp_path / f"{name}.yaml"
    path.write_text(f"""name: {name}
satellite: {ROOT / "configs" / "textbook-appendix-b.yaml"}
orbit: {{altitude_km: 415.0, inclination_deg: 51.6}}
environment:
  atmosphere: {{model: ussa76}}
  aerodynamics: {aero}
  gravity_gradient: {aero}
  orbital_decay: false
control:
  mode: reorient
  max_torque_Nm: {u_max}
  from: {{alpha_deg: {alpha0}, rate_deg_s: {rate0}}}
  to:   {{alpha_deg: 0, rate_deg_s: 0}}
  duration_s: 1400
{extra}""")
    return path


def _problem(path):
    from cubesat_res.analysis.reorient.problem import problem_from_scenario
    from cubesat_res.config.loader import load_scenario

    return problem_from_scenario(load_scenario(path))


def test_a_satellite_that_cannot_stop_is_not_unwound(tmp_path):
    # u_max 100x smaller than the book's: stopping from +1 °/s takes 3447°; the old plan went to 0° and swung
    # out to ~3570° before unwinding ten turns.
    from cubesat_res.analysis.reorient.plan import analyse

    p = _problem(_scenario(tmp_path, 120, 1, u_max="5.0e-8", aero="false"))
    assert p.target_turns == 10
    assert math.degrees(p.alpha_target_rad) == pytest.approx(3600.0, abs=1e-9)
    r = analyse(p, "time-optimal").methods["time-optimal"]
    a = np.degrees(r.trajectory.alpha_rad)
    assert a.max() - a[-1] < 1.0  # no swing beyond the target and back
    assert r.feasible and r.duration_s < 7000.0  # the stop alone takes 2π/… ≈ 6 900 s; 0° took ~18 900 s


def test_inverse_and_min_energy_plan_to_the_nearest_equivalent(tmp_path):
    # From 120° at +1 °/s to 0° (book satellite and torque): the old plans swung to 315–345° and back to 0°.
    from cubesat_res.analysis.reorient.plan import analyse

    p = _problem(_scenario(tmp_path, 120, 1))
    assert math.degrees(p.alpha_target_rad) % 360.0 == pytest.approx(0.0, abs=1e-9)
    res = analyse(p, "all").methods
    for key in ("inverse", "min-energy", "time-optimal"):
        a = np.degrees(res[key].trajectory.alpha_rad)
        assert a[-1] == pytest.approx(360.0, abs=0.01), key
        assert a.max() < 540.0 and a.min() > 119.0, key  # to 360°, never back through 0° (no turn unwound)


def test_as_written_keeps_the_target(tmp_path):
    p = _problem(_scenario(tmp_path, 120, 1, extra="  target_turns: as_written\n"))
    assert p.target_turns == 0 and p.alpha_target_rad == 0.0


def test_the_book_case_keeps_its_published_target():
    p = _problem(ROOT / "scenarios" / "reorient-appendix-b-all.yaml")
    assert p.target_turns == 0 and p.alpha_target_rad == 0.0


def test_energy_comparison_says_more_with_a_positive_number():
    from types import SimpleNamespace

    from cubesat_res.outputs.reports.tables import reorient_text

    prob = SimpleNamespace(
        name="x", k_a_per_s2=0.0, k_g_per_s2=0.0, max_torque_Nm=1.0, target_turns=0, alpha_target_rad=0.0
    )
    summary = {"comparison": {"duration_s": 100.0, "inverse_energy_saving_percent": -434.3}}
    text = reorient_text(SimpleNamespace(problem=prob, methods={}), summary, "all")
    assert "needs 434.3 % more energy than the bang-bang" in text
    assert "-434.3" not in text and "−434.3" not in text


@pytest.mark.slow  # ~20 s: a spatial flight
def test_a_spatial_flight_that_misses_exits_1(tmp_path):
    from typer.testing import CliRunner

    from cubesat_res.cli import app

    r = CliRunner().invoke(
        app,
        [
            "reorient",
            str(ROOT / "scenarios" / "reorient-appendix-b-time-optimal.yaml"),
            "-m",
            "time-optimal",
            "-o",
            str(tmp_path / "o"),
            "--fly",
            "spatial",
            "--spin",
            "3",
        ],
    )
    assert r.exit_code == 1, r.output
    assert "MISSED: " in r.output and "time-optimal flown on the spatial model misses the target box" in r.output
