"""Spatial attitude simulation of a scenario: parameters, integration, derived outputs, reductions.

The scenario is turned into the right-hand-side parameters of
:func:`cubesat_res.models.dynamics.build_params` and integrated by one of
:data:`cubesat_res.numerics.integrate.INTEGRATORS`. The output states arrive in blocks and are
turned into α, ψ, φ, ω_rel (Barinova et al. 2021, eqs (1)–(4)), R, G and the precession type
(eq. (6)); each block goes to the resonance detector window by window
(:mod:`cubesat_res.detection.stream`), to the binned chart series
(:mod:`cubesat_res.analysis.run_series`), to a caller's ``on_block`` (the MCAP log) and, only when
asked, to a kept history, so memory does not grow with the duration.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from typing import Any, Callable, Optional

import numpy as np

from cubesat_res import defaults
from cubesat_res.analysis.results import compact_repr
from cubesat_res.detection.batch import Detection
from cubesat_res.detection.stream import StreamingDetector
from cubesat_res.detection.windows import default_window_s
from cubesat_res.errors import ParameterError, ScenarioError, param
from cubesat_res.models import dynamics as dyn
from cubesat_res.models import frames
from cubesat_res.models import resonance as res
from cubesat_res.models.satellite import SatelliteParams


@dataclass(frozen=True)
class SimulationSetup:
    """Everything the integrator needs, built from a scenario (SI units)."""

    name: str
    sat: SatelliteParams
    params: np.ndarray
    y0: np.ndarray
    duration_s: float
    output_step_s: float
    rtol: float
    atol: float
    integrator: str
    floor_altitude_m: float
    window_s: Optional[float]
    density_fn: Callable
    orbital_decay: bool
    inclination_rad: float
    atmosphere_range_m: tuple[float, float] = (-math.inf, math.inf)


@dataclass(frozen=True)
class StateChunk:
    """A block of output samples with their derived quantities (SI units, radians; body axes for vectors).

    ``quaternion`` is of the body in the trajectory frame (w, x, y, z), normalised and continuous in
    sign (each sample takes the sign nearest to the previous one); ``long_axis`` is the body x axis
    in trajectory axes (the first row of the DCM); ``precession`` is "direct" | "reverse" (P eq. (6)).
    """

    t_s: np.ndarray
    altitude_m: np.ndarray
    u_rad: np.ndarray
    quaternion: np.ndarray
    long_axis: np.ndarray
    omega_body_rad_s: np.ndarray
    omega_rel_rad_s: np.ndarray
    alpha_rad: np.ndarray
    psi_rad: np.ndarray
    phi_rad: np.ndarray
    r_rad_s: np.ndarray
    g_rad_s: np.ndarray
    precession: np.ndarray

    @property
    def size(self) -> int:
        return int(self.t_s.size)


#: Fields of :class:`StateChunk` that a kept history concatenates.
_HISTORY_FIELDS = (
    "t_s",
    "altitude_m",
    "u_rad",
    "quaternion",
    "omega_body_rad_s",
    "omega_rel_rad_s",
    "alpha_rad",
    "psi_rad",
    "phi_rad",
    "r_rad_s",
    "g_rad_s",
    "precession",
)


@dataclass(frozen=True)
class RunStatistics:
    """Reduced statistics of a run, accumulated as it is integrated (memory independent of the duration).

    ``series`` holds the binned chart series (:class:`cubesat_res.analysis.run_series.BinnedSeries`):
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


class _History:
    """A field of the kept history of a :class:`SimulationResult` (an explicit, typed attribute; raises
    ``AttributeError`` for a run made without ``keep_history``)."""

    def __init__(self, doc: str):
        self.__doc__ = doc

    def __set_name__(self, owner: type, name: str) -> None:
        self.name = name

    def __get__(self, obj: Optional["SimulationResult"], owner: Optional[type] = None) -> np.ndarray:
        if obj is None:
            return self  # type: ignore[return-value]  # the descriptor itself, for documentation tools
        if obj.history is None:
            raise AttributeError(f"{self.name}: the run was made without keep_history")
        return obj.history[self.name]


