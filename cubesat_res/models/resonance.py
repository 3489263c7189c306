"""Resonance theory of the spatial angle of attack (Barinova et al. 2021, eqs (6)–(29)).

All functions are pure and vectorised over altitude (numpy broadcasting). Rates are in
[rad/s], relative to the trajectory frame, in body axes (docs/model.md#kinematics, docs/model.md#resonance-theory).

Precession types: ``"direct"`` (G > R) and ``"reverse"`` (R > G), eq. (6).
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction

import numpy as np
import numpy.typing as npt

from cubesat_res.constants import MU_EARTH_M3_S2, R_EARTH_M
from cubesat_res.models.arrays import ArrayLike, FloatArray
from cubesat_res.models.satellite import SatelliteParams

#: Causes of a resonance (Barinova et al. 2021, table of resonant ratios).
CAUSES = ("shape", "Ixy", "Ixz", "Iyz", "delta_i", "dy", "dz")

PRECESSIONS = ("direct", "reverse")


@dataclass(frozen=True)
class ResonantRatio:
    """One resonant ratio k_res = λ/ω of the paper's table.

    Attributes
    ----------
    fraction : fractions.Fraction
        k_res as an exact fraction.
    direct, reverse : bool
        Whether the ratio can occur with direct / reverse precession.
    causes : tuple of str
        Asymmetries (drawn from :data:`CAUSES`) that excite the ratio.
    """

    fraction: Fraction
    direct: bool
    reverse: bool
    causes: tuple[str, ...]

    @property
    def value(self) -> float:
        """k_res as a float [-]."""
        return float(self.fraction)

    @property
    def label(self) -> str:
        """k_res as a string: "0", "3/4", "-1/3"."""
        return str(self.fraction)

    def occurs_in(self, precession: str) -> bool:
        """Whether the ratio belongs to the given precession type."""
        return self.direct if precession == "direct" else self.reverse


def _table() -> tuple[ResonantRatio, ...]:
    # Barinova et al. 2021, table "Resonant ratios and their causes" (docs/model.md#resonance-theory).
    F = Fraction
    rows: list[ResonantRatio] = []

    def both_signs(k: Fraction, causes: tuple[str, ...]) -> None:
        rows.append(ResonantRatio(-k, True, False, causes))
        rows.append(ResonantRatio(k, True, False, causes))

    rows.append(ResonantRatio(F(0), True, False, ("shape", "Ixy", "Ixz", "Iyz", "delta_i", "dy", "dz")))
    both_signs(F(1, 6), ("Iyz", "delta_i"))
    both_signs(F(1, 5), ("dy", "dz"))
    both_signs(F(1, 4), ("shape",))
    both_signs(F(1, 3), ("Iyz", "delta_i", "dy", "dz"))
    both_signs(F(2, 5), ("dy", "dz"))
    rows.append(ResonantRatio(F(1, 2), True, False, ("shape", "Iyz", "delta_i")))
    for k, causes in (
        (F(3, 5), ("dy", "dz")),
        (F(2, 3), ("dy", "dz")),
        (F(3, 4), ("shape",)),
        (F(1), ("Ixy", "Ixz", "Iyz", "delta_i", "dy", "dz")),
        (F(3, 2), ("Iyz", "delta_i")),
        (F(2), ("Ixy", "Ixz", "dy", "dz")),
        (F(3), ("Ixy", "Ixz", "dy", "dz")),
    ):
        rows.append(ResonantRatio(k, True, True, causes))
    return tuple(sorted(rows, key=lambda r: r.fraction))


#: The 19 direct and 7 reverse ratios of the paper's table, sorted by value.
RATIOS: tuple[ResonantRatio, ...] = _table()


def ratios_for(precession: str) -> tuple[ResonantRatio, ...]:
    """The ratios of the table that occur with ``precession`` ("direct" | "reverse")."""
    if precession not in PRECESSIONS:
        raise ValueError(f"precession must be one of {PRECESSIONS}, got {precession!r}")
    return tuple(r for r in RATIOS if r.occurs_in(precession))


def design_causes(sat: SatelliteParams, rel_tol: float = 1e-9) -> frozenset[str]:
    """The causes of resonance present in a design.

    Parameters
    ----------
    sat : SatelliteParams
        The satellite (inertia [kg m^2] and centre-of-mass offset [m] in body axes).
    rel_tol : float
        An asymmetry counts when it exceeds ``rel_tol`` times I_n (inertia) or the length
        (offsets) [-].

    Returns
    -------
    frozenset of str
        Always contains "shape" (a box always excites the shape ratios); plus "Ixy", "Ixz",
        "Iyz" for non-zero products of inertia, "delta_i" for I_y ≠ I_z, "dy", "dz" for
        lateral offsets of the centre of mass (Barinova et al. 2021, table of ratios).
    """
    in_ = sat.transverse_inertia_kg_m2
    ixy, ixz, iyz = sat.products_of_inertia_kg_m2
    tol_i = rel_tol * in_
    tol_l = rel_tol * sat.length_m
    present = {"shape"}
    if abs(ixy) > tol_i:
        present.add("Ixy")
    if abs(ixz) > tol_i:
        present.add("Ixz")
    if abs(iyz) > tol_i:
        present.add("Iyz")
    if abs(float(sat.inertia_kg_m2[2, 2] - sat.inertia_kg_m2[1, 1])) > tol_i:
        present.add("delta_i")
    if abs(float(sat.com_offset_m[1])) > tol_l:
        present.add("dy")
    if abs(float(sat.com_offset_m[2])) > tol_l:
        present.add("dz")
    return frozenset(present)


def is_excitable(ratio: ResonantRatio, causes_present: frozenset[str]) -> bool:
    """Whether the design has at least one of the ratio's causes."""
    return bool(set(ratio.causes) & causes_present)


