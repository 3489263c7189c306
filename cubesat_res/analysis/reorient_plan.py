"""Planned reorientation in the orbit plane: inverse dynamics, time-optimal and minimum-energy programs.

docs/model.md#planar-model (reorientation); Belokonov & Kramlikh 2022, §3.3–3.4. Each method is a function
``(problem) -> MethodResult`` in :data:`METHODS`; :func:`analyse` runs one of them (or ``all``).

- ``inverse``: the cubic through the boundary conditions and u = J_n(α̃'' − f(α̃)) (T 3.13–3.16);
  max |u| is checked against u_max and, if it is exceeded, the shortest feasible duration is found by
  a scan and bisection on T.
- ``time-optimal``: the analytic bang-bang program of the double integrator (T 3.17–3.28), then the
  switching-curve feedback flown closed-loop on the full planar model (scipy ``solve_ivp`` with an
  event at each switch; Filippov sliding where the relay would chatter).
- ``min-energy``: the Pontryagin boundary-value problem (T 3.29–3.35) solved with ``solve_bvp``,
  started from the inverse-dynamics solution.

The final-state errors of the programs (``inverse``, ``min-energy``) are those of the program's
torque u(t) flown open-loop on the planar model with ``solve_ivp`` (DOP853, rtol 1e-10): a check of
the program on the plant, not just of its own trajectory. Energies are ∫u² dt [N² m² s].
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Callable, Mapping

import numpy as np

from cubesat_res import defaults
from cubesat_res.analysis.results import compact_repr
from cubesat_res.errors import InfeasibleError, ParameterError, ScenarioError, param
from cubesat_res.models import reorient as rm
from cubesat_res.models.planar import planar_rhs, restoring_acceleration
from cubesat_res.numerics.switched import PerArcSamples, Plant, Target, integrate_switched
from cubesat_res.numerics.switching_laws import TimeOptimalSwitchingCurve
from cubesat_res.units import rad_to_deg

DENSE_POINTS = 20001  # grid for max |u| and the energy quadrature (Simpson); u is smooth on it
FLIGHT_RTOL = defaults.CONTROL_RTOL
FLIGHT_ATOL = defaults.CONTROL_ATOL
BVP_TOL = 1e-7  # solve_bvp tol on the scaled state (O(1..100)); see solve_min_energy
BVP_MAX_NODES = 100_000
FEASIBILITY_RTOL = 1e-9  # |u| ≤ u_max (1 + this): rounding, not a physical margin


@dataclass(frozen=True)
class ReorientProblem:
    """A planar reorientation: boundary states, torque limit, plant.

    Attributes
    ----------
    alpha0_rad, rate0_rad_s : float
        Initial α [rad] and α' [rad/s].
    alpha_target_rad, rate_target_rad_s : float
        Final α [rad] and α' [rad/s] (not wrapped).
    max_torque_Nm : float
        u_max [N m].
    transverse_inertia_kg_m2 : float
        J_n [kg m²].
    k_a_per_s2, k_g_per_s2 : float
        Aerodynamic and gravity-gradient coefficients [1/s²] (0, 0: the double integrator).
    duration_s : float or None
        Manoeuvre time T for inverse and min-energy [s].
    name : str
        Scenario name.
    altitude_m : float or None
        Altitude the coefficients were evaluated at [m] (information only).
    """

    alpha0_rad: float
    rate0_rad_s: float
    alpha_target_rad: float
    rate_target_rad_s: float
    max_torque_Nm: float
    transverse_inertia_kg_m2: float
    k_a_per_s2: float
    k_g_per_s2: float
    duration_s: float | None = None
    name: str = "reorient"
    altitude_m: float | None = None
    target_turns: int = 0  # k of the planned target α^T + 2πk against the one written (information only)

    def __post_init__(self):
        if not self.max_torque_Nm > 0.0:
            raise ScenarioError(f"control.max_torque_Nm must be > 0, got {self.max_torque_Nm!r}", source=self.name)
        if self.duration_s is not None and not self.duration_s > 0.0:
            raise ScenarioError(f"control.duration_s must be > 0, got {self.duration_s!r}", source=self.name)
        if not self.transverse_inertia_kg_m2 > 0.0:
            raise ScenarioError("J_n must be > 0", source=self.name)

    @property
    def control_accel_rad_s2(self) -> float:
        """a = u_max / J_n [rad/s²]."""
        return self.max_torque_Nm / self.transverse_inertia_kg_m2


@dataclass(frozen=True, eq=False)
class Trajectory:
    """A sampled reorientation: t [s], α [rad], α' [rad/s], u [N m] (arrays of equal length)."""

    time_s: np.ndarray
    alpha_rad: np.ndarray
    rate_rad_s: np.ndarray
    torque_Nm: np.ndarray


