"""Resonance detection from a simulated time history (Barinova et al. 2021, eqs (27)–(29)).

Per analysis window the motion is measured, not predicted:

- λ, the mean proper-rotation rate: least-squares slope of the unwrapped φ(t) [rad/s];
- ω, the attack-angle frequency: from the upward crossings of α(t) − mean α, ``2π (n − 1) / (t_n − t_1)``
  with the crossing times interpolated linearly [rad/s];
- the uncertainty of λ/ω (below) and from it the locking tolerance of the window;
- the ratio of the paper's table for the precession type of the window that λ/ω is locked to (the
  nearest one, if it is within the tolerance; none otherwise), and whether that ratio is excitable
  for the design (it has one of the ratio's causes: the same test as ``critical`` and ``check``,
  :func:`cubesat_res.models.resonance.is_excitable`);
- the critical rate of the nearest ratio at the window's mean altitude (P eq. (29));
- α max and min.

**Locking tolerance.** The φ residuals about the fitted slope are modulated at ω and so correlated over
an attack-angle period; one independent sample per period is taken instead. Over the N periods of the
window (between consecutive upward crossings t_i, t_{i+1}, T_i = t_{i+1} − t_i):

- σ_λ = s(λ_i) / √N with λ_i = (φ(t_{i+1}) − φ(t_i)) / T_i (the standard error of the φ slope);
- σ_ω = ω s(T_i) / (√N T̄) (the standard error of the α-crossing period, propagated to ω = 2π / T̄);
- σ_{λ/ω} = √((σ_λ / ω)² + (λ σ_ω / ω²)²) (first-order propagation, λ and ω taken independent);
- tolerance = max(``ratio_tol``, 2 σ_{λ/ω}) — a coverage factor of 2, with the floor ``ratio_tol``
  (default 0.03: about the smallest spacing of the table, 1/5 − 1/6 = 1/30, so that a perfectly
  periodic motion still needs λ/ω close to one ratio). With fewer than three upward crossings in the
  window σ is undefined (NaN) and the floor applies.

A window with σ_{λ/ω} above ``max_sigma`` (default 0.1) does not resolve the ratio and is never
locked (``nearest_ratio`` null). Such windows are those where φ slips by about a revolution in some
periods — α passing close to 0, where φ is not defined, or an irregular proper rotation: in the paper
cases (``scenarios/fig*.yaml``) they have σ ≥ 0.189, the other windows σ ≤ 0.092 (295 windows).

A resonance is flagged when, over consecutive windows, λ/ω stays within each window's tolerance of
the same ratio while α max rises at least ``growth_threshold_rad`` above the largest α max seen
before: the attack-angle amplitude grows while the frequencies stay locked (Barinova et al. 2021,
§2). The first window is the baseline (its α max starts the record) and is never part of an event,
so no resonance is reported before there is something to compare with. An unresolved window (below)
neither breaks nor confirms a run, up to :data:`MAX_UNRESOLVED_WINDOWS` in a row: the next one ends the
run at the last window before that stretch, and so does a window of the other precession type (the
ratio of one type says nothing about the other's); a lock measured in the baseline window carries into the
unresolved windows right after it (:class:`IncrementalFlagger`). A bounded beat of the
amplitude is flagged once at most. Per window the trend of the per-period maxima
(``alpha_growth_rad``) is reported as well.
"""

from __future__ import annotations

import bisect
import math
from dataclasses import dataclass

import numpy as np

from cubesat_res.models import resonance as res
from cubesat_res.models.satellite import SatelliteParams


@dataclass(frozen=True)
class WindowStats:
    """Measured frequencies and amplitudes over one analysis window (SI units, radians)."""

    t_start_s: float
    t_end_s: float
    altitude_m: float
    precession: str
    lambda_rad_s: float
    omega_rad_s: float
    ratio: float
    nearest_label: str
    nearest_value: float
    critical_rate_rad_s: float  # NaN where eq. (29) has no solution
    omega_x_rad_s: float  # mean ω_rel,x in the window
    alpha_max_rad: float
    alpha_min_rad: float
    alpha_growth_rad: float  # trend of the per-period α maxima over the window (slope × window) [rad]
    ratio_sigma: float = float("nan")  # standard uncertainty of λ/ω (module docstring) [-]
    ratio_tol: float = float("nan")  # locking tolerance of this window [-]; NaN: the caller's ratio_tol
    matched_label: str | None = None  # the ratio λ/ω is locked to (nearest, within ratio_tol); None: none
    excitable: bool | None = None  # the matched ratio has one of the design's causes; None: no match


