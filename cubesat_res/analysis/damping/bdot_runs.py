"""B-dot detumbling runs, m = −k Ḃ (Belokonov & Kramlikh 2022, §3.1): what :mod:`cubesat_res.analysis.damping.bdot` compares.

The spatial run on the dynamics of :mod:`cubesat_res.models.dynamics` through the control seam
(:mod:`cubesat_res.models.control_laws.bdot`), set up by the one builder of ``simulate``
(:func:`cubesat_res.analysis.simulate.inputs.run_inputs`: with the satellite's residual dipole, magnet and hysteresis
rods when it carries them) and integrated by the spatial-run driver (:mod:`cubesat_res.analysis.simulate.run`), and the textbook's planar model
(:func:`cubesat_res.models.magnetic_field.planar_field_rate_coefficient`); both give a :class:`BdotRun`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from cubesat_res import defaults
from cubesat_res.errors import IntegrationError, ScenarioError
from cubesat_res.models import planar
from cubesat_res.models.frames import body_to_traj_nb
from cubesat_res.models.magnetic_field import planar_field_rate_coefficient
from cubesat_res.units import deg_to_rad

#: Rate milestones [rad/s] reported for every B-dot run (1, 0.5, 0.1 °/s).
BDOT_MILESTONES_RAD_S = tuple(deg_to_rad(x) for x in (1.0, 0.5, 0.1))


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
    y : numpy.ndarray or None
        The integrated states (spatial: the 9 attitude entries of :mod:`cubesat_res.models.dynamics`, then the
        flux density of each hysteresis rod [T]).
    milestone_times_s : dict
        {rate [rad/s]: time after which ``rate_rad_s`` stays at or below it [s] or None}, for
        :data:`BDOT_MILESTONES_RAD_S`.
    magnetic_torque_Nm : numpy.ndarray, shape (n, 3), or None
        Torque of the satellite's magnetic elements (residual dipole, magnet, rods), body axes [N m], from the run's
        own right-hand side (:func:`cubesat_res.models.torque_history.torques_along`); None without them.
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
    milestone_times_s: dict = field(default_factory=dict)
    magnetic_torque_Nm: np.ndarray | None = None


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


def _milestone_times(t_s, rate_rad_s) -> dict:
    """{milestone [rad/s]: settle time [s] or None} for :data:`BDOT_MILESTONES_RAD_S`."""
    return {m: settle_time_s(t_s, rate_rad_s, m) for m in BDOT_MILESTONES_RAD_S}


def run_bdot_spatial(
    sat,
    environment,
    orbit,
    initial_state,
    gain,
    max_dipole_Am2,
    tilt_rad,
    duration_s,
    *,
    target_rate_rad_s=0.0,
    output_step_s=defaults.OUTPUT_STEP_S,
    rtol=defaults.BDOT_RTOL,
    atol=defaults.BDOT_ATOL,
    ideal=False,
    integrator="auto",
    inclination_rad=None,
    field_model="dipole",
    epoch=None,
    raan_rad=None,
    magnetics=None,
) -> BdotRun:
    """B-dot on the spatial dynamics (:mod:`cubesat_res.models.dynamics`) with the dipole field along the orbit.

    The parameters and the initial state come from the builder of ``simulate``
    (:func:`cubesat_res.analysis.simulate.inputs.run_inputs`), the law's block and tables in its control seam and,
    with ``magnetics``, the satellite's magnetic elements acting beside the law.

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
        "compiled" (the seam's law, :func:`cubesat_res.analysis.simulate.run.integrate`), "scipy"
        (solve_ivp DOP853 on the spatial right-hand side plus I⁻¹ M_c), or "auto" (= "compiled").
    inclination_rad : float or None
        Overrides ``orbit.inclination_rad`` [rad].
    field_model : str
        "dipole" or "igrf" (IGRF coefficients at ``epoch``, evaluated in the compiled right-hand side).
    epoch : datetime.datetime or None
        UTC time of t = 0 (IGRF coefficients and the Earth rotation angle); needed for "igrf".
    raan_rad : float or None
        Right ascension of the ascending node Ω [rad]; default ``orbit.raan_rad`` (0 when the orbit has none).
    magnetics : cubesat_res.analysis.simulate.inputs.MagneticInputs or None
        The satellite's residual dipole, magnet and hysteresis rods in their field
        (:func:`cubesat_res.analysis.simulate.inputs.scenario_magnetics`, at the run's inclination); their torque acts
        beside the law's and each rod's flux density is a state. None: no magnetic elements.
    """
    from cubesat_res.analysis.simulate import inputs, run
    from cubesat_res.analysis.simulate.types import SpatialRun
    from cubesat_res.models import dynamics
    from cubesat_res.models.control_laws.bdot import bdot_dipole_nb, bdot_params
    from cubesat_res.models.control_laws.registry import CONTROL_LAWS

    incl = orbit.inclination_rad if inclination_rad is None else float(inclination_rad)
    raan = float(getattr(orbit, "raan_rad", 0.0)) if raan_rad is None else float(raan_rad)
    earth_angle0 = 0.0
    if field_model == "igrf":
        from cubesat_res.analysis.geomagnetic import igrf_coefficients, julian_date
        from cubesat_res.models.igrf import gmst_rad

        if epoch is None:
            raise ScenarioError("the IGRF field needs the scenario epoch")
        try:
            coefs = igrf_coefficients(epoch)
        except ValueError as exc:
            raise ScenarioError(f"epoch: {exc} (control.field.model igrf needs an epoch the IGRF covers)") from None
        earth_angle0 = gmst_rad(julian_date(epoch))
    cp = bdot_params(
        gain, max_dipole_Am2, incl, raan, tilt_rad, ideal=ideal, field_model=field_model, earth_angle0_rad=earth_angle0
    )
    use_compiled = integrator in ("compiled", "auto")
    extend = None
    if field_model == "igrf":
        from cubesat_res.models.control_laws.bdot import append_igrf_table

        def extend(p):
            return append_igrf_table(p, dynamics.P_CONTROL, coefs.table(), coefs.nmax)

    p, y0 = inputs.run_inputs(
        sat,
        environment,
        orbit.altitude_m,
        run.initial_state_y0(initial_state, orbit, alpha_rate=False),
        control=inputs.ControlBlock("bdot", cp, extend),
        magnetics=magnetics,
    )
    cp = p[dynamics.P_CONTROL :].copy()
    if not use_compiled:
        p = p.copy()
        p[dynamics.P_CONTROL_LAW] = CONTROL_LAWS["none"]
    inertia = np.asarray(sat.inertia_kg_m2, dtype=float)
    inv = np.linalg.inv(inertia)
    re = p[dynamics.P_RE]
    mu = p[dynamics.P_MU]

    def control(t, y):
        rad = re + y[dynamics.IDX_ALT]
        w0 = math.sqrt(mu / rad**3)
        r = body_to_traj_nb(y[0], y[1], y[2], y[3])
        wr = (y[4] - w0 * r[3], y[5] - w0 * r[4], y[6] - w0 * r[5])
        m1, m2, m3, bx, by, bz = bdot_dipole_nb(t, y[8], y[7], cp, r, y[4], y[5], y[6], wr[0], wr[1], wr[2], w0)
        return np.array([m1, m2, m3]), np.array([bx, by, bz]), np.array(wr)

    if use_compiled:
        res = run.integrate(SpatialRun(p, y0, duration_s, output_step_s, rtol, atol))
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
    w = ys[:, dynamics.IDX_OMEGA : dynamics.IDX_OMEGA + 3]
    energy = 0.5 * np.einsum("ni,ij,nj->n", w, inertia, w)
    rate = np.linalg.norm(w, axis=1)
    peak = float(np.max(np.abs(dip))) if n else 0.0
    sat_frac = (
        float(np.mean(np.any(np.abs(dip) >= max_dipole_Am2 * (1 - 1e-9), axis=1)))
        if max_dipole_Am2 is not None and n
        else 0.0
    )
    return BdotRun(
        float(gain),
        t_s,
        rate,
        np.linalg.norm(wrel, axis=1),
        energy,
        dip,
        tq,
        settle_time_s(t_s, rate, target_rate_rad_s),
        float(rate[-1]),
        peak,
        sat_frac,
        "spatial",
        name,
        ys,
        _milestone_times(t_s, rate),
        magnetic_torque_Nm(t_s, ys, p),
    )


def magnetic_torque_Nm(t_s, ys, p):
    """The torque of the magnetic elements at the saved states of a spatial run [N m] (n, 3), body axes, from the
    run's own right-hand side (:func:`cubesat_res.models.torque_history.torques_along`); None without them."""
    from cubesat_res.models import dynamics
    from cubesat_res.models.torque_history import torques_along

    if p[dynamics.P_MAG_ON] == 0.0:
        return None
    return torques_along(t_s, ys, p)["magnetic_Nm"]


def run_bdot_planar(
    k_a_per_s2,
    k_g_per_s2,
    transverse_inertia_kg_m2,
    radius_m,
    orbital_rate_rad_s,
    inclination_rad,
    alpha0_rad,
    rate0_rad_s,
    gain,
    duration_s,
    *,
    u0_rad=0.0,
    max_dipole_Am2=None,
    target_rate_rad_s=0.0,
    output_step_s=defaults.OUTPUT_STEP_S,
    rtol=defaults.CONTROL_RTOL,
    atol=defaults.CONTROL_ATOL,
) -> BdotRun:
    """The textbook's planar B-dot model (T 3.1 with the ideal law and the aligned dipole): a time-varying damping.

    Rotation α' about the orbit normal with m = k ω × B gives M = −k α' |B_⊥(u)|² about the normal
    (:func:`cubesat_res.models.magnetic_field.planar_field_rate_coefficient`), i.e. the planar model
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
    sol = solve_ivp(
        fun, (0.0, duration_s), [alpha0_rad, rate0_rad_s], method="DOP853", rtol=rtol, atol=atol, t_eval=t_eval
    )
    if not sol.success:
        raise IntegrationError(f"planar B-dot run failed: {sol.message}")
    a, r = sol.y
    eqs = [e for e in planar.equilibria(k_a_per_s2, k_g_per_s2) if e.stable]
    e_min = (
        min(float(planar.planar_energy(e.alpha_rad, 0.0, k_a_per_s2, k_g_per_s2)) for e in eqs)
        if eqs
        else float(np.min(planar.planar_energy(np.linspace(0, 2 * np.pi, 721), 0.0, k_a_per_s2, k_g_per_s2)))
    )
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
    return BdotRun(
        float(gain),
        sol.t,
        amp,
        np.abs(r),
        jn * de,
        dip,
        tq,
        ttt,
        float(amp[-1]),
        peak,
        sat_frac,
        "planar",
        "scipy",
        np.stack([a, r], axis=1),
        _milestone_times(sol.t, amp),
    )