@dataclass(frozen=True, eq=False)
class MethodResult:
    """One method's outcome.

    Attributes
    ----------
    method : str
        Key in the summary (``inverse``, ``time-optimal``, ``min-energy``, ``inverse-at-time-optimal``).
    duration_s : float
        Manoeuvre time [s] (for ``time-optimal``, the closed-loop flight's time to the target).
    energy_N2m2s : float
        ∫u² dt [N² m² s].
    max_torque_Nm : float
        max |u| [N m].
    final_alpha_error_rad, final_rate_error_rad_s : float
        α(T) − α^T [rad], α'(T) − α'^T [rad/s] of the flown program.
    feasible : bool
        |u| ≤ u_max throughout (and, for ``time-optimal``, the target reached).
    trajectory : Trajectory
        Samples for plots and logs.
    converged : bool or None
        ``min-energy`` only: solve_bvp converged.
    details : Mapping
        Method-specific numbers (SI), e.g. ``shortest_feasible_duration_s``, ``analytic_duration_s``.
    """

    method: str
    duration_s: float
    energy_N2m2s: float
    max_torque_Nm: float
    final_alpha_error_rad: float
    final_rate_error_rad_s: float
    feasible: bool
    trajectory: Trajectory
    converged: bool | None = None
    details: Mapping[str, Any] = field(default_factory=dict)


@compact_repr
@dataclass(frozen=True, eq=False)
class ReorientResult:
    """All methods run for one problem, in run order."""

    problem: ReorientProblem
    method: str
    methods: Mapping[str, MethodResult]


# ------------------------------------------------------------------------------------------
# Problem from a scenario
# ------------------------------------------------------------------------------------------
def problem_from_scenario(scenario) -> ReorientProblem:
    """Build the problem from a validated scenario with ``control.mode: reorient`` and an ``orbit``.

    Raises
    ------
    ScenarioError
        When the control section is not a reorientation.
    """
    from cubesat_res.analysis.environment import planar_coefficients

    ctl = scenario.control
    if getattr(ctl, "mode", None) != "reorient":
        raise ScenarioError(
            f"reorient needs control.mode: reorient (got control.mode: {getattr(ctl, 'mode', None)})",
            source=scenario.name,
        )
    coeff = planar_coefficients(scenario)
    p = ReorientProblem(
        alpha0_rad=ctl.from_.alpha_rad,
        rate0_rad_s=ctl.from_.rate_rad_s,
        alpha_target_rad=ctl.to.alpha_rad,
        rate_target_rad_s=ctl.to.rate_rad_s,
        max_torque_Nm=float(ctl.max_torque_Nm),
        transverse_inertia_kg_m2=float(coeff.transverse_inertia_kg_m2),
        k_a_per_s2=float(coeff.k_a_per_s2),
        k_g_per_s2=float(coeff.k_g_per_s2),
        duration_s=None if ctl.duration_s is None else float(ctl.duration_s),
        name=scenario.name,
        altitude_m=float(coeff.altitude_m),
    )
    return nearest_equivalent_target(p) if ctl.target_turns == "nearest" else p


