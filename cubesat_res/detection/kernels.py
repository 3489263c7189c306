"""Compiled reductions of the output stream: derived angles per sample and measurements per window.

Two kernels, compiled with numba (``cache=True``; under ``NUMBA_DISABLE_JIT=1`` the same functions run
as Python):

- :func:`derive_block_nb`: the derived quantities of :func:`cubesat_res.analysis.simulate.derived.derive_outputs`
  (normalised quaternion, B, ψ, α, φ, ω_rel, R, G and the precession type of Barinova et al. 2021,
  eqs (1)–(6)) for a block of states, one pass per sample;
- :func:`window_measures_nb`: per analysis window, the measurements of
  :func:`cubesat_res.detection.batch.detect_resonances` (λ, ω, σ_{λ/ω}, α growth, mean altitude and
  ω_x, α max/min, the count of direct-precession samples) for many windows in one call.

Both repeat the numpy reference operation for operation — the sums in numpy's pairwise order
(:func:`_pairwise_sum`), ``np.unwrap``'s rule, ``np.interp`` and ``np.dot`` — so that their numbers equal
the reference ones (tested on a set of runs, ``tests/detection/test_kernels.py``).
"""

from __future__ import annotations

import math

import numpy as np

from cubesat_res.constants import MU_EARTH_M3_S2, R_EARTH_M
from cubesat_res.models.jit import njit  # the package's cache folder (cubesat_res.models.jit)

#: Columns of :func:`window_measures_nb`'s result (σ_{λ/ω} = ``math.hypot`` of its two terms
#: ``W_SIGMA_LAMBDA``, ``W_SIGMA_OMEGA``: Python's own hypot, which the reference uses, is not libm's).
(W_LAMBDA, W_OMEGA, W_SIGMA_LAMBDA, W_SIGMA_OMEGA, W_GROWTH, W_ALT, W_OMX, W_AMAX, W_AMIN, W_NDIRECT, W_N) = range(11)
N_MEASURES = 11


@njit(cache=True)
def _pw_leaf(a, lo, n):
    """numpy's pairwise sum of ``a[lo:lo + n]`` for n ≤ 128 (``DOUBLE_pairwise_sum``: 8 accumulators)."""
    if n < 8:
        res = 0.0
        for i in range(n):
            res += a[lo + i]
        return res
    r0, r1, r2, r3 = a[lo], a[lo + 1], a[lo + 2], a[lo + 3]
    r4, r5, r6, r7 = a[lo + 4], a[lo + 5], a[lo + 6], a[lo + 7]
    i = 8
    m = n - n % 8
    while i < m:
        r0 += a[lo + i]
        r1 += a[lo + i + 1]
        r2 += a[lo + i + 2]
        r3 += a[lo + i + 3]
        r4 += a[lo + i + 4]
        r5 += a[lo + i + 5]
        r6 += a[lo + i + 6]
        r7 += a[lo + i + 7]
        i += 8
    res = ((r0 + r1) + (r2 + r3)) + ((r4 + r5) + (r6 + r7))
    while i < n:
        res += a[lo + i]
        i += 1
    return res


@njit(cache=True)
def _pw(a, lo, n):
    """numpy's pairwise sum of ``a[lo:lo + n]``: above 128 elements the sum of two halves (the first a
    multiple of 8), evaluated here with an explicit stack (a recursive function cannot be cached)."""
    if n <= 128:
        return _pw_leaf(a, lo, n)
    s_lo = np.empty(96, dtype=np.int64)
    s_n = np.empty(96, dtype=np.int64)
    s_join = np.empty(96, dtype=np.bool_)
    vals = np.empty(96)
    sp, vp = 1, 0
    s_lo[0], s_n[0], s_join[0] = lo, n, False
    while sp > 0:
        sp -= 1
        l, m, join = s_lo[sp], s_n[sp], s_join[sp]  # noqa: E741 - l, m: the pairwise-sum stack entry
        if join:
            vals[vp - 2] = vals[vp - 2] + vals[vp - 1]
            vp -= 1
        elif m <= 128:
            vals[vp] = _pw_leaf(a, l, m)
            vp += 1
        else:
            n2 = m // 2
            n2 -= n2 % 8
            s_lo[sp], s_n[sp], s_join[sp] = l, m, True
            s_lo[sp + 1], s_n[sp + 1], s_join[sp + 1] = l + n2, m - n2, False
            s_lo[sp + 2], s_n[sp + 2], s_join[sp + 2] = l, n2, False
            sp += 3
    return vals[0]


