"""The two switching functions flown by :func:`cubesat_res.numerics.switched.integrate_switched`.

- :class:`RelaySwitchingLine`: s = k_α (α − α_k) + k_α' (α' − α'_k), the straight switching line of the
  relay law (Belokonov & Kramlikh 2022, eqs (3.6)–(3.9)); ``damp`` in relay mode.
- :class:`TimeOptimalSwitchingCurve`: s = α1 + |α2 − α'^T| (α2 + α'^T)/(2 u_max/J_n), α1 = α − α^T, the
  pair of parabolas of the time-optimal double integrator (Belokonov & Kramlikh 2022, eq. (3.28), with
  J_n restored); ``reorient --method time-optimal``.

Both evaluate the pure functions of :mod:`cubesat_res.models.control_laws.relay` and :mod:`cubesat_res.models.reorient`;
angles [rad], rates [rad/s].
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Protocol

import numpy as np

from cubesat_res.models.control_laws import relay as relay_model
from cubesat_res.models.reorient import time_optimal as reorient_model


class SwitchingFunction(Protocol):
    """What the integrator needs of a switching function s(α, α') (u = −M sign(s))."""

    def value(self, alpha_rad: float, rate_rad_s: float) -> float:
        """s."""

    def gradient(self, alpha_rad: float, rate_rad_s: float) -> tuple[float, float]:
        """(∂s/∂α, ∂s/∂α')."""

    def branch(self, alpha_rad: float, rate_rad_s: float) -> int:
        """Label of the piece of the line the point is on (held fixed along a sliding segment)."""

    def sliding_acceleration(self, alpha_rad: float, rate_rad_s: float, branch: int) -> float:
        """α'' that keeps ṡ = 0 on that piece of s = 0, −s_α α'/s_α' [rad/s²]."""

    @property
    def branch_event(self) -> Callable[[float, float], float] | None:
        """Optional function of (α, α') whose zero ends a sliding segment (None: no such point)."""


@dataclass(frozen=True)
class RelaySwitchingLine:
    """s = k_α (α − α_k) + k_α' (α' − α'_k) (T 3.6); sliding along it obeys α'' = −(k_α/k_α') α'.

    Attributes
    ----------
    gain_angle_per_rad, gain_rate_s_per_rad : float
        k_α [1/rad], k_α' [s/rad] (k_α' > 0 for a sliding mode; with k_α' = 0 the line is α = α_k and
        no sliding is possible).
    target_alpha_rad, target_rate_rad_s : float
        α_k [rad], α'_k [rad/s].
    """

    gain_angle_per_rad: float
    gain_rate_s_per_rad: float
    target_alpha_rad: float
    target_rate_rad_s: float
    branch_event = None

    def value(self, alpha_rad, rate_rad_s):
        return float(
            relay_model.switching_function(
                alpha_rad,
                rate_rad_s,
                self.gain_angle_per_rad,
                self.gain_rate_s_per_rad,
                self.target_alpha_rad,
                self.target_rate_rad_s,
            )
        )

    def gradient(self, alpha_rad, rate_rad_s):
        return self.gain_angle_per_rad, self.gain_rate_s_per_rad

    def branch(self, alpha_rad, rate_rad_s):
        """0: the line is one piece."""
        return 0

    def sliding_acceleration(self, alpha_rad, rate_rad_s, branch=0):
        """α'' = −(k_α/k_α') α' [rad/s²] (ṡ = 0): the equivalent control of T 3.6–3.7 over J_n, plus f."""
        if self.gain_rate_s_per_rad == 0.0:
            return 0.0
        return -(self.gain_angle_per_rad / self.gain_rate_s_per_rad) * float(rate_rad_s)


@dataclass(frozen=True)
class TimeOptimalSwitchingCurve:
    """s = α1 + |α2 − α'^T|(α2 + α'^T)/(2a), a = u_max/J_n (T 3.28); sliding along it is α'' = −b a.

    The curve's branches b = sign(α2 − α'^T) meet at its vertex α2 = α'^T (the target when α1 = 0 there),
    where ∂s/∂α2 changes sign; :meth:`branch_event` ends a sliding segment there.

    Attributes
    ----------
    target_alpha_rad, target_rate_rad_s : float
        α^T [rad], α'^T [rad/s].
    control_accel_rad_s2 : float
        a = u_max/J_n [rad/s²].
    """

    target_alpha_rad: float
    target_rate_rad_s: float
    control_accel_rad_s2: float

    def value(self, alpha_rad, rate_rad_s):
        return float(
            reorient_model.switching_function(
                alpha_rad - self.target_alpha_rad, rate_rad_s, self.target_rate_rad_s, self.control_accel_rad_s2
            )
        )

    def gradient(self, alpha_rad, rate_rad_s):
        return 1.0, float(
            reorient_model.switching_function_rate_derivative(
                rate_rad_s, self.target_rate_rad_s, self.control_accel_rad_s2
            )
        )

    def branch(self, alpha_rad, rate_rad_s):
        """b = sign(α2 − α'^T): +1 the branch of the last arc u = −u_max, −1 that of u = +u_max."""
        return int(np.sign(rate_rad_s - self.target_rate_rad_s))

    def sliding_acceleration(self, alpha_rad, rate_rad_s, branch):
        """α'' = −s_α α'/s_α' = −b a [rad/s²] on branch b: the equivalent torque of
        :func:`cubesat_res.models.reorient.time_optimal.sliding_torque` divided by J_n, plus f."""
        return -float(branch) * self.control_accel_rad_s2

    def branch_event(self, alpha_rad, rate_rad_s):
        """α2 − α'^T [rad/s]: zero at the curve's vertex."""
        return rate_rad_s - self.target_rate_rad_s
