"""The planar analysis: equilibria, stability, wells and amplitudes (Belokonov & Kramlikh 2022, §2.1–2.3; docs/model.md#planar-model)."""

import math
from pathlib import Path

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from cubesat_res.analysis.planar import analyse_planar, oscillation_amplitudes, phase_portrait, well_of, wells
from cubesat_res.config import load_scenario
from cubesat_res.models import planar
from cubesat_res.outputs.reports.control import planar_summary

SCEN = Path(__file__).resolve().parents[2] / "scenarios"
coef = st.floats(1e-8, 1e-4)


@settings(max_examples=60, deadline=None)
@given(coef, coef)
def test_balancing_angle_and_stability(k_a, k_g):
    assume(abs(k_a - k_g) > 1e-9 * k_g)  # k_a = |k_g| is the degenerate bifurcation point (Δk = 0)
    eqs = planar.equilibria(k_a, k_g)
    zero = next(e for e in eqs if e.alpha_rad == 0.0)
    bal = [e for e in eqs if e.kind == "balancing"]
    if k_a < k_g:
        # T 2.2: cos α_b = k_a/|k_g|; α = 0 unstable, α_b stable (tolerance: float rounding only)
        assert not zero.stable
        assert len(bal) == 2 and all(e.stable for e in bal)
        assert math.cos(bal[0].alpha_rad) == pytest.approx(k_a / k_g, rel=1e-9, abs=1e-12)
    else:
        # docs/model.md#planar-model: with k_a > |k_g| the velocity direction is stable and there is no balancing angle
        assert zero.stable and not bal


@settings(max_examples=40, deadline=None)
@given(coef, coef)
def test_wells_bounded_by_saddles(k_a, k_g):
    # k_a = |k_g| is the degenerate bifurcation point (Δk = 0): the balancing angle merges with α = 0 and
    # the well has no depth (found by hypothesis at k_a = 6.948242117491027e-05, k_g one ulp above)
    assume(abs(k_a - k_g) > 1e-9 * k_g)
    for w in wells(k_a, k_g):
        c = w.equilibrium.alpha_rad
        assert w.lower_rad < c < w.upper_rad
        # the well bottom lies below the escape energy (a strict minimum of V between the saddles)
        assert planar.planar_energy(c, 0.0, k_a, k_g) < w.escape_energy


def test_small_amplitude_matches_linear():
    # a small oscillation: amplitudes → sqrt(Δα² + Δα'²/Δk) and Δk·that (linear limit, T 2.7); 1e-3 relative
    k_a, k_g = 1.3e-6, 2.8e-6
    w = well_of(1.0, k_a, k_g)
    dk = w.equilibrium.stiffness_per_s2
    da, dr = 1e-3, 2e-7
    a, r = oscillation_amplitudes(w.equilibrium.alpha_rad + da, dr, w, k_a, k_g)
    lin = math.hypot(da, dr / math.sqrt(dk))
    assert a == pytest.approx(lin, rel=2e-3)
    assert r == pytest.approx(lin * math.sqrt(dk), rel=2e-3)


def test_escape_gives_infinite_amplitude():
    k_a, k_g = 1.3e-6, 2.8e-6
    w = well_of(1.0, k_a, k_g)
    assert oscillation_amplitudes(1.0, 0.01, w, k_a, k_g) == (
        math.inf,
        math.inf,
    )  # 0.57 °/s is far above the separatrix


def test_appendix_a_scenario():
    # textbook appendix A at 450 km: α_b ≈ 62–63° (docs/model.md#planar-model)
    r = analyse_planar(load_scenario(SCEN / "planar-appendix-a-450km.yaml"))
    assert 62.0 <= math.degrees(r.balancing_angle_rad) <= 63.0
    s = planar_summary(r)
    stable = [e for e in s["equilibria"] if e["stable"]]
    assert len(stable) == 2
    # frequency = sqrt(Δk) = sqrt(|k_g| sin² α_b) (T 2.7 at cos α_b = k_a/|k_g|)
    assert stable[0]["frequency_rad_s"] == pytest.approx(math.sqrt(2.8e-6 * (1 - (1.3 / 2.8) ** 2)), rel=1e-12)


def test_portrait_track_conserves_energy():
    # the initial trajectory of the undamped model keeps E (planar_energy is its first integral); 1e-8 of the well depth
    k_a, k_g = 1.3e-6, 2.8e-6
    p = phase_portrait(k_a, k_g, 1.05, -1e-4, grid=(61, 41))
    e = planar.planar_energy(p.initial_track_alpha_rad, p.initial_track_rate_rad_s, k_a, k_g)
    assert np.ptp(e) < 1e-8 * (k_a + k_g)