@njit(cache=True)
def _pairwise_sum(a):
    """``np.sum`` of a contiguous 1-D float64 array, bit for bit."""
    return _pw(a, 0, a.size)


@njit(cache=True)
def _mean(a):
    return _pairwise_sum(a) / a.size


@njit(cache=True)
def _std1(a):
    """``np.std(a, ddof=1)``."""
    d = a - _mean(a)
    return math.sqrt(_pairwise_sum(d * d) / (a.size - 1))


@njit(cache=True)
def _unwrap(p):
    """``np.unwrap(p)`` (period 2π, discontinuity π)."""
    n = p.size
    out = p.copy()
    acc = 0.0
    tau = 2.0 * math.pi
    for i in range(1, n):
        dd = p[i] - p[i - 1]
        ddmod = (dd + math.pi) % tau - math.pi  # Python's float % is numpy's np.mod (fmod, then the divisor's sign)
        if ddmod == -math.pi and dd > 0.0:
            ddmod = math.pi
        corr = ddmod - dd
        if abs(dd) < math.pi:
            corr = 0.0
        acc += corr
        out[i] = p[i] + acc
    return out


@njit(cache=True)
def _interp_at(x, xp, fp, j):
    """``np.interp(x, xp, fp)`` with ``xp[j] <= x < xp[j + 1]`` known (numpy's formula)."""
    if xp[j] == x:
        return fp[j]
    slope = (fp[j + 1] - fp[j]) / (xp[j + 1] - xp[j])
    return slope * (x - xp[j]) + fp[j]


@njit(cache=True)
def _slope(t, ph):
    tm = t - _mean(t)
    return np.dot(tm, ph - _mean(ph)) / np.dot(tm, tm)


@njit(cache=True)
def _measure(t, alpha, phi, alt, omx, direct, out):
    """One window's measurements into ``out`` (columns ``W_*``); the reference is ``detect_resonances``."""
    n = t.size
    out[W_N] = n
    out[W_ALT] = _mean(alt)
    out[W_OMX] = _mean(omx)
    amax, amin = alpha[0], alpha[0]
    nd = 0
    for i in range(n):
        amax = max(amax, alpha[i])
        amin = min(amin, alpha[i])
        if direct[i]:
            nd += 1
    out[W_AMAX], out[W_AMIN], out[W_NDIRECT] = amax, amin, nd
    ph = _unwrap(phi)
    # upward crossings of α − mean α, the times interpolated linearly
    a = alpha - _mean(alpha)
    idx = np.empty(n, dtype=np.int64)
    nc = 0
    for i in range(n - 1):
        if a[i] < 0.0 and a[i + 1] >= 0.0:
            idx[nc] = i
            nc += 1
    idx = idx[:nc]
    tc = np.empty(nc)
    for j in range(nc):
        i = idx[j]
        tc[j] = t[i] + (t[i + 1] - t[i]) * (-a[i]) / (a[i + 1] - a[i])
    out[W_LAMBDA] = _slope(t, ph)
    out[W_OMEGA] = 2.0 * math.pi * (nc - 1) / (tc[-1] - tc[0]) if nc >= 2 else np.nan
    # σ_{λ/ω}, one sample per period
    if nc >= 3:
        phc = np.empty(nc)
        for j in range(nc):
            i = idx[j] if tc[j] < t[idx[j] + 1] else idx[j] + 1  # t[i] <= tc[j] < t[i + 1]
            phc[j] = ph[n - 1] if i == n - 1 else _interp_at(tc[j], t, ph, i)
        period = tc[1:] - tc[:-1]
        m = period.size
        lam_i = (phc[1:] - phc[:-1]) / period
        t_mean = _mean(period)
        om = 2.0 * math.pi / t_mean
        lam = _mean(lam_i)
        s_lam = _std1(lam_i) / math.sqrt(m)
        s_om = om * _std1(period) / (math.sqrt(m) * t_mean)
        out[W_SIGMA_LAMBDA], out[W_SIGMA_OMEGA] = s_lam / om, lam * s_om / (om * om)
        # trend of the per-period maxima over a[idx[j] : idx[j+1] + 1]
        maxima = np.empty(nc - 1)
        for j in range(nc - 1):
            mx = alpha[idx[j]]
            for i in range(idx[j] + 1, idx[j + 1] + 1):
                mx = max(mx, alpha[i])
            maxima[j] = mx
        mid = 0.5 * (tc[:-1] + tc[1:])
        tm = mid - _mean(mid)
        out[W_GROWTH] = np.dot(tm, maxima - _mean(maxima)) / np.dot(tm, tm) * (t[-1] - t[0])
    else:
        out[W_SIGMA_LAMBDA] = out[W_SIGMA_OMEGA] = np.nan
        out[W_GROWTH] = 0.0