def nearest_equivalent_target(p: ReorientProblem) -> ReorientProblem:
    """The problem with its target α^T replaced by the equivalent α^T + 2πk (α is an angle: modulo 2π) that
    the time-optimal double-integrator program (T 3.17–3.28) reaches first.

    The candidates are the k nearest to the start angle and to the stopping point α0 + α0'|α0'|/(2a),
    a = u_max/J_n, each with its neighbours: a satellite that cannot stop before it has turned ten times
    is planned to the equivalent it reaches, not unwound back. Every method then plans to the same target,
    so their table compares one manoeuvre. Ties go to the smaller |k|.
    """
    two_pi = 2.0 * np.pi
    a = p.control_accel_rad_s2
    stop = p.alpha0_rad + p.rate0_rad_s * abs(p.rate0_rad_s) / (2.0 * a)
    centres = {int(np.round((x - p.alpha_target_rad) / two_pi)) for x in (p.alpha0_rad, stop)}
    ks = sorted({c + d for c in centres for d in (-1, 0, 1)}, key=abs)

    def t_star(k: int) -> float:
        return rm.time_optimal_program(
            p.alpha0_rad,
            p.rate0_rad_s,
            p.alpha_target_rad + two_pi * k,
            p.rate_target_rad_s,
            p.max_torque_Nm,
            p.transverse_inertia_kg_m2,
        ).duration_s

    best = min(ks, key=lambda k: (t_star(k), abs(k)))
    if best == 0:
        return p
    from dataclasses import replace

    return replace(p, alpha_target_rad=p.alpha_target_rad + two_pi * best, target_turns=p.target_turns + best)


def _required_duration(p: ReorientProblem, method: str) -> float:
    if p.duration_s is None:
        raise ParameterError(f"control.duration_s is required for {param('method')} {method}", source=p.name)
    return p.duration_s


# ------------------------------------------------------------------------------------------
# Helpers
# ------------------------------------------------------------------------------------------
def _energy(time_s: np.ndarray, torque_Nm: np.ndarray) -> float:
    from scipy.integrate import simpson

    return float(simpson(torque_Nm * torque_Nm, x=time_s))


def _fly_open_loop(p: ReorientProblem, torque_of_t: Callable[[float], float], duration_s: float):
    """Integrate the planar model under a torque program; return (α(T), α'(T))."""
    from scipy.integrate import solve_ivp

    def rhs(t, y):
        return planar_rhs(t, y, p.k_a_per_s2, p.k_g_per_s2, 0.0, torque_of_t(t), p.transverse_inertia_kg_m2)

    sol = solve_ivp(
        rhs, (0.0, duration_s), [p.alpha0_rad, p.rate0_rad_s], method="DOP853", rtol=FLIGHT_RTOL, atol=FLIGHT_ATOL
    )
    if not sol.success or not np.all(np.isfinite(sol.y[:, -1])):
        from cubesat_res.errors import IntegrationError

        raise IntegrationError(f"open-loop flight of the program failed: {sol.message}", source=p.name)
    return float(sol.y[0, -1]), float(sol.y[1, -1])


def _cubic_torque(p: ReorientProblem, coeffs, t):
    return rm.inverse_dynamics_torque(t, coeffs, p.k_a_per_s2, p.k_g_per_s2, p.transverse_inertia_kg_m2)


def inverse_max_torque_Nm(p: ReorientProblem, duration_s: float) -> float:
    """max |u| of the inverse-dynamics program of duration T [N m] (T 3.16), on a dense grid."""
    coeffs = rm.cubic_coefficients(p.alpha0_rad, p.rate0_rad_s, p.alpha_target_rad, p.rate_target_rad_s, duration_s)
    t = np.linspace(0.0, duration_s, DENSE_POINTS)
    return float(np.max(np.abs(_cubic_torque(p, coeffs, t))))


