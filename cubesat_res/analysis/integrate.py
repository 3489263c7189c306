"""The one integrator seam for the spatial right-hand side (:func:`cubesat_res.models.dynamics.rhs_nb`).

Two integrators, chosen by name through :data:`INTEGRATORS`:

- ``"dopri853"``: the explicit Runge–Kutta method of order 8 of Dormand and Prince (DOP853; Hairer,
  Nørsett & Wanner, *Solving ODEs I*, §II.5 and II.6), with its 3rd/5th-order error estimate,
  scipy's step-size control (safety 0.9, factors 0.2…10, exponent −1/8) and its 7th-order dense
  output, compiled with numba. The whole step loop runs inside numba; output is sampled from
  the dense output on the regular grid ``t0 + k·output_step_s``. The right-hand side has kinks
  (S̃ sums |·| of the flow direction's body components); the loop holds the branch of every |·|
  within a step (:func:`~cubesat_res.models.dynamics.rhs_branch_nb`), locates the sign changes on
  the dense output and restarts the step there, so every step integrates a smooth function and
  the error control does not spend rejected steps on the kinks. The Butcher tableau is
  :mod:`cubesat_res.analysis.dop853_coefficients` (Hairer, Nørsett & Wanner, 2nd ed., §II.10; equal
  bit for bit to scipy's copy, tested); on a smooth right-hand side the loop reproduces scipy's
  ``DOP853`` step for step (tested).
- ``"scipy"``: scipy's ``DOP853`` solver (the solver behind ``solve_ivp(method="DOP853")``)
  stepped from Python on the same right-hand side, for cross-checks.

Both run in chunks of simulated time so a caller can show progress, stop at an altitude floor
(an event located on the dense output by bisection) and stop on Ctrl-C keeping what was
integrated. Chunking does not change the steps taken.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from typing import Callable, Optional

import numpy as np

from cubesat_res.errors import IntegrationError
from cubesat_res.models.dynamics import IDX_ALT, N_STATE, rhs, rhs_branch_nb, rhs_nb, switching_nb
from cubesat_res.models.frames import njit

#: Stop reasons of :class:`IntegrationResult`.
STOP_COMPLETED = "completed"
STOP_FLOOR = "altitude_floor"
STOP_INTERRUPTED = "interrupted"

#: Absolute-tolerance floors of the altitude [m] and of the argument of latitude [rad]. Their
#: derivatives are nearly constant, so with a tiny atol their error estimate is rounding noise of the
#: stage sums (order-dependent); these floors keep it out of the step control and are far below the
#: accuracy either state needs (the relative term rtol·H ≈ 3e-4 m dominates for H anyway).
ATOL_ALTITUDE_M = 1e-6
ATOL_ARG_LATITUDE_RAD = 1e-9

# kernel status codes (counters[C_STATUS])
_RUNNING, _DONE, _FLOOR, _TOO_SMALL, _NONFINITE = 0, 1, 2, -1, -2
C_STEPS, C_REJECTED, C_NFEV, C_KOUT, C_STATUS, C_KINKS = 0, 1, 2, 3, 4, 5

#: Iterations that locate the floor (bisection, to 2^-60 of the step) or a kink (regula falsi, at most)
_N_BISECT = 60
#: Points of a step (its end included) at which the switching functions are probed for a sign change
_N_PROBES = 8


@dataclass(frozen=True)
class IntegrationResult:
    """Output of an integrator.

    Attributes
    ----------
    t_s : numpy.ndarray, shape (n,)
        Output times [s]: the regular grid up to the end, plus the event time when the run
        stopped at the altitude floor.
    y : numpy.ndarray, shape (n, N_STATE)
        States at ``t_s`` (:mod:`cubesat_res.models.dynamics` layout).
    n_steps, n_rejected, n_rhs : int
        Accepted steps, rejected steps, right-hand-side evaluations.
    stop_reason : str
        ``"completed"``, ``"altitude_floor"`` or ``"interrupted"``.
    t_end_s : float
        Time reached [s].
    wall_s : float
        Wall time of the integration alone [s].
    step_times_s : numpy.ndarray or None
        Times of the accepted steps, when requested (tests).
    interrupt : BaseException or None
        The ``KeyboardInterrupt`` (or its SIGTERM subclass) that stopped the run, if any.
    n_kinks : int
        Steps ended at a located sign change of S̃'s |·| arguments (compiled loop with ``locate_kinks``).
    """

    t_s: np.ndarray
    y: np.ndarray
    n_steps: int
    n_rejected: int
    n_rhs: int
    stop_reason: str
    t_end_s: float
    wall_s: float
    step_times_s: Optional[np.ndarray] = None
    interrupt: Optional[BaseException] = None
    n_kinks: int = 0


def _tableau():
    from cubesat_res.analysis import dop853_coefficients as c

    n = c.N_STAGES
    return (np.ascontiguousarray(c.A, dtype=float), np.ascontiguousarray(c.B, dtype=float),
            np.ascontiguousarray(c.C, dtype=float), np.ascontiguousarray(c.E3, dtype=float),
            np.ascontiguousarray(c.E5, dtype=float), np.ascontiguousarray(c.D, dtype=float), n)


@njit(cache=True)
def _dense_eval(x, y_old, F, out):
    """Evaluate the DOP853 dense output at the fraction x of the step into ``out``."""
    _dense_eval_n(x, y_old, F, out, y_old.size)


@njit(cache=True)
def _dense_eval_n(x, y_old, F, out, m):
    """:func:`_dense_eval` of the first ``m`` entries of the state (the quaternion: m = 4).

    ``y_old + x (F0 + (1−x) (F1 + x (F2 + (1−x) (F3 + x (F4 + (1−x) (F5 + x F6))))))``, the 7 rows of
    ``F`` (scipy's ``Dop853DenseOutput``), evaluated from the inside out.
    """
    u = 1.0 - x
    for i in range(m):
        acc = F[6, i] * x
        acc = (acc + F[5, i]) * u
        acc = (acc + F[4, i]) * x
        acc = (acc + F[3, i]) * u
        acc = (acc + F[2, i]) * x
        acc = (acc + F[1, i]) * u
        acc = (acc + F[0, i]) * x
        out[i] = acc + y_old[i]


@njit(cache=True)
def _switching_at(x, k, y, F, p, signs, ytmp, sw):
    """``signs[k] · s_k`` at the fraction x of the step, s_k the k-th switching function on the dense output."""
    _dense_eval_n(x, y, F, ytmp, 4)
    switching_nb(ytmp, p, sw)
    return signs[k] * sw[k]


@njit(cache=True)
def _locate_change(k, lo, hi, g_lo, g_hi, y, F, p, signs, ytmp, sw):
    """The fraction just past the sign change of switching function k in [lo, hi] (``g_lo ≥ 0 > g_hi``, g =
    signs[k] · s_k on the dense output): Illinois regula falsi, the bracket shrunk to 1e-13 of the step."""
    side = 0
    for _ in range(_N_BISECT):
        if hi - lo <= 1e-13:
            break
        x = hi - g_hi * (hi - lo) / (g_hi - g_lo)
        if not (lo < x < hi):
            x = 0.5 * (lo + hi)
        g = _switching_at(x, k, y, F, p, signs, ytmp, sw)
        if g < 0.0:
            hi, g_hi = x, g
            if side == -1:
                g_lo *= 0.5
            side = -1
        else:
            lo, g_lo = x, g
            if side == 1:
                g_hi *= 0.5
            side = 1
    return hi


@njit(cache=True)
def _dense_coefficients(t, h, y, f, f_new, y_new, p, signs, locate, A, C, D, K, F, ytmp):
    """The three extra stages of the dense output and its coefficients ``F`` for the step t → t + h."""
    n = y.size
    n_st = K.shape[0] - 4
    for s in range(n_st + 1, A.shape[0]):
        _combine(A[s], s, K, F[0])  # F[0] as scratch, set below
        for i in range(n):
            ytmp[i] = y[i] + h * F[0, i]
        _stage(t + C[s] * h, ytmp, p, signs, locate, K[s])
    for r in range(D.shape[0]):
        _combine(D[r], D.shape[1], K, F[3 + r])
        for i in range(n):
            F[3 + r, i] *= h
    for i in range(n):
        dy = y_new[i] - y[i]
        F[0, i] = dy
        F[1, i] = h * f[i] - dy
        F[2, i] = 2.0 * dy - h * (f_new[i] + f[i])


@njit(cache=True)
def _combine(w, m, K, out):
    """``out[i] = Σ_{j<m} w[j] K[j, i]``, summed in order of j (zero weights skipped: the same sums)."""
    n = out.size
    for i in range(n):
        out[i] = 0.0
    for j in range(m):
        wj = w[j]
        if wj != 0.0:
            for i in range(n):
                out[i] += wj * K[j, i]


@njit(cache=True)
def _stage(t, y, p, signs, locate, out):
    """One right-hand-side evaluation: on the step's branch (``locate``) or with S̃'s |·| as is."""
    if locate:
        rhs_branch_nb(t, y, p, signs, out)
    else:
        rhs_nb(t, y, p, out)


@njit(cache=True)
def _dop853_chunk(state, y, f, t_stop, t_end, p, rtol, atol, max_step, t_grid0, dt_out, out_y, floor_alt,
                  A, B, C, E3, E5, D, K, F, counters, step_log, signs, locate):
    """Advance DOP853 until ``t ≥ t_stop`` (or the end, the floor, a failure); all results in place.

    ``state = [t, h_abs, t_event]``; ``y``, ``f`` the current state and derivative; ``counters``
    (int64) = [steps, rejected, nfev, k_out, status]; ``out_y`` rows ``k_out…`` receive the grid
    samples ``t_grid0 + k_out·dt_out``; ``step_log`` (length ≥ 1) receives accepted step times while
    it has room. When ``out_y`` ends before the grid does (streaming), the loop also returns early
    once the next step might overflow it; the caller drains the rows and calls again.

    Kinks (``locate`` True): every stage is evaluated on one smooth branch of the right-hand side,
    the sign pattern ``signs`` of the switching functions (:func:`switching_nb`) held over the step.
    After an accepted step the switching functions are probed on its dense output at
    ``_N_PROBES`` points (the end included); at the first probe with another pattern, the first
    sign change is located (Illinois regula falsi on the dense output), the step ends just past
    it (its state from the dense output, 7th order), that sign flips and the next step starts
    there on the new branch (counters[C_KINKS] counts these restarts). No step then integrates
    across a kink, so the error control sees a smooth right-hand side; a change and its return
    within one step (a graze) is caught when it spans a probe.
    """
    acc_v = np.empty(y.size)
    acc3_v = np.empty(y.size)
    sw = np.empty(3)
    sw2 = np.empty(3)
    sw_lo = np.empty(3)
    sw_end = np.empty(3)
    n = y.size
    n_st = B.size
    y_new = np.empty(n)
    f_new = np.empty(n)
    ytmp = np.empty(n)
    t = state[0]
    h_abs = state[1]
    n_out_max = out_y.shape[0]
    streaming = t_grid0 + n_out_max * dt_out <= t_end  # the buffer ends before the grid does
    while t < t_stop:
        if streaming and counters[C_KOUT] + h_abs / dt_out + 2.0 > n_out_max:
            break  # the next step might not fit: return so that the caller drains the buffer
        min_step = 10.0 * abs(np.nextafter(t, np.inf) - t)
        if h_abs > max_step:
            h_abs = max_step
        elif h_abs < min_step:
            h_abs = min_step
        rejected = False
        while True:
            if not h_abs >= min_step:  # also catches NaN
                counters[C_STATUS] = _TOO_SMALL
                state[0] = t
                state[1] = h_abs
                return
            t_new = t + h_abs
            if t_new > t_end:
                t_new = t_end
            h = t_new - t
            h_abs = abs(h)
            for i in range(n):
                K[0, i] = f[i]
            # (sums over the stages j with i innermost, in the same order for each i; zero weights skipped)
            for s in range(1, n_st):
                _combine(A[s], s, K, acc_v)
                for i in range(n):
                    ytmp[i] = y[i] + h * acc_v[i]
                _stage(t + C[s] * h, ytmp, p, signs, locate, K[s])
            _combine(B, n_st, K, acc_v)
            for i in range(n):
                y_new[i] = y[i] + h * acc_v[i]
            _stage(t_new, y_new, p, signs, locate, f_new)
            for i in range(n):
                K[n_st, i] = f_new[i]
            counters[C_NFEV] += n_st
            e5 = 0.0
            e3 = 0.0
            _combine(E5, n_st + 1, K, acc_v)
            _combine(E3, n_st + 1, K, acc3_v)
            for i in range(n):
                sc = atol[i] + max(abs(y[i]), abs(y_new[i])) * rtol
                a5 = acc_v[i] / sc
                a3 = acc3_v[i] / sc
                e5 += a5 * a5
                e3 += a3 * a3
            if e5 == 0.0 and e3 == 0.0:
                err = 0.0
            else:
                err = h_abs * e5 / math.sqrt((e5 + 0.01 * e3) * n)
            if not math.isfinite(err):
                h_abs *= 0.2
                rejected = True
                counters[C_REJECTED] += 1
                continue
            if err < 1.0:
                if err == 0.0:
                    factor = 10.0
                else:
                    factor = min(10.0, 0.9 * err ** (-1.0 / 8.0))
                if rejected:
                    factor = min(1.0, factor)
                h_abs *= factor
                break
            h_abs *= max(0.2, 0.9 * err ** (-1.0 / 8.0))
            rejected = True
            counters[C_REJECTED] += 1
        # accepted step t -> t_new
        finite = True
        for i in range(n):
            if not math.isfinite(y_new[i]):
                finite = False
        if not finite:
            counters[C_STATUS] = _NONFINITE
            state[0] = t
            state[1] = h_abs
            return
        # kinks: the first sign change of a switching function in the step, probed on the dense output
        # at _N_PROBES points (a change and its return within one step is caught when it spans a
        # probe), then bisected; the step ends just past it and the next starts on the new branch
        n_sw = switching_nb(y_new, p, sw_end) if locate else 0
        k_out = counters[C_KOUT]
        need_dense = n_sw > 0 or y_new[IDX_ALT] < floor_alt or (k_out < n_out_max and t_grid0 + k_out * dt_out <= t_new)
        if need_dense:
            _dense_coefficients(t, h, y, f, f_new, y_new, p, signs, locate, A, C, D, K, F, ytmp)
            counters[C_NFEV] += A.shape[0] - n_st - 1
        kink = -1
        x_lo = 0.0
        x_hi = 1.0
        for j in range(1, _N_PROBES + 1 if n_sw > 0 else 0):
            x_hi = j / _N_PROBES
            if j == _N_PROBES:
                for k in range(n_sw):
                    sw[k] = sw_end[k]
            else:
                _dense_eval_n(x_hi, y, F, ytmp, 4)
                switching_nb(ytmp, p, sw)
            for k in range(n_sw):
                if sw[k] * signs[k] < 0.0:
                    kink = k
            if kink >= 0:
                break
            x_lo = x_hi
            for k in range(n_sw):
                sw_lo[k] = sw[k]
        x_end = 1.0
        if kink >= 0:
            x_end = x_hi
            for k in range(n_sw):
                g_hi = sw[k] * signs[k]
                if g_hi >= 0.0:
                    continue
                if x_end < x_hi:  # does k change sign before the earliest change found so far?
                    g_hi = _switching_at(x_end, k, y, F, p, signs, ytmp, sw2)
                    if g_hi >= 0.0:
                        continue
                if x_lo > 0.0:
                    g_lo = signs[k] * sw_lo[k]
                else:
                    switching_nb(y, p, sw2)
                    g_lo = max(0.0, signs[k] * sw2[k])
                x_end = _locate_change(k, x_lo, x_end, g_lo, g_hi, y, F, p, signs, ytmp, sw2)
                kink = k
            _dense_eval(x_end, y, F, y_new)
            signs[kink] = -signs[kink]
            counters[C_KINKS] += 1
            rhs_branch_nb(t + x_end * h, y_new, p, signs, f_new)
            counters[C_NFEV] += 1
        below = y_new[IDX_ALT] < floor_alt
        if below:
            lo = 0.0
            hi = x_end
            for _ in range(_N_BISECT):
                mid = 0.5 * (lo + hi)
                _dense_eval(mid, y, F, ytmp)
                if ytmp[IDX_ALT] < floor_alt:
                    hi = mid
                else:
                    lo = mid
            x_end = hi
            state[2] = t + x_end * h
            _dense_eval(x_end, y, F, y_new)
            _stage(t + x_end * h, y_new, p, signs, locate, f_new)
            counters[C_NFEV] += 1
        t_lim = t_new if x_end == 1.0 else t + x_end * h
        ks = counters[C_STEPS]
        if ks < step_log.size:
            step_log[ks] = t_lim
        counters[C_STEPS] = ks + 1
        if need_dense:
            while k_out < n_out_max:
                tk = t_grid0 + k_out * dt_out
                if tk > t_lim:
                    break
                _dense_eval((tk - t) / h, y, F, out_y[k_out])
                k_out += 1
            counters[C_KOUT] = k_out
        for i in range(n):
            y[i] = y_new[i]
            f[i] = f_new[i]
        t = t_lim
        if below:
            counters[C_STATUS] = _FLOOR
            break
        if t >= t_end:
            counters[C_STATUS] = _DONE
            break
    state[0] = t
    state[1] = h_abs


def _rms(x):
    return float(np.linalg.norm(x) / math.sqrt(x.size))


def initial_step(fun, t0, y0, f0, t_end, rtol, atol, max_step, order=7):
    """Initial step [s] by Hairer, Nørsett & Wanner §II.4 (the rule of scipy's ``select_initial_step``)."""
    interval = abs(t_end - t0)
    scale = atol + np.abs(y0) * rtol
    d0 = _rms(y0 / scale)
    d1 = _rms(f0 / scale)
    h0 = 1e-6 if (d0 < 1e-5 or d1 < 1e-5) else 0.01 * d0 / d1
    h0 = min(h0, interval)
    f1 = fun(t0 + h0, y0 + h0 * f0)
    d2 = _rms((f1 - f0) / scale) / h0
    if d1 <= 1e-15 and d2 <= 1e-15:
        h1 = max(1e-6, h0 * 1e-3)
    else:
        h1 = (0.01 / max(d1, d2)) ** (1.0 / (order + 1))
    return min(100 * h0, h1, interval, max_step)


def atol_vector(atol) -> np.ndarray:
    """Per-component absolute tolerance: ``atol`` for the quaternion and rates, with the floors
    :data:`ATOL_ALTITUDE_M` and :data:`ATOL_ARG_LATITUDE_RAD` for H and u (an array passes through)."""
    a = np.asarray(atol, dtype=float)
    if a.ndim == 1:
        if a.shape != (N_STATE,):
            raise IntegrationError(f"atol must be a scalar or have {N_STATE} entries")
        return a.copy()
    v = np.full(N_STATE, float(a))
    v[IDX_ALT] = max(float(a), ATOL_ALTITUDE_M)
    v[IDX_ALT + 1] = max(float(a), ATOL_ARG_LATITUDE_RAD)
    return v


def _grid_size(t0, t_end, dt_out):
    return int(math.floor((t_end - t0) / dt_out * (1 + 1e-12))) + 1


def _check_args(t0, t_end, output_step_s, rtol, atol):
    if not t_end > t0:
        raise IntegrationError(f"the end time {t_end} s must be after the start {t0} s")
    if not output_step_s > 0:
        raise IntegrationError(f"output_step_s must be > 0, got {output_step_s}")
    if not (rtol > 0 and np.all(np.asarray(atol) > 0)):
        raise IntegrationError("rtol and atol must be > 0")


def integrate_dopri853(p, y0, t0_s, t_end_s, *, rtol=1e-9, atol=1e-10, output_step_s=5.0,
                       floor_altitude_m=-np.inf, max_step_s=np.inf, chunk_s=1000.0,
                       progress: Optional[Callable[[float], None]] = None, record_steps=False,
                       first_step_s: Optional[float] = None,
                       on_output: Optional[Callable[[np.ndarray, np.ndarray], None]] = None,
                       locate_kinks: bool = True):
    """Integrate :func:`rhs_nb` with the compiled DOP853 loop.

    Parameters
    ----------
    p : numpy.ndarray
        Right-hand-side parameters (:func:`cubesat_res.models.dynamics.build_params`).
    y0 : array_like, shape (N_STATE,)
        Initial state.
    t0_s, t_end_s : float
        Start and end time [s].
    rtol : float
        Relative tolerance (scipy's meaning).
    atol : float or array_like, shape (N_STATE,)
        Absolute tolerance in the units of each state; a scalar is expanded by :func:`atol_vector`.
    output_step_s : float
        Output grid spacing [s].
    floor_altitude_m : float
        Stop when the altitude falls below this [m].
    max_step_s : float
        Largest step [s].
    chunk_s : float
        Simulated time between returns to Python (progress, Ctrl-C) [s].
    progress : callable, optional
        Called with the time reached [s] after each chunk.
    record_steps : bool
        Keep the accepted step times (``step_times_s``).
    first_step_s : float, optional
        First step [s]; default: Hairer's rule (:func:`initial_step`).
    on_output : callable, optional
        Streaming: called as ``on_output(t_s, y)`` with each new block of output samples (times [s],
        states; the arrays are the caller's to keep), in time order, the event or interruption
        sample included; the result then holds only the last sample and memory stays flat.
    locate_kinks : bool
        Hold the branch of S̃'s |·| within each step and restart the step at each located sign change
        (:func:`cubesat_res.models.dynamics.rhs_branch_nb`, :func:`~cubesat_res.models.dynamics.switching_nb`);
        False integrates across the kinks (the error control then meets them by rejecting steps).

    Returns
    -------
    IntegrationResult
    """
    _check_args(t0_s, t_end_s, output_step_s, rtol, atol)
    A, B, C, E3, E5, D, _ = _tableau()
    p = np.ascontiguousarray(p, dtype=float)
    y = np.array(y0, dtype=float)
    if y.shape != (N_STATE,):
        raise IntegrationError(f"y0 must have {N_STATE} entries")
    atol_v = atol_vector(atol)
    f = rhs(t0_s, y, p)
    if not (np.all(np.isfinite(y)) and np.all(np.isfinite(f))):
        raise IntegrationError(f"non-finite initial state or derivative at t = {t0_s:.6g} s")
    if first_step_s is not None:
        h0 = min(float(first_step_s), t_end_s - t0_s)
    else:
        h0 = initial_step(lambda t, yy: rhs(t, yy, p), t0_s, y, f, t_end_s, rtol, atol_v, max_step_s)
    n_out = _grid_size(t0_s, t_end_s, output_step_s)
    if on_output is not None:
        n_out = min(n_out, int(chunk_s / output_step_s) + 16)
    out_y = np.empty((n_out, N_STATE))
    k_base = 0  # grid index of out_y[0] (streaming)
    K = np.empty((A.shape[0], N_STATE))
    F = np.empty((3 + D.shape[0], N_STATE))
    counters = np.zeros(6, dtype=np.int64)
    sw0 = np.empty(3)
    switching_nb(y, p, sw0)
    signs = np.where(sw0 < 0.0, -1.0, 1.0)  # the branch at the start (+ on a zero)
    counters[C_NFEV] = 2
    state = np.array([float(t0_s), h0, np.nan])
    step_log = np.empty(2_000_000 if record_steps else 1)
    stop = STOP_COMPLETED
    interrupt = None
    wall0 = time.perf_counter()
    emitted_s = -np.inf  # last time handed to on_output

    def drain():
        nonlocal k_base, emitted_s
        k = int(counters[C_KOUT])
        if on_output is not None and k:
            t_blk, y_blk = t0_s + output_step_s * np.arange(k_base, k_base + k), out_y[:k].copy()
            emitted_s = float(t_blk[-1])
            k_base += k
            counters[C_KOUT] = 0  # handed over before the call: an interrupt inside it does not repeat rows
            on_output(t_blk, y_blk)

    try:
        t_stop = float(t0_s)
        while counters[C_STATUS] == _RUNNING:
            if state[0] >= t_stop:
                t_stop = min(t_stop + chunk_s, t_end_s)
            if on_output is not None and out_y.shape[0] < state[1] / output_step_s + 8:
                out_y = np.empty((int(state[1] / output_step_s) + 64, N_STATE))  # a step longer than a chunk
            _dop853_chunk(state, y, f, t_stop, float(t_end_s), p, float(rtol), atol_v, float(max_step_s),
                          float(t0_s) + output_step_s * k_base, float(output_step_s), out_y, float(floor_altitude_m),
                          A, B, C, E3, E5, D, K, F, counters, step_log, signs, bool(locate_kinks))
            drain()
            if progress is not None:
                progress(float(state[0]))
    except KeyboardInterrupt as exc:
        stop = STOP_INTERRUPTED
        interrupt = exc
    wall = time.perf_counter() - wall0
    status = int(counters[C_STATUS])
    if status == _TOO_SMALL:
        raise IntegrationError(f"step size underflow at t = {state[0]:.6g} s")
    if status == _NONFINITE:
        raise IntegrationError(f"non-finite state at t = {state[0]:.6g} s")
    if on_output is not None:
        drain()
        t_last = float(state[2]) if status == _FLOOR else float(state[0])
        if t_last > emitted_s:  # the event or interruption sample
            on_output(np.array([t_last]), y[None, :].copy())
        steps = int(counters[C_STEPS])
        return IntegrationResult(t_s=np.array([t_last]), y=y[None, :].copy(), n_steps=steps,
                                 n_rejected=int(counters[C_REJECTED]), n_rhs=int(counters[C_NFEV]),
                                 stop_reason=STOP_FLOOR if status == _FLOOR else stop, t_end_s=float(state[0]),
                                 wall_s=wall, interrupt=interrupt, n_kinks=int(counters[C_KINKS]),
                                 step_times_s=step_log[:min(steps, step_log.size)].copy() if record_steps else None)
    k = int(counters[C_KOUT])
    t_out = t0_s + output_step_s * np.arange(k)
    y_out = out_y[:k]
    if status == _FLOOR:
        stop = STOP_FLOOR
        t_ev = float(state[2])
        if k == 0 or t_ev > t_out[-1]:
            t_out = np.append(t_out, t_ev)
            y_out = np.vstack([y_out, y[None, :]])
    elif stop == STOP_INTERRUPTED and k > 0 and float(state[0]) > t_out[-1]:
        t_out = np.append(t_out, float(state[0]))
        y_out = np.vstack([y_out, y[None, :]])
    else:
        y_out = y_out.copy()
    steps = int(counters[C_STEPS])
    return IntegrationResult(t_s=t_out, y=y_out, n_steps=steps, n_rejected=int(counters[C_REJECTED]),
                             n_rhs=int(counters[C_NFEV]), stop_reason=stop, t_end_s=float(state[0]),
                             wall_s=wall, interrupt=interrupt, n_kinks=int(counters[C_KINKS]),
                             step_times_s=step_log[:min(steps, step_log.size)].copy() if record_steps else None)


def integrate_scipy(p, y0, t0_s, t_end_s, *, rtol=1e-9, atol=1e-10, output_step_s=5.0,
                    floor_altitude_m=-np.inf, max_step_s=np.inf, chunk_s=1000.0,
                    progress: Optional[Callable[[float], None]] = None, record_steps=False,
                    first_step_s: Optional[float] = None,
                    on_output: Optional[Callable[[np.ndarray, np.ndarray], None]] = None):
    """Integrate the same right-hand side with scipy's ``DOP853`` (``solve_ivp``'s solver), stepped from Python.

    Same parameters and result as :func:`integrate_dopri853`. Slow (a Python call per stage);
    meant for cross-checks: with ``on_output`` the samples are handed over in one block at the end
    (the history is held, memory is not flat).
    """
    from scipy.integrate import DOP853

    _check_args(t0_s, t_end_s, output_step_s, rtol, atol)
    p = np.ascontiguousarray(p, dtype=float)
    y0 = np.array(y0, dtype=float)
    if not np.all(np.isfinite(y0)):
        raise IntegrationError(f"non-finite initial state at t = {t0_s:.6g} s")
    solver = DOP853(lambda t, yy: rhs(t, yy, p), float(t0_s), y0, float(t_end_s), rtol=rtol, atol=atol_vector(atol),
                    max_step=max_step_s, first_step=first_step_s)
    n_out = _grid_size(t0_s, t_end_s, output_step_s)
    out_y = np.empty((n_out, N_STATE))
    k = 0
    steps = []
    n_steps = 0
    stop = STOP_COMPLETED
    t_next_progress = t0_s + chunk_s
    t_ev = None
    interrupt = None
    wall0 = time.perf_counter()
    try:
        while k < n_out and t0_s + k * output_step_s <= t0_s:  # the initial state
            out_y[k] = y0
            k += 1
        while solver.status == "running":
            msg = solver.step()
            if solver.status == "failed":
                raise IntegrationError(f"scipy DOP853 failed at t = {solver.t:.6g} s: {msg}")
            n_steps += 1
            if record_steps:
                steps.append(solver.t)
            if not np.all(np.isfinite(solver.y)):
                raise IntegrationError(f"non-finite state at t = {solver.t:.6g} s")
            t_lim = solver.t
            dense = None
            if solver.y[IDX_ALT] < floor_altitude_m:
                dense = solver.dense_output()
                lo, hi = solver.t_old, solver.t
                for _ in range(60):
                    mid = 0.5 * (lo + hi)
                    if dense(mid)[IDX_ALT] < floor_altitude_m:
                        hi = mid
                    else:
                        lo = mid
                t_ev = t_lim = hi
            if k < n_out and t0_s + k * output_step_s <= t_lim:
                dense = dense or solver.dense_output()
                while k < n_out and t0_s + k * output_step_s <= t_lim:
                    out_y[k] = dense(t0_s + k * output_step_s)
                    k += 1
            if t_ev is not None:
                stop = STOP_FLOOR
                y_ev = dense(t_ev)
                break
            if progress is not None and solver.t >= t_next_progress:
                progress(float(solver.t))
                t_next_progress += chunk_s
    except KeyboardInterrupt as exc:
        stop = STOP_INTERRUPTED
        interrupt = exc
    wall = time.perf_counter() - wall0
    t_out = t0_s + output_step_s * np.arange(k)
    y_out = out_y[:k].copy()
    t_reached = float(solver.t)
    if stop == STOP_FLOOR and (k == 0 or t_ev > t_out[-1]):
        t_out = np.append(t_out, t_ev)
        y_out = np.vstack([y_out, y_ev[None, :]])
        t_reached = float(t_ev)
    if progress is not None:
        progress(t_reached)
    if on_output is not None:
        if t_out.size:
            on_output(t_out, y_out)
        t_out, y_out = t_out[-1:], y_out[-1:]
    return IntegrationResult(t_s=t_out, y=y_out, n_steps=n_steps, n_rejected=-1, n_rhs=int(solver.nfev),
                             stop_reason=stop, t_end_s=t_reached, wall_s=wall, interrupt=interrupt,
                             step_times_s=np.array(steps) if record_steps else None)


#: Integrators by name (scenario ``simulation.integrator``, CLI ``--integrator``).
INTEGRATORS = {"dopri853": integrate_dopri853, "scipy": integrate_scipy}