@dataclass(frozen=True)
class ResonanceEvent:
    """A detected resonance: λ/ω locked near ``label`` while α max grew."""

    t_s: float  # start of the first window of the locked run
    t_end_s: float  # end of the last window of the run
    altitude_m: float  # mean altitude of the first window
    label: str
    value: float
    precession: str
    alpha_max_start_rad: float  # the largest α max before the run (from the first period on) [rad]
    alpha_max_peak_rad: float  # largest α max over the run [rad]
    growth_rad: float  # alpha_max_peak_rad − alpha_max_start_rad [rad]
    excitable: bool | None = None  # the ratio has one of the design's causes (as in critical/check)
    ratio_tol: float = float("nan")  # largest locking tolerance over the run's windows [-]


@dataclass(frozen=True)
class Detection:
    """Result of :func:`detect_resonances`."""

    window_s: float
    windows: tuple[WindowStats, ...]
    events: tuple[ResonanceEvent, ...]


def default_window_s(omega_rad_s: float, output_step_s: float, periods: float = 6.0) -> float:
    """A window of ``periods`` attack-angle periods 2π/ω, a multiple of the output step [s]."""
    if not (omega_rad_s > 0 and math.isfinite(omega_rad_s)):
        return max(2000.0, 20 * output_step_s)
    w = periods * 2.0 * math.pi / omega_rad_s
    return max(20 * output_step_s, output_step_s * round(w / output_step_s))


def _upward_crossings(t_s, alpha_rad):
    a = np.asarray(alpha_rad, dtype=float) - float(np.mean(alpha_rad))
    idx = np.nonzero((a[:-1] < 0.0) & (a[1:] >= 0.0))[0]
    t = np.asarray(t_s, dtype=float)
    return idx, t[idx] + (t[idx + 1] - t[idx]) * (-a[idx]) / (a[idx + 1] - a[idx])


def _frequency(tc) -> float:
    """ω from the upward-crossing times ``tc`` [rad/s]; NaN with fewer than two."""
    if tc.size < 2:
        return float("nan")
    return 2.0 * math.pi * (tc.size - 1) / (tc[-1] - tc[0])


def _growth(t, a, idx, tc) -> float:
    """α max growth from the crossings (``idx``, ``tc``) of α (:func:`amplitude_growth`) [rad]."""
    if idx.size < 3:
        return 0.0
    # per-period maxima over a[idx[j] : idx[j+1] + 1]: the maxima of [idx[j], idx[j+1]) and the end sample
    seg = np.maximum.reduceat(a[: idx[-1] + 1], idx)[:-1]
    maxima = np.maximum(seg, a[idx[1:]])
    mid = 0.5 * (tc[:-1] + tc[1:])
    tm = mid - mid.mean()
    slope = float(np.dot(tm, maxima - maxima.mean()) / np.dot(tm, tm))
    return slope * (t[-1] - t[0])


def _slope(t, ph) -> float:
    """Least-squares slope of ``ph`` against ``t``."""
    tm = t - t.mean()
    return float(np.dot(tm, ph - ph.mean()) / np.dot(tm, tm))


def _ratio_sigma(t, tc, ph_unwrapped) -> float:
    """σ_{λ/ω} from the crossing times ``tc`` and the unwrapped φ (:func:`ratio_uncertainty`) [-]."""
    if tc.size < 3:
        return float("nan")
    ph = np.interp(tc, t, ph_unwrapped)
    period = np.diff(tc)
    n = period.size
    lam_i = np.diff(ph) / period
    t_mean = float(np.mean(period))
    om = 2.0 * math.pi / t_mean
    lam = float(np.mean(lam_i))
    s_lam = float(np.std(lam_i, ddof=1)) / math.sqrt(n)
    s_om = om * float(np.std(period, ddof=1)) / (math.sqrt(n) * t_mean)
    return math.hypot(s_lam / om, lam * s_om / (om * om))