@compact_repr
@dataclass(frozen=True)
class SimulationResult:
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

    _repr_properties = ("alpha_max_rad", "precession_start")

    t_s = _History("Output times [s] from the epoch.")
    altitude_m = _History("Altitude above the reference sphere [m].")
    u_rad = _History("Argument of latitude [rad].")
    quaternion = _History("Quaternion of the body in the trajectory frame (w, x, y, z), shape (n, 4) [-].")
    omega_body_rad_s = _History("Absolute angular velocity in body axes, shape (n, 3) [rad/s].")
    omega_rel_rad_s = _History("Angular velocity relative to the trajectory frame, body axes, shape (n, 3) [rad/s].")
    alpha_rad = _History("Angle of attack α, Barinova et al. 2021 eq. (1) [rad].")
    psi_rad = _History("Precession angle ψ, eq. (1) [rad].")
    phi_rad = _History("Proper rotation angle φ, eq. (1) [rad].")
    r_rad_s = _History("R of the precession criterion, eq. (6) [rad/s].")
    g_rad_s = _History("G of the precession criterion, eq. (6) [rad/s].")
    precession = _History("Precession type per sample (eq. (6)): 'direct' or 'reverse'.")

    def to_xarray(self) -> Any:
        """The kept history as an ``xarray.Dataset`` over ``time_s`` (needs the ``notebook`` extra)."""
        from cubesat_res.analysis.labelled import simulation_dataset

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


#: [deg] The spatial model's range of the Euler angle α (the angle between the long axis and the velocity).
SPATIAL_ALPHA_RANGE_DEG = (0.0, 180.0)


def check_spatial_alpha(state, name: str | None = None) -> None:
    """Refuse an initial α outside 0..180° for the spatial model (the schema's wider [-180, 360] is for the
    planar analyses, whose α is an angle in the orbit plane). Raises ScenarioError naming the field."""
    lo, hi = SPATIAL_ALPHA_RANGE_DEG
    if not lo <= state.alpha_deg <= hi:
        raise ScenarioError(
            f"the spatial model takes {lo:g}..{hi:g} deg (the Euler angle between the long axis and "
            f"the velocity), got {state.alpha_deg:g}",
            source=name or None,
            field="initial_state.alpha_deg",
        )


def build_setup(scenario, *, duration_s: Optional[float] = None, integrator: Optional[str] = None) -> SimulationSetup:
    """Check a :class:`cubesat_res.config.Scenario` for ``simulate`` and build the run's inputs.

    Raises
    ------
    ScenarioError
        A missing section, duration ≤ 0, an output step longer than the duration, an unknown integrator.
    """
    from cubesat_res.numerics.integrate import INTEGRATORS

    scenario.require("orbit", "initial_state")
    sim = scenario.simulation
    if sim is None and duration_s is None:
        raise ParameterError(
            f"simulate needs the 'simulation' section (or {param('duration_s')})", source=scenario.name
        )
    dur = float(duration_s if duration_s is not None else sim.duration_s)
    if not (dur > 0 and math.isfinite(dur)):
        raise ParameterError(f"{param('duration_s')}: must be > 0 s, got {dur:g}", source=scenario.name)
    out_step = float(sim.output_step_s) if sim is not None else defaults.OUTPUT_STEP_S
    if out_step > dur:
        raise ScenarioError(
            f"simulation.output_step_s ({out_step:g} s) must not exceed the duration ({dur:g} s)", source=scenario.name
        )
    name = integrator or (sim.integrator if sim is not None else "dopri853")
    if name not in INTEGRATORS:
        raise ScenarioError(f"integrator must be one of {', '.join(INTEGRATORS)}, got {name!r}", source=scenario.name)
    env = scenario.environment
    sat = scenario.satellite.derived()
    density_fn = env.atmosphere.density_function()
    lo, hi = env.atmosphere.altitude_range_m()
    h0 = float(scenario.orbit.altitude_m)
    floor = float(env.floor_altitude_km) * 1e3 if env.floor_altitude_km is not None else float(lo)
    if env.orbital_decay and h0 <= floor:
        raise ScenarioError(
            f"orbit.altitude_km ({h0 / 1e3:g}) must be above the floor ({floor / 1e3:g} km)", source=scenario.name
        )
    params = spatial_params(sat, env, h0)
    st = scenario.initial_state
    rates = np.array(st.rates_rad_s, dtype=float)
    if st.alpha_rate_rad_s != 0.0:
        # α' given separately adds its share of ω_rel (P eq. (4) with ψ' = φ' = 0)
        rates = rates + frames.euler_rates_to_omega_rel(0.0, st.alpha_rate_rad_s, 0.0, st.alpha_rad, st.phi_rad)
    check_spatial_alpha(st, scenario.name)
    y0 = dyn.initial_state(
        st.psi_rad,
        st.alpha_rad,
        st.phi_rad,
        rates,
        h0,
        rates_frame=st.rates_frame,
        u0_rad=float(scenario.orbit.argument_of_latitude_rad),
    )
    return SimulationSetup(
        name=scenario.name,
        sat=sat,
        params=params,
        y0=y0,
        duration_s=dur,
        output_step_s=out_step,
        rtol=float(sim.rtol) if sim is not None else defaults.RTOL,
        atol=float(sim.atol) if sim is not None else defaults.ATOL,
        integrator=name,
        floor_altitude_m=floor if env.orbital_decay else -math.inf,
        window_s=(float(sim.window_s) if sim is not None and sim.window_s is not None else None),
        density_fn=density_fn,
        orbital_decay=bool(env.orbital_decay),
        inclination_rad=float(scenario.orbit.inclination_rad),
        atmosphere_range_m=(float(lo), float(hi)),
    )