def shortest_feasible_inverse_duration(
    p: ReorientProblem, lower_s: float | None = None, upper_s: float | None = None
) -> float:
    """Shortest T for which the inverse-dynamics program keeps |u| ≤ u_max [s].

    Scans T upwards on a geometric grid (ratio 1.02) from ``lower_s`` (default: half the double-integrator
    minimum time, a lower bound up to the disturbances) to ``upper_s`` (default 200 × that time), then
    bisects between the last infeasible and the first feasible grid point to 1e-6 relative. max |u| need
    not be monotonic in T: the result is the shortest found on that grid.

    Raises
    ------
    InfeasibleError
        When no T in the range is feasible.
    """
    t_star = rm.time_optimal_program(
        p.alpha0_rad,
        p.rate0_rad_s,
        p.alpha_target_rad,
        p.rate_target_rad_s,
        p.max_torque_Nm,
        p.transverse_inertia_kg_m2,
    ).duration_s
    base = max(t_star, 1.0)
    lo = 0.5 * base if lower_s is None else lower_s
    hi = 200.0 * base if upper_s is None else upper_s
    limit = p.max_torque_Nm * (1.0 + FEASIBILITY_RTOL)

    def ok(T):
        return inverse_max_torque_Nm(p, T) <= limit

    if ok(lo):
        return float(lo)
    prev = lo
    T = lo
    while True:
        T = min(T * 1.02, hi)
        if ok(T):
            break
        if T >= hi:
            raise InfeasibleError(
                f"inverse dynamics: no duration in [{lo:.6g}, {hi:.6g}] s keeps |u| <= {p.max_torque_Nm:g} N m",
                source=p.name,
            )
        prev = T
    a, b = prev, T
    while b - a > 1e-6 * b:
        m = 0.5 * (a + b)
        a, b = (a, m) if ok(m) else (m, b)
    return float(b)


