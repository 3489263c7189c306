"""Resonance theory against Barinova, Belokonov & Timbai 2021 (docs/model.md#resonance-theory, docs/validation.md#samsat-218d).

Published critical rates are read off the paper's text and figures (two significant digits).
With the U.S. Standard Atmosphere 1976 (official tables) docs/validation.md#samsat-218d states they are reproduced
within 5 %; the paper's own atmosphere is unnamed (GOST 4401-81 differs from USSA76 by up to
2.5 % in density, i.e. ~1.3 % in rate, over 250–400 km), so 5 % is the tolerance.
"""

from __future__ import annotations

import numpy as np
import pytest

from cubesat_res.analysis.critical import critical_curves
from cubesat_res.models import resonance
from cubesat_res.models.atmosphere import ussa76_density
from cubesat_res.models.satellite import SatelliteParams
from cubesat_res.units import deg_to_rad, rad_to_deg


def samsat(**over) -> SatelliteParams:
    """SamSat-218D (docs/validation.md#samsat-218d) with optional overrides of inertia diagonal / offsets."""
    iy = over.get("iy", 0.014)
    iz = over.get("iz", 0.014)
    d = np.array([0.05, over.get("dy", 0.0), over.get("dz", 0.0)])
    return SatelliteParams("SamSat-218D", 1.8, 0.328, 0.01, 3.28, 2.2, np.diag([0.004, iy, iz]), d)


def crit_deg_s(sat, label, precession, altitude_km):
    h = np.array([altitude_km * 1e3])
    wa = resonance.omega_a_rad_s(h, ussa76_density(h), sat)
    from fractions import Fraction

    k = float(Fraction(label))
    return rad_to_deg(float(resonance.critical_rate_rad_s(k, precession, wa, resonance.relative_axial_inertia(sat))[0]))


PUBLISHED = [
    # (figure, satellite overrides, ratio, precession, altitude km, published °/s)
    ("Fig. 4", {}, "0", "direct", 318.5, 0.65),
    ("Fig. 7", {}, "3/4", "reverse", 311.0, 0.36),
    ("Fig. 8", {"dz": 0.005}, "3/5", "reverse", 324.0, 0.12),
    ("Fig. 10", {"iy": 0.0125, "iz": 0.0155}, "-1/3", "direct", 296.8, 0.28),
    ("text", {}, "3/2", "direct", 374.0, 2.0),
]


@pytest.mark.parametrize("fig,over,label,prec,h_km,published", PUBLISHED, ids=[p[0] for p in PUBLISHED])
def test_published_critical_rates(fig, over, label, prec, h_km, published):
    computed = crit_deg_s(samsat(**over), label, prec, h_km)
    # Barinova et al. 2021 (docs/validation.md#samsat-218d): within 5 % with USSA76 (see module docstring).
    assert computed == pytest.approx(published, rel=0.05), f"{fig}: {computed:.4f} vs {published}"


def test_text_two_deg_s_direct_crossings():
    """Paper's text: ω_x = 2 °/s, direct: no critical curve at 400 km, 3/2 at ≈374 km, 11 more down to 200 km."""
    sat = samsat()
    h = np.linspace(200e3, 400e3, 4001)
    res = critical_curves(sat, ussa76_density, h)
    target = deg_to_rad(2.0)
    at_400 = [
        c
        for c in res.curves_for("direct")
        if np.isfinite(c.rate_rad_s[-1]) and abs(c.rate_rad_s[-1] - target) < 1e-3 * target
    ]
    assert at_400 == []  # no curve at 2 °/s at 400 km
    crossings = {}
    for c in res.curves_for("direct"):
        f = c.rate_rad_s - target
        idx = np.flatnonzero(np.isfinite(f[:-1]) & np.isfinite(f[1:]) & (np.sign(f[:-1]) != np.sign(f[1:])))
        if idx.size:
            crossings[c.ratio.label] = h[idx[-1]] / 1e3
    # the first curve met descending from 400 km is 3/2, at ≈374 km (5 % in rate ≈ 3 km in altitude)
    first = max(crossings, key=crossings.get)
    assert first == "3/2"
    assert crossings["3/2"] == pytest.approx(374.0, abs=4.0)
    # "11 more critical curves crossed down to 200 km": exact count (paper's text)
    assert len(crossings) - 1 == 11