def continuous_quaternions(q, q_prev=None):
    """Unit quaternions with the sign of each sample nearest to the previous one (no ±q jumps).

    Parameters
    ----------
    q : numpy.ndarray, shape (n, 4)
        Unit quaternions (w, x, y, z); q and −q are the same attitude.
    q_prev : numpy.ndarray, shape (4,), optional
        The sample before ``q[0]`` (the last one of the previous block); without it the first sample
        is taken with w ≥ 0.

    Returns
    -------
    numpy.ndarray, shape (n, 4)
    """
    q = np.asarray(q, dtype=float)
    if q.shape[0] == 0:
        return q.copy()
    ref = q_prev if q_prev is not None else np.array([1.0, 0.0, 0.0, 0.0])
    dots = np.einsum("ij,ij->i", q, np.vstack([ref[None, :], q[:-1]]))
    if q_prev is None and q[0, 0] == 0.0:
        dots[0] = 1.0
    sign = np.where(np.cumsum(dots < 0.0) % 2 == 1, -1.0, 1.0)
    return q * sign[:, None]


def derive_outputs(t_s, y, sat: SatelliteParams, q_prev=None):
    """Derived quantities of output states (frames: Barinova et al. 2021, §1, eqs (1)–(4); R, G: eq. (6)).

    Parameters
    ----------
    t_s : numpy.ndarray, shape (n,)
        Times [s].
    y : numpy.ndarray, shape (n, N_STATE)
        States (:mod:`cubesat_res.models.dynamics` layout).
    sat : SatelliteParams
        For Ī_x.
    q_prev : numpy.ndarray, shape (4,), optional
        Output quaternion of the previous sample (sign continuity across blocks).

    Returns
    -------
    dict
        quaternion (normalised, sign-continuous), dcm, psi, alpha, phi [rad], omega_body, omega_rel
        [rad/s], R, G [rad/s], precession (str array), quaternion_norm_drift [-].
    """
    q_raw = y[:, 0:4]
    norm = np.linalg.norm(q_raw, axis=1)
    q = continuous_quaternions(q_raw / norm[:, None], q_prev)
    b = frames.dcm_from_quat(q)
    psi, alpha, phi = frames.euler_from_dcm(b)
    omega0 = dyn.orbital_rate_rad_s(y[:, dyn.IDX_ALT])
    w = y[:, 4:7]
    w_rel = frames.omega_rel_from_absolute(w, b, omega0)
    ix_bar = res.relative_axial_inertia(sat)
    r, g = res.rg_from_rates(w_rel, alpha, phi, ix_bar)
    prec = res.precession_type(r, g)
    return dict(
        quaternion=q,
        dcm=b,
        psi=psi,
        alpha=alpha,
        phi=phi,
        omega_body=w,
        omega_rel=w_rel,
        R=r,
        G=g,
        precession=prec,
        quaternion_norm_drift=float(np.max(np.abs(norm - 1.0))) if norm.size else 0.0,
    )