def attack_angle_frequency(t_s, alpha_rad):
    """ω from the upward crossings of α − mean α [rad/s]; NaN with fewer than two crossings.

    Parameters
    ----------
    t_s : numpy.ndarray
        Times [s], increasing.
    alpha_rad : numpy.ndarray
        α(t) [rad].
    """
    return _frequency(_upward_crossings(t_s, alpha_rad)[1])


def amplitude_growth(t_s, alpha_rad):
    """Growth of α max across a window [rad]: least-squares slope of the per-period maxima × window length.

    The periods are delimited by the upward crossings of α − mean α; with fewer than two complete
    periods the growth is 0.
    """
    t = np.asarray(t_s, dtype=float)
    a = np.asarray(alpha_rad, dtype=float)
    idx, tc = _upward_crossings(t, a)
    return _growth(t, a, idx, tc)


def proper_rotation_rate(t_s, phi_rad):
    """λ: least-squares slope of the unwrapped φ(t) [rad/s]."""
    return _slope(np.asarray(t_s, dtype=float), np.unwrap(np.asarray(phi_rad, dtype=float)))


def ratio_uncertainty(t_s, alpha_rad, phi_rad):
    """Standard uncertainty of λ/ω over a window, one sample per attack-angle period [-].

    σ_λ = s(λ_i)/√N, σ_ω = ω s(T_i)/(√N T̄), σ_{λ/ω} = √((σ_λ/ω)² + (λ σ_ω/ω²)²) over the N complete
    periods T_i between upward crossings of α − mean α, λ_i = Δφ_i / T_i (module docstring).

    Parameters
    ----------
    t_s : numpy.ndarray
        Times [s], increasing.
    alpha_rad, phi_rad : numpy.ndarray
        α(t), φ(t) [rad] (φ wrapped or not).

    Returns
    -------
    float
        σ_{λ/ω} [-]; NaN with fewer than two complete periods.
    """
    t = np.asarray(t_s, dtype=float)
    _, tc = _upward_crossings(t, alpha_rad)
    return _ratio_sigma(t, tc, np.unwrap(np.asarray(phi_rad, dtype=float)))


def locking_tolerance(ratio_sigma: float, floor: float, max_sigma: float) -> float:
    """max(floor, 2 σ_{λ/ω}) [-]; NaN where σ exceeds ``max_sigma`` (the window does not resolve the ratio)."""
    if not math.isfinite(ratio_sigma):
        return float(floor)
    if ratio_sigma > max_sigma:
        return float("nan")
    return max(float(floor), 2.0 * ratio_sigma)


_CANDIDATES: dict = {}


def _nearest(ratio: float, precession: str):
    """The ratio of the table for ``precession`` nearest to ``ratio`` (the lower of two at equal distance)."""
    cands = _CANDIDATES.get(precession)
    if cands is None:
        rs = tuple(sorted(res.ratios_for(precession), key=lambda r: r.value))
        cands = _CANDIDATES[precession] = (tuple(r.value for r in rs), rs)
    values, rs = cands
    i = bisect.bisect_left(values, ratio)
    if i == 0:
        return rs[0]
    if i == len(values) or abs(values[i - 1] - ratio) <= abs(values[i] - ratio):
        return rs[i - 1]
    return rs[i]


