"""Generate ``cubesat_res/data/ussa76_density.csv`` from the defining equations of the
U.S. Standard Atmosphere, 1976 above 86 km, and validate it against published table values.

Source
------
NOAA/NASA/USAF, "U.S. Standard Atmosphere, 1976", NOAA-S/T 76-1562 (NASA-TM-X-74335),
U.S. Government Printing Office, Washington, D.C., October 1976, Part 1, section 1.3
("The defining relationships above 86 km"; table numbers below are that Part's):

* gravity         g(Z) = g0 (r0 / (r0 + Z))^2
* temperature     kinetic temperature: 86-91 km isothermal, 91-110 km elliptical,
                  110-120 km linear (12 K/km), 120-1000 km exponential approach to 1000 K (Table 5)
* N2              hydrostatic, with M = M0 below 100 km and M = M(N2) above
* O, O2, Ar, He   molecular + eddy diffusion with the thermal-diffusion factor alpha (Table 6)
                  and the empirical vertical-transport term v/(D+K) (Table 7)
* H               150-1000 km, constant upward flux phi, n(H) given at 500 km
* mass density    rho = sum_i n_i M_i / N_A

Equation numbers are not quoted: I could not check them against a copy of the document.

The constants are the standard's own (Part 1, Tables 2, 5-9) and stay in this script; they are
not project-wide constants (cubesat_res/constants.py holds those). The equations were written
from the standard's published description; no third-party code was copied.

Numerical method: the integrals are evaluated as cumulative trapezoid sums on a
uniform grid of spacing ``--step-m`` (default 2 m; halving it to 1 m changes the tabulated
densities by < 3e-6 relative, see the README). The species are computed in the standard's
order: N2; then O and O2 (their diffusion coefficient and mean molecular weight use N2 only);
then Ar and He (N2+O+O2); then H (N2+O+O2+Ar+He).

Run from the repository root::

    python tools/ussa76/generate_ussa76.py            # writes the CSV, prints the validation
    python tools/ussa76/generate_ussa76.py --check    # validation only, writes nothing
"""

from __future__ import annotations

import argparse
import csv
import math
import os
import sys
import tempfile
from pathlib import Path

import numpy as np

# --- Constants of the standard (Part 1, Table 2 and section 1.3) ---------------------------
R_STAR = 8.31432e3  # [J/(kmol K)] gas constant, Table 2
G0 = 9.80665  # [m/s^2] sea-level gravity, Table 2
R0 = 6.356766e6  # [m] effective Earth radius for geopotential and gravity
M0 = 28.9644  # [kg/kmol] sea-level mean molecular weight, Table 2
N_A = 6.022169e26  # [1/kmol] Avogadro constant, Table 2
K_BOLTZ = 1.380622e-23  # [J/K] Boltzmann constant, Table 2

# Molecular weights [kg/kmol], Table 3
M_I = {"N2": 28.0134, "O": 15.9994, "O2": 31.9988, "Ar": 39.948, "He": 4.0026, "H": 1.00797}

# Number densities at Z7 = 86 km [1/m^3], Table 9 (H is not present below 150 km)
N_86 = {"N2": 1.129794e20, "O": 8.6e16, "O2": 3.030898e19, "Ar": 1.351400e18, "He": 7.5817e14}

# Thermal diffusion factor alpha and molecular diffusion coefficients D = a/n (T/273.15)^b,
# a [1/(m s)], b [-]; Table 6
ALPHA = {"O": 0.0, "O2": 0.0, "Ar": 0.0, "He": -0.40, "H": -0.25}
A_DIFF = {"O": 6.986e20, "O2": 4.863e20, "Ar": 4.487e20, "He": 1.700e21, "H": 3.305e21}
B_DIFF = {"O": 0.750, "O2": 0.750, "Ar": 0.870, "He": 0.691, "H": 0.500}

# Vertical flux term v/(D+K) = Q (Z-U)^2 exp(-W (Z-U)^3) + q (u-Z)^2 exp(-w (u-Z)^3),
# Z in km, result in 1/km; the q-term only for O and only below u = 97 km. Table 7:
# species: (Q [km^-3], U [km], W [km^-3], q [km^-3], u [km], w [km^-3])
FLUX = {
    "O": (-5.809644e-4, 56.90311, 2.706240e-5, -3.416248e-3, 97.0, 5.008765e-4),
    "O2": (1.366212e-4, 86.0, 8.333333e-5, 0.0, 0.0, 0.0),
    "Ar": (9.434079e-5, 86.0, 8.333333e-5, 0.0, 0.0, 0.0),
    "He": (-2.457369e-4, 86.0, 6.666667e-4, 0.0, 0.0, 0.0),
}

