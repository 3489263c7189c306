"""The `planar` analysis: coefficients, equilibria and phase-portrait data of the planar model (docs/model.md#planar-model).

α'' = −k_a sin α + |k_g| sin α cos α (Belokonov & Kramlikh 2022, eqs (1.15), (2.1)–(2.7), signs of docs/model.md#planar-model).
The undamped model is conservative with E(α, α') = α'²/2 + V(α), V = −k_a cos α − |k_g| sin² α / 2
(:func:`cubesat_res.models.planar.planar_energy`), so its trajectories are the level curves of E: the
portrait is an energy grid, the separatrices are the levels of the saddles, and each stable point gets a
family of levels between its minimum and its lowest neighbouring saddle.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from cubesat_res.analysis.environment import PlanarCoefficients, planar_coefficients
from cubesat_res.analysis.results import compact_repr
from cubesat_res.errors import AnalysisError
from cubesat_res.models import planar


def wrap_angle_rad(alpha_rad):
    """α wrapped into [−π, π) [rad]."""
    return (np.asarray(alpha_rad, dtype=float) + math.pi) % (2.0 * math.pi) - math.pi


@dataclass(frozen=True)
class Well:
    """The potential well of a stable equilibrium, bounded by its neighbouring saddles.

    Attributes
    ----------
    equilibrium : cubesat_res.models.planar.Equilibrium
        The stable point (angle wrapped into [−π, π)).
    lower_rad, upper_rad : float
        Neighbouring unstable equilibria (upper > centre > lower, unwrapped around the centre) [rad];
        the well spans the circle when there is no saddle (then ± π about the centre).
    escape_energy : float
        Lowest saddle energy: levels below it stay in the well [1/s^2] (E of planar_energy).
    """

    equilibrium: planar.Equilibrium
    lower_rad: float
    upper_rad: float
    escape_energy: float


def wells(k_a_per_s2: float, k_g_per_s2: float) -> list[Well]:
    """The wells of every stable equilibrium of the undamped planar model (Belokonov & Kramlikh 2022, §2.1).

    Parameters
    ----------
    k_a_per_s2, k_g_per_s2 : float
        k_a, |k_g| [1/s^2].
    """
    eqs = planar.equilibria(k_a_per_s2, k_g_per_s2)
    saddles = [e.alpha_rad for e in eqs if not e.stable]
    out = []
    for e in eqs:
        if not e.stable:
            continue
        c = float(wrap_angle_rad(e.alpha_rad))
        if saddles:
            offs = [float(wrap_angle_rad(s - c)) for s in saddles]
            pos = [o for o in offs if o > 0] or [o + 2 * math.pi for o in offs]
            neg = [o for o in offs if o < 0] or [o - 2 * math.pi for o in offs]
            up, lo = c + min(pos), c + max(neg)
            esc = float(
                min(
                    planar.planar_energy(up, 0.0, k_a_per_s2, k_g_per_s2),
                    planar.planar_energy(lo, 0.0, k_a_per_s2, k_g_per_s2),
                )
            )
        else:
            up, lo, esc = c + math.pi, c - math.pi, math.inf
        eq = planar.Equilibrium(c, e.stable, e.stiffness_per_s2, e.frequency_rad_s, e.kind)
        out.append(Well(eq, lo, up, esc))
    return out


def well_of(alpha_rad: float, k_a_per_s2: float, k_g_per_s2: float) -> Well:
    """The well whose saddles bracket α (the nearest stable point) [rad].

    Raises
    ------
    AnalysisError
        When the model has no stable equilibrium (k_a = |k_g| = 0 or a degenerate case).
    """
    ws = wells(k_a_per_s2, k_g_per_s2)
    if not ws:
        raise AnalysisError(
            "the planar model has no stable equilibrium with these coefficients "
            f"(k_a = {k_a_per_s2:.3g}, |k_g| = {k_g_per_s2:.3g} 1/s^2)"
        )
    return min(ws, key=lambda w: abs(float(wrap_angle_rad(alpha_rad - w.equilibrium.alpha_rad))))


def oscillation_amplitudes(alpha_rad, rate_rad_s, well: Well, k_a_per_s2: float, k_g_per_s2: float):
    """Amplitudes of the conservative oscillation through a state: angle from the turning points, rate from E.

    For E below the escape energy the motion through (α, α') would turn at α± with V(α±) = E; the angle
    amplitude is max(α+ − α_e, α_e − α−) and the rate amplitude sqrt(2 (E − V(α_e))). For a linear oscillator
    these are the envelopes of (T 2.11). Above the escape energy both are infinite (rotation or escape).

    Parameters
    ----------
    alpha_rad, rate_rad_s : float
        State [rad], [rad/s].
    well : Well
        The well of the equilibrium about which amplitudes are measured.
    k_a_per_s2, k_g_per_s2 : float
        k_a, |k_g| [1/s^2].

    Returns
    -------
    tuple of float
        (angle amplitude [rad], rate amplitude [rad/s]).
    """
    from scipy.optimize import brentq

    c = well.equilibrium.alpha_rad
    e = float(planar.planar_energy(alpha_rad, rate_rad_s, k_a_per_s2, k_g_per_s2))
    e0 = float(planar.planar_energy(c, 0.0, k_a_per_s2, k_g_per_s2))
    rate_amp = math.sqrt(max(2.0 * (e - e0), 0.0))
    if not e < well.escape_energy:
        return math.inf, math.inf
    if e <= e0:
        return 0.0, 0.0

    def g(a):
        return float(planar.planar_energy(a, 0.0, k_a_per_s2, k_g_per_s2)) - e

    up = brentq(g, c, well.upper_rad, xtol=1e-13, rtol=1e-12)
    lo = brentq(g, well.lower_rad, c, xtol=1e-13, rtol=1e-12)
    return max(up - c, c - lo), rate_amp


@dataclass(frozen=True)
class PhasePortrait:
    """Data of a phase portrait of the undamped planar model.

    Attributes
    ----------
    alpha_rad : numpy.ndarray, shape (n,)
        Angle grid [rad] over [−π, π].
    rate_rad_s : numpy.ndarray, shape (m,)
        Rate grid [rad/s].
    energy : numpy.ndarray, shape (m, n)
        E(α, α') on the grid [1/s^2].
    separatrix_levels : tuple of float
        Energies of the saddles [1/s^2].
    family_levels : tuple of float
        Energies of the trajectories drawn around the stable points [1/s^2].
    initial_alpha_rad, initial_rate_rad_s : float
        The scenario's initial point (α wrapped).
    initial_track_alpha_rad, initial_track_rate_rad_s : numpy.ndarray
        The undamped trajectory through it over about one oscillation.
    """

    alpha_rad: np.ndarray
    rate_rad_s: np.ndarray
    energy: np.ndarray
    separatrix_levels: tuple
    family_levels: tuple
    initial_alpha_rad: float
    initial_rate_rad_s: float
    initial_track_alpha_rad: np.ndarray
    initial_track_rate_rad_s: np.ndarray


@compact_repr
@dataclass(frozen=True)
class PlanarResult:
    """Result of the `planar` analysis.

    Attributes
    ----------
    scenario_name : str
    coefficients : PlanarCoefficients
    equilibria : list of cubesat_res.models.planar.Equilibrium
        In [0, 2π) with stability and linearised frequency (T 2.1–2.7).
    balancing_angle_rad : float or None
        α_b with cos α_b = k_a / |k_g| (T 2.2), when k_a < |k_g|.
    portrait : PhasePortrait
    """

    scenario_name: str
    coefficients: PlanarCoefficients
    equilibria: list
    balancing_angle_rad: float | None
    portrait: PhasePortrait


def phase_portrait(
    k_a_per_s2: float,
    k_g_per_s2: float,
    initial_alpha_rad: float = 0.0,
    initial_rate_rad_s: float = 0.0,
    n_family: int = 5,
    grid=(721, 401),
) -> PhasePortrait:
    """Energy grid, separatrix and family levels, and the trajectory through the initial point.

    Parameters
    ----------
    k_a_per_s2, k_g_per_s2 : float
        k_a, |k_g| [1/s^2].
    initial_alpha_rad, initial_rate_rad_s : float
        Highlighted initial state [rad], [rad/s].
    n_family : int
        Trajectories drawn in each well.
    grid : tuple of int
        (angle, rate) grid sizes.
    """
    from scipy.integrate import solve_ivp

    ws = wells(k_a_per_s2, k_g_per_s2)
    if not ws:
        raise AnalysisError(
            "the planar model has no stable equilibrium: nothing to draw "
            f"(k_a = {k_a_per_s2:.3g}, |k_g| = {k_g_per_s2:.3g} 1/s^2)"
        )
    eqs = planar.equilibria(k_a_per_s2, k_g_per_s2)
    sep = tuple(
        sorted(
            {
                round(float(planar.planar_energy(e.alpha_rad, 0.0, k_a_per_s2, k_g_per_s2)), 30)
                for e in eqs
                if not e.stable
            }
        )
    )
    family = []
    for w in ws:
        e0 = float(planar.planar_energy(w.equilibrium.alpha_rad, 0.0, k_a_per_s2, k_g_per_s2))
        top = w.escape_energy if math.isfinite(w.escape_energy) else e0 + 2.0 * (k_a_per_s2 + k_g_per_s2)
        family += [e0 + (top - e0) * f for f in np.linspace(0.0, 1.0, n_family + 2)[1:-1]]
    # rotations above the highest saddle
    e_max = max(sep) if sep else max(family)
    e_min = min(float(planar.planar_energy(w.equilibrium.alpha_rad, 0.0, k_a_per_s2, k_g_per_s2)) for w in ws)
    family += [e_max + (e_max - e_min) * f for f in (0.25, 0.75)]
    a0 = float(wrap_angle_rad(initial_alpha_rad))
    e_init = float(planar.planar_energy(a0, initial_rate_rad_s, k_a_per_s2, k_g_per_s2))
    rate_top = max(math.sqrt(2.0 * (max(family + [e_init]) - e_min)), abs(initial_rate_rad_s)) * 1.15
    alpha = np.linspace(-math.pi, math.pi, grid[0])
    rate = np.linspace(-rate_top, rate_top, grid[1])
    aa, rr = np.meshgrid(alpha, rate)
    energy = planar.planar_energy(aa, rr, k_a_per_s2, k_g_per_s2)
    w = well_of(a0, k_a_per_s2, k_g_per_s2)
    assert w.equilibrium.frequency_rad_s is not None  # a well's equilibrium is stable
    period = 2.0 * math.pi / w.equilibrium.frequency_rad_s
    sol = solve_ivp(
        planar.planar_rhs,
        (0.0, 1.2 * period),
        [a0, initial_rate_rad_s],
        method="DOP853",
        rtol=1e-10,
        atol=1e-12,
        args=(k_a_per_s2, k_g_per_s2),
        dense_output=True,
    )
    t = np.linspace(0.0, sol.t[-1], 1500)
    track = sol.sol(t)
    return PhasePortrait(
        alpha, rate, energy, sep, tuple(sorted(family)), a0, float(initial_rate_rad_s), track[0], track[1]
    )


def analyse_planar(scenario) -> PlanarResult:
    """The `planar` analysis of a scenario (needs ``orbit``; ``initial_state`` optional).

    Parameters
    ----------
    scenario : cubesat_res.config.Scenario
    """
    c = planar_coefficients(scenario)
    if c.k_a_per_s2 == 0.0 and c.k_g_per_s2 == 0.0:
        raise AnalysisError(
            "k_a = |k_g| = 0 (aerodynamics and gravity gradient both off): the planar model has no restoring torque",
            source=scenario.name,
        )
    ist = scenario.initial_state
    a0 = ist.alpha_rad if ist is not None else 0.0
    r0 = ist.alpha_rate_rad_s if ist is not None else 0.0
    portrait = phase_portrait(c.k_a_per_s2, c.k_g_per_s2, a0, r0)
    return PlanarResult(
        scenario.name,
        c,
        planar.equilibria(c.k_a_per_s2, c.k_g_per_s2),
        planar.balancing_angle_rad(c.k_a_per_s2, c.k_g_per_s2),
        portrait,
    )
