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
  :mod:`cubesat_res.numerics.dop853_coefficients` (Hairer, Nørsett & Wanner, 2nd ed., §II.10; equal
  bit for bit to scipy's copy, tested); on a smooth right-hand side the loop reproduces scipy's
  ``DOP853`` step for step (tested).
- ``"scipy"``: scipy's ``DOP853`` solver (the solver behind ``solve_ivp(method="DOP853")``)
  stepped from Python on the same right-hand side, for cross-checks.

Both run in chunks of simulated time so a caller can show progress, stop at an altitude floor
(an event located on the dense output by bisection) and stop on Ctrl-C keeping what was
integrated: an interruption raises :class:`cubesat_res.errors.Interrupted` whose ``partial`` is the
:class:`IntegrationResult` up to the stop (``stop_reason`` "interrupted"). Chunking does not change the
steps taken. Default tolerances and steps: :mod:`cubesat_res.defaults`.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from typing import Callable, Optional

import numpy as np

from cubesat_res import defaults
from cubesat_res.errors import IntegrationError, Interrupted
from cubesat_res.models.dynamics import IDX_ALT, N_STATE, rhs, switching_nb
from cubesat_res.numerics.dop853_loop import (
    _FLOOR,
    _NONFINITE,
    _RUNNING,
    _TOO_SMALL,
    C_KINKS,
    C_KOUT,
    C_NFEV,
    C_REJECTED,
    C_STATUS,
    C_STEPS,
    _dop853_chunk,
)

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
        Times of the accepted steps, when requested (tests), all of them.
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
    n_kinks: int = 0


def _tableau():
    from cubesat_res.numerics import dop853_coefficients as c

    n = c.N_STAGES
    return (
        np.ascontiguousarray(c.A, dtype=float),
        np.ascontiguousarray(c.B, dtype=float),
        np.ascontiguousarray(c.C, dtype=float),
        np.ascontiguousarray(c.E3, dtype=float),
        np.ascontiguousarray(c.E5, dtype=float),
        np.ascontiguousarray(c.D, dtype=float),
        n,
    )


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


def integrate_dopri853(
    p,
    y0,
    t0_s,
    t_end_s,
    *,
    rtol=defaults.RTOL,
    atol=defaults.ATOL,
    output_step_s=defaults.OUTPUT_STEP_S,
    floor_altitude_m=-np.inf,
    max_step_s=np.inf,
    chunk_s=defaults.CHUNK_S,
    progress: Optional[Callable[[float], None]] = None,
    record_steps=False,
    first_step_s: Optional[float] = None,
    on_output: Optional[Callable[[np.ndarray, np.ndarray], None]] = None,
    locate_kinks: bool = True,
):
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

    Raises
    ------
    cubesat_res.errors.Interrupted
        On Ctrl-C or SIGTERM, with the :class:`IntegrationResult` up to the stop as ``partial``.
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
    step_log = np.empty(defaults.STEP_LOG_START if record_steps else 0)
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
            _dop853_chunk(
                state,
                y,
                f,
                t_stop,
                float(t_end_s),
                p,
                float(rtol),
                atol_v,
                float(max_step_s),
                float(t0_s) + output_step_s * k_base,
                float(output_step_s),
                out_y,
                float(floor_altitude_m),
                A,
                B,
                C,
                E3,
                E5,
                D,
                K,
                F,
                counters,
                step_log,
                signs,
                bool(locate_kinks),
            )
            if record_steps and counters[C_STEPS] >= step_log.size:  # full: the loop returned early
                step_log = np.concatenate([step_log, np.empty(step_log.size)])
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
        return _finished(
            IntegrationResult(
                t_s=np.array([t_last]),
                y=y[None, :].copy(),
                n_steps=steps,
                n_rejected=int(counters[C_REJECTED]),
                n_rhs=int(counters[C_NFEV]),
                stop_reason=STOP_FLOOR if status == _FLOOR else stop,
                t_end_s=float(state[0]),
                wall_s=wall,
                n_kinks=int(counters[C_KINKS]),
                step_times_s=step_log[:steps].copy() if record_steps else None,
            ),
            interrupt,
        )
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
    return _finished(
        IntegrationResult(
            t_s=t_out,
            y=y_out,
            n_steps=steps,
            n_rejected=int(counters[C_REJECTED]),
            n_rhs=int(counters[C_NFEV]),
            stop_reason=stop,
            t_end_s=float(state[0]),
            wall_s=wall,
            n_kinks=int(counters[C_KINKS]),
            step_times_s=step_log[:steps].copy() if record_steps else None,
        ),
        interrupt,
    )


def _finished(result: IntegrationResult, interrupt: Optional[BaseException]) -> IntegrationResult:
    """``result``, or :class:`Interrupted` carrying it when the run was stopped by ``interrupt``."""
    if interrupt is not None:
        raise Interrupted.from_interrupt(interrupt, result) from interrupt
    return result


def integrate_scipy(
    p,
    y0,
    t0_s,
    t_end_s,
    *,
    rtol=defaults.RTOL,
    atol=defaults.ATOL,
    output_step_s=defaults.OUTPUT_STEP_S,
    floor_altitude_m=-np.inf,
    max_step_s=np.inf,
    chunk_s=defaults.CHUNK_S,
    progress: Optional[Callable[[float], None]] = None,
    record_steps=False,
    first_step_s: Optional[float] = None,
    on_output: Optional[Callable[[np.ndarray, np.ndarray], None]] = None,
):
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
    solver = DOP853(
        lambda t, yy: rhs(t, yy, p),
        float(t0_s),
        y0,
        float(t_end_s),
        rtol=rtol,
        atol=atol_vector(atol),
        max_step=max_step_s,
        first_step=first_step_s,
    )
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
    return _finished(
        IntegrationResult(
            t_s=t_out,
            y=y_out,
            n_steps=n_steps,
            n_rejected=-1,
            n_rhs=int(solver.nfev),
            stop_reason=stop,
            t_end_s=t_reached,
            wall_s=wall,
            step_times_s=np.array(steps) if record_steps else None,
        ),
        interrupt,
    )


#: Integrators by name (scenario ``simulation.integrator``, CLI ``--integrator``).
INTEGRATORS = {"dopri853": integrate_dopri853, "scipy": integrate_scipy}
