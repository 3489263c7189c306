"""The lifetime study and the crossing timeline (analysis/lifetime.py, analysis/timeline.py)."""

from __future__ import annotations

import datetime as dt
import time
from pathlib import Path

import numpy as np
import pytest

from cubesat_res.analysis import lifetime as lt
from cubesat_res.analysis import timeline as tm
from cubesat_res.analysis.critical import critical_rates
from cubesat_res.config import load_scenario, validate_scenario
from cubesat_res.config.overrides import with_overrides
from cubesat_res.units import deg_to_rad

ROOT = Path(__file__).resolve().parents[2]
TIMELINE = ROOT / "scenarios" / "timeline-samsat-218d-400km.yaml"
TWO = (deg_to_rad(2.0), deg_to_rad(2.0))


@pytest.fixture(scope="module")
def cycle():
    sc = load_scenario(TIMELINE)
    return sc, lt.lifetime_study(sc)


@pytest.fixture(scope="module")
def paper():
    sc = with_overrides(load_scenario(TIMELINE), {"environment.atmosphere": {"model": "ussa76"}})
    return sc, lt.lifetime_study(sc)


def test_the_levels_of_the_cycle_order_the_lifetimes(cycle):
    sc, res = cycle
    assert res.mode == "cycle" and [r.level for r in res.runs] == ["p05", "p50", "p95"]
    life = {r.level: r.lifetime_s for r in res.runs}
    assert all(r.reached_floor for r in res.runs)
    # a denser atmosphere all along (the 95th percentile of F10.7) re-enters first
    assert life["p95"] < life["p50"] < life["p05"]
    for r in res.runs:
        assert np.all(np.diff(r.altitude_m) <= 0.0) and r.altitude_m[0] == pytest.approx(400e3)
        assert r.altitude_m[-1] == pytest.approx(res.floor_altitude_m, abs=1.0)  # the floor event, 1 m
        assert np.max(np.diff(r.time_s)) <= lt.SAMPLE_STEP_S + 1e-6


def test_the_timeline_follows_the_cycle(cycle):
    sc, res = cycle
    tl = tm.timeline(res, sc, TWO, 0.05)
    first = {lv: tl.first_crossings(lv)[0] for lv in ("p05", "p50", "p95")}
    # the first excitable curve met at 2 °/s is 3/4 direct at every level, met earliest at p95
    assert {(c.ratio_label, c.precession) for _, c in first.values()} == {("3/4", "direct")}
    assert first["p95"][0].start_s < first["p50"][0].start_s < first["p05"][0].start_s
    # where it is met: the critical rate at the entry is at the margin's edge, 2 (1 - 0.05) °/s
    w = first["p50"][0]
    assert w.start_rate_rad_s == pytest.approx(deg_to_rad(1.9), rel=2e-3)  # linear between samples a day apart


def test_the_paper_case_crosses_3_2_where_critical_puts_it(paper):
    """Barinova et al. 2021 §5: ω_x0 = 2 °/s, no curve at 400 km, λ = 3ω/2 first, at ≈ 374 km (`critical`: 377.8)."""
    sc, res = paper
    tl = tm.timeline(res, sc, TWO, 0.0, all_curves=True, altitude_m=(200e3, 400e3))
    crossings = tl.first_crossings("profile")
    w, c = crossings[0]
    assert (c.ratio_label, c.precession) == ("3/2", "direct") and not w.at_start
    grid = np.arange(370e3, 385e3, 10.0)
    crit = critical_rates(sc, grid)
    rate = next(x.rate_rad_s for x in crit.curves if x.ratio.label == "3/2" and x.precession == "direct")
    h_critical = float(np.interp(deg_to_rad(2.0), rate[::-1], grid[::-1]))
    assert h_critical == pytest.approx(377.8e3, abs=0.1e3)
    # the same altitude from the decay: the entry is linear in time between samples at most a day apart
    assert w.start_altitude_m == pytest.approx(h_critical, abs=50.0)
    # and every curve `critical` has crossing 2 °/s between 200 and 400 km is met on the way down, in that order
    grid = np.arange(200e3, 400e3 + 1.0, 100.0)
    crit = critical_rates(sc, grid)
    expected = []
    for x in crit.curves:
        s = np.sign(x.rate_rad_s - deg_to_rad(2.0))
        k = np.nonzero(np.isfinite(s[:-1]) & np.isfinite(s[1:]) & (s[:-1] != s[1:]))[0]
        if k.size:
            expected.append((float(grid[k[-1]]), x.ratio.label, x.precession))
    got = [(c.ratio_label, c.precession) for _, c in crossings]
    assert sorted(got) == sorted((lab, p) for _, lab, p in expected)
    direct = [lab for lab, p in got if p == "direct"]
    # the paper's Fig. 11: 3/2 and the 11 direct curves after it down to 200 km, from the highest down
    assert len(direct) == 12
    assert direct == [lab for _, lab, p in sorted(expected, reverse=True) if p == "direct"]


