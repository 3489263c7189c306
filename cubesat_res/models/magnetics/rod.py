"""A hysteresis rod of finite length: demagnetising factor, internal field, moment and the rate of its flux density.

docs/model.md#hysteresis-rods. A thin rod of volume V along the body unit vector ê, magnetised uniformly along
its axis (the magnetisation M [A/m] and its flux density B [T] are the rod's means):

- the external field along the rod, H_e = (B_geo · ê) / μ0 [A/m], B_geo the geomagnetic field in body axes [T];
- the internal field, reduced by the rod's own poles: H = H_e − N M with M = B/μ0 − H, so

      H = (H_e − N B / μ0) / (1 − N),

  N the demagnetising factor along the axis;
- the material obeys its loop in (H, B) (:mod:`cubesat_res.models.magnetics.hysteresis`): dB/dt = g dH/dt with
  g = dB/dH of the differential model. With the relation above this is explicit in the external field:

      dB/dt = g dH_e/dt / (1 − N + g N / μ0),

  and H moves the way H_e does (dH/dt = dH_e/dt · μ0 / (μ0 (1 − N) + g N)), so the branch is the sign of
  dH_e/dt;
- the rod's moment m = V M ê = V (B/μ0 − H) ê [A m^2] (≈ V B / μ0 ê of Flatley & Henretty: H is below 1e-4 of
  B/μ0 for a rod in the geomagnetic field), its torque m × B_geo.

Demagnetising factor. A long rod is demagnetised strongly: with N ≈ 5e-4 (length/diameter 95) and the material
slope ≈ 2e5 μ0 of HyMu-80, H ≈ H_e / 100 and the rod runs minor loops far inside its major loop. N is that of the
prolate spheroid of the rod's length/diameter ratio m (Osborn 1945, Phys. Rev. 67, 351; Stoner 1945, Phil. Mag.
36, 803):

    N = [m / √(m² − 1) · ln(m + √(m² − 1)) − 1] / (m² − 1),   N → (ln 2m − 1) / m² for m ≫ 1,

the usual approximation of a cylinder by the ellipsoid inscribed in it (a cylinder is not uniformly magnetised;
its fluxmetric factor, Chen, Brug & Goldfarb 1991, IEEE Trans. Magn. 27, 3601, can be given instead).

Apparent loop. Seen from outside (B against H_e) the loop is sheared, H_e = (1 − N) H + N B / μ0: it keeps its
coercive field (1 − N) H_c but its remanence falls to the B where the descending branch meets H = −N B / (μ0 (1 − N))
(:func:`apparent_remanence_T`), ≈ μ0 H_c / N for N μ_r ≫ 1. An apparent loop measured on a rod can be given
directly as the material's loop with N = 0.
"""

from __future__ import annotations

import math

import numpy as np

from cubesat_res.models.arrays import ArrayLike, FloatArray
from cubesat_res.models.frames import njit
from cubesat_res.models.magnetics.hysteresis import flux_slope_nb, limiting_branch_T, loop_k_per_A_m
from cubesat_res.models.magnetics.layout import ROD_AXIS, ROD_COERCIVITY, ROD_DEMAG, ROD_K, ROD_SATURATION, ROD_VOLUME

#: μ0, the magnetic constant [N/A^2] (CODATA 2018: 1.25663706212e-6; 4π × 1e-7 to 1e-10).
MU0 = 1.25663706212e-6


def demagnetizing_factor(length_m: float, diameter_m: float) -> float:
    """Axial demagnetising factor N [-] of a rod, as the prolate spheroid of its length/diameter (module docstring).

    Parameters
    ----------
    length_m : float
        Rod length L [m] (> 0).
    diameter_m : float
        Rod diameter D [m] (> 0, ≤ L).

    Returns
    -------
    float
        N in (0, 1/3]; 1/3 for L = D (a sphere).
    """
    if not (length_m > 0.0 and diameter_m > 0.0 and diameter_m <= length_m):
        raise ValueError(f"a rod needs 0 < diameter ≤ length, got L = {length_m:g} m, D = {diameter_m:g} m")
    m = length_m / diameter_m
    e2 = 1.0 - 1.0 / (m * m)  # the eccentricity squared: N = (1 − e²) (atanh e − e) / e³
    if e2 < 0.04:  # near a sphere the closed form cancels: its series (1 − e²) Σ e^(2j) / (2j + 3), to 1e-17
        return (1.0 - e2) * sum(e2**j / (2 * j + 3) for j in range(14))
    e = math.sqrt(e2)
    return (1.0 - e2) * (math.atanh(e) - e) / (e2 * e)