def derive_block(y, sat: SatelliteParams, q_prev=None, *, full: bool = True) -> dict:
    """:func:`derive_outputs` by the compiled kernel (:func:`cubesat_res.detection.kernels.derive_block_nb`,
    the same numbers, tested), plus ``direct`` (G > R, bool). ``full`` False: only what a reduced run needs —
    α, φ, ω_rel, R, ``direct``, the drift and G of the first sample only (no quaternion, DCM row, ψ or
    precession strings)."""
    from cubesat_res.detection.kernels import derive_block_nb

    y = np.ascontiguousarray(y, dtype=float)
    n = y.shape[0]
    q = np.empty((n, 4)) if full else np.empty((0, 4))
    axis = np.empty((n, 3)) if full else np.empty((0, 3))
    psi = np.empty(n) if full else np.empty(0)
    alpha, phi, r, g = np.empty(n), np.empty(n), np.empty(n), np.empty(n)
    w_rel = np.empty((n, 3))
    direct = np.empty(n, dtype=np.bool_)
    has_prev = q_prev is not None
    drift = derive_block_nb(
        y,
        res.relative_axial_inertia(sat),
        np.asarray(q_prev if has_prev else np.zeros(4), float),
        has_prev,
        full,
        q,
        axis,
        psi,
        alpha,
        phi,
        w_rel,
        r,
        g,
        direct,
    )
    out = dict(
        alpha=alpha,
        phi=phi,
        omega_body=y[:, 4:7],
        omega_rel=w_rel,
        R=r,
        G=g if full else g[:1],
        direct=direct,
        quaternion_norm_drift=float(drift) if n else 0.0,
    )
    if full:
        out.update(quaternion=q, long_axis=axis, psi=psi, precession=np.where(direct, "direct", "reverse"))
    return out


def _chunk(t_s, y, d) -> StateChunk:
    axis = d["long_axis"] if "long_axis" in d else np.ascontiguousarray(d["dcm"][:, 0, :])
    return StateChunk(
        t_s=t_s,
        altitude_m=y[:, dyn.IDX_ALT].copy(),
        u_rad=y[:, dyn.IDX_U].copy(),
        quaternion=d["quaternion"],
        long_axis=axis,
        omega_body_rad_s=d["omega_body"].copy(),
        omega_rel_rad_s=d["omega_rel"],
        alpha_rad=d["alpha"],
        psi_rad=d["psi"],
        phi_rad=d["phi"],
        r_rad_s=d["R"],
        g_rad_s=d["G"],
        precession=d["precession"],
    )


def state_chunk(t_s, y, sat: SatelliteParams, q_prev=None) -> StateChunk:
    """The :class:`StateChunk` of states ``y`` at ``t_s`` (:func:`derive_outputs`), e.g. of a ``damp`` run."""
    t = np.asarray(t_s, dtype=float)
    y = np.asarray(y, dtype=float)
    return _chunk(t, y, derive_outputs(t, y, sat, q_prev))


def _window_s(setup: SimulationSetup, r0_rad_s: float, g0_rad_s: float) -> float:
    """The analysis window: ``simulation.window_s`` or 6 attack-angle periods at the start (P eq. (28))."""
    if setup.window_s is not None:
        return setup.window_s
    h0 = float(setup.y0[dyn.IDX_ALT])
    rho0 = float(np.asarray(setup.density_fn(np.array([h0])), dtype=float).ravel()[0])
    om_a = float(res.omega_a_rad_s(h0, rho0, setup.sat))
    _, om = res.lambda_omega(float(r0_rad_s), float(g0_rad_s), om_a, res.relative_axial_inertia(setup.sat))
    return default_window_s(float(om), setup.output_step_s)


