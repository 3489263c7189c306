"""The data of a spatial run: the integrator's inputs (:class:`SpatialRun`; built from a scenario,
:class:`SimulationSetup`) and the result of a ``simulate`` run.

:class:`SimulationResult` carries the counters of the integration, the reduced statistics
(:class:`RunStatistics`), the resonance windows and, when kept, the whole sampled history (the fields of
:class:`cubesat_res.analysis.simulate.derived.StateHistory`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, Callable, Optional

import numpy as np

from cubesat_res.analysis.labelled import simulation_dataset
from cubesat_res.analysis.results import compact_repr
from cubesat_res.analysis.simulate.derived import StateHistory
from cubesat_res.detection.batch import Detection
from cubesat_res.models.dynamics import P_MAG_ON
from cubesat_res.models.satellite import SatelliteParams
from cubesat_res.units import rad_to_deg


@dataclass(frozen=True)
class SpatialRun:
    """What the integrator needs for one spatial run (SI units): the right-hand side's parameters (from
    :func:`cubesat_res.analysis.simulate.inputs.spatial_params`), the initial state, the run from t = 0 to
    ``duration_s``, its output grid, tolerances, integrator (a name of
    :data:`cubesat_res.numerics.integrate.INTEGRATORS`) and the altitude floor it stops at."""

    params: np.ndarray
    y0: np.ndarray
    duration_s: float
    output_step_s: float
    rtol: float
    atol: float
    integrator: str = "dopri853"
    floor_altitude_m: float = -math.inf


@dataclass(frozen=True, kw_only=True)
class SimulationSetup(SpatialRun):
    """A spatial run built from a scenario, with what its reductions need: the satellite, the density
    function, the analysis window and the orbit (SI units)."""

    name: str
    sat: SatelliteParams
    window_s: Optional[float]
    density_fn: Callable
    orbital_decay: bool
    inclination_rad: float
    atmosphere_range_m: tuple[float, float] = (-math.inf, math.inf)
    avoidance: Any = None  # the resonance-avoidance loop's AvoidanceSetup (analysis.simulate.avoidance); None: none

    @property
    def magnetic(self) -> bool:
        """Whether magnetic torques act (the parameter vector's magnetic block is on)."""
        return bool(self.params[P_MAG_ON] != 0.0)


@dataclass(frozen=True)
class RunStatistics:
    """Reduced statistics of a run, accumulated as it is integrated (memory independent of the duration).

    ``series`` holds the binned chart series (:class:`cubesat_res.analysis.simulate.series.BinnedSeries`):
    ``alpha_deg``, ``altitude_km``, ``phi_unwrapped_deg`` and ``omega_x_deg_s`` in time bins, and
    ``omega_x_vs_altitude_deg_s`` with ``omega_x_vs_altitude_km`` (ω_x relative to the trajectory frame
    and the altitude, in altitude bins when the orbit decays, else in time bins).
    ``hodograph`` maps "start" and "widest amplitude" to ``(t_start_s, t_end_s, long_axis)``.
    """

    n_samples: int
    alpha_max_rad: float
    start_altitude_m: float
    end_altitude_m: float
    min_altitude_m: float
    max_altitude_m: float
    precession_start: str
    precessions: tuple[str, ...]
    quaternion_norm_drift: float
    series: dict
    hodograph: dict
    t_exceed_s: float = math.nan  # first output time with α above ``run_setup``'s ``alpha_limit_rad``; NaN: never


@compact_repr
@dataclass(frozen=True)
class SimulationResult(StateHistory):
    """A simulated run: counters, statistics, resonance windows, the critical curves over its altitudes,
    and (when kept) the whole sampled history.

    The history arrays (``t_s``, ``alpha_rad``, …, SI units, radians, body axes; one value per output
    time) exist only for runs made with ``keep_history=True``; the CLI streams them to the MCAP log
    instead. :meth:`to_xarray` gives them as an ``xarray.Dataset`` over time.
    """

    name: str
    integrator: str
    n_steps: int
    n_rejected: int
    n_rhs: int
    integration_wall_s: float
    stop_reason: str
    duration_requested_s: float
    t_end_s: float
    floor_altitude_m: float
    detection: Detection
    resonance_flags: tuple[bool, ...]
    stats: RunStatistics
    critical: object  # cubesat_res.analysis.critical.CriticalResult over the run's altitudes (values)
    sat: SatelliteParams
    density_fn: Callable  # ρ(H) [kg/m^3] of the run's atmosphere
    history: Optional[dict] = field(default=None, repr=False)
    #: the hysteresis rods along the run: ``t_s`` [s], ``u_rad`` [rad], ``flux_T`` (n, n_rods) B [T] and
    #: ``internal_A_m`` (n, n_rods) H [A/m] at every output sample (None without rods)
    rods: Optional[dict] = field(default=None, repr=False)
    avoidance: Any = None  # the loop's AvoidanceStats (analysis.simulate.avoidance) with the loop's parameters

    _repr_properties = ("alpha_max_rad", "precession_start")

    def to_xarray(self) -> Any:
        """The kept history as an ``xarray.Dataset`` over ``time_s`` (needs the ``notebook`` extra)."""

        return simulation_dataset(self)

    @property
    def precession_start(self) -> str:
        """Precession type at t = 0 (P eq. (6))."""
        return self.stats.precession_start

    @property
    def alpha_max_rad(self) -> float:
        """Largest α over the run [rad]."""
        return self.stats.alpha_max_rad

    @property
    def quaternion_norm_drift(self) -> float:
        """Largest | |q| − 1 | of the integrated (unnormalised) quaternion [-]."""
        return self.stats.quaternion_norm_drift


@dataclass(frozen=True)
class AlphaGate:
    """``simulate``'s gate: the run fails (exit 1) when its largest angle of attack exceeds the limit.

    Attributes
    ----------
    limit_deg : float
        The limit as given (``--fail-above-alpha`` or ``requirements.alpha_max_deg``) [deg].
    alpha_max_rad : float
        The run's largest α [rad].
    """

    limit_deg: float
    alpha_max_rad: float

    @property
    def alpha_max_deg(self) -> float:
        return rad_to_deg(self.alpha_max_rad)

    @property
    def passed(self) -> bool:
        return bool(self.alpha_max_deg <= self.limit_deg)

    @property
    def reason(self) -> str | None:
        """Why it failed (None when it passed)."""
        return (
            None if self.passed else f"alpha max {self.alpha_max_deg:.2f} deg exceeds the limit {self.limit_deg:g} deg"
        )