def orbital_speed_m_s(altitude_m: ArrayLike) -> FloatArray:
    """Circular orbital speed V = sqrt(μ / (R_E + H)) [m/s] (Barinova et al. 2021, after eq. (2)).

    Parameters
    ----------
    altitude_m : array_like
        Altitude H above the mean Earth radius [m].
    """
    return np.sqrt(MU_EARTH_M3_S2 / (R_EARTH_M + np.asarray(altitude_m, dtype=np.float64)))


def orbital_rate_rad_s(altitude_m: ArrayLike) -> FloatArray:
    """Orbital rate ω0 = sqrt(μ / r³) of a circular orbit [rad/s] (docs/model.md#frames-and-angles).

    Parameters
    ----------
    altitude_m : array_like
        Altitude H [m]; r = R_E + H.
    """
    r = R_EARTH_M + np.asarray(altitude_m, dtype=np.float64)
    return np.sqrt(MU_EARTH_M3_S2 / r**3)


def dynamic_pressure_pa(altitude_m: ArrayLike, density_kg_m3: ArrayLike) -> FloatArray:
    """Dynamic pressure q = ρ V² / 2 [Pa], atmosphere rotation neglected (Barinova et al. 2021, eq. (2)).

    Parameters
    ----------
    altitude_m : array_like
        Altitude [m].
    density_kg_m3 : array_like
        Atmospheric density at that altitude [kg/m^3].
    """
    v = orbital_speed_m_s(altitude_m)
    return 0.5 * np.asarray(density_kg_m3, dtype=np.float64) * v * v


def m_nk(side_area_ratio: float) -> float:
    """Sine-fit coefficient m_nk = (4 + 8 k_s) / (3π) [-] (Barinova et al. 2021, eq. (17)).

    Parameters
    ----------
    side_area_ratio : float
        k_s = side-face area / front-face area [-].
    """
    return (4.0 + 8.0 * side_area_ratio) / (3.0 * np.pi)


def relative_axial_inertia(sat: SatelliteParams) -> float:
    """Ī_x = I_x / I_n [-] with I_n = (I_y + I_z)/2 (Barinova et al. 2021, after eq. (5))."""
    return float(sat.inertia_kg_m2[0, 0]) / sat.transverse_inertia_kg_m2


#: Why a design with Δx ≤ 0 has no resonance analysis: it is not stabilised at all.
STATIC_INSTABILITY = "statically unstable: Δx ≤ 0, the aerodynamic torque does not restore"


def static_instability(sat: SatelliteParams) -> str | None:
    """Why the design is not aerodynamically stable, or None when it is (Barinova et al. 2021, eq. (10)).

    The restoring coefficient m0 = −c0 q S Δx / I_n of eq. (10) is negative (restoring) only for
    Δx > 0 (centre of mass ahead of the geometric centre, towards the front face); with m_nk > 0
    (eq. (17)) ω_a exists exactly then. With Δx ≤ 0 there is no ω_a, hence no critical rate, and
    the satellite tumbles whatever its spin.

    Parameters
    ----------
    sat : SatelliteParams
        Uses Δx [m] (body x, from the geometric centre to the centre of mass).

    Returns
    -------
    str or None
        ``"statically unstable: Δx ≤ 0, …"`` with the value of Δx [m], or None.
    """
    dx = float(sat.com_offset_m[0])
    if dx > 0.0:
        return None
    return f"{STATIC_INSTABILITY} (Δx = {dx * 100:+.3g} cm)"


def omega_a_rad_s(altitude_m: ArrayLike, density_kg_m3: ArrayLike, sat: SatelliteParams) -> FloatArray:
    """Aerodynamic frequency ω_a = sqrt(−m0 m_nk) [rad/s] (Barinova et al. 2021, eqs (10), (17), (27)).

    m0 = −c0 q S Δx / I_n is the restoring coefficient of eq. (10).

    Parameters
    ----------
    altitude_m : array_like
        Altitude [m].
    density_kg_m3 : array_like
        Density at that altitude [kg/m^3].
    sat : SatelliteParams
        Uses c0, S [m^2], Δx [m] (body x), k_s, I_n [kg m^2].

    Returns
    -------
    numpy.ndarray
        ω_a [rad/s]; NaN where Δx ≤ 0 (no aerodynamic restoring moment).
    """
    q = dynamic_pressure_pa(altitude_m, density_kg_m3)
    m0 = -sat.drag_coefficient * q * sat.reference_area_m2 * float(sat.com_offset_m[0]) / sat.transverse_inertia_kg_m2
    arg = -m0 * m_nk(sat.side_area_ratio)
    with np.errstate(invalid="ignore"):
        return np.where(arg > 0, np.sqrt(np.where(arg > 0, arg, 0.0)), np.nan)