class _Accumulator:
    """Everything :func:`run_setup` reduces from the stream: detector, chart series, extremes, history."""

    def __init__(
        self,
        setup: SimulationSetup,
        on_block,
        keep_history: bool,
        series: bool = True,
        alpha_limit_rad: Optional[float] = None,
    ):
        from cubesat_res.analysis.run_series import SeriesReducer

        self.setup, self.on_block = setup, on_block
        self.detector: Optional[StreamingDetector] = None
        self.with_series = series
        self.alpha_limit = alpha_limit_rad
        self.t_exceed = math.nan
        self.series = (
            None
            if not series
            else SeriesReducer(
                0.0, setup.duration_s, ("alpha_deg", "altitude_km", "phi_unwrapped_deg", "omega_x_deg_s")
            )
        )
        # ω_x against altitude: binned by altitude when the orbit decays (the last hours of a descent
        # cross more altitude than the first weeks), else by time
        h0 = float(setup.y0[dyn.IDX_ALT])
        self.by_altitude = setup.orbital_decay and math.isfinite(setup.floor_altitude_m) and setup.floor_altitude_m < h0
        self.omega_x = (
            None
            if not series
            else SeriesReducer(setup.floor_altitude_m - 1.0, h0 + 1.0, ("omega_x_deg_s", "altitude_km"))
            if self.by_altitude
            else SeriesReducer(0.0, setup.duration_s, ("omega_x_deg_s", "altitude_km"))
        )
        self.history: Optional[list] = [] if keep_history else None
        self.q_last = None
        self.phi_last: float | None = None  # last unwrapped φ [rad]
        self.n = 0
        self.alpha_max = -math.inf
        self.h_first = self.h_last = math.nan
        self.h_min, self.h_max = math.inf, -math.inf
        self.prec_first = ""
        self.precessions: set = set()
        self.drift = 0.0
        self.consumer_wall_s = 0.0  # time spent on the blocks (derivation, reductions, on_block) [s]

    def __call__(self, t_s, y) -> None:
        from cubesat_res.interrupts import deferred

        wall0 = time.perf_counter()
        try:
            with deferred():  # a block is derived, reduced and logged whole, or not at all
                self._take(t_s, y)
        finally:
            self.consumer_wall_s += time.perf_counter() - wall0

    def _take(self, t_s, y) -> None:
        full = self.with_series or self.history is not None or self.on_block is not None
        d = derive_block(y, self.setup.sat, self.q_last, full=full)
        c = _chunk(t_s, y, d) if full else None
        alpha, alt = d["alpha"], y[:, dyn.IDX_ALT]
        if self.detector is None:
            self.detector = StreamingDetector(
                self.setup.sat, self.setup.density_fn, _window_s(self.setup, d["R"][0], d["G"][0])
            )
            self.h_first = float(alt[0])
            self.prec_first = "direct" if d["direct"][0] else "reverse"
        if c is not None:  # the full path (history, series or quaternion continuity)
            self.q_last = c.quaternion[-1].copy()
        self.n += t_s.size
        self.alpha_max = max(self.alpha_max, float(np.max(alpha)))
        if self.alpha_limit is not None and math.isnan(self.t_exceed):
            over = np.flatnonzero(alpha > self.alpha_limit)
            if over.size:
                self.t_exceed = float(t_s[over[0]])
        self.h_last = float(alt[-1])
        self.h_min = min(self.h_min, float(np.min(alt)))
        self.h_max = max(self.h_max, float(np.max(alt)))
        direct = d["direct"]  # G > R (P eq. (6))
        if direct.any():
            self.precessions.add("direct")
        if not direct.all():
            self.precessions.add("reverse")
        self.drift = max(self.drift, d["quaternion_norm_drift"])
        if self.with_series:
            assert c is not None  # series need the full path (with_series implies full)
            self._add_series(c)
        if self.history is not None:
            self.history.append(c)
        done = self.detector.feed(
            dict(
                t=t_s,
                alpha=alpha,
                phi=d["phi"],
                altitude=np.ascontiguousarray(alt),
                omega_x=np.ascontiguousarray(d["omega_rel"][:, 0]),
                direct=direct,
                axis=c.long_axis if c is not None else None,
            )
        )
        if self.on_block is not None:
            self.on_block(c, done)

    def _add_series(self, c: StateChunk) -> None:
        assert self.series is not None and self.omega_x is not None  # made when with_series
        # φ unwrapped across blocks: unwrap after the previous block's last unwrapped value
        ph = (
            np.unwrap(c.phi_rad)
            if self.phi_last is None
            else np.unwrap(np.concatenate([[self.phi_last], c.phi_rad]))[1:]
        )
        self.phi_last = float(ph[-1])
        wx = np.degrees(c.omega_rel_rad_s[:, 0])
        self.series.add(
            c.t_s,
            {
                "alpha_deg": np.degrees(c.alpha_rad),
                "altitude_km": c.altitude_m / 1e3,
                "phi_unwrapped_deg": np.degrees(ph),
                "omega_x_deg_s": wx,
            },
        )
        self.omega_x.add(
            c.altitude_m if self.by_altitude else c.t_s, {"omega_x_deg_s": wx, "altitude_km": c.altitude_m / 1e3}
        )

    def finish(self):
        """Close the detector (windows that end with the run go to ``on_block`` with an empty chunk)."""
        if self.detector is None:
            return Detection(window_s=float(self.setup.window_s or 0.0), windows=(), events=()), ()
        done, det = self.detector.finish()
        if done and self.on_block is not None:
            self.on_block(None, done)
        return det, tuple(self.detector.flags)

    def statistics(self) -> RunStatistics:
        hod = {}
        det = self.detector
        if det is not None and det.first_window is not None and det.widest_window is not None:  # set together
            for key, (w, axis) in (("start", det.first_window), ("widest amplitude", det.widest_window)):
                hod[key] = (w.t_start_s, w.t_end_s, axis)
        names = ("alpha_deg", "altitude_km", "phi_unwrapped_deg", "omega_x_deg_s")
        series = (
            {}
            if not self.with_series or self.series is None or self.omega_x is None
            else {
                **{k: self.series.series(k) for k in names},
                "omega_x_vs_altitude_deg_s": self.omega_x.series("omega_x_deg_s"),
                "omega_x_vs_altitude_km": self.omega_x.series("altitude_km"),
            }
        )
        return RunStatistics(
            n_samples=self.n,
            alpha_max_rad=self.alpha_max if self.n else math.nan,
            start_altitude_m=self.h_first,
            end_altitude_m=self.h_last,
            min_altitude_m=self.h_min,
            max_altitude_m=self.h_max,
            precession_start=self.prec_first,
            precessions=tuple(sorted(self.precessions)),
            quaternion_norm_drift=self.drift,
            series=series,
            hodograph=hod,
            t_exceed_s=self.t_exceed,
        )

    def history_dict(self) -> Optional[dict]:
        if self.history is None:
            return None
        if not self.history:
            return {k: np.empty(0) for k in _HISTORY_FIELDS}
        return {k: np.concatenate([getattr(c, k) for c in self.history]) for k in _HISTORY_FIELDS}