def test_ratio_table_counts_and_shape_excitability():
    """19 direct and 7 reverse ratios; symmetric offset-free SamSat-218D excites exactly the shape ratios."""
    assert len(resonance.ratios_for("direct")) == 19
    assert len(resonance.ratios_for("reverse")) == 7
    present = resonance.design_causes(samsat())
    assert present == {"shape"}
    excitable = {
        (r.label, p)
        for p in resonance.PRECESSIONS
        for r in resonance.ratios_for(p)
        if resonance.is_excitable(r, present)
    }
    assert excitable == {
        ("0", "direct"),
        ("-1/4", "direct"),
        ("1/4", "direct"),
        ("1/2", "direct"),
        ("3/4", "direct"),
        ("3/4", "reverse"),
    }


def test_causes_detected():
    assert resonance.design_causes(samsat(dz=0.005)) == {"shape", "dz"}
    assert resonance.design_causes(samsat(iy=0.0125, iz=0.0155)) == {"shape", "delta_i"}
    tensor = np.array([[0.004, -1e-4, 0.0], [-1e-4, 0.014, -2e-4], [0.0, -2e-4, 0.014]])
    sat = SatelliteParams("x", 1.8, 0.328, 0.01, 3.28, 2.2, tensor, np.array([0.05, 0.001, 0.0]))
    assert resonance.design_causes(sat) == {"shape", "Ixy", "Iyz", "dy"}


def test_no_solution_cases():
    """d ≤ 0 or a non-positive denominator of eq. (29) give no rate (docs/model.md#resonance-theory)."""
    wa = np.array([0.01])
    ix = resonance.relative_axial_inertia(samsat())
    assert np.isnan(resonance.critical_rate_rad_s(3.0, "direct", wa, ix)).all()  # d = 7: denominator < 0
    assert np.isnan(resonance.critical_rate_rad_s(0.5, "reverse", wa, ix)).all()  # d = 0
    assert np.isnan(resonance.critical_rate_rad_s(-0.5, "direct", wa, ix)).all()  # d = 0
    assert np.isfinite(resonance.critical_rate_rad_s(2.0, "direct", wa, ix)).all()  # d = 5: denominator > 0


def test_scaling_with_dynamic_pressure():
    """ω_x,kr ∝ ω_a ∝ sqrt(ρ V²): doubling ρ multiplies every critical rate by √2 (eq. (29))."""
    sat = samsat()
    h = np.array([250e3, 300e3, 350e3])
    rho = ussa76_density(h)
    ix = resonance.relative_axial_inertia(sat)
    for r in resonance.ratios_for("direct"):
        a = resonance.critical_rate_rad_s(r.value, "direct", resonance.omega_a_rad_s(h, rho, sat), ix)
        b = resonance.critical_rate_rad_s(r.value, "direct", resonance.omega_a_rad_s(h, 2 * rho, sat), ix)
        np.testing.assert_allclose(b[np.isfinite(a)], np.sqrt(2) * a[np.isfinite(a)], rtol=1e-12)
    # and ω_a² ∝ V² at fixed ρ: compare two altitudes with the same density
    wa = resonance.omega_a_rad_s(h, np.full(3, 1e-11), sat)
    v2 = resonance.orbital_speed_m_s(h) ** 2
    np.testing.assert_allclose(wa**2 / v2, (wa**2 / v2)[0], rtol=1e-12)


def test_lambda_omega_consistent_with_critical_rate():
    """At ω_x = ω_x,kr, eqs (27)–(28) give λ = k_res ω exactly (eq. (29) is derived from them)."""
    sat = samsat()
    ix = resonance.relative_axial_inertia(sat)
    wa = 0.01
    for prec in resonance.PRECESSIONS:
        for r in resonance.ratios_for(prec):
            wx = float(resonance.critical_rate_rad_s(r.value, prec, np.array([wa]), ix)[0])
            if not np.isfinite(wx):
                continue
            R = ix * wx
            G = R + (1.0 if prec == "direct" else -1.0)  # only sign(R − G) matters in (27)
            lam, om = resonance.lambda_omega(R, G, wa, ix)
            assert lam == pytest.approx(r.value * om, rel=1e-9, abs=1e-12), (r.label, prec)


def test_rg_precession_of_paper_cases():
    """R, G of eq. (6) for the paper's initial states: Fig. 7 reverse, Fig. 4 and Fig. 10 direct."""
    ix = 0.004 / 0.014
    r, g = resonance.rg_from_rates(deg_to_rad(np.array([0.35, 0, 0])), deg_to_rad(30), 0.0, ix)
    assert resonance.precession_type(r, g) == "reverse"
    r, g = resonance.rg_from_rates(deg_to_rad(np.array([0.6, 0, 0.25])), deg_to_rad(30), 0.0, ix)
    assert resonance.precession_type(r, g) == "direct"
    r, g = resonance.rg_from_rates(deg_to_rad(np.array([0.3, 0, 0.3])), deg_to_rad(20), deg_to_rad(45), ix)
    assert resonance.precession_type(r, g) == "direct"