def window_stats(
    t_start_s: float,
    t_end_s: float,
    altitude_m: float,
    precession: str,
    lambda_rad_s: float,
    omega_rad_s: float,
    ratio_sigma: float,
    omega_x_rad_s: float,
    alpha_max_rad: float,
    alpha_min_rad: float,
    alpha_growth_rad: float,
    sat: SatelliteParams,
    density_kg_m3: float,
    *,
    ratio_tol: float = 0.03,
    max_sigma: float = 0.1,
    ix_bar: float | None = None,
    causes: frozenset | None = None,
    omega_a_rad_s: float | None = None,
) -> WindowStats:
    """A window's :class:`WindowStats` from its measurements: λ/ω, the locking tolerance, the nearest ratio of
    the table for ``precession``, its critical rate at the window's altitude (P eq. (29), ``density_kg_m3``
    the density there) and whether λ/ω is locked to it (module docstring). ``ix_bar`` and ``causes``
    (:func:`cubesat_res.models.resonance.design_causes`) default to the design's, ``omega_a_rad_s`` to ω_a at the
    window's altitude and density (P eq. (27))."""
    ix_bar = res.relative_axial_inertia(sat) if ix_bar is None else ix_bar
    causes = res.design_causes(sat) if causes is None else causes
    om = omega_rad_s
    ratio = lambda_rad_s / om if om > 0 else float("nan")
    tol = locking_tolerance(ratio_sigma, ratio_tol, max_sigma)
    matched, excitable = None, None
    if math.isfinite(ratio):
        near = _nearest(ratio, precession)
        label, value = near.label, near.value
        om_a = float(res.omega_a_rad_s(altitude_m, density_kg_m3, sat)) if omega_a_rad_s is None else omega_a_rad_s
        crit = float(res.critical_rate_rad_s(value, precession, om_a, ix_bar))
        if abs(ratio - value) <= tol:  # False for NaN (unresolved)
            matched, excitable = label, res.is_excitable(near, causes)
    else:
        label, value, crit = "", float("nan"), float("nan")
    return WindowStats(
        t_start_s=t_start_s,
        t_end_s=t_end_s,
        altitude_m=altitude_m,
        precession=precession,
        lambda_rad_s=lambda_rad_s,
        omega_rad_s=om,
        ratio=ratio,
        nearest_label=label,
        nearest_value=value,
        critical_rate_rad_s=crit,
        omega_x_rad_s=omega_x_rad_s,
        alpha_max_rad=alpha_max_rad,
        alpha_min_rad=alpha_min_rad,
        alpha_growth_rad=alpha_growth_rad,
        ratio_sigma=ratio_sigma,
        ratio_tol=tol,
        matched_label=matched,
        excitable=excitable,
    )


def detect_resonances(
    t_s,
    alpha_rad,
    phi_rad,
    altitude_m,
    omega_rel_rad_s,
    precession,
    sat: SatelliteParams,
    density_fn,
    window_s: float,
    *,
    ratio_tol: float = 0.03,
    growth_threshold_rad: float = math.radians(3.0),
    max_sigma: float = 0.1,
) -> Detection:
    """Measure λ, ω per window and flag resonances.

    Parameters
    ----------
    t_s : numpy.ndarray, shape (n,)
        Times [s] (regular output grid).
    alpha_rad, phi_rad : numpy.ndarray, shape (n,)
        α, φ [rad].
    altitude_m : numpy.ndarray, shape (n,)
        H [m].
    omega_rel_rad_s : numpy.ndarray, shape (n, 3)
        ω_rel, body axes [rad/s].
    precession : numpy.ndarray of str, shape (n,)
        "direct" | "reverse" per sample (P eq. (6)).
    sat : SatelliteParams
        For ω_a and Ī_x (critical rates, P eq. (29)).
    density_fn : callable
        ρ(H) [kg/m^3].
    window_s : float
        Window length [s].
    ratio_tol : float
        Floor of the locking tolerance |λ/ω − k_res| [-]; each window's tolerance is
        max(ratio_tol, 2 σ_{λ/ω}) (module docstring).
    growth_threshold_rad : float
        Growth of α max over a locked run that flags a resonance [rad].
    max_sigma : float
        Windows with σ_{λ/ω} above this do not resolve a ratio and are never locked [-].

    Returns
    -------
    Detection
    """
    t = np.asarray(t_s, dtype=float)
    ix_bar = res.relative_axial_inertia(sat)
    present = res.design_causes(sat)
    windows: list[WindowStats] = []
    if t.size >= 2:
        t0 = t[0]
        n_win = int(math.floor((t[-1] - t0) / window_s + 1e-9))
        for k in range(n_win):
            a, b = t0 + k * window_s, t0 + (k + 1) * window_s
            # t increases: the samples in [a, b] are a slice (contiguous copies, as a boolean mask gives,
            # so that the reductions sum in the same order)
            m = slice(int(np.searchsorted(t, a, side="left")), int(np.searchsorted(t, b, side="right")))
            if m.stop - m.start < 10:
                continue
            tw = np.ascontiguousarray(t[m])
            aw = np.ascontiguousarray(alpha_rad[m], dtype=float)
            alt = float(np.mean(np.ascontiguousarray(altitude_m[m])))
            prec_w = precession[m]
            prec = "direct" if np.count_nonzero(prec_w == "direct") * 2 > prec_w.size else "reverse"
            ph = np.unwrap(np.ascontiguousarray(phi_rad[m], dtype=float))
            idx, tc = _upward_crossings(tw, aw)
            windows.append(
                window_stats(
                    float(a),
                    float(b),
                    alt,
                    prec,
                    _slope(tw, ph),
                    _frequency(tc),
                    _ratio_sigma(tw, tc, ph),
                    float(np.mean(np.ascontiguousarray(omega_rel_rad_s[m, 0]))),
                    float(np.max(aw)),
                    float(np.min(aw)),
                    _growth(tw, aw, idx, tc),
                    sat,
                    float(np.asarray(density_fn(np.array([alt])), dtype=float).ravel()[0]),
                    ratio_tol=ratio_tol,
                    max_sigma=max_sigma,
                    ix_bar=ix_bar,
                    causes=present,
                )
            )
    initial = first_period_alpha_max(t, alpha_rad, windows, window_s)
    return Detection(
        window_s=float(window_s),
        windows=tuple(windows),
        events=tuple(_flag(windows, ratio_tol, growth_threshold_rad, initial)),
    )