def critical_over_run(setup: SimulationSetup, lo_m: float, hi_m: float, n: int = 400):
    """Critical curves (P eq. (29)) over the run's altitudes ± 2 km (at least 5 %), within the atmosphere
    model's range [m]; values for the ω_x chart."""
    from cubesat_res.analysis.critical import critical_curves

    pad = max(2e3, 0.05 * (hi_m - lo_m))
    a_lo, a_hi = setup.atmosphere_range_m
    grid = np.linspace(max(lo_m - pad, a_lo), min(hi_m + pad, a_hi), n)
    return critical_curves(setup.sat, setup.density_fn, grid)


def run_setup(
    setup: SimulationSetup,
    *,
    progress: Optional[Callable[[float], None]] = None,
    chunk_s: float = defaults.CHUNK_S,
    on_block: Optional[Callable] = None,
    keep_history: bool = True,
    reduced: bool = False,
    alpha_limit_rad: Optional[float] = None,
) -> SimulationResult:
    """Integrate a :class:`SimulationSetup`, streaming the samples through the reductions.

    Parameters
    ----------
    progress : callable, optional
        Called with the simulated time reached [s] after each chunk.
    chunk_s : float
        Simulated time per block [s].
    on_block : callable, optional
        ``on_block(chunk, windows)`` for each block: a :class:`StateChunk` (``None`` for the windows
        that end with the run) and the analysis windows it completed as ``(WindowStats, flag)``
        (``flag``: the window belongs to a run flagged as a resonance so far). For the MCAP log.
    keep_history : bool
        Keep every sample in the result (tests, library use); the CLI streams instead.
    reduced : bool
        Only what an ensemble sample needs (``montecarlo``): no chart series (``stats.series`` empty) and
        no critical curves (``critical`` None); the detector, α max, altitudes and precessions as usual.
    alpha_limit_rad : float, optional
        Record the first output time with α above this [rad] in ``stats.t_exceed_s``.

    Raises
    ------
    cubesat_res.errors.Interrupted
        Ctrl-C (or SIGTERM) ends the integration early: its ``partial`` is the :class:`SimulationResult` of
        what was integrated (``stop_reason`` "interrupted").
    """
    from cubesat_res.errors import Interrupted
    from cubesat_res.numerics.integrate import INTEGRATORS

    acc = _Accumulator(setup, on_block, keep_history, series=not reduced, alpha_limit_rad=alpha_limit_rad)
    try:
        out = INTEGRATORS[setup.integrator](
            setup.params,
            setup.y0,
            0.0,
            setup.duration_s,
            rtol=setup.rtol,
            atol=setup.atol,
            output_step_s=setup.output_step_s,
            floor_altitude_m=setup.floor_altitude_m,
            chunk_s=chunk_s,
            progress=progress,
            on_output=acc,
        )
    except Interrupted as exc:
        raise Interrupted(_result(setup, acc, exc.partial, reduced), exc.exit_code) from exc
    return _result(setup, acc, out, reduced)


