"""Resonance detection fed chunk by chunk, with memory bounded by one analysis window.

The measurements per window are those of :func:`cubesat_res.analysis.detect.detect_resonances`
(it is called on each window's samples, so λ, ω, λ/ω, the critical rate and α max/min are the
same numbers), and the flagging rule is the detector's own :class:`~cubesat_res.analysis.detect.IncrementalFlagger`
(Barinova et al. 2021, §2: λ/ω locked to a ratio of the table while α max rises
``growth_threshold_rad`` above the record before the run), applied window by window: a window's ``resonance`` flag is known when the window ends (causal), and
the events equal the batch detector's (tested).
"""

from __future__ import annotations

import dataclasses
import math
from typing import Optional

import numpy as np

from cubesat_res.analysis.detect import Detection, IncrementalFlagger, WindowStats, detect_resonances

#: Per-sample fields a window keeps (``axis`` = long body axis in trajectory axes, for the hodograph).
_FIELDS = ("t", "alpha", "phi", "altitude", "omega_rel", "precession", "axis")


class StreamingDetector:
    """Cut the sample stream into the detector's windows ``[t0 + k·w, t0 + (k+1)·w]`` and measure each.

    Feed :meth:`feed` with blocks of samples in time order; it returns the windows completed by the
    block as ``(WindowStats, resonance_flag)``. Keeps the samples of the current window only (and,
    for the hodograph, those of the first and of the widest-amplitude window).

    Parameters
    ----------
    sat : SatelliteParams
    density_fn : callable
        ρ(H) [kg/m^3] (the critical rate of each window, P eq. (29)).
    window_s : float
        Window length [s].
    """

    def __init__(self, sat, density_fn, window_s: float, *, ratio_tol: float = 0.03,
                 growth_threshold_rad: float = math.radians(3.0)):
        self.sat, self.density_fn, self.window_s = sat, density_fn, float(window_s)
        self.ratio_tol, self.threshold = ratio_tol, growth_threshold_rad
        self.windows: list[WindowStats] = []
        self.flags: list[bool] = []
        self.first_window: Optional[tuple[WindowStats, np.ndarray]] = None  # (stats, axis samples)
        self.widest_window: Optional[tuple[WindowStats, np.ndarray]] = None
        self._buf: Optional[dict] = None
        self._t0: Optional[float] = None
        self._k = 0  # index of the window being filled
        self._prefix: Optional[dict] = {"t": [], "alpha": []}  # α until the first period is known
        self._initial: Optional[float] = None
        self._pending: list[WindowStats] = []
        self._flagger: Optional[IncrementalFlagger] = None
        self._t_last = -math.inf

    # -- sample buffer --------------------------------------------------------------------
    def _append(self, block: dict) -> None:
        if self._buf is None:
            self._buf = {k: np.asarray(block[k]) for k in _FIELDS}
        else:
            self._buf = {k: np.concatenate([self._buf[k], np.asarray(block[k])]) for k in _FIELDS}

    def _bounds(self, k: int) -> tuple[float, float]:
        assert self._t0 is not None  # set by the first block
        return self._t0 + k * self.window_s, self._t0 + (k + 1) * self.window_s

    def feed(self, block: dict) -> list[tuple[WindowStats, bool]]:
        """Add samples (dict of arrays: t [s], alpha, phi [rad], altitude [m], omega_rel (n,3) [rad/s],
        precession (str), axis (n,3)); returns the windows completed so far as (stats, flag)."""
        t = np.asarray(block["t"], dtype=float)
        if t.size == 0:
            return []
        if self._t0 is None:
            self._t0 = float(t[0])
        self._t_last = float(t[-1])
        if self._prefix is not None:
            self._prefix["t"].append(t)
            self._prefix["alpha"].append(np.asarray(block["alpha"], dtype=float))
        self._append(block)
        assert self._buf is not None  # _append filled it
        done = []
        while self._buf["t"][-1] > self._bounds(self._k)[1]:
            done.extend(self._close_window())
        done.extend(self._settle_initial(final=False))
        return done

    def finish(self) -> tuple[list[tuple[WindowStats, bool]], Detection]:
        """End of the samples: close the windows the batch detector would count; the Detection."""
        done = []
        if self._t0 is not None:
            n_win = int(math.floor((self._t_last - self._t0) / self.window_s + 1e-9))
            while self._k < n_win:
                done.extend(self._close_window())
        done.extend(self._settle_initial(final=True))
        events = self._flagger.finish() if self._flagger is not None else ()
        return done, Detection(window_s=self.window_s, windows=tuple(self.windows), events=tuple(events))

    # -- windows --------------------------------------------------------------------------
    def _close_window(self) -> list[tuple[WindowStats, bool]]:
        a, b = self._bounds(self._k)
        buf = self._buf
        assert buf is not None  # a window closes only after samples came
        t = buf["t"]
        # t increases: the window's samples and those kept for the next windows are slices
        m = slice(int(np.searchsorted(t, a, side="left")), int(np.searchsorted(t, b, side="right")))
        self._k += 1
        keep = slice(int(np.searchsorted(t, self._bounds(self._k)[0], side="left")), None)
        stats = None
        if m.stop - m.start >= 10:
            tw = t[m]
            span = float(tw[-1] - tw[0]) * (1.0 + 1e-12)
            det = detect_resonances(tw, buf["alpha"][m], buf["phi"][m], buf["altitude"][m], buf["omega_rel"][m],
                                    buf["precession"][m], self.sat, self.density_fn, span,
                                    ratio_tol=self.ratio_tol, growth_threshold_rad=self.threshold)
            if det.windows:
                stats = dataclasses.replace(det.windows[0], t_start_s=float(a), t_end_s=float(b))
                axis = buf["axis"][m].copy()
                if self.first_window is None:
                    self.first_window = (stats, axis)
                wid = stats.alpha_max_rad - stats.alpha_min_rad
                if self.widest_window is None or wid > (self.widest_window[0].alpha_max_rad
                                                        - self.widest_window[0].alpha_min_rad):
                    self.widest_window = (stats, axis)
        self._buf = {k: v[keep] for k, v in buf.items()}
        if stats is None:
            return []
        self.windows.append(stats)
        self._pending.append(stats)
        return self._flush_pending()

    def _settle_initial(self, final: bool) -> list[tuple[WindowStats, bool]]:
        """α max of the first attack-angle period (the detector's initial record), once the data cover it."""
        if self._initial is None and self._prefix is not None and (self.windows or final):
            om0 = self.windows[0].omega_rad_s if self.windows else float("nan")
            period = 2.0 * math.pi / om0 if om0 > 0 else self.window_s / 6.0
            if final or (self._t0 is not None and self._t_last > self._t0 + period):
                t = np.concatenate(self._prefix["t"])
                a = np.concatenate(self._prefix["alpha"])
                self._initial = float(np.max(a[t <= t[0] + period]))
                self._prefix = None
                self._flagger = IncrementalFlagger(self._initial, self.ratio_tol, self.threshold)
        return self._flush_pending()

    def _flush_pending(self) -> list[tuple[WindowStats, bool]]:
        if self._flagger is None:
            return []
        out = [(w, self._flagger.add(w)) for w in self._pending]
        self.flags.extend(f for _, f in out)
        self._pending = []
        return out