def first_period_alpha_max(t_s, alpha_rad, windows, window_s: float) -> float:
    """α max over the first attack-angle period 2π/ω of the first window (a sixth of the window if
    ω is unknown) [rad]; NaN with fewer than two samples. The reference a growth is measured from."""
    t = np.asarray(t_s, dtype=float)
    if t.size < 2:
        return float("nan")
    om0 = windows[0].omega_rad_s if windows else float("nan")
    first = t <= t[0] + (2.0 * math.pi / om0 if om0 > 0 else window_s / 6.0)
    return float(np.max(np.asarray(alpha_rad)[first]))


#: Consecutive unresolved windows an open run may span; one more ends it (at the window before them).
MAX_UNRESOLVED_WINDOWS = 3


@dataclass
class _Run:
    """A run of consecutive windows locked to one ratio (the state of the flagging rule).

    ``lock`` is the window whose measured λ/ω gave the ratio (it may be the baseline window, see
    :class:`IncrementalFlagger`); ``first`` the first window of the run after the baseline.
    """

    lock: WindowStats
    first: WindowStats
    last: WindowStats
    peak_rad: float
    tols: list
    unresolved: int = 0  # unresolved windows since the last resolved one
    kept: "tuple | None" = None  # (last, peak) before that unresolved stretch