@njit(cache=True)
def window_measures_nb(t, alpha, phi, alt, omx, direct, starts, stops):
    """Measurements of the windows ``[starts[k], stops[k])`` (sample indices), shape (len(starts), N_MEASURES).

    Parameters
    ----------
    t : numpy.ndarray, shape (n,)
        Times [s], increasing.
    alpha, phi : numpy.ndarray, shape (n,)
        α, φ [rad] (Barinova et al. 2021, eq. (1)); φ wrapped.
    alt : numpy.ndarray, shape (n,)
        Altitude [m].
    omx : numpy.ndarray, shape (n,)
        ω_rel,x [rad/s] (body x).
    direct : numpy.ndarray of bool, shape (n,)
        Direct precession per sample (P eq. (6)).
    starts, stops : numpy.ndarray of int64
        Sample ranges of the windows (each at least 10 samples).

    Returns
    -------
    numpy.ndarray, shape (k, N_MEASURES)
        λ [rad/s], ω [rad/s] (NaN: fewer than two crossings), the two terms of σ_{λ/ω} [-] (NaN: fewer than
        three), growth
        [rad], mean altitude [m], mean ω_x [rad/s], α max, α min [rad], direct samples, samples.
    """
    k = starts.size
    out = np.empty((k, N_MEASURES))
    for w in range(k):
        lo, hi = starts[w], stops[w]
        _measure(
            np.ascontiguousarray(t[lo:hi]),
            np.ascontiguousarray(alpha[lo:hi]),
            np.ascontiguousarray(phi[lo:hi]),
            np.ascontiguousarray(alt[lo:hi]),
            np.ascontiguousarray(omx[lo:hi]),
            direct[lo:hi],
            out[w],
        )
    return out


