"""The `damp` analyses: passive damping design and verification, relay stabilisation, B-dot detumbling.

- passive (Belokonov & Kramlikh 2022, §2.4, eqs (2.8)–(2.14)): design k_d from the damped linear solution
  (:mod:`cubesat_res.models.damping`), verify on the nonlinear planar model
  (:func:`cubesat_res.models.planar.planar_rhs`, scipy ``solve_ivp``).
- relay (T §3.2, eqs (3.6)–(3.9)): the planar model with u = −M sign(s), integrated arc by arc with an event
  at the switching line; a Filippov sliding mode is detected and followed on the line instead of chattering;
  in the linearised high-orbit case the closed-form arcs (:mod:`cubesat_res.models.relay`) are compared.
- bdot (T §3.1): m = −k Ḃ on the spatial dynamics of :mod:`cubesat_res.models.dynamics`, and the textbook's
  planar model for comparison (:mod:`cubesat_res.models.magnetic`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from cubesat_res.constants import R_EARTH_M
from cubesat_res.analysis.environment import PlanarCoefficients, planar_coefficients
from cubesat_res.analysis.planar import Well, oscillation_amplitudes, well_of, wrap_angle_rad
from cubesat_res.errors import AnalysisError, InfeasibleError, IntegrationError, ScenarioError
from cubesat_res.models import damping as damping_model
from cubesat_res.models import planar
from cubesat_res.models import relay as relay_model

#: Verification tolerance of the designed k_d on the nonlinear model: the design is made on the linear
#: envelope; the nonlinear amplitude at T differs from it by the damping ripple (≈ λ/ω) and the
#: nonlinearity of the well, a few per cent for the textbook cases.
VERIFICATION_TOLERANCE = 0.05


def _planar_settings(scenario):
    sim = scenario.simulation
    rtol = sim.rtol if sim is not None else 1e-10
    atol = sim.atol if sim is not None else 1e-12
    step = sim.output_step_s if sim is not None else None
    return rtol, atol, step


# ============================================================================================
# passive
# ============================================================================================
@dataclass(frozen=True)
class PassiveRun:
    """A nonlinear planar run with passive damping, and the amplitudes at its end.

    Attributes
    ----------
    damping_per_s : float
        k_d [1/s].
    t_s, alpha_rad, rate_rad_s : numpy.ndarray
        Samples [s], [rad], [rad/s].
    angle_amplitude_rad, rate_amplitude_rad_s : numpy.ndarray
        Linear-equivalent amplitude histories sqrt(2ΔE/Δk) [rad], sqrt(2ΔE) [rad/s] (ΔE above the well bottom).
    final_angle_amplitude_rad, final_rate_amplitude_rad_s : float
        Amplitudes of the conservative oscillation through the final state (turning points) [rad], [rad/s].
    """

    damping_per_s: float
    t_s: np.ndarray
    alpha_rad: np.ndarray
    rate_rad_s: np.ndarray
    angle_amplitude_rad: np.ndarray
    rate_amplitude_rad_s: np.ndarray
    final_angle_amplitude_rad: float
    final_rate_amplitude_rad_s: float


@dataclass(frozen=True)
class PassiveResult:
    """Result of ``damp`` with ``control.mode: passive``.

    Attributes
    ----------
    coefficients : PlanarCoefficients
    well : Well
        The equilibrium about which the satellite oscillates.
    designed : bool
        k_d came from the design (``--design``).
    damping_per_s : float
        k_d [1/s].
    duration_s : float
        T (target time, or the simulation duration) [s].
    angle_target_rad, rate_target_rad_s : float or None
        Targets [rad], [rad/s].
    linear_angle_amplitude_rad, linear_rate_amplitude_rad_s : float or None
        Linear envelopes at T (T 2.11); None when k_d is at/above critical damping.
    run : PassiveRun
        Nonlinear verification.
    target_met : bool or None
        Both nonlinear amplitudes at T at or below the targets; None without targets.
    target_met_within_tolerance : bool or None
        Both within (1 + VERIFICATION_TOLERANCE) × target.
    reduced_check : PassiveRun or None
        With the design: the run at 0.9 k_d, which should miss the targets (the design is the smallest k_d).
    """

    scenario_name: str
    coefficients: PlanarCoefficients
    well: Well
    designed: bool
    damping_per_s: float
    duration_s: float
    angle_target_rad: float | None
    rate_target_rad_s: float | None
    linear_angle_amplitude_rad: float | None
    linear_rate_amplitude_rad_s: float | None
    run: PassiveRun
    target_met: bool | None
    target_met_within_tolerance: bool | None
    reduced_check: PassiveRun | None = None


def run_passive(k_a_per_s2, k_g_per_s2, well: Well, alpha0_rad, rate0_rad_s, damping_per_s, duration_s,
                output_step_s=None, rtol=1e-10, atol=1e-12) -> PassiveRun:
    """Integrate the nonlinear planar model with damping −k_d α' (T 2.8, 2.13) and measure the final amplitudes.

    Parameters
    ----------
    k_a_per_s2, k_g_per_s2 : float
        k_a, |k_g| [1/s^2].
    well : Well
        Equilibrium and well for the amplitudes.
    alpha0_rad, rate0_rad_s : float
        Initial state [rad], [rad/s].
    damping_per_s : float
        k_d [1/s].
    duration_s : float
        Integration time [s].
    output_step_s : float or None
        Sampling step [s]; default: 1/40 of the oscillation period.
    rtol, atol : float
        solve_ivp tolerances.
    """
    from scipy.integrate import solve_ivp

    period = 2.0 * math.pi / well.equilibrium.frequency_rad_s
    step = output_step_s if output_step_s is not None else period / 40.0
    n = max(2, int(math.ceil(duration_s / step)) + 1)
    t_eval = np.linspace(0.0, duration_s, n)
    sol = solve_ivp(planar.planar_rhs, (0.0, duration_s), [alpha0_rad, rate0_rad_s], method="DOP853", rtol=rtol,
                    atol=atol, t_eval=t_eval, args=(k_a_per_s2, k_g_per_s2, damping_per_s))
    if not sol.success:
        raise IntegrationError(f"passive damping run failed: {sol.message}")
    a, r = sol.y
    e0 = float(planar.planar_energy(well.equilibrium.alpha_rad, 0.0, k_a_per_s2, k_g_per_s2))
    de = np.maximum(planar.planar_energy(a, r, k_a_per_s2, k_g_per_s2) - e0, 0.0)
    fa, fr = oscillation_amplitudes(float(a[-1]), float(r[-1]), well, k_a_per_s2, k_g_per_s2)
    return PassiveRun(float(damping_per_s), sol.t, a, r, np.sqrt(2.0 * de / well.equilibrium.stiffness_per_s2),
                      np.sqrt(2.0 * de), fa, fr)


def analyse_passive(scenario, design: bool = False) -> PassiveResult:
    """``damp`` in passive mode: optional k_d design (T 2.10–2.12), then the nonlinear verification.

    Parameters
    ----------
    scenario : cubesat_res.config.Scenario
        Needs ``orbit``, ``initial_state`` (α, α'), ``control.mode: passive``.
    design : bool
        Design k_d from ``control.target`` (``--design``).

    Raises
    ------
    ScenarioError
        Missing target or k_d.
    InfeasibleError
        No underdamped k_d meets the targets.
    """
    scenario.require("orbit", "initial_state")
    ctl = scenario.control
    c = planar_coefficients(scenario)
    a0, r0 = scenario.initial_state.alpha_rad, scenario.initial_state.alpha_rate_rad_s
    well = well_of(a0, c.k_a_per_s2, c.k_g_per_s2)
    eq = well.equilibrium
    d0 = float(wrap_angle_rad(a0 - eq.alpha_rad))
    a0 = eq.alpha_rad + d0
    tgt = ctl.target
    if design and tgt is None:
        raise ScenarioError(f"{scenario.name}: --design needs control.target (angle_deg, rate_deg_s, orbits or time_s)")
    if tgt is not None:
        duration = tgt.duration_s(c.orbital_period_s)
    elif scenario.simulation is not None:
        duration = scenario.simulation.duration_s
    else:
        raise ScenarioError(f"{scenario.name}: give control.target or simulation.duration_s for the passive run")
    if design:
        kd = damping_model.design_damping_per_s(d0, r0, eq.stiffness_per_s2, duration, tgt.angle_rad, tgt.rate_rad_s)
        if kd is None:
            raise InfeasibleError(
                f"{scenario.name}: no underdamped k_d < 2 sqrt(Δk) = {2 * eq.frequency_rad_s:.4g} 1/s brings the "
                f"amplitudes to {tgt.angle_deg:g}° / {tgt.rate_deg_s:g} °/s within {duration:.0f} s")
    else:
        if ctl.damping_per_s is None:
            raise ScenarioError(f"{scenario.name}: control.damping_per_s is missing (or run with --design)")
        kd = float(ctl.damping_per_s)
    try:
        la, lr = damping_model.damped_linear_envelopes(duration, d0, r0, eq.stiffness_per_s2, kd)
        la, lr = float(la), float(lr)
    except ValueError:
        la = lr = None
    rtol, atol, step = _planar_settings(scenario)
    run = run_passive(c.k_a_per_s2, c.k_g_per_s2, well, a0, r0, kd, duration, step, rtol, atol)
    met = within = None
    if tgt is not None:
        met = bool(run.final_angle_amplitude_rad <= tgt.angle_rad and run.final_rate_amplitude_rad_s <= tgt.rate_rad_s)
        f = 1.0 + VERIFICATION_TOLERANCE
        within = bool(run.final_angle_amplitude_rad <= f * tgt.angle_rad
                      and run.final_rate_amplitude_rad_s <= f * tgt.rate_rad_s)
    reduced = None
    if design and kd > 0.0:
        reduced = run_passive(c.k_a_per_s2, c.k_g_per_s2, well, a0, r0, 0.9 * kd, duration, step, rtol, atol)
    return PassiveResult(scenario.name, c, well, design, kd, duration,
                         None if tgt is None else tgt.angle_rad, None if tgt is None else tgt.rate_rad_s,
                         la, lr, run, met, within, reduced)


# ============================================================================================
# relay
# ============================================================================================
def _nonlinear_model(k_a_per_s2, k_g_per_s2, transverse_inertia_kg_m2):
    def rhs(t, y, u):
        return planar.planar_rhs(t, y, k_a_per_s2, k_g_per_s2, 0.0, u, transverse_inertia_kg_m2)

    def restoring(alpha):
        return float(planar.restoring_acceleration(alpha, k_a_per_s2, k_g_per_s2))

    return rhs, restoring


def _linearised_model(equilibrium_rad, stiffness_per_s2, transverse_inertia_kg_m2):
    def rhs(t, y, u):
        return relay_model.linearised_rhs(t, y, equilibrium_rad, stiffness_per_s2, u, transverse_inertia_kg_m2)

    def restoring(alpha):
        return -stiffness_per_s2 * (alpha - equilibrium_rad)

    return rhs, restoring


@dataclass(frozen=True)
class RelayRun:
    """A relay-controlled planar run (piecewise integration with events).

    Attributes
    ----------
    t_s, alpha_rad, rate_rad_s, torque_Nm : numpy.ndarray
        Samples [s], [rad], [rad/s], [N m] (u is the equivalent control while sliding).
    sliding : numpy.ndarray of bool
        Samples on a sliding segment.
    switch_times_s, switch_alpha_rad, switch_rate_rad_s : numpy.ndarray
        Crossings of the switching line where u changed sign [s], [rad], [rad/s].
    sliding_intervals_s : list of (float, float)
        Sliding segments [s].
    time_to_target_s : float or None
        Entry into the target box after which the state stays in it to the end of the run [s] (sampled on a
        fine grid of each arc); None when the run ends outside the box.
    remains_in_target : bool
        The run ends in the box.
    first_entry_s : float or None
        First entry into the box, possibly only passing through it [s].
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
    time_to_target_s: float | None
    remains_in_target: bool
    first_entry_s: float | None = None


def integrate_relay(alpha0_rad, rate0_rad_s, max_torque_Nm, gain_angle_per_rad, gain_rate_s_per_rad,
                    target_alpha_rad, target_rate_rad_s, tolerance_rad, tolerance_rad_s, duration_s, *,
                    k_a_per_s2=0.0, k_g_per_s2=0.0, transverse_inertia_kg_m2=1.0, model="nonlinear",
                    equilibrium_rad=None, stiffness_per_s2=None, output_step_s=5.0, rtol=1e-10, atol=1e-12,
                    max_switches=100000) -> RelayRun:
    """Integrate α'' = f(α) + u/J_n, u = −M sign(s) (T 3.6–3.7), with events at s = 0 and Filippov sliding.

    Each arc has a constant u and ends where s crosses 0 in the direction that ends it (solve_ivp
    event). At a crossing, if both vector fields point into the line (ṡ(−M) < 0 < ṡ(+M)), the motion slides:
    it is integrated on the line, α' = α'_k − (k_α/k_α')(α − α_k), with the equivalent control, until
    |u_eq| reaches M; then it leaves on the side of sign(u_eq). Otherwise u changes sign (a switch).

    Parameters
    ----------
    alpha0_rad, rate0_rad_s : float
        Initial state [rad], [rad/s].
    max_torque_Nm : float
        M [N m].
    gain_angle_per_rad, gain_rate_s_per_rad : float
        k_α [1/rad], k_α' [s/rad].
    target_alpha_rad, target_rate_rad_s : float
        α_k [rad], α'_k [rad/s].
    tolerance_rad, tolerance_rad_s : float
        Half-widths of the target box [rad], [rad/s].
    duration_s : float
        Run time [s].
    k_a_per_s2, k_g_per_s2, transverse_inertia_kg_m2 : float
        Coefficients [1/s^2] and J_n [kg m^2] of the nonlinear model (:func:`planar.planar_rhs`).
    model : str
        "nonlinear" (planar_rhs) or "linearised" (T 3.8 about ``equilibrium_rad`` with ``stiffness_per_s2``).
    output_step_s : float
        Sampling step [s].
    rtol, atol : float
        solve_ivp tolerances.
    max_switches : int
        Safety limit on the number of switches.
    """
    from scipy.integrate import solve_ivp

    jn = transverse_inertia_kg_m2
    if model == "nonlinear":
        rhs, restoring = _nonlinear_model(k_a_per_s2, k_g_per_s2, jn)
    elif model == "linearised":
        rhs, restoring = _linearised_model(equilibrium_rad, stiffness_per_s2, jn)
    else:
        raise ValueError(f"model must be 'nonlinear' or 'linearised', got {model!r}")
    ka, kr, M = gain_angle_per_rad, gain_rate_s_per_rad, max_torque_Nm
    ak, rk = target_alpha_rad, target_rate_rad_s

    def s_of(a, r):
        return float(relay_model.switching_function(a, r, ka, kr, ak, rk))

    def box(a, r):
        return max(abs(a - ak) / tolerance_rad, abs(r - rk) / tolerance_rad_s) - 1.0

    ts, als, rts, us, sl = [], [], [], [], []
    sw_t, sw_a, sw_r, slide_iv = [], [], [], []
    first_entry = [None]
    entry = [None]  # start of the current stay in the box
    inside_prev = [False]

    def record(t, a, r, u, sliding):
        ts.append(t)
        als.append(a)
        rts.append(r)
        us.append(u)
        sl.append(sliding)

    def note_box(t_arr, a_arr, r_arr):
        inside = np.maximum(np.abs(a_arr - ak) / tolerance_rad, np.abs(r_arr - rk) / tolerance_rad_s) <= 1.0
        for tt, ins in zip(t_arr, inside):
            if ins and not inside_prev[0]:
                entry[0] = float(tt)
                if first_entry[0] is None:
                    first_entry[0] = float(tt)
            elif not ins:
                entry[0] = None
            inside_prev[0] = bool(ins)

    t, a, r = 0.0, float(alpha0_rad), float(rate0_rad_s)
    s0 = s_of(a, r)
    sign = 1.0 if s0 >= 0.0 else -1.0
    if s0 == 0.0 and kr > 0.0 and relay_model.is_sliding(r, restoring(a), M, ka, kr, jn):
        sign = 0.0  # starts sliding
    grid_next = 0.0
    while t < duration_s:
        if sign == 0.0:
            # ---- sliding on the line: 1-D motion α' = α'_k − (k_α/k_α')(α − α_k) with u_eq
            def line_rhs(tt, z):
                return [float(relay_model.switching_line_rate_rad_s(z[0], ka, kr, ak, rk))]

            def ueq_of(z0):
                rr = float(relay_model.switching_line_rate_rad_s(z0, ka, kr, ak, rk))
                return float(relay_model.equivalent_torque_Nm(rr, restoring(z0), ka, kr, jn)), rr

            def exit_event(tt, z):
                return M - abs(ueq_of(z[0])[0])

            exit_event.terminal = True
            exit_event.direction = -1
            t_eval = np.arange(grid_next, duration_s + 1e-9, output_step_s)
            t_eval = t_eval[t_eval >= t]
            sol = solve_ivp(line_rhs, (t, duration_s), [a], method="DOP853", rtol=rtol, atol=atol,
                            events=exit_event, t_eval=t_eval if t_eval.size else None, dense_output=True)
            if not sol.success:
                raise IntegrationError(f"relay sliding segment failed: {sol.message}")
            t_end = float(sol.t_events[0][0]) if sol.t_events[0].size else duration_s
            sa = sol.y[0] if t_eval.size else np.array([])
            st = sol.t if t_eval.size else np.array([])
            for tt, zz in zip(st, sa):
                u_eq, rr = ueq_of(zz)
                record(float(tt), float(zz), rr, u_eq, True)
            a_end = float(sol.sol(t_end)[0])
            fine = np.linspace(t, t_end, 200)
            za = sol.sol(fine)[0]
            note_box(fine, za, np.asarray(relay_model.switching_line_rate_rad_s(za, ka, kr, ak, rk)))
            slide_iv.append((t, t_end))
            u_exit, r_end = ueq_of(a_end)
            grid_next = (math.floor(t_end / output_step_s) + 1) * output_step_s
            t, a, r = t_end, a_end, r_end
            if t >= duration_s:
                break
            sign = -1.0 if u_exit > 0 else 1.0  # u = −M sign(s): u_eq → +M leaves into s < 0
            continue

        u = -M * sign

        def crossing(tt, y):
            return s_of(y[0], y[1])

        crossing.terminal = True
        crossing.direction = -1 if sign > 0 else 1
        t_eval = np.arange(grid_next, duration_s + 1e-9, output_step_s)
        t_eval = t_eval[t_eval >= t]
        sol = solve_ivp(lambda tt, y, u=u: rhs(tt, y, u), (t, duration_s), [a, r], method="DOP853", rtol=rtol,
                        atol=atol, events=crossing, t_eval=t_eval if t_eval.size else None, dense_output=True)
        if not sol.success:
            raise IntegrationError(f"relay arc failed: {sol.message}")
        if t_eval.size:
            for tt, aa, rr in zip(sol.t, sol.y[0], sol.y[1]):
                record(float(tt), float(aa), float(rr), u, False)
        hit = sol.t_events[0].size > 0
        t_end = float(sol.t_events[0][0]) if hit else duration_s
        fine = np.linspace(t, t_end, 400)
        yf = sol.sol(fine)
        note_box(fine, yf[0], yf[1])
        a, r = (float(v) for v in (sol.y_events[0][0] if hit else sol.sol(t_end)))
        t = t_end
        grid_next = (math.floor(t / output_step_s) + 1) * output_step_s
        if not hit:
            break
        if kr > 0.0 and relay_model.is_sliding(r, restoring(a), M, ka, kr, jn):
            sign = 0.0
            continue
        sw_t.append(t)
        sw_a.append(a)
        sw_r.append(r)
        if len(sw_t) >= max_switches:
            raise IntegrationError(f"relay run exceeded {max_switches} switches by t = {t:.1f} s")
        sign = -sign
    order = np.argsort(ts, kind="stable")
    t_arr = np.asarray(ts)[order]
    a_arr, r_arr = np.asarray(als)[order], np.asarray(rts)[order]
    remains = entry[0] is not None and box(a, r) <= 1e-9
    return RelayRun(t_arr, a_arr, r_arr, np.asarray(us)[order], np.asarray(sl, dtype=bool)[order],
                    np.asarray(sw_t), np.asarray(sw_a), np.asarray(sw_r), slide_iv, entry[0] if remains else None,
                    bool(remains), first_entry[0])


@dataclass(frozen=True)
class RelayResult:
    """Result of ``damp`` with ``control.mode: relay``.

    Attributes
    ----------
    coefficients : PlanarCoefficients
    max_torque_Nm : float
        M [N m] (given, or twice the peak gravity-gradient torque 3 ω0² (J_n − J_x) / 2).
    max_torque_default : bool
    gains : tuple of float
        (k_α [1/rad], k_α' [s/rad]).
    target : tuple of float
        (α_k [rad], α'_k [rad/s], tol [rad], tol [rad/s]).
    run : RelayRun
        Nonlinear run.
    closed_form : cubesat_res.models.relay.LinearRelayArcs or None
        The linearised closed-form arcs (T 3.9), for the high-orbit case (k_a = 0) about the local vertical.
    closed_form_max_switch_time_error_s : float or None
        Largest difference between the closed-form and the nonlinear switching times (same count compared).
    """

    scenario_name: str
    coefficients: PlanarCoefficients
    max_torque_Nm: float
    max_torque_default: bool
    gains: tuple
    target: tuple
    duration_s: float
    run: RelayRun
    closed_form: relay_model.LinearRelayArcs | None
    closed_form_max_switch_time_error_s: float | None
    closed_form_compared: int


def default_relay_torque_Nm(c: PlanarCoefficients) -> float:
    """Twice the peak gravity-gradient torque, 2 · 3 ω0² (J_n − J_x)/2 [N m] (Belokonov & Kramlikh 2022, §3.2).

    Uses |k_g| J_n = 3 ω0² (J_n − J_x), so the value follows a planar override of |k_g|.
    """
    return 2.0 * 0.5 * c.k_g_per_s2 * c.transverse_inertia_kg_m2


def analyse_relay(scenario) -> RelayResult:
    """``damp`` in relay mode (T 3.6–3.9) on the nonlinear planar model, with the closed form when k_a = 0.

    Parameters
    ----------
    scenario : cubesat_res.config.Scenario
        Needs ``orbit``, ``initial_state`` (α, α'), ``simulation.duration_s``, ``control.mode: relay``.
    """
    scenario.require("orbit", "initial_state", "simulation")
    ctl = scenario.control
    c = planar_coefficients(scenario)
    default = ctl.max_torque_Nm is None
    M = default_relay_torque_Nm(c) if default else float(ctl.max_torque_Nm)
    if M <= 0.0:
        raise ScenarioError(f"{scenario.name}: control.max_torque_Nm defaults to twice the gravity-gradient "
                            "torque, which is zero here (gravity_gradient off); give it explicitly")
    tg = ctl.target
    a0, r0 = scenario.initial_state.alpha_rad, scenario.initial_state.alpha_rate_rad_s
    sim = scenario.simulation
    run = integrate_relay(a0, r0, M, ctl.gains.angle, ctl.gains.rate, tg.alpha_rad, tg.rate_rad_s, tg.tolerance_rad,
                          tg.tolerance_rad_s, sim.duration_s, k_a_per_s2=c.k_a_per_s2, k_g_per_s2=c.k_g_per_s2,
                          transverse_inertia_kg_m2=c.transverse_inertia_kg_m2, output_step_s=sim.output_step_s,
                          rtol=min(sim.rtol, 1e-9), atol=min(sim.atol, 1e-12))
    cf, err, n_cmp = None, None, 0
    if c.k_a_per_s2 == 0.0 and c.k_g_per_s2 > 0.0:
        w = well_of(a0, 0.0, c.k_g_per_s2)
        cf = relay_model.linear_relay_arcs(a0, r0, w.equilibrium.alpha_rad, w.equilibrium.stiffness_per_s2,
                                           c.transverse_inertia_kg_m2, M, ctl.gains.angle, ctl.gains.rate,
                                           tg.alpha_rad, tg.rate_rad_s, sim.duration_s)
        n_cmp = int(min(cf.switch_times_s.size, run.switch_times_s.size))
        if n_cmp:
            err = float(np.max(np.abs(cf.switch_times_s[:n_cmp] - run.switch_times_s[:n_cmp])))
    return RelayResult(scenario.name, c, M, default, (ctl.gains.angle, ctl.gains.rate),
                       (tg.alpha_rad, tg.rate_rad_s, tg.tolerance_rad, tg.tolerance_rad_s), sim.duration_s, run, cf,
                       err, n_cmp)


# ============================================================================================
# B-dot
# ============================================================================================
@dataclass(frozen=True)
class BdotRun:
    """A B-dot detumbling run.

    Attributes
    ----------
    gain : float
        k [A m^2 s/T].
    t_s : numpy.ndarray
        Samples [s].
    rate_rad_s : numpy.ndarray
        The rate the target applies to [rad/s]: the absolute (inertial) body rate |ω| for the spatial model
        (what a gyro measures, the usual detumbling criterion), the rate amplitude sqrt(2 (E − E_min)) for the
        planar model.
    other_rate_rad_s : numpy.ndarray
        |ω_rel| relative to the trajectory frame [rad/s] (spatial), |α'| (planar).
    energy_J : numpy.ndarray
        Kinetic energy ½ ωᵀ I ω [J] (spatial, absolute ω) or J_n (E − E_min) [J] (planar).
    dipole_Am2 : numpy.ndarray, shape (n, 3)
        Commanded (saturated) dipole [A m^2] (planar: the equivalent dipole magnitude in the first column).
    torque_Nm : numpy.ndarray, shape (n, 3)
        Control torque, body axes [N m].
    time_to_target_s : float or None
        Time after which the rate stays at or below the target until the end of the run.
    final_rate_rad_s : float
    peak_dipole_Am2 : float
        Largest per-axis |m| [A m^2].
    saturated_fraction : float
        Fraction of samples with an axis at the limit.
    model : str
        "spatial" or "planar".
    integrator : str
    """

    gain: float
    t_s: np.ndarray
    rate_rad_s: np.ndarray
    other_rate_rad_s: np.ndarray
    energy_J: np.ndarray
    dipole_Am2: np.ndarray
    torque_Nm: np.ndarray
    time_to_target_s: float | None
    final_rate_rad_s: float
    peak_dipole_Am2: float
    saturated_fraction: float
    model: str
    integrator: str
    y: np.ndarray | None = None


def settle_time_s(t_s, value, threshold):
    """First sample time after which ``value`` stays ≤ ``threshold`` to the end; None if the last sample exceeds it."""
    v = np.asarray(value)
    above = np.flatnonzero(v > threshold)
    if above.size == 0:
        return float(t_s[0])
    j = above[-1]
    if j == v.size - 1:
        return None
    return float(t_s[j + 1])


def bdot_law_available() -> bool:
    """True when the spatial right-hand side's control seam dispatches the B-dot law (compiled path)."""
    from cubesat_res.models import dynamics

    return "bdot" in dynamics.CONTROL_LAWS


def run_bdot_spatial(sat, environment, orbit, initial_state, gain, max_dipole_Am2, tilt_rad, duration_s, *,
                     target_rate_rad_s=0.0, output_step_s=5.0, rtol=1e-9, atol=1e-10, ideal=False,
                     integrator="auto", inclination_rad=None) -> BdotRun:
    """B-dot on the spatial dynamics (:mod:`cubesat_res.models.dynamics`) with the dipole field along the orbit.

    Parameters
    ----------
    sat : SatelliteParams
    environment : cubesat_res.config.Environment
        Torque switches and atmosphere.
    orbit : cubesat_res.config.Orbit
        Altitude, inclination, initial argument of latitude.
    initial_state : cubesat_res.config.InitialState
        Euler angles and body rates.
    gain : float
        k [A m^2 s/T].
    max_dipole_Am2 : float or None
        Per-axis limit [A m^2].
    tilt_rad : float
        Dipole tilt [rad].
    duration_s : float
        Run time [s].
    target_rate_rad_s : float
        Target on the absolute rate |ω| [rad/s] for the settle time.
    output_step_s, rtol, atol : float
        Sampling step [s] and tolerances.
    ideal : bool
        Ideal law Ḃ ≈ −ω × B.
    integrator : str
        "compiled" (the seam's law, :func:`cubesat_res.analysis.integrate.integrate_dopri853`), "scipy"
        (solve_ivp DOP853 on the spatial right-hand side plus I⁻¹ M_c), or "auto" (compiled when available).
    """
    from cubesat_res.models import dynamics
    from cubesat_res.models.frames import body_to_traj_nb
    from cubesat_res.models.magnetic import bdot_dipole_nb, bdot_params

    incl = orbit.inclination_rad if inclination_rad is None else float(inclination_rad)
    cp = bdot_params(gain, max_dipole_Am2, incl, 0.0, tilt_rad, ideal=ideal)
    use_compiled = integrator == "compiled" or (integrator == "auto" and bdot_law_available())
    law = "bdot" if use_compiled else "none"
    from cubesat_res.analysis.simulate import spatial_params

    p = spatial_params(sat, environment, orbit.altitude_m, control_law=law, control_params=cp if use_compiled else None)
    y0 = dynamics.initial_state(initial_state.psi_rad, initial_state.alpha_rad, initial_state.phi_rad,
                                initial_state.rates_rad_s, orbit.altitude_m, rates_frame=initial_state.rates_frame,
                                u0_rad=orbit.argument_of_latitude_rad)
    inertia = np.asarray(sat.inertia_kg_m2, dtype=float)
    inv = np.linalg.inv(inertia)
    re = p[dynamics.P_RE]
    mu = p[dynamics.P_MU]

    def control(t, y):
        rad = re + y[dynamics.IDX_ALT]
        w0 = math.sqrt(mu / rad ** 3)
        r = body_to_traj_nb(y[0], y[1], y[2], y[3])
        wr = (y[4] - w0 * r[3], y[5] - w0 * r[4], y[6] - w0 * r[5])
        m1, m2, m3, bx, by, bz = bdot_dipole_nb(t, y[8], y[7], cp, r, y[4], y[5], y[6], wr[0], wr[1], wr[2], w0)
        return np.array([m1, m2, m3]), np.array([bx, by, bz]), np.array(wr)

    if use_compiled:
        from cubesat_res.analysis.integrate import integrate_dopri853

        res = integrate_dopri853(p, y0, 0.0, duration_s, rtol=rtol, atol=atol, output_step_s=output_step_s)
        t_s, ys = res.t_s, res.y
        name = "dopri853"
    else:
        from scipy.integrate import solve_ivp

        def fun(t, y):
            f = dynamics.rhs(t, y, p)
            m, b, _ = control(t, y)
            f[4:7] += inv @ np.cross(m, b)
            return f

        t_eval = np.arange(0.0, duration_s + 1e-9, output_step_s)
        sol = solve_ivp(fun, (0.0, duration_s), y0, method="DOP853", rtol=rtol, atol=atol, t_eval=t_eval)
        if not sol.success:
            raise IntegrationError(f"B-dot run failed: {sol.message}")
        t_s, ys = sol.t, sol.y.T
        name = "scipy"
    n = t_s.size
    dip = np.empty((n, 3))
    tq = np.empty((n, 3))
    wrel = np.empty((n, 3))
    for j in range(n):
        m, b, wr = control(float(t_s[j]), ys[j])
        dip[j], tq[j], wrel[j] = m, np.cross(m, b), wr
    w = ys[:, 4:7]
    energy = 0.5 * np.einsum("ni,ij,nj->n", w, inertia, w)
    rate = np.linalg.norm(w, axis=1)
    peak = float(np.max(np.abs(dip))) if n else 0.0
    sat_frac = float(np.mean(np.any(np.abs(dip) >= max_dipole_Am2 * (1 - 1e-9), axis=1))) \
        if max_dipole_Am2 is not None and n else 0.0
    return BdotRun(float(gain), t_s, rate, np.linalg.norm(wrel, axis=1), energy, dip, tq,
                   settle_time_s(t_s, rate, target_rate_rad_s), float(rate[-1]), peak, sat_frac, "spatial", name, ys)


def run_bdot_planar(k_a_per_s2, k_g_per_s2, transverse_inertia_kg_m2, radius_m, orbital_rate_rad_s, inclination_rad,
                    alpha0_rad, rate0_rad_s, gain, duration_s, *, u0_rad=0.0, max_dipole_Am2=None,
                    target_rate_rad_s=0.0, output_step_s=5.0, rtol=1e-10, atol=1e-12) -> BdotRun:
    """The textbook's planar B-dot model (T 3.1 with the ideal law and the aligned dipole): a time-varying damping.

    Rotation α' about the orbit normal with m = k ω × B gives M = −k α' |B_⊥(u)|² about the normal
    (:func:`cubesat_res.models.magnetic.planar_field_rate_coefficient`), i.e. the planar model
    (:func:`planar.planar_rhs`) with k_d(t) = k |B_⊥(u0 + ω0 t)|² / J_n. With a dipole limit the in-plane dipole
    k α' |B_⊥| is capped at m_max (a magnitude limit in the plane, the planar analogue). The orbital motion of
    the field is neglected as the textbook neglects the orbital rate (T §1.4).

    Parameters
    ----------
    k_a_per_s2, k_g_per_s2 : float
        Planar coefficients [1/s^2].
    transverse_inertia_kg_m2 : float
        J_n [kg m^2].
    radius_m, orbital_rate_rad_s, inclination_rad : float
        Orbit radius [m], ω0 [rad/s], i [rad].
    alpha0_rad, rate0_rad_s : float
        Initial state [rad], [rad/s].
    gain : float
        k [A m^2 s/T].
    duration_s : float
        Run time [s].
    u0_rad : float
        Initial argument of latitude [rad].
    max_dipole_Am2 : float or None
        Dipole magnitude limit [A m^2].
    target_rate_rad_s : float
        Target on the rate amplitude sqrt(2 (E − E_min)) [rad/s].
    output_step_s, rtol, atol : float
    """
    from scipy.integrate import solve_ivp

    from cubesat_res.models.magnetic import planar_field_rate_coefficient

    jn = transverse_inertia_kg_m2

    def kd_of(t, rate):
        b2 = float(planar_field_rate_coefficient(u0_rad + orbital_rate_rad_s * t, radius_m, inclination_rad))
        if max_dipole_Am2 is not None and rate != 0.0:
            m = gain * abs(rate) * math.sqrt(b2)
            if m > max_dipole_Am2:
                return max_dipole_Am2 * math.sqrt(b2) / (abs(rate) * jn)
        return gain * b2 / jn

    def fun(t, y):
        return planar.planar_rhs(t, y, k_a_per_s2, k_g_per_s2, kd_of(t, y[1]))

    t_eval = np.arange(0.0, duration_s + 1e-9, output_step_s)
    sol = solve_ivp(fun, (0.0, duration_s), [alpha0_rad, rate0_rad_s], method="DOP853", rtol=rtol, atol=atol,
                    t_eval=t_eval)
    if not sol.success:
        raise IntegrationError(f"planar B-dot run failed: {sol.message}")
    a, r = sol.y
    eqs = [e for e in planar.equilibria(k_a_per_s2, k_g_per_s2) if e.stable]
    e_min = min(float(planar.planar_energy(e.alpha_rad, 0.0, k_a_per_s2, k_g_per_s2)) for e in eqs) if eqs else \
        float(np.min(planar.planar_energy(np.linspace(0, 2 * np.pi, 721), 0.0, k_a_per_s2, k_g_per_s2)))
    de = np.maximum(planar.planar_energy(a, r, k_a_per_s2, k_g_per_s2) - e_min, 0.0)
    amp = np.sqrt(2.0 * de)
    kd = np.array([kd_of(t, rr) for t, rr in zip(sol.t, r)])
    torque = -kd * r * jn
    b = np.sqrt(planar_field_rate_coefficient(u0_rad + orbital_rate_rad_s * sol.t, radius_m, inclination_rad))
    dip = np.zeros((sol.t.size, 3))
    dip[:, 0] = np.where(b > 0, np.abs(torque) / np.where(b > 0, b, 1.0), 0.0)
    tq = np.zeros((sol.t.size, 3))
    tq[:, 1] = torque
    first = np.flatnonzero(amp <= target_rate_rad_s)
    ttt = float(sol.t[first[0]]) if first.size else None  # dE/dt = −k_d α'² ≤ 0: amplitude never grows back
    peak = float(np.max(dip[:, 0]))
    sat_frac = float(np.mean(dip[:, 0] >= max_dipole_Am2 * (1 - 1e-9))) if max_dipole_Am2 is not None else 0.0
    return BdotRun(float(gain), sol.t, amp, np.abs(r), jn * de, dip, tq, ttt, float(amp[-1]), peak, sat_frac,
                   "planar", "scipy", np.stack([a, r], axis=1))


#: Inclinations [deg] of the B-dot comparison (the textbook does not give its inclination).
BDOT_INCLINATIONS_RAD = tuple(math.radians(x) for x in (30.0, 51.6, 70.0, 90.0, 97.5))
#: Rate milestones [rad/s] reported for every B-dot run (1, 0.5, 0.1 °/s).
BDOT_MILESTONES_RAD_S = tuple(math.radians(x) for x in (1.0, 0.5, 0.1))


@dataclass(frozen=True)
class BdotResult:
    """Result of ``damp`` with ``control.mode: bdot``.

    Attributes
    ----------
    run : BdotRun
        The scenario's spatial run.
    planar_run : BdotRun
        The textbook's planar model at the same inclination (ideal law, aligned dipole).
    inclination_runs : tuple of (float, BdotRun, BdotRun)
        (i [rad], spatial run, planar run) for :data:`BDOT_INCLINATIONS_RAD` (only the times are kept).
    designed : bool
    design_trials : tuple of (float, float or None, float)
        (gain, time to target [s] or None, final rate [rad/s]) of the gains tried by the design.
    """

    scenario_name: str
    gain: float
    max_dipole_Am2: float | None
    tilt_rad: float
    inclination_rad: float
    target_rate_rad_s: float | None
    target_time_s: float | None
    run: BdotRun
    planar_run: BdotRun
    inclination_runs: tuple
    designed: bool
    design_trials: tuple = ()


def _bdot_runs(scenario, gain, inclination_rad, duration_s, target_rate):
    """The spatial run at the scenario's inclination, or at ``inclination_rad`` [rad] when given."""
    ctl = scenario.control
    sim = scenario.simulation
    incl = scenario.orbit.inclination_rad if inclination_rad is None else float(inclination_rad)
    sp = run_bdot_spatial(scenario.satellite.derived(), scenario.environment, scenario.orbit, scenario.initial_state,
                          gain, ctl.max_dipole_Am2, ctl.field.tilt_rad, duration_s, target_rate_rad_s=target_rate,
                          output_step_s=sim.output_step_s, rtol=sim.rtol, atol=sim.atol, inclination_rad=incl)
    return sp, incl


def _bdot_planar(scenario, inclination_rad, gain, duration_s, target_rate):
    c = planar_coefficients(scenario)
    ist = scenario.initial_state
    w_ref = float(np.linalg.norm(ist.rates_rad_s))
    rate0 = float(ist.rates_rad_s[1]) if abs(ist.rates_rad_s[1]) > 0 else w_ref
    return run_bdot_planar(c.k_a_per_s2, c.k_g_per_s2, c.transverse_inertia_kg_m2,
                           R_EARTH_M + c.altitude_m,
                           c.orbital_rate_rad_s, inclination_rad, ist.alpha_rad, rate0, gain, duration_s,
                           u0_rad=scenario.orbit.argument_of_latitude_rad, max_dipole_Am2=scenario.control.max_dipole_Am2,
                           target_rate_rad_s=target_rate, output_step_s=scenario.simulation.output_step_s)


def design_bdot_gain(scenario, gains=None, refine=6):
    """Smallest gain whose spatial run reaches the target rate within the target time (the dipole limit applied).

    A log grid of gains is tried in increasing order; the first feasible one is refined by bisection in log k
    against the previous (infeasible) grid point. Time to target is not monotone in k (a large gain saturates
    and, unsaturated, locks the body to the field), so the grid, not a single root search, decides feasibility.

    Returns
    -------
    tuple
        (gain or None, trials as (gain, time_to_target_s, final_rate_rad_s)).
    """
    tg = scenario.control.target
    grid = gains if gains is not None else np.geomspace(1e3, 1e6, 13)
    trials = []

    def ok(k):
        run, _ = _bdot_runs(scenario, float(k), None, tg.time_s, tg.rate_rad_s)
        trials.append((float(k), run.time_to_target_s, run.final_rate_rad_s))
        return run.time_to_target_s is not None and run.time_to_target_s <= tg.time_s

    prev = None
    for k in grid:
        if ok(k):
            if prev is None:
                return float(k), tuple(trials)
            lo, hi = math.log(prev), math.log(float(k))
            for _ in range(refine):
                mid = 0.5 * (lo + hi)
                if ok(math.exp(mid)):
                    hi = mid
                else:
                    lo = mid
            return math.exp(hi), tuple(trials)
        prev = float(k)
    return None, tuple(trials)


def analyse_bdot(scenario, design: bool = False, inclinations_rad=BDOT_INCLINATIONS_RAD) -> BdotResult:
    """``damp`` in bdot mode: the spatial run, the textbook's planar model, and a sweep of inclinations.

    Parameters
    ----------
    scenario : cubesat_res.config.Scenario
        Needs ``orbit``, ``initial_state`` (spatial), ``simulation``, ``control.mode: bdot``.
    design : bool
        Find the gain from ``control.target`` (:func:`design_bdot_gain`).
    inclinations_rad : sequence of float
        Inclinations of the comparison sweep [rad] (empty to skip).

    Raises
    ------
    InfeasibleError
        When the design finds no gain.
    """
    scenario.require("orbit", "initial_state", "simulation")
    ctl = scenario.control
    tg = ctl.target
    trials = ()
    if design:
        if tg is None:
            raise ScenarioError(f"{scenario.name}: --design needs control.target (rate_deg_s, time_s)")
        gain, trials = design_bdot_gain(scenario)
        if gain is None:
            best = min(trials, key=lambda x: x[2])
            raise InfeasibleError(
                f"{scenario.name}: no gain in 1e3..1e6 A m^2 s/T brings |ω| to {tg.rate_deg_s:g} °/s within "
                f"{tg.time_s:g} s (dipole limit {ctl.max_dipole_Am2} A m^2); the lowest final rate was "
                f"{math.degrees(best[2]):.3g} °/s at k = {best[0]:.3g}. Larger gains saturate the dipole, so the "
                "torque, not the gain, limits the decay; and B-dot cannot bring |ω| below the rotation of the field "
                "along the orbit (of the order of the orbital rate, 0.06–0.2 °/s here), around which the "
                "gravity-gradient and aerodynamic torques keep the body oscillating")
    else:
        if ctl.gain is None:
            raise ScenarioError(f"{scenario.name}: control.gain is missing (or run with --design)")
        gain = float(ctl.gain)
    duration = scenario.simulation.duration_s
    target = tg.rate_rad_s if tg is not None else 0.0
    run, incl = _bdot_runs(scenario, gain, None, duration, target)
    planar_run = _bdot_planar(scenario, incl, gain, duration, target)
    sweep = []
    for i_rad in inclinations_rad:
        sp, _ = _bdot_runs(scenario, gain, i_rad, duration, target)
        sweep.append((i_rad, sp, _bdot_planar(scenario, i_rad, gain, duration, target)))
    return BdotResult(scenario.name, gain, ctl.max_dipole_Am2, ctl.field.tilt_rad, scenario.orbit.inclination_rad,
                      None if tg is None else tg.rate_rad_s, None if tg is None else tg.time_s, run, planar_run,
                      tuple(sweep), design, trials)


#: The damp modes: control.mode -> analysis function (scenario, design) -> result.
DAMP_MODES = {
    "passive": analyse_passive,
    "bdot": analyse_bdot,
    "relay": lambda scenario, design=False: analyse_relay(scenario),
}


def analyse_damp(scenario, design: bool = False):
    """Dispatch ``damp`` on ``control.mode`` (:data:`DAMP_MODES`)."""
    mode = scenario.control.mode
    if mode not in DAMP_MODES:
        raise ScenarioError(f"{scenario.name}: control.mode: damp needs one of {sorted(DAMP_MODES)}, got {mode!r}")
    if design and mode == "relay":
        raise ScenarioError(f"{scenario.name}: --design is for passive and bdot; relay takes its gains from the file")
    return DAMP_MODES[mode](scenario, design=design)