# Background gases that enter D_i (via n) and M (in the eddy term) for each species, sec. 1.3
BACKGROUND = {
    "O": ("N2",),
    "O2": ("N2",),
    "Ar": ("N2", "O", "O2"),
    "He": ("N2", "O", "O2"),
    "H": ("N2", "O", "O2", "Ar", "He"),
}

# Temperature profile, Table 5
Z7, Z8, Z9, Z10, Z11, Z12 = 86e3, 91e3, 110e3, 120e3, 500e3, 1000e3  # [m]
T7 = 186.8673  # [K] kinetic temperature 86-91 km
TC = 263.1905  # [K] ellipse centre temperature
A_ELL = -76.3232  # [K] ellipse semi-axis in temperature
a_ELL = -19.9429e3  # [m] ellipse semi-axis in altitude
T9 = 240.0  # [K] at 110 km
L_K9 = 12.0e-3  # [K/m] gradient 110-120 km
T10 = 360.0  # [K] at 120 km
T_INF = 1000.0  # [K] exospheric temperature
LAMBDA = L_K9 / (T_INF - T10)  # [1/m] exponential-segment rate, = L_K9 / (T_inf - T10)

# Eddy diffusion: K = K7 (86-95 km), K7 exp(1 - 400/(400 - (Z-95)^2)) (95-115 km,
# Z in km), 0 above 115 km
K7 = 1.2e2  # [m^2/s]
Z_M = 100e3  # [m] height where M switches from M0 to the computed mean molecular weight
Z_K_START, Z_K_END = 95e3, 115e3  # [m]

# Hydrogen: n(H) at 500 km and upward flux
N_H_500 = 8.0e10  # [1/m^3]
PHI_H = 7.2e11  # [1/(m^2 s)]
Z_H_START = 150e3  # [m]