# ------------------------------------------------------------------------------------------
# Methods
# ------------------------------------------------------------------------------------------
def run_inverse(
    p: ReorientProblem, duration_s: float | None = None, key: str = "inverse", search: bool = True
) -> MethodResult:
    """Inverse-dynamics program (Belokonov & Kramlikh 2022, eqs (3.13)–(3.16)) of duration T.

    ``duration_s`` defaults to ``p.duration_s``. When max |u| > u_max and ``search`` is set, the
    shortest feasible duration is in ``details['shortest_feasible_duration_s']`` (None if none found).
    """
    T = _required_duration(p, key) if duration_s is None else float(duration_s)
    coeffs = rm.cubic_coefficients(p.alpha0_rad, p.rate0_rad_s, p.alpha_target_rad, p.rate_target_rad_s, T)
    t = np.linspace(0.0, T, DENSE_POINTS)
    alpha, rate, _, _ = rm.cubic_state(t, coeffs)
    u = _cubic_torque(p, coeffs, t)
    umax = float(np.max(np.abs(u)))
    feasible = umax <= p.max_torque_Nm * (1.0 + FEASIBILITY_RTOL)
    aT, vT = _fly_open_loop(p, lambda tt: float(_cubic_torque(p, coeffs, tt)), T)
    details: dict[str, object] = {"cubic_coefficients": [float(c) for c in coeffs]}
    if not feasible and search:
        try:
            details["shortest_feasible_duration_s"] = shortest_feasible_inverse_duration(p)
        except InfeasibleError:
            details["shortest_feasible_duration_s"] = None
    step = max(1, (DENSE_POINTS - 1) // 2000)
    traj = Trajectory(t[::step], alpha[::step], rate[::step], u[::step])
    return MethodResult(
        key,
        T,
        _energy(t, u),
        umax,
        aT - p.alpha_target_rad,
        vT - p.rate_target_rad_s,
        bool(feasible),
        traj,
        None,
        details,
    )


@dataclass(frozen=True, eq=False)
class _Flight:
    trajectory: Trajectory
    reached: bool
    end_time_s: float
    switches: int
    sliding_time_s: float
    final_state: tuple[float, float]


def fly_bang_bang(
    p: ReorientProblem,
    t_max_s: float,
    tolerance_rad: float = 1e-7,
    tolerance_rad_s: float = 1e-9,
    max_switches: int = 2000,
    samples: int = 2000,
) -> _Flight:
    """Fly u = −u_max sign(s(α − α^T, α')) closed-loop on the full planar model (T 3.28, docs/model.md#planar-model).

    The flight is :func:`cubesat_res.numerics.switched.integrate_switched` on the switching curve
    (:class:`cubesat_res.numerics.switching_laws.TimeOptimalSwitchingCurve`): arcs of constant torque
    end at a terminal event on s = 0. Where both fields point into the curve (the relay would chatter)
    the state slides along it under the equivalent torque
    u_eq = −sign(α' − α'^T) u_max − J_n f(α) (:func:`cubesat_res.models.reorient.sliding_torque`) until
    it reaches α' = α'^T (the target) or |u_eq| reaches u_max. The flight stops at the first crossing of
    α' = α'^T within (``tolerance_rad``, ``tolerance_rad_s``) of the target, after ``max_switches``
    switches or at ``t_max_s``. ``samples`` points per ``t_max_s`` in each segment.
    ``switches`` counts the torque changes: switches at the curve, entries into and exits from sliding.
    """
    xT, vT = p.alpha_target_rad, p.rate_target_rad_s
    ka, kg = p.k_a_per_s2, p.k_g_per_s2

    def restoring(alpha):
        return float(restoring_acceleration(alpha, ka, kg))

    def close(alpha, rate):
        return abs(alpha - xT) <= tolerance_rad and abs(rate - vT) <= tolerance_rad_s

    curve = TimeOptimalSwitchingCurve(xT, vT, p.control_accel_rad_s2)
    run = integrate_switched(
        Plant(restoring, p.transverse_inertia_kg_m2),
        curve,
        p.max_torque_Nm,
        p.alpha0_rad,
        p.rate0_rad_s,
        t_max_s,
        sampling=PerArcSamples(samples, max(t_max_s, 1.0)),
        target=Target(lambda alpha, rate: rate - vT, close),
        rtol=FLIGHT_RTOL,
        atol=FLIGHT_ATOL,
        max_switches=max_switches,
    )
    slides = run.sliding_intervals_s
    entries = len(slides) - (1 if run.segments and run.segments[0].kind == "sliding" else 0)
    traj = Trajectory(run.t_s, run.alpha_rad, run.rate_rad_s, run.torque_Nm)
    return _Flight(
        traj,
        run.reached,
        run.end_time_s,
        int(run.switch_times_s.size) + entries + run.sliding_exits,
        float(sum(b - a for a, b in slides)),
        run.final_state,
    )


def run_time_optimal(p: ReorientProblem, key: str = "time-optimal") -> MethodResult:
    """Time-optimal bang-bang: analytic double-integrator solution (T 3.17–3.28), then flown closed-loop.

    ``duration_s`` is the closed-loop flight's time to the target on the full planar model;
    ``details`` holds the analytic ``analytic_duration_s``, ``analytic_switch_time_s``,
    ``analytic_energy_N2m2s`` (u_max² T*) and ``extra_time_s`` = flight time − T*. The relay's
    |u| is u_max at every instant (also while it chatters along the curve), so its energy is u_max² × time.

    Restriction: the law and the analytic program are exact for any target rate α'^T on the double
    integrator. On the disturbed plant with α'^T ≠ 0 the target is a moving point, a miss does not shrink
    on the next pass, and the flight may not reach it within its time limit (``reached: False``,
    ``feasible: False``); with α'^T = 0 the misses shrink and the target is reached.
    """
    prog = rm.time_optimal_program(
        p.alpha0_rad,
        p.rate0_rad_s,
        p.alpha_target_rad,
        p.rate_target_rad_s,
        p.max_torque_Nm,
        p.transverse_inertia_kg_m2,
    )
    t_max = 5.0 * prog.duration_s + 1000.0
    flight = fly_bang_bang(p, t_max)
    aT, vT = flight.final_state
    details = {
        "analytic_duration_s": prog.duration_s,
        "analytic_switch_time_s": prog.switch_time_s,
        "analytic_first_torque_sign": prog.first_sign,
        "analytic_switch_alpha_rad": prog.switch_alpha_rad,
        "analytic_switch_rate_rad_s": prog.switch_rate_rad_s,
        "analytic_energy_N2m2s": p.max_torque_Nm**2 * prog.duration_s,
        "extra_time_s": flight.end_time_s - prog.duration_s,
        "reached": flight.reached,
        "switches": flight.switches,
        "sliding_time_s": flight.sliding_time_s,
        "flight_time_limit_s": t_max,
    }
    return MethodResult(
        key,
        flight.end_time_s,
        p.max_torque_Nm**2 * flight.end_time_s,
        p.max_torque_Nm,
        aT - p.alpha_target_rad,
        vT - p.rate_target_rad_s,
        flight.reached,
        flight.trajectory,
        None,
        details,
    )


def _bvp_energy(sol, p: ReorientProblem, T: float) -> float:
    tau = np.linspace(0.0, 1.0, DENSE_POINTS)
    return _energy(tau * T, p.transverse_inertia_kg_m2 * sol.sol(tau)[2] / T**2)


def solve_min_energy(p: ReorientProblem, duration_s: float, nodes: int = 101):
    """Solve the minimum-energy BVP (T 3.29–3.35) with ``scipy.integrate.solve_bvp`` from the inverse-dynamics solution.

    The Pontryagin conditions are necessary only: with the sin terms and long manoeuvres the BVP has several
    extremals, and the one solve_bvp reaches from the cubic can cost more than the cubic itself. Two starts
    are therefore tried and the converged extremal of lower ∫u² dt is kept:

    1. ``direct``: the cubic of the full problem (α̃, α̃', and the costates of
       :func:`cubesat_res.models.reorient.inverse_dynamics_costates`);
    2. ``homotopy``: the disturbance-free problem, whose optimum *is* the cubic, continued in steps of the
       disturbance scale λ (k_a, |k_g| → λ k_a, λ |k_g|, λ: 0 → 1), which follows the branch of the convex
       problem's unique optimum.

    Each start is solved to tol 1e-6 and the chosen one refined to ``BVP_TOL`` (kept at 1e-6 if the
    refinement runs out of nodes).

    Returns
    -------
    (scipy BVP result, str, float)
        The result (``sol.sol(τ)`` gives the scaled state of
        :func:`cubesat_res.models.reorient.min_energy_rhs_scaled`), the start used and the tolerance reached;
        ``(last failed result, "none", 1e-6)`` when no start converged.
    """
    from scipy.integrate import solve_bvp

    from cubesat_res.models.planar import restoring_slope

    T = float(duration_s)
    ka, kg = p.k_a_per_s2, p.k_g_per_s2
    coeffs = rm.cubic_coefficients(p.alpha0_rad, p.rate0_rad_s, p.alpha_target_rad, p.rate_target_rad_s, T)

    def guess(n: int, lam: float) -> tuple[np.ndarray, np.ndarray]:
        tau = np.linspace(0.0, 1.0, n)
        alpha, rate, _, _ = rm.cubic_state(tau * T, coeffs)
        w, mu = rm.inverse_dynamics_costates(tau * T, coeffs, lam * ka, lam * kg)
        return tau, np.vstack([alpha, T * rate, T**2 * w, T**3 * mu])

    def solve(x, z, lam, tol, max_nodes):
        a, g = lam * ka, lam * kg

        def fun(_, zz):
            return rm.min_energy_rhs_scaled(_, zz, T, a, g)

        def fun_jac(_, zz):
            n = zz.shape[1]
            jac = np.zeros((4, 4, n))
            fp = restoring_slope(zz[0], a, g)
            fpp = a * np.sin(zz[0]) - 2.0 * g * np.sin(2.0 * zz[0])  # f'' of f = −k_a sin α + |k_g| sin α cos α
            jac[0, 1] = 1.0
            jac[1, 0] = T * T * fp
            jac[1, 2] = 1.0
            jac[2, 3] = -1.0
            jac[3, 0] = -T * T * fpp * zz[2]
            jac[3, 2] = -T * T * fp
            return jac

        def bc(za, zb):
            return rm.min_energy_bc(za, zb, p.alpha0_rad, p.rate0_rad_s, p.alpha_target_rad, p.rate_target_rad_s, T)

        return solve_bvp(fun, bc, x, z, fun_jac=fun_jac, tol=tol, bc_tol=tol, max_nodes=max_nodes)

    coarse = max(BVP_TOL, 1e-6)
    candidates, last = [], None
    # 1. direct from the cubic of the full problem (retried on a finer initial mesh)
    for n in (nodes, 10 * nodes):
        sol = solve(*guess(n, 1.0), 1.0, coarse, BVP_MAX_NODES // 5)
        last = sol
        if sol.success:
            candidates.append((sol, "direct"))
            break
    # 2. homotopy in the disturbance scale from the disturbance-free optimum (the cubic)
    if ka != 0.0 or kg != 0.0:
        x, z = guess(nodes, 0.0)
        lam, step = 0.0, 0.2
        while lam < 1.0 and step > 1e-3:
            trial = min(1.0, lam + step)
            sol = solve(x, z, trial, coarse, BVP_MAX_NODES // 5)
            if sol.success:
                lam, x, z = trial, sol.x, sol.y
                step = min(0.5, 1.5 * step)
            else:
                step *= 0.5
                last = sol
        if lam == 1.0:
            candidates.append((sol, "homotopy"))
    if not candidates:
        return last, "none", coarse
    best, start = min(candidates, key=lambda c: _bvp_energy(c[0], p, T))
    if BVP_TOL < coarse:
        fine = solve(best.x, best.y, 1.0, BVP_TOL, BVP_MAX_NODES // 2)
        if fine.success:
            return fine, start, BVP_TOL
    return best, start, coarse


def run_min_energy(p: ReorientProblem, duration_s: float | None = None, key: str = "min-energy") -> MethodResult:
    """Minimum-energy program ∫u² dt → min (Belokonov & Kramlikh 2022, eqs (3.29)–(3.35)).

    When solve_bvp does not converge the result has ``converged: False``, ``feasible: False``, NaN numbers and
    a one-point trajectory (the start); :func:`verdict` turns that into exit 1.
    """
    T = _required_duration(p, key) if duration_s is None else float(duration_s)
    sol, start, tol = solve_min_energy(p, T)
    if start == "none" or not sol.success:  # reported, not raised: ``all`` keeps the other methods
        nan = float("nan")
        start_point = Trajectory(np.array([0.0]), np.array([p.alpha0_rad]), np.array([p.rate0_rad_s]), np.array([0.0]))
        return MethodResult(
            key,
            T,
            nan,
            nan,
            nan,
            nan,
            False,
            start_point,
            False,
            {"bvp_start": "none", "bvp_nodes": int(sol.x.size), "bvp_message": " ".join(str(sol.message).split())},
        )
    J = p.transverse_inertia_kg_m2
    tau = np.linspace(0.0, 1.0, DENSE_POINTS)
    z = sol.sol(tau)
    t = tau * T
    u = J * z[2] / T**2
    umax = float(np.max(np.abs(u)))
    aT, vT = _fly_open_loop(p, lambda tt: float(J * sol.sol(tt / T)[2] / T**2), T)
    step = max(1, (DENSE_POINTS - 1) // 2000)
    traj = Trajectory(t[::step], z[0][::step], z[1][::step] / T, u[::step])
    details = {
        "bvp_start": start,
        "bvp_tolerance": tol,
        "bvp_nodes": int(sol.x.size),
        "bvp_max_rms_residual": float(np.max(sol.rms_residuals)),
        "bvp_message": str(sol.message),
    }
    return MethodResult(
        key,
        T,
        _energy(t, u),
        umax,
        aT - p.alpha_target_rad,
        vT - p.rate_target_rad_s,
        bool(umax <= p.max_torque_Nm * (1.0 + FEASIBILITY_RTOL)),
        traj,
        True,
        details,
    )


def _single(fn):
    def run(p: ReorientProblem) -> dict[str, MethodResult]:
        r = fn(p)
        return {r.method: r}

    run.__doc__ = fn.__doc__
    return run


def run_all(p: ReorientProblem) -> dict[str, MethodResult]:
    """The three methods and the inverse-dynamics program flown at the time-optimal (analytic) duration."""
    out = {}
    out["inverse"] = run_inverse(p)
    out["time-optimal"] = run_time_optimal(p)
    out["min-energy"] = run_min_energy(p)
    t_star = float(out["time-optimal"].details["analytic_duration_s"])
    out["inverse-at-time-optimal"] = run_inverse(p, duration_s=t_star, key="inverse-at-time-optimal", search=False)
    return out


METHODS: dict[str, Callable[[ReorientProblem], dict[str, MethodResult]]] = {
    "inverse": _single(run_inverse),
    "time-optimal": _single(run_time_optimal),
    "min-energy": _single(run_min_energy),
    "all": run_all,
}


def analyse(p: ReorientProblem, method: str) -> ReorientResult:
    """Run ``method`` (a key of :data:`METHODS`) and return every method result it produced.

    A program that breaks the torque limit or does not converge is marked ``feasible: False`` (and
    ``converged: False``), not raised; see :func:`verdict` for the exit code.

    Raises
    ------
    ScenarioError
        Unknown method, or a missing ``control.duration_s``.
    """
    if method not in METHODS:
        raise ParameterError(f"{param('method')}: unknown method {method!r}; choose one of {', '.join(METHODS)}")
    return ReorientResult(p, method, METHODS[method](p))


#: Methods whose feasibility decides ``--method all`` (``inverse-at-time-optimal`` is a comparison only).
VERDICT_METHODS = ("inverse", "time-optimal", "min-energy")


def method_failure(p: ReorientProblem, r: MethodResult) -> str | None:
    """Why one method's plan fails (one line, without the scenario name), or None when it is feasible.

    - did not converge (``min-energy``: solve_bvp);
    - ``time-optimal``: the closed-loop flight did not reach the target within its time limit;
    - otherwise max |u| > u_max (``inverse`` adds the shortest feasible duration found by search).
    """
    if r.converged is False:
        return (
            f"{r.method}: solve_bvp did not converge for T = {r.duration_s:g} s "
            f"({r.details.get('bvp_message', '')}; {r.details.get('bvp_nodes', 0)} nodes)"
        )
    if r.feasible:
        return None
    if "flight_time_limit_s" in r.details:
        return (
            f"{r.method}: the closed-loop flight did not reach the target within "
            f"{r.details['flight_time_limit_s']:.6g} s (final errors {rad_to_deg(r.final_alpha_error_rad):.3g} deg, "
            f"{rad_to_deg(r.final_rate_error_rad_s):.3g} deg/s)"
        )
    hint = ""
    if "shortest_feasible_duration_s" in r.details:
        best = r.details["shortest_feasible_duration_s"]
        hint = (
            f"; the shortest feasible duration is {best:.6g} s"
            if best is not None
            else "; no feasible duration was found by search"
        )
    return (
        f"{r.method} over T = {r.duration_s:g} s needs max |u| = {r.max_torque_Nm:.4g} N m > "
        f"u_max = {p.max_torque_Nm:.4g} N m{hint}"
    )


def verdict(result: ReorientResult) -> str | None:
    """The failure message (the CLI raises it as InfeasibleError, exit 1), else None. One rule for every method:

    - a single method: its plan is infeasible (|u| > u_max, or the time-optimal flight missed the target) or
      did not converge (:func:`method_failure`);
    - ``all``: none of :data:`VERDICT_METHODS` is feasible (the table marks each method; the comparison
      program ``inverse-at-time-optimal`` breaks the limit by design and does not count).
    """
    p = result.problem
    if result.method != "all":
        why = method_failure(p, result.methods[result.method])
        return None if why is None else f"{p.name}: {why}"
    failures = [method_failure(p, result.methods[k]) for k in VERDICT_METHODS if k in result.methods]
    if failures and all(f is not None for f in failures):
        return f"{p.name}: no method is feasible: " + "; ".join(f for f in failures if f is not None)
    return None