def rg_from_rates(
    omega_rel_rad_s: ArrayLike, alpha_rad: ArrayLike, phi_rad: ArrayLike, ix_bar: float
) -> tuple[FloatArray, FloatArray]:
    """R and G of Barinova et al. 2021, eq. (6) [rad/s].

    Parameters
    ----------
    omega_rel_rad_s : array_like, shape (..., 3)
        Angular velocity relative to the trajectory frame, body axes [rad/s].
    alpha_rad : array_like
        Spatial angle of attack α [rad].
    phi_rad : array_like
        Proper-rotation angle φ [rad].
    ix_bar : float
        Ī_x = I_x / I_n [-].

    Returns
    -------
    R, G : numpy.ndarray
        R = Ī_x ω_x, G = R cos α + (ω_y sin φ + ω_z cos φ) sin α [rad/s].
    """
    w = np.asarray(omega_rel_rad_s, dtype=np.float64)
    alpha = np.asarray(alpha_rad, dtype=np.float64)
    phi = np.asarray(phi_rad, dtype=np.float64)
    r = ix_bar * w[..., 0]
    g = r * np.cos(alpha) + (w[..., 1] * np.sin(phi) + w[..., 2] * np.cos(phi)) * np.sin(alpha)
    return r, g


def precession_type(r: ArrayLike, g: ArrayLike) -> npt.NDArray[np.str_]:
    """ "direct" where G > R, else "reverse" (Barinova et al. 2021, after eq. (6)); vectorised."""
    return np.where(np.asarray(g) > np.asarray(r), "direct", "reverse")


def lambda_omega(r: ArrayLike, g: ArrayLike, omega_a: ArrayLike, ix_bar: float) -> tuple[FloatArray, FloatArray]:
    """Mean proper-rotation frequency λ and attack-angle frequency ω (Barinova et al. 2021, eqs (27), (28)).

    Parameters
    ----------
    r, g : array_like
        R and G of eq. (6) [rad/s].
    omega_a : array_like
        Aerodynamic frequency [rad/s].
    ix_bar : float
        Ī_x [-].

    Returns
    -------
    lam, omega : numpy.ndarray
        λ ≈ R (1/Ī_x − 1/2) + sign(R − G) sqrt(ω_a² + R²/4) [rad/s];
        ω ≈ 2 sqrt(ω_a² + R²/4) [rad/s].
    """
    r = np.asarray(r, dtype=np.float64)
    root = np.sqrt(np.asarray(omega_a, dtype=np.float64) ** 2 + 0.25 * r * r)
    lam = r * (1.0 / ix_bar - 0.5) + np.sign(r - np.asarray(g, dtype=np.float64)) * root
    return lam, 2.0 * root


def resonance_d(k_res: float, precession: str) -> float:
    """d = 2 k_res + 1 (direct) or 2 k_res − 1 (reverse) (Barinova et al. 2021, eq. (29))."""
    if precession not in PRECESSIONS:
        raise ValueError(f"precession must be one of {PRECESSIONS}, got {precession!r}")
    return 2.0 * k_res + 1.0 if precession == "direct" else 2.0 * k_res - 1.0


def critical_rate_rad_s(k_res: float, precession: str, omega_a: ArrayLike, ix_bar: float) -> FloatArray:
    """Critical longitudinal rate ω_x,kr (Barinova et al. 2021, eq. (29)) [rad/s].

    ω_x,kr = d sqrt(ω_a² / (1 − Ī_x + (1 − d²) Ī_x² / 4)), d from :func:`resonance_d`.

    Parameters
    ----------
    k_res : float
        Resonant ratio λ/ω [-].
    precession : {"direct", "reverse"}
        Precession type.
    omega_a : array_like
        Aerodynamic frequency [rad/s] (vectorised, e.g. over altitude).
    ix_bar : float
        Ī_x [-].

    Returns
    -------
    numpy.ndarray
        ω_x,kr [rad/s]; NaN where d ≤ 0 or the denominator is ≤ 0 (no real solution).
    """
    d = resonance_d(k_res, precession)
    omega_a = np.asarray(omega_a, dtype=np.float64)
    den = 1.0 - ix_bar + 0.25 * (1.0 - d * d) * ix_bar * ix_bar
    if d <= 0.0 or den <= 0.0:
        return np.full_like(omega_a, np.nan)
    return d * np.sqrt(omega_a * omega_a / den)