class IncrementalFlagger:
    """The flagging rule, one window at a time: runs of windows locked to one ratio whose α max exceeds the
    largest α max seen before by the threshold.

    A window is locked when it has a ``matched_label`` (λ/ω within its own tolerance of a ratio); it is
    *unresolved* when its λ/ω uncertainty is too large to tell the ratio (``ratio_tol`` NaN: φ slipped by
    about a revolution in some period, as when α passes near 0). An unresolved window carries no information
    on the lock: it neither breaks nor confirms a run, and it extends an open one — at most
    :data:`MAX_UNRESOLVED_WINDOWS` in a row, and only of the run's precession type; a longer stretch or a
    change of type ends the run at its last window before the stretch. The first
    ``baseline_windows`` windows only set the record (with ``initial_alpha_max_rad``, the α max of the first
    attack-angle period): no event starts before a baseline exists. A lock measured in the baseline is
    remembered, so that when the amplitude grows in the unresolved windows right after it, the event is
    dated after the baseline but attributed to the ratio actually measured. Comparing with the running
    record keeps a bounded beat of the amplitude, which repeats the same maxima, from being flagged again and
    again. The batch detector (:func:`detect_resonances`) and the streaming one (``analysis/detect_stream.py``)
    both use this class, so their events are the same by construction.

    Parameters
    ----------
    initial_alpha_max_rad : float
        Largest α in the first attack-angle period [rad] (NaN: none).
    ratio_tol : float
        Floor of the locking tolerance [-] (reported for events whose windows have no finite tolerance).
    growth_threshold_rad : float
        Rise of α max above the record that flags a run [rad].
    baseline_windows : int
        Windows that only set the record.
    """

    def __init__(
        self,
        initial_alpha_max_rad: float,
        ratio_tol: float = 0.03,
        growth_threshold_rad: float = math.radians(3.0),
        baseline_windows: int = 1,
    ):
        x = float(initial_alpha_max_rad)
        self.record = x if math.isfinite(x) else float("-inf")
        self.ratio_tol = float(ratio_tol)
        self.threshold = float(growth_threshold_rad)
        self._baseline_left = max(int(baseline_windows), 0)
        self.events: list[ResonanceEvent] = []
        self._run: _Run | None = None
        self._seed: WindowStats | None = None  # a lock of the baseline, carried through unresolved windows

    def _flagged(self) -> bool:
        assert self._run is not None  # called after a run was opened or extended
        return self._run.peak_rad - self.record >= self.threshold

    def add(self, w: WindowStats) -> bool:
        """Take the next window; returns whether it belongs to a run that is flagged so far."""
        unresolved = math.isnan(w.ratio_tol)
        if self._baseline_left > 0:
            self._baseline_left -= 1
            if math.isfinite(w.alpha_max_rad):
                self.record = max(self.record, w.alpha_max_rad)
            self._seed = w if w.matched_label is not None else (self._seed if unresolved else None)
            return False
        run = self._run
        if unresolved:
            if run is None and self._seed is not None:
                run = self._run = _Run(self._seed, w, w, w.alpha_max_rad, [self._seed.ratio_tol])
                self._seed = None
            if run is not None and (w.precession != run.lock.precession or run.unresolved >= MAX_UNRESOLVED_WINDOWS):
                if run.kept is not None:  # end the run before the unresolved stretch
                    run.last, run.peak_rad = run.kept
                self._close()
                run = None
            if run is None:
                self.record = max(self.record, w.alpha_max_rad)
                return False
            if run.unresolved == 0:
                run.kept = (run.last, run.peak_rad)
            run.unresolved += 1
            run.last = w
            run.peak_rad = max(run.peak_rad, w.alpha_max_rad)
            return self._flagged()
        self._seed = None
        if run is not None:
            run.unresolved, run.kept = 0, None
        if run is not None and w.matched_label == run.lock.matched_label and w.precession == run.lock.precession:
            run.last = w
            run.peak_rad = max(run.peak_rad, w.alpha_max_rad)
            run.tols.append(w.ratio_tol)
        else:
            self._close()
            if w.matched_label is None:
                self.record = max(self.record, w.alpha_max_rad)
                return False
            self._run = _Run(w, w, w, w.alpha_max_rad, [w.ratio_tol])
        return self._flagged()

    def _close(self) -> None:
        run = self._run
        if run is None:
            return
        if run.peak_rad - self.record >= self.threshold:
            f, lock = run.first, run.lock
            assert lock.matched_label is not None  # a run is opened only on a locked window
            tols = [x for x in run.tols if math.isfinite(x)]
            self.events.append(
                ResonanceEvent(
                    t_s=f.t_start_s,
                    t_end_s=run.last.t_end_s,
                    altitude_m=f.altitude_m,
                    label=lock.matched_label,
                    value=lock.nearest_value,
                    precession=lock.precession,
                    alpha_max_start_rad=self.record,
                    alpha_max_peak_rad=run.peak_rad,
                    growth_rad=run.peak_rad - self.record,
                    excitable=lock.excitable,
                    ratio_tol=max(tols) if tols else self.ratio_tol,
                )
            )
        self.record = max(self.record, run.peak_rad)
        self._run = None

    def finish(self) -> tuple[ResonanceEvent, ...]:
        """Close the open run; the events."""
        self._close()
        return tuple(self.events)


def _flag(windows, ratio_tol, growth_threshold_rad, initial_alpha_max_rad, baseline_windows: int = 1):
    """The events of :class:`IncrementalFlagger` over a whole list of windows."""
    flagger = IncrementalFlagger(initial_alpha_max_rad, ratio_tol, growth_threshold_rad, baseline_windows)
    for w in windows:
        flagger.add(w)
    return list(flagger.finish())
