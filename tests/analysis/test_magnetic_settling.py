"""Passive magnetic settling against a published case: CSSWE (scenarios/magnetic-csswe-pmac.yaml).

Gerhardt & Palo, "Passive Magnetic Attitude Control for CubeSat Spacecraft" (AIAA/USU Conference on Small
Satellites, 2010): their simulation of CSSWE settles within 10° of the field lines after 6.5 days. The inputs are
those a public re-implementation of that paper carries (docs/validation.md#passive-magnetic-settling-csswe).

The tolerance is wide on purpose, a factor 2.5 either way: the paper's rods switch between the two limiting
branches of the arctan loop at each reversal of dB/dt (a full major loop every half cycle), while this model's rods
follow the Flatley–Henretty differential loop, whose minor loops dissipate less when the field swings by little
more than the coercivity (here |H| ≲ 2 H_c) — so settling is expected slower, by a factor of order 2; the field
(IGRF-14 at the epoch against the paper's) and the release attitude differ too. What it catches: rods that do not
damp (no settling in 16 days) or damp an order of magnitude too much (settled within a day and a half).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from cubesat_res.analysis.simulate.run import build_setup, integrate
from cubesat_res.config import load_scenario
from cubesat_res.models.torque_history import torques_along
from cubesat_res.units import rad_to_deg

SCENARIO = Path(__file__).resolve().parents[2] / "scenarios" / "magnetic-csswe-pmac.yaml"
PUBLISHED_DAYS = 6.5  # Gerhardt & Palo 2010: within 10° of the field lines


def angle_to_field_deg(scenario):
    """Times [days] and the angle between the magnet (body z) and the local field [deg] along the run."""
    setup = build_setup(scenario)
    out = integrate(setup)
    b = torques_along(out.t_s, out.y, setup.params)["field_body_T"]
    cos = b[:, 2] / np.linalg.norm(b, axis=1)
    return out.t_s / 86400.0, rad_to_deg(np.arccos(np.clip(cos, -1.0, 1.0)))


def settling_day(t_days, angle_deg, orbit_days: float, limit_deg: float = 10.0):
    """The start of the first orbit whose mean angle is within ``limit_deg`` and stays so for every later orbit."""
    edges = np.arange(0.0, t_days[-1], orbit_days)
    means = np.array([angle_deg[(t_days >= a) & (t_days < a + orbit_days)].mean() for a in edges])
    above = np.nonzero(means > limit_deg)[0]
    k = above[-1] + 1 if above.size else 0
    return float(edges[k]) if k < edges.size else None


@pytest.mark.slow  # 16 days with four rods: ≈ 6 s of integration
def test_csswe_settles_within_10_deg_in_a_time_of_the_published_order():
    sc = load_scenario(SCENARIO)
    t, ang = angle_to_field_deg(sc)
    orbit_days = 5800.0 / 86400.0  # a 600 km orbit's period
    day = settling_day(t, ang, orbit_days)
    assert day is not None, "not settled within 16 days"
    # measured: 13.5 days (mean over an orbit within 10° for good), against the published 6.5
    assert PUBLISHED_DAYS / 2.5 <= day <= PUBLISHED_DAYS * 2.5
    assert np.mean(ang[t < 1.0]) > 45.0  # it starts tumbling (the angle covers the sphere: mean ≈ 90°)
