"""Tests of cubesat_res.models.atmosphere.

Official values: tests/data/ussa76_reference.csv (U.S. Standard Atmosphere 1976, NOAA-S/T 76-1562,
Part 4 Table I, printed to 4 significant digits; sources per row in the file's header).
"""

from __future__ import annotations

import csv
import importlib.util
import math
import socket
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from cubesat_res.models import atmosphere as atm

HERE = Path(__file__).resolve().parents[1]
ROOT = HERE.parent
REFERENCE = HERE / "data" / "ussa76_reference.csv"


def _reference_rows() -> list[tuple[float, str, str]]:
    with REFERENCE.open(newline="") as fh:
        reader = csv.DictReader(line for line in fh if not line.startswith("#"))
        return [(float(r["altitude_km"]), r["density_kg_m3"], r["source"]) for r in reader]


# --------------------------------------------------------------------------------------------
# ussa76
# --------------------------------------------------------------------------------------------
@pytest.mark.parametrize(("altitude_km", "printed", "source"), _reference_rows())
def test_ussa76_reproduces_official_table_value(altitude_km, printed, source):
    # Source: NOAA-S/T 76-1562 Table I (row's source key, see the CSV header).
    # Tolerance: 0.05 % relative = the largest possible print rounding of a 4-digit value
    # (half a unit in the 4th digit of a mantissa 1.000). Measured worst: 0.035 % (320 km).
    # Our integration of the standard's equations differs from the committee's in the last
    # printed digit at a few rows (e.g. 850 km: 0.013 % = 1.03 units of 1e-18), so "rounds
    # to the printed digits" would be too strict; 0.05 % still catches any real error.
    rho = atm.ussa76_density(altitude_km * 1e3)
    official = float(printed)
    tol = 5e-4 * official
    assert abs(rho - official) <= tol, f"{altitude_km} km ({source}): {rho:.5e} vs {printed}"


def test_ussa76_table_values_300_and_400_km():
    # Source: NOAA-S/T 76-1562 Table I: 1.916e-11 kg/m^3 at 300 km, 2.803e-12 at 400 km
    # (docs/validation.md#samsat-218d). Tolerance 0.05 %: the 4-digit print rounding.
    assert atm.ussa76_density(300e3) == pytest.approx(1.916e-11, rel=5e-4)
    assert atm.ussa76_density(400e3) == pytest.approx(2.803e-12, rel=5e-4)


def test_ussa76_is_not_the_ussa1976_pypi_profile():
    # The `ussa1976` PyPI package is 3-7 % above the official tables at 200-500 km (docs/validation.md#samsat-218d,
    # atmosphere). Our 250 km value must be within 0.1 % of Table I (6.073e-11), far from +3 %.
    assert abs(atm.ussa76_density(250e3) / 6.073e-11 - 1.0) < 1e-3


def test_ussa76_monotone_decreasing():
    # Physics: hydrostatic density falls with altitude everywhere in the standard (86-1000 km).
    h = np.linspace(86e3, 1000e3, 20001)
    rho = atm.ussa76_density(h)
    assert np.all(np.diff(rho) < 0.0)


def test_ussa76_exact_at_table_nodes_and_log_linear_between():
    # Log-interpolation is exact at the nodes (tolerance: float64 round-off of exp(log(x))),
    # and between two nodes rho is their geometric mean at the midpoint.
    table_h, table_rho = atm.ussa76_table()
    np.testing.assert_allclose(atm.ussa76_density(table_h), table_rho, rtol=1e-13)
    mid = 0.5 * (table_h[:-1] + table_h[1:])
    np.testing.assert_allclose(atm.ussa76_density(mid), np.sqrt(table_rho[:-1] * table_rho[1:]), rtol=1e-12)


def test_ussa76_table_is_read_only_and_spans_range():
    table_h, table_rho = atm.ussa76_table()
    assert not table_h.flags.writeable and not table_rho.flags.writeable
    with pytest.raises(ValueError):
        table_rho[0] = 1.0
    assert (table_h[0], table_h[-1]) == atm.ALTITUDE_RANGE_M["ussa76"]
    # Table spacing: <= 0.5 km below 150 km, <= 1 km above.
    dh = np.diff(table_h)
    assert np.all(dh[table_h[:-1] < 150e3] <= 500.0) and np.all(dh <= 1000.0)


