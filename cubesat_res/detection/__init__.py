"""Resonance detection in a simulated or measured time history (Barinova et al. 2021, eqs (27)–(29)).

Modules: :mod:`.windows` (the measurements of one analysis window), :mod:`.flagging` (the rule that
flags a resonance over consecutive windows), :mod:`.batch` (a whole history at once), :mod:`.stream`
(chunk by chunk, memory bounded by one window) and :mod:`.kernels` (the compiled reductions both use).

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