def test_a_band_passed_between_two_samples_is_found():
    t = np.array([0.0, 10.0, 20.0])
    h = np.array([3.0, 2.0, 1.0])
    rate = np.array([1.0, 3.0, 5.0])
    gaps = tm.band_gaps(rate, rate, 2.0, 2.0)  # below 0.5, -0.5, -1.5; above -0.5, 0.5, 1.5: crossed at t = 5
    (w,) = tm._windows(t, h, gaps, rate, 0.0, 0.0, 20.0)
    assert w.start_s == pytest.approx(5.0) and w.end_s == pytest.approx(5.0) and not w.at_start
    (w,) = tm._windows(t, h, gaps, rate, 0.25, 0.0, 20.0)  # both gaps <= 0.25 between t = 2.5 and 7.5
    assert (w.start_s, w.end_s) == pytest.approx((2.5, 7.5))
    assert tm._windows(t, h, gaps, rate, 0.25, 8.0, 20.0) == ()  # judged from t = 8 only


def test_a_wide_band_is_entered_between_two_samples():
    """A band [2, 3] and rates 1, 3.5 a segment apart: the rate reaches 2 at t = 4 (of 10), leaves 3 at t = 8; with
    the gaps clamped to 0 inside, the entry would fall on a sample (t = 10)."""
    t = np.array([0.0, 10.0])
    h = np.array([2.0, 1.0])
    rate = np.array([1.0, 3.5])
    (w,) = tm._windows(t, h, tm.band_gaps(rate, rate, 2.0, 3.0), rate, 0.0, 0.0, 10.0)
    assert (w.start_s, w.end_s) == pytest.approx((4.0, 8.0))
    # an interval of rates [r - 0.5, r + 0.5] reaches the band half a unit of rate earlier: t = 2 … 10
    (w,) = tm._windows(t, h, tm.band_gaps(rate - 0.5, rate + 0.5, 2.0, 3.0), rate, 0.0, 0.0, 10.0)
    assert (w.start_s, w.end_s) == pytest.approx((2.0, 10.0))


def test_the_timeline_is_fast_from_a_warm_start(cycle):
    sc, _ = cycle
    tm.lifetime_and_timeline(sc)
    t0 = time.perf_counter()
    tm.lifetime_and_timeline(sc)
    # measured 0.52 s on the 2-core machine (benchmarks/bench_lifetime.py); the target is 1 s, the bound
    # leaves room for a loaded CI machine
    assert time.perf_counter() - t0 < 3.0


def test_minxss_1_lifetime():
    """MinXSS-1, a 3U CubeSat of 3.5163 kg deployed from the ISS on 2016-05-16 (402 km, 51.65°), decayed on
    2017-05-06: 355 days (Mason et al., "MinXSS-2 CubeSat mission overview: improvements from the successful
    MinXSS-1 mission", arXiv:1706.06967: "MinXSS-1, which flew from 2016-05-16 to 2017-05-06"; the mass and orbit
    from the mission's record).
    The solar-cycle table holds observed months there, so p05 = p50 = p95.

    Its drag area is the uncertain input: a 3U (0.01 m² end-on, 0.034 m² side-on) with two deployed solar panels,
    pointed at the Sun, so the area facing the flow turns over every orbit; no published attitude-averaged area
    is used here. The test brackets the observed life between the predictions for 0.03 and 0.06 m² (c0 = 2.2,
    σ = 0.019–0.038 m²/kg: the body side-on to the panels half-on) and asks the middle, 0.045 m², to be within
    15 % — of the order of an empirical density model's spread against measured densities at 400 km (an
    assumption of this test, not a published figure) and of c0 (2.2 ± 10 %)."""
    observed_days = (dt.date(2017, 5, 6) - dt.date(2016, 5, 16)).days
    assert observed_days == 355

    def life(area):
        sc = validate_scenario(
            {
                "name": "minxss-1",
                "epoch": "2016-05-16T00:00:00Z",
                "satellite": {
                    "name": "MinXSS-1",
                    "mass_kg": 3.5163,
                    "length_m": 0.34,
                    "reference_area_m2": area,
                    "side_area_ratio": 3.4,
                    "drag_coefficient": 2.2,
                    "inertia_kg_m2": {"xx": 0.0067, "yy": 0.041, "zz": 0.041},
                    "com_offset_m": {"x": 0.02},
                },
                "orbit": {"altitude_km": 402, "inclination_deg": 51.65},
                "environment": {"atmosphere": {"model": "nrlmsis", "activity": {"cycle": "p50"}}},
            }
        )
        res = lt.lifetime_study(sc)
        days = [r.lifetime_s / 86400.0 for r in res.runs]
        assert max(days) - min(days) < 1e-6 * days[0]  # observed months: one history at every level
        return days[0]

    assert life(0.06) < observed_days < life(0.03)
    assert life(0.045) == pytest.approx(observed_days, rel=0.15)


def test_bad_inputs_name_the_parameter(cycle):
    from cubesat_res.errors import ScenarioError

    sc, _ = cycle
    with pytest.raises(ScenarioError, match="floor_km"):
        lt.lifetime_study(sc, floor_km=450.0)
    with pytest.raises(ScenarioError, match="max_years"):
        lt.lifetime_study(sc, max_years=0.0)
    with pytest.raises(ScenarioError, match="attitude"):
        lt.lifetime_study(sc, attitude="spinning")
    no_orbit = load_scenario(ROOT / "scenarios" / "check-samsat-218d.yaml")
    with pytest.raises(ScenarioError, match="orbit"):
        lt.lifetime_study(no_orbit)