def test_ussa76_interpolation_error_below_limit():
    # Requirement: log-interpolation error of the shipped table < 0.2 % in 150-600 km. Measured here
    # against the generator's fine (2 m step) solution of the standard's equations; the
    # generator must also reproduce the packaged table (regeneration check, rtol 1e-7 =
    # the 8 significant digits written to the CSV).
    script = ROOT / "tools" / "ussa76" / "generate_ussa76.py"
    spec = importlib.util.spec_from_file_location("generate_ussa76", script)
    gen = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(gen)
    z, rho, _, _ = gen.compute(2.0)
    table_h, table_rho = atm.ussa76_table()
    np.testing.assert_allclose(gen.sample(z, rho, table_h, 2.0), table_rho, rtol=1e-7)
    band = (z >= 150e3) & (z <= 600e3)
    err = np.max(np.abs(atm.ussa76_density(z[band]) / rho[band] - 1.0))
    assert err < 2e-3
    assert err < 2e-4  # measured 1.1e-4; guards against a coarser table slipping in
    err_all = np.max(np.abs(atm.ussa76_density(z) / rho - 1.0))
    assert err_all < 5e-4  # measured 3.8e-4 (at 109.8 km, 0.5 km spacing)


@pytest.mark.parametrize("h_m", [85_999.0, 1_000_001.0, -1.0, math.nan, math.inf])
def test_ussa76_out_of_range_raises(h_m):
    with pytest.raises(ValueError, match="ussa76"):
        atm.ussa76_density(h_m)
    with pytest.raises(ValueError):
        atm.ussa76_density(np.array([300e3, h_m]))


def test_shapes_scalar_and_array():
    assert np.ndim(atm.ussa76_density(300e3)) == 0
    h = np.full((2, 3), 300e3)
    out = atm.ussa76_density(h)
    assert out.shape == (2, 3) and out.dtype == np.float64
    assert atm.ussa76_density(np.array([])).shape == (0,)


@settings(max_examples=50, deadline=None)
@given(st.floats(86e3, 1000e3), st.floats(86e3, 1000e3))
def test_ussa76_order_property(h1, h2):
    # Property: higher altitude never has higher density (monotone table, monotone interpolation).
    lo, hi = min(h1, h2), max(h1, h2)
    assert atm.ussa76_density(hi) <= atm.ussa76_density(lo)


# --------------------------------------------------------------------------------------------
# exponential
# --------------------------------------------------------------------------------------------
def test_exponential_reference_point_and_scale_height():
    rho0, h0, hs = 1.916e-11, 300e3, 50e3
    # Definition rho(h0) = rho0; tolerance: float64 round-off.
    assert atm.exponential_density(h0, rho0, h0, hs) == pytest.approx(rho0, rel=1e-15)
    # Over one scale height the density falls by e (definition of H); round-off tolerance.
    ratio = atm.exponential_density(h0, rho0, h0, hs) / atm.exponential_density(h0 + hs, rho0, h0, hs)
    assert ratio == pytest.approx(math.e, rel=1e-14)
    out = atm.exponential_density(np.array([200e3, 400e3]), rho0, h0, hs)
    np.testing.assert_allclose(out, rho0 * np.exp(np.array([2.0, -2.0])), rtol=1e-14)


@pytest.mark.parametrize("h_m", [-1.0, 2000e3 + 1.0, math.nan])
def test_exponential_out_of_range_raises(h_m):
    with pytest.raises(ValueError, match="exponential"):
        atm.exponential_density(h_m, 1e-11, 300e3, 50e3)


def test_exponential_rejects_bad_parameters():
    with pytest.raises(ValueError):
        atm.exponential_density(300e3, 0.0, 300e3, 50e3)
    with pytest.raises(ValueError):
        atm.exponential_density(300e3, 1e-11, 300e3, -1.0)


# --------------------------------------------------------------------------------------------
# table
# --------------------------------------------------------------------------------------------
def test_table_exact_at_nodes_and_geometric_mean_between():
    th = np.array([200e3, 300e3, 400e3])
    tr = np.array([2.541e-10, 1.916e-11, 2.803e-12])
    np.testing.assert_allclose(atm.table_density(th, th, tr), tr, rtol=1e-13)
    # Log-linear: midpoint is the geometric mean of the neighbours (tolerance: round-off).
    assert atm.table_density(250e3, th, tr) == pytest.approx(math.sqrt(tr[0] * tr[1]), rel=1e-12)
    assert atm.table_altitude_range_m(th) == (200e3, 400e3)


@pytest.mark.parametrize("h_m", [199e3, 401e3, math.nan])
def test_table_out_of_range_raises(h_m):
    th = np.array([200e3, 300e3, 400e3])
    tr = np.array([2.541e-10, 1.916e-11, 2.803e-12])
    with pytest.raises(ValueError, match="table"):
        atm.table_density(h_m, th, tr)