def temperature(z_m: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Kinetic temperature [K] and its gradient [K/m] at geometric altitude ``z_m`` [m] (Table 5 profile)."""
    z = np.asarray(z_m, dtype=float)
    t = np.empty_like(z)
    dt = np.empty_like(z)
    s1 = z < Z8
    t[s1], dt[s1] = T7, 0.0
    s2 = (z >= Z8) & (z < Z9)
    x = (z[s2] - Z8) / a_ELL
    root = np.sqrt(1.0 - x * x)
    t[s2] = TC + A_ELL * root
    dt[s2] = -(A_ELL / a_ELL) * x / root
    s3 = (z >= Z9) & (z < Z10)
    t[s3] = T9 + L_K9 * (z[s3] - Z9)
    dt[s3] = L_K9
    s4 = z >= Z10
    xi = (z[s4] - Z10) * (R0 + Z10) / (R0 + z[s4])
    e = np.exp(-LAMBDA * xi)
    t[s4] = T_INF - (T_INF - T10) * e
    dt[s4] = LAMBDA * (T_INF - T10) * ((R0 + Z10) / (R0 + z[s4])) ** 2 * e
    return t, dt


def gravity(z_m: np.ndarray) -> np.ndarray:
    """Acceleration of gravity [m/s^2] at geometric altitude ``z_m`` [m] (inverse-square law, r0)."""
    return G0 * (R0 / (R0 + z_m)) ** 2


def eddy_diffusion(z_m: np.ndarray) -> np.ndarray:
    """Eddy-diffusion coefficient K [m^2/s] of the standard (constant, exponential decay, zero)."""
    z = np.asarray(z_m, dtype=float)
    k = np.zeros_like(z)
    k[z < Z_K_START] = K7
    s = (z >= Z_K_START) & (z < Z_K_END)
    zk = (z[s] - Z_K_START) / 1e3
    k[s] = K7 * np.exp(1.0 - 400.0 / (400.0 - zk * zk))
    return k


def flux_term(species: str, z_m: np.ndarray) -> np.ndarray:
    """Vertical-transport term v_i/(D_i + K) [1/m] with the Table 7 constants (Z in km there)."""
    q_big, u_big, w_big, q_small, u_small, w_small = FLUX[species]
    zk = np.asarray(z_m, dtype=float) / 1e3
    d = zk - u_big
    out = q_big * d * d * np.exp(-w_big * d * d * d)
    if q_small != 0.0:
        s = zk < u_small
        d2 = u_small - zk[s]
        out[s] += q_small * d2 * d2 * np.exp(-w_small * d2 * d2 * d2)
    return out / 1e3  # 1/km -> 1/m


def cumtrapz(y: np.ndarray, dz: float) -> np.ndarray:
    """Cumulative trapezoid integral of ``y`` on a uniform grid of step ``dz``, starting at 0."""
    out = np.zeros_like(y)
    out[1:] = np.cumsum(0.5 * (y[1:] + y[:-1]) * dz)
    return out


def number_densities(z_m: np.ndarray, dz: float) -> dict[str, np.ndarray]:
    """Number densities [1/m^3] of N2, O, O2, Ar, He, H on the uniform grid ``z_m`` [m] (86 km first)."""
    t, dtdz = temperature(z_m)
    g = gravity(z_m)
    k = eddy_diffusion(z_m)
    below_zm = z_m < Z_M
    n: dict[str, np.ndarray] = {}

    # N2: M = M0 below 100 km, M(N2) above.
    m_n2 = np.where(below_zm, M0, M_I["N2"])
    n["N2"] = N_86["N2"] * (T7 / t) * np.exp(-cumtrapz(m_n2 * g / (R_STAR * t), dz))

    # O, O2, then Ar, He: diffusive equilibrium with eddy mixing and the flux term.
    for sp in ("O", "O2", "Ar", "He"):
        bg = BACKGROUND[sp]
        n_bg = sum(n[b] for b in bg)
        m_mix = sum(n[b] * M_I[b] for b in bg) / n_bg
        m_mix = np.where(below_zm, M0, m_mix)
        d_mol = A_DIFF[sp] / n_bg * (t / 273.15) ** B_DIFF[sp]
        ratio = d_mol / (d_mol + k)
        f = (g / (R_STAR * t)) * ratio * (M_I[sp] + m_mix * k / d_mol + ALPHA[sp] * R_STAR * dtdz / g)
        integrand = f + flux_term(sp, z_m)
        n[sp] = N_86[sp] * (T7 / t) * np.exp(-cumtrapz(integrand, dz))

    # H, 150-1000 km, integrated from 500 km in both directions.
    n_h = np.zeros_like(z_m)
    s = z_m >= Z_H_START - 0.5 * dz
    zs, ts = z_m[s], t[s]
    i500 = int(np.argmin(np.abs(zs - Z11)))
    n_bg = sum(n[b][s] for b in BACKGROUND["H"])
    d_h = A_DIFF["H"] / n_bg * (ts / 273.15) ** B_DIFF["H"]
    tau = cumtrapz(g[s] * M_I["H"] / (R_STAR * ts), dz)
    tau -= tau[i500]  # tau(Z) = int_{500 km}^{Z} g M_H / (R* T) dZ
    mu = (ts / ts[i500]) ** (1.0 + ALPHA["H"]) * np.exp(tau)
    integral = cumtrapz(mu / d_h, dz)
    integral -= integral[i500]  # int_{500 km}^{Z} mu / D_H dZ
    n_h[s] = (N_H_500 - PHI_H * integral) / mu
    n["H"] = n_h
    return n


def compute(step_m: float = 2.0) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Altitude [m], density [kg/m^3], kinetic temperature [K] and pressure [Pa], 86-1000 km."""
    count = int(round((Z12 - Z7) / step_m))
    z = Z7 + step_m * np.arange(count + 1)
    n = number_densities(z, step_m)
    rho = sum(n[sp] * M_I[sp] for sp in n) / N_A
    t, _ = temperature(z)
    p = sum(n.values()) * K_BOLTZ * t
    return z, rho, t, p


def output_grid_km() -> np.ndarray:
    """Table altitudes [km]: 0.5 km from 86 to 150 km, 1 km from 150 to 1000 km."""
    low = np.arange(86.0, 150.0, 0.5)
    high = np.arange(150.0, 1000.0 + 0.5, 1.0)
    return np.concatenate([low, high])


def sample(z_fine_m: np.ndarray, values: np.ndarray, z_out_m: np.ndarray, step_m: float) -> np.ndarray:
    """Pick fine-grid values at output altitudes (which lie on the fine grid)."""
    idx = np.rint((z_out_m - z_fine_m[0]) / step_m).astype(int)
    if not np.allclose(z_fine_m[idx], z_out_m, atol=1e-6):
        raise RuntimeError("output altitudes are not on the fine grid")
    return values[idx]


def read_reference(path: Path) -> list[dict[str, str]]:
    with path.open(newline="") as fh:
        return [row for row in csv.DictReader(line for line in fh if not line.startswith("#"))]


def validate(z_m, rho, p, ref_rows, table_km=None, table_rho=None, markdown=False) -> float:
    """Print the comparison with the published values; return the worst |difference| [%]."""
    worst = 0.0
    if markdown:
        print("| altitude, km | official, kg/m³ | this table, kg/m³ | diff, % | source |")
        print("|---:|---:|---:|---:|---|")
    else:
        print(f"{'Z km':>7} {'official':>11} {'generated':>12} {'diff %':>8} {'table %':>8}  source")
    for row in ref_rows:
        zk = float(row["altitude_km"])
        off = float(row["density_kg_m3"])
        gen = float(np.exp(np.interp(zk * 1e3, z_m, np.log(rho))))
        d = 100.0 * (gen / off - 1.0)
        worst = max(worst, abs(d))
        tab = ""
        if table_km is not None:
            tv = float(np.exp(np.interp(zk, table_km, np.log(table_rho))))
            tab = f"{100.0 * (tv / off - 1.0):8.3f}"
        if markdown:
            print(f"| {zk:g} | {row['density_kg_m3']} | {gen:.5e} | {d:+.3f} | {row['source']} |")
        else:
            print(f"{zk:7.1f} {off:11.4e} {gen:12.5e} {d:8.3f} {tab:>8}  {row['source']}")
    return worst


def interpolation_error(z_m, rho, table_km, table_rho, lo_km, hi_km) -> tuple[float, float]:
    """Max |relative error| of log-interpolating the table vs the fine solution in [lo, hi] km."""
    s = (z_m >= lo_km * 1e3) & (z_m <= hi_km * 1e3)
    approx = np.exp(np.interp(z_m[s] / 1e3, table_km, np.log(table_rho)))
    err = np.abs(approx / rho[s] - 1.0)
    i = int(np.argmax(err))
    return float(err[i]), float(z_m[s][i] / 1e3)


def write_csv(path: Path, table_km: np.ndarray, table_rho: np.ndarray, step_m: float) -> None:
    header = (
        "# U.S. Standard Atmosphere 1976 (NOAA-S/T 76-1562), mass density vs geometric altitude,\n"
        "# computed from the standard's defining equations above 86 km by\n"
        f"# tools/ussa76/generate_ussa76.py (integration step {step_m:g} m). Provenance and measured\n"
        "# agreement with the official Table I values: ussa76_density.README.md.\n"
    )
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=path.name, suffix=".tmp")
    try:
        with os.fdopen(fd, "w", newline="") as fh:
            fh.write(header)
            fh.write("altitude_km,density_kg_m3\n")
            for zk, r in zip(table_km, table_rho):
                fh.write(f"{zk:.1f},{r:.7e}\n")
        os.replace(tmp, path)
    except BaseException:
        os.unlink(tmp)
        raise