def rod_volume_m3(length_m: float, diameter_m: float) -> float:
    """Volume of a cylindrical rod, π D² L / 4 [m^3].

    Parameters
    ----------
    length_m, diameter_m : float
        L, D [m].
    """
    return math.pi * diameter_m * diameter_m * length_m / 4.0


def internal_field_A_m(external_A_m: ArrayLike, flux_T: ArrayLike, demag: float) -> FloatArray:
    """H = (H_e − N B / μ0) / (1 − N) [A/m], the field inside the rod (module docstring).

    Parameters
    ----------
    external_A_m : array_like
        H_e, the external field along the rod [A/m].
    flux_T : array_like
        B, the rod's flux density [T].
    demag : float
        N [-], 0 ≤ N < 1.
    """
    return (np.asarray(external_A_m, dtype=float) - demag * np.asarray(flux_T, dtype=float) / MU0) / (1.0 - demag)


@njit(cache=True, inline="always")
def rod_flux_rate_nb(
    external_A_m: float,
    external_rate_A_m_s: float,
    flux_T: float,
    demag: float,
    coercivity_A_m: float,
    k: float,
    saturation_T: float,
    s: float,
) -> tuple[float, float]:
    """dB/dt of a rod [T/s] and its internal field H [A/m] (module docstring), scalar compiled.

    Parameters
    ----------
    external_A_m : float
        H_e along the rod [A/m].
    external_rate_A_m_s : float
        dH_e/dt [A/(m s)].
    flux_T : float
        B, the rod's mean flux density [T].
    demag : float
        N [-].
    coercivity_A_m, k, saturation_T : float
        The material's loop: H_c [A/m], k [m/A] (:func:`~cubesat_res.models.magnetics.hysteresis.loop_k_per_A_m`),
        B_s [T].
    s : float
        The branch: +1 while H_e rises, −1 while it falls [-].

    Returns
    -------
    tuple of 2 float
        (dB/dt [T/s], H [A/m]).
    """
    h = (external_A_m - demag * flux_T / MU0) / (1.0 - demag)
    g = flux_slope_nb(h, flux_T, coercivity_A_m, k, saturation_T, s)
    return g * external_rate_A_m_s / (1.0 - demag + g * demag / MU0), h


def rod_flux_rate_T_s(
    external_A_m: ArrayLike,
    external_rate_A_m_s: ArrayLike,
    flux_T: ArrayLike,
    demag: float,
    coercivity_A_m: float,
    remanence_T: float,
    saturation_T: float,
) -> FloatArray:
    """Vectorised :func:`rod_flux_rate_nb`, the branch taken from the sign of dH_e/dt: dB/dt [T/s].

    Parameters
    ----------
    external_A_m, external_rate_A_m_s, flux_T : array_like
        H_e [A/m], dH_e/dt [A/(m s)], B [T].
    demag : float
        N [-].
    coercivity_A_m, remanence_T, saturation_T : float
        H_c [A/m], B_r [T], B_s [T] of the material.
    """
    k = loop_k_per_A_m(coercivity_A_m, remanence_T, saturation_T)
    he, hd, b = np.broadcast_arrays(
        np.asarray(external_A_m, float), np.asarray(external_rate_A_m_s, float), np.asarray(flux_T, float)
    )
    out = np.empty(he.shape)
    for i in np.ndindex(he.shape):
        hdi = float(hd[i])
        s = math.copysign(1.0, hdi)
        out[i] = rod_flux_rate_nb(float(he[i]), hdi, float(b[i]), demag, coercivity_A_m, k, saturation_T, s)[0]
    return out


def rod_moment_Am2(flux_T: ArrayLike, internal_A_m: ArrayLike, volume_m3: float) -> FloatArray:
    """|m| = V (B / μ0 − H) [A m^2], the rod's moment along its axis (module docstring).

    Parameters
    ----------
    flux_T : array_like
        B [T].
    internal_A_m : array_like
        H inside the rod [A/m].
    volume_m3 : float
        V [m^3].
    """
    return volume_m3 * (np.asarray(flux_T, dtype=float) / MU0 - np.asarray(internal_A_m, dtype=float))