def test_table_rejects_malformed_tables():
    with pytest.raises(ValueError):
        atm.table_density(250e3, [300e3, 200e3], [1e-11, 1e-10])  # not increasing
    with pytest.raises(ValueError):
        atm.table_density(250e3, [200e3, 300e3], [1e-10, 0.0])  # non-positive density
    with pytest.raises(ValueError):
        atm.table_density(250e3, [200e3], [1e-10])  # too short


# --------------------------------------------------------------------------------------------
# nrlmsis
# --------------------------------------------------------------------------------------------
@pytest.fixture
def no_network(monkeypatch):
    """Fail loudly if anything opens a socket or asks pymsis for space-weather data."""
    import pymsis.msis
    import pymsis.utils

    def refuse(*args, **kwargs):
        raise AssertionError("network / space-weather file access attempted")

    monkeypatch.setattr(socket.socket, "connect", refuse)
    monkeypatch.setattr(socket, "create_connection", refuse)
    monkeypatch.setattr(pymsis.utils, "download_f107_ap", refuse)
    monkeypatch.setattr(pymsis.utils, "get_f107_ap", refuse)
    monkeypatch.setattr(pymsis.msis, "get_f107_ap", refuse)


MODERATE = dict(
    f107_sfu=150.0,
    f107a_sfu=150.0,
    ap=15.0,
    # A date far beyond any space-weather file: only explicit indices can make this work.
    time_utc=np.datetime64("2091-03-20T12:00:00"),
    latitude_rad=math.radians(45.0),
    longitude_rad=math.radians(30.0),
)


def test_nrlmsis_offline_finite_float64_and_near_ussa76(no_network):
    h = np.linspace(150e3, 800e3, 14)
    rho = atm.nrlmsis_density(h, **MODERATE)
    assert isinstance(rho, np.ndarray) and rho.dtype == np.float64 and rho.shape == h.shape
    assert np.all(np.isfinite(rho)) and np.all(rho > 0.0)
    assert np.all(np.diff(rho) < 0.0)
    # Moderate activity (F10.7 = 150, Ap = 15): NRLMSIS at 300 km is within a factor 3 of the
    # 1976 standard (itself a moderate-activity mean; thermospheric density varies ~x10 over a
    # solar cycle, so a factor 3 is a sanity bound, not a precision check). Measured: x1.9.
    ratio = atm.nrlmsis_density(300e3, **MODERATE) / atm.ussa76_density(300e3)
    assert 1.0 / 3.0 < ratio < 3.0


def test_nrlmsis_scalar_and_single_altitude(no_network):
    r0 = atm.nrlmsis_density(300e3, **MODERATE)
    r1 = atm.nrlmsis_density(np.array([300e3]), **MODERATE)
    assert np.ndim(r0) == 0 and r1.shape == (1,)
    assert r0 == r1[0]


def test_nrlmsis_responds_to_solar_flux(no_network):
    # Physics: higher F10.7 heats the thermosphere -> higher density at 400 km.
    low = atm.nrlmsis_density(400e3, **{**MODERATE, "f107_sfu": 70.0, "f107a_sfu": 70.0})
    high = atm.nrlmsis_density(400e3, **{**MODERATE, "f107_sfu": 250.0, "f107a_sfu": 250.0})
    assert high > 2.0 * low


@pytest.mark.parametrize("h_m", [-1.0, 1000e3 + 1.0, math.nan])
def test_nrlmsis_out_of_range_raises(h_m):
    with pytest.raises(ValueError, match="nrlmsis"):
        atm.nrlmsis_density(h_m, **MODERATE)


# --------------------------------------------------------------------------------------------
# registry
# --------------------------------------------------------------------------------------------
def test_registry_names_agree():
    assert set(atm.ATMOSPHERE_MODELS) == set(atm.ALTITUDE_RANGE_M)
    assert set(atm.ATMOSPHERE_MODELS) == {"ussa76", "exponential", "nrlmsis", "table"}
    assert atm.ALTITUDE_RANGE_M["ussa76"] == (86e3, 1000e3)
    for lo, hi in atm.ALTITUDE_RANGE_M.values():
        assert 0.0 <= lo < hi


def test_import_is_cheap():
    # The module must not import pymsis or scipy at import time (cli start-up budget).
    import subprocess
    import sys

    code = (
        "import sys, cubesat_res.models.atmosphere; assert 'pymsis' not in sys.modules and 'scipy' not in sys.modules"
    )
    subprocess.run([sys.executable, "-c", code], check=True)