@njit(cache=True)
def derive_block_nb(y, ix_bar, q_prev, has_prev, full, q_out, axis_out, psi, alpha, phi, w_rel, r, g, direct):
    """Derived quantities of a block of states (the reference is ``derive_outputs``), written into the arrays.

    Parameters
    ----------
    y : numpy.ndarray, shape (n, N_STATE)
        States (:mod:`cubesat_res.models.dynamics` layout: q (w, x, y, z), ω body [rad/s], H [m], u [rad]).
    ix_bar : float
        Ī_x = I_x / I_n [-].
    q_prev : numpy.ndarray, shape (4,)
        The previous block's last output quaternion (sign continuity), used when ``has_prev``.
    full : bool
        Also the sign-continuous quaternion, the long axis (first row of B), ψ and G; False leaves them unset
        (G only at the first sample) and decides the precession type from B where G is far from R.
    q_out, axis_out, psi, alpha, phi, w_rel, r, g, direct : numpy.ndarray
        Outputs, shapes (n, 4), (n, 3), (n,), (n,), (n,), (n, 3), (n,), (n,), (n,) bool: quaternion [-],
        long body axis in trajectory axes [-], ψ, α, φ [rad] (eq. (1)), ω_rel in body axes [rad/s] (eq. (4)),
        R, G [rad/s] (eq. (6)), G > R (direct precession).

    Returns
    -------
    float
        Largest | |q| − 1 | of the integrated quaternion [-].
    """
    n = y.shape[0]
    drift = 0.0
    pw, px, py, pz = 1.0, 0.0, 0.0, 0.0
    if has_prev:
        pw, px, py, pz = q_prev[0], q_prev[1], q_prev[2], q_prev[3]
    flip = False
    for i in range(n):
        a0, a1, a2, a3 = y[i, 0], y[i, 1], y[i, 2], y[i, 3]
        nrm = math.sqrt(((a0 * a0 + a1 * a1) + a2 * a2) + a3 * a3)
        drift = max(drift, abs(nrm - 1.0))
        w, x, yy, z = a0 / nrm, a1 / nrm, a2 / nrm, a3 / nrm
        if full:
            d = ((w * pw + x * px) + yy * py) + z * pz
            if i == 0 and not has_prev and w == 0.0:
                d = 1.0
            if d < 0.0:
                flip = not flip
            pw, px, py, pz = w, x, yy, z
            if flip:
                w, x, yy, z = -w, -x, -yy, -z
            q_out[i, 0], q_out[i, 1], q_out[i, 2], q_out[i, 3] = w, x, yy, z
        # dcm_from_quat normalises again
        n2 = math.sqrt(((w * w + x * x) + yy * yy) + z * z)
        w, x, yy, z = w / n2, x / n2, yy / n2, z / n2
        b00 = 1 - 2 * (yy * yy + z * z)
        b01 = 2 * (x * yy + w * z)
        b02 = 2 * (x * z - w * yy)
        b10 = 2 * (x * yy - w * z)
        b11 = 1 - 2 * (x * x + z * z)
        b20 = 2 * (x * z + w * yy)
        b21 = 2 * (yy * z - w * x)
        s_alpha = math.hypot(b10, b20)
        al = math.atan2(s_alpha, min(max(b00, -1.0), 1.0))
        if s_alpha < 1e-12:
            ps, ph = 0.0, math.atan2(-b21, b11)
        else:
            ps, ph = math.atan2(b01, -b02), math.atan2(b10, b20)
        if full:
            axis_out[i, 0], axis_out[i, 1], axis_out[i, 2] = b00, b01, b02
            psi[i] = ps
        alpha[i], phi[i] = al, ph
        om0 = math.sqrt(MU_EARTH_M3_S2 / (R_EARTH_M + y[i, 7]) ** 3.0)
        wx = y[i, 4] - om0 * b01
        wy = y[i, 5] - om0 * b11
        wz = y[i, 6] - om0 * b21
        w_rel[i, 0], w_rel[i, 1], w_rel[i, 2] = wx, wy, wz
        ri = ix_bar * wx
        if full or i == 0 or s_alpha < 1e-12:
            gi = ri * math.cos(al) + (wy * math.sin(ph) + wz * math.cos(ph)) * math.sin(al)
            g[i] = gi
            direct[i] = gi > ri
        else:
            # only the sign of G − R is needed: cos α, sin α, sin φ, cos φ from B agree with those of the
            # angles to a few ulp, so G from them decides unless it is within a wide margin of R
            ga = ri * b00 + (wy * (b10 / s_alpha) + wz * (b20 / s_alpha)) * s_alpha
            if abs(ga - ri) > 1e-12 * (abs(ri) + abs(wy) + abs(wz)):
                direct[i] = ga > ri
            else:
                gi = ri * math.cos(al) + (wy * math.sin(ph) + wz * math.cos(ph)) * math.sin(al)
                direct[i] = gi > ri
        r[i] = ri
    return drift
