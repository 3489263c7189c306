"""The result of :func:`cubesat_res.numerics.switched.integrate_switched`: its segments and samples."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

#: Segment kinds: a constant-torque arc, a Filippov sliding segment, a ride along the line with a tangent field.
ARC, SLIDING, RIDING = "arc", "sliding", "riding"


@dataclass(frozen=True, eq=False)
class Segment:
    """One segment on [t0_s, t1_s] with its dense solution.

    ``kind`` is "arc" (u = ``torque_sign`` M), "sliding" (Filippov, u = u_eq, ``torque_sign`` 0) or "riding":
    on the line with the tangent field u = ``torque_sign`` M (= u_eq), e.g. the last arc of the time-optimal
    program, which lies on its switching curve; it is followed like a sliding segment but is not one.
    """

    t0_s: float
    t1_s: float
    kind: str
    torque_sign: int
    start_state: tuple[float, float]
    solution: Any  # scipy's OdeSolution (callable on times)

    def state(self, time_s) -> np.ndarray:
        """(α [rad], α' [rad/s]) at ``time_s`` (array) inside the segment, shape (2, n)."""
        t = np.atleast_1d(np.asarray(time_s, dtype=float))
        if self.t1_s <= self.t0_s:
            return np.repeat(np.asarray(self.start_state, dtype=float)[:, None], t.size, axis=1)
        return np.asarray(self.solution(t))


@dataclass(frozen=True, eq=False)
class SwitchedRun:
    """Result of :func:`integrate_switched`.

    Attributes
    ----------
    t_s, alpha_rad, rate_rad_s, torque_Nm : numpy.ndarray
        Samples [s], [rad], [rad/s], [N m] (the equivalent control, within ±M, while sliding).
    sliding : numpy.ndarray of bool
        Samples on a sliding segment.
    switch_times_s, switch_alpha_rad, switch_rate_rad_s : numpy.ndarray
        Crossings of s = 0 where u changed sign [s], [rad], [rad/s].
    sliding_intervals_s : list of (float, float)
        Sliding segments [s].
    sliding_exits : int
        Sliding or riding segments left because |u_eq| exceeded M.
    segments : tuple of Segment
        All segments in time order.
    end_time_s : float
        Time the run ended [s].
    final_state : (float, float)
        (α [rad], α' [rad/s]) at ``end_time_s``.
    reached : bool
        Stopped at the :class:`Target`.
    stop_reason : str
        "target", "time" or "max_switches".
    """

    t_s: np.ndarray
    alpha_rad: np.ndarray
    rate_rad_s: np.ndarray
    torque_Nm: np.ndarray
    sliding: np.ndarray
    switch_times_s: np.ndarray
    switch_alpha_rad: np.ndarray
    switch_rate_rad_s: np.ndarray
    sliding_intervals_s: list
    sliding_exits: int
    segments: tuple
    end_time_s: float
    final_state: tuple
    reached: bool
    stop_reason: str