def main(argv: list[str] | None = None) -> int:
    root = Path(__file__).resolve().parents[2]
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--step-m", type=float, default=2.0, help="integration step [m]")
    ap.add_argument("--out", type=Path, default=root / "cubesat_res" / "data" / "ussa76_density.csv")
    ap.add_argument("--reference", type=Path, default=root / "tests" / "data" / "ussa76_reference.csv")
    ap.add_argument("--check", action="store_true", help="validate only; do not write the CSV")
    ap.add_argument("--markdown", action="store_true", help="print the comparison as a Markdown table")
    args = ap.parse_args(argv)

    z, rho, t, p = compute(args.step_m)
    table_km = output_grid_km()
    table_rho = sample(z, rho, table_km * 1e3, args.step_m)
    # Round as written to the CSV so the measured errors are those of the shipped file.
    table_rho = np.array([float(f"{r:.7e}") for r in table_rho])

    worst = validate(z, rho, p, read_reference(args.reference), table_km, table_rho, args.markdown)
    print(f"worst |generated/official - 1| = {worst:.3f} %")
    for lo, hi in ((86, 150), (150, 600), (600, 1000), (86, 1000)):
        e, at = interpolation_error(z, rho, table_km, table_rho, lo, hi)
        print(f"log-interpolation error {lo}-{hi} km: max {100 * e:.2e} % at {at:.3f} km")
    for zk in (86, 100, 150, 200, 300, 400, 500, 1000):
        i = int(round((zk * 1e3 - Z7) / args.step_m))
        print(f"  Z={zk:5d} km  T={t[i]:8.3f} K  P={p[i]:.4e} Pa  rho={rho[i]:.4e} kg/m^3")
    if not args.check:
        write_csv(args.out, table_km, table_rho, args.step_m)
        print(f"wrote {len(table_km)} rows to {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
