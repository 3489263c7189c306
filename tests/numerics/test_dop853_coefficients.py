"""The project's DOP853 tableau equals scipy's bit for bit (so the compiled loop can match scipy step for step)."""

import numpy as np
import pytest

from cubesat_res.numerics import dop853_coefficients as ours

scipy_coeffs = pytest.importorskip("scipy.integrate._ivp.dop853_coefficients")


@pytest.mark.parametrize("name", ["A", "B", "C", "D", "E3", "E5"])
def test_arrays_equal_scipy_exactly(name):
    a, b = np.asarray(getattr(ours, name)), np.asarray(getattr(scipy_coeffs, name))
    assert a.dtype == np.float64 and a.shape == b.shape
    assert np.array_equal(a, b)  # exact: literals printed with repr round-trip


def test_sizes_equal_scipy():
    for name in ("N_STAGES", "N_STAGES_EXTENDED", "INTERPOLATOR_POWER"):
        assert getattr(ours, name) == getattr(scipy_coeffs, name)


def test_weights_are_consistent():
    # an explicit Runge–Kutta tableau: row sums of A equal the nodes, weights sum to 1, estimators to 0
    n = ours.N_STAGES
    np.testing.assert_allclose(ours.A[:n, :n].sum(axis=1), ours.C[:n], rtol=0, atol=1e-15)
    assert abs(ours.B.sum() - 1.0) < 1e-15
    assert abs(ours.E5.sum()) < 1e-15 and abs(ours.E3.sum()) < 1e-15


def test_end_point_is_the_last_stage_row():
    # the compiled loop evaluates y_new and f_new as stage N_STAGES (numerics/dop853_loop.py): that needs
    # A[N_STAGES, :N_STAGES] == B and A[N_STAGES, N_STAGES:] == 0 exactly, C[N_STAGES] == 1
    n = ours.N_STAGES
    assert np.array_equal(ours.A[n, :n], ours.B)
    assert not np.any(ours.A[n, n:])
    assert ours.C[n] == 1.0