def midline_flux_T(
    external_A_m: float, demag: float, coercivity_A_m: float, remanence_T: float, saturation_T: float
) -> float:
    """The rod's B on the midline of its loop in the external field H_e [T]: a start inside the loop.

    Solves (H_e − N B/μ0)/(1 − N) = tan(π B/(2 B_s))/k, the internal field on the curve halfway between the two
    branches (B = (2 B_s/π) atan(k H)); a rod demagnetised before launch and brought into a steady field sits
    near it. The root is unique (the left side falls, the right side rises with B).

    Parameters
    ----------
    external_A_m : float
        H_e along the rod [A/m].
    demag : float
        N [-].
    coercivity_A_m, remanence_T, saturation_T : float
        H_c [A/m], B_r [T], B_s [T] of the material.
    """
    k = loop_k_per_A_m(coercivity_A_m, remanence_T, saturation_T)
    bs = saturation_T

    def f(b: float) -> float:
        return (external_A_m - demag * b / MU0) / (1.0 - demag) - math.tan(0.5 * math.pi * b / bs) / k

    lim = bs * (1.0 - 1e-15)
    if f(0.0) == 0.0:
        return 0.0
    from scipy.optimize import brentq  # scipy at first use: the config's import chain stays light

    return float(brentq(f, 0.0, math.copysign(lim, external_A_m), xtol=1e-15, rtol=4 * np.finfo(float).eps))


def apparent_remanence_T(demag: float, coercivity_A_m: float, remanence_T: float, saturation_T: float) -> float:
    """B_r of the apparent loop (B against H_e) of a rod [T]: the descending branch at H_e = 0 (module docstring).

    Solves B = B_d(H) with H = −N B / (μ0 (1 − N)); equals B_r for N = 0.

    Parameters
    ----------
    demag : float
        N [-].
    coercivity_A_m, remanence_T, saturation_T : float
        H_c [A/m], B_r [T], B_s [T] of the material.
    """
    if demag == 0.0:
        return remanence_T

    def f(b: float) -> float:
        h = -demag * b / (MU0 * (1.0 - demag))
        return float(limiting_branch_T(h, coercivity_A_m, remanence_T, saturation_T, ascending=False)) - b

    from scipy.optimize import brentq

    return float(brentq(f, 0.0, remanence_T, xtol=1e-15, rtol=4 * np.finfo(float).eps))


def apparent_coercivity_A_m(demag: float, coercivity_A_m: float) -> float:
    """H_c of the apparent loop, (1 − N) H_c [A/m] (where B = 0, H_e = (1 − N) H).

    Parameters
    ----------
    demag : float
        N [-].
    coercivity_A_m : float
        H_c of the material [A/m].
    """
    return (1.0 - demag) * coercivity_A_m


@njit(cache=True, inline="always")
def rod_terms_nb(
    p: FloatArray,
    off: int,
    flux_T: float,
    bx: float,
    by: float,
    bz: float,
    gx: float,
    gy: float,
    gz: float,
    frozen: bool,
    s_held: float,
) -> tuple[float, float, float, float]:
    """One rod of the magnetic block in the right-hand side: its torque [N m] and dB/dt [T/s] (module docstring).

    Parameters
    ----------
    p : numpy.ndarray
        Parameter vector; the rod's :class:`~cubesat_res.models.magnetics.layout.RodParams` slots start at ``off``.
    off : int
        Index of the rod's first slot.
    flux_T : float
        B of the rod (its state) [T].
    bx, by, bz : float
        Geomagnetic field, body axes [T].
    gx, gy, gz : float
        Rate of its body components [T/s].
    frozen : bool
        Take the branch ``s_held`` (the integrator holds it over a step) instead of the sign of dH_e/dt.
    s_held : float
        ±1 [-].

    Returns
    -------
    tuple of 4 float
        (τ_x, τ_y, τ_z) [N m] body axes, dB/dt [T/s]; zeros for an unused slot (volume 0).
    """
    vol = p[off + ROD_VOLUME]
    if vol <= 0.0:
        return 0.0, 0.0, 0.0, 0.0
    ex, ey, ez = p[off + ROD_AXIS], p[off + ROD_AXIS + 1], p[off + ROD_AXIS + 2]
    he = (bx * ex + by * ey + bz * ez) / MU0
    hdot = (gx * ex + gy * ey + gz * ez) / MU0
    s = s_held if frozen else math.copysign(1.0, hdot)
    demag = p[off + ROD_DEMAG]
    db, h = rod_flux_rate_nb(
        he, hdot, flux_T, demag, p[off + ROD_COERCIVITY], p[off + ROD_K], p[off + ROD_SATURATION], s
    )
    mag = vol * (flux_T / MU0 - h)
    mx, my, mz = mag * ex, mag * ey, mag * ez
    return my * bz - mz * by, mz * bx - mx * bz, mx * by - my * bx, db