def _result(setup: SimulationSetup, acc: _Accumulator, out, reduced: bool) -> SimulationResult:
    """The :class:`SimulationResult` of an integration ``out`` whose samples ``acc`` reduced."""
    det, flags = acc.finish()
    stats = acc.statistics()
    crit = (
        critical_over_run(setup, stats.min_altitude_m, stats.max_altitude_m)
        if stats.n_samples and not reduced
        else None
    )
    return SimulationResult(
        name=setup.name,
        integrator=setup.integrator,
        n_steps=out.n_steps,
        n_rejected=out.n_rejected,
        n_rhs=out.n_rhs,
        integration_wall_s=out.wall_s - acc.consumer_wall_s,
        stop_reason=out.stop_reason,
        duration_requested_s=setup.duration_s,
        t_end_s=out.t_end_s,
        floor_altitude_m=setup.floor_altitude_m,
        detection=det,
        resonance_flags=flags,
        stats=stats,
        critical=crit,
        sat=setup.sat,
        density_fn=setup.density_fn,
        history=acc.history_dict(),
    )


def spatial_params(sat, env, altitude_m: float, *, control_law: str = "none", control_params=None):
    """The spatial right-hand side's parameter vector for a scenario environment starting at ``altitude_m``.

    With orbital decay the density is tabulated from 1 km below the floor (or the bottom of the
    atmosphere model) up to ``altitude_m``; without it, the density is the one at ``altitude_m``.

    Parameters
    ----------
    sat : SatelliteParams
    env : cubesat_res.config.Environment
        Atmosphere, torque switches, floor.
    altitude_m : float
        Initial altitude [m].
    control_law, control_params
        As :func:`cubesat_res.models.dynamics.build_params`.
    """
    lo, _ = env.atmosphere.altitude_range_m()
    floor = float(env.floor_altitude_km) * 1e3 if env.floor_altitude_km is not None else float(lo)
    table_lo = max(float(lo), min(floor - 1e3, altitude_m))
    h = float(altitude_m)
    return dyn.build_params(
        sat,
        env.atmosphere.density_function(),
        (table_lo, h) if env.orbital_decay else (h, h),
        aerodynamics=env.aerodynamics,
        gravity_gradient=env.gravity_gradient,
        orbital_decay=env.orbital_decay,
        control_law=control_law,
        control_params=control_params,
    )


def simulate(
    scenario,
    *,
    duration_s: Optional[float] = None,
    integrator: Optional[str] = None,
    progress: Optional[Callable[[float], None]] = None,
    keep_history: bool = True,
) -> SimulationResult:
    """Simulate a scenario: :func:`build_setup` then :func:`run_setup` (the history kept by default)."""
    return run_setup(
        build_setup(scenario, duration_s=duration_s, integrator=integrator),
        progress=progress,
        keep_history=keep_history,
    )
