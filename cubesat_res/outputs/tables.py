"""Tables of results as text, CSV and JSON (units converted to °/s and km here, at the edge)."""

from __future__ import annotations

import csv
import io
import json
import math
from typing import Any

from cubesat_res.analysis.check import CheckResult
from cubesat_res.analysis.critical import CriticalResult
from cubesat_res.constants import DEG
from cubesat_res.models.resonance import PRECESSIONS

DASH = "—"


def _deg(x: float) -> float | None:
    return None if not math.isfinite(x) else x / DEG


def critical_records(result: CriticalResult) -> list[dict[str, Any]]:
    """One record per (altitude, precession, ratio): the JSON/CSV contract of ``critical``."""
    out = []
    for h, c, rate in result.rows():
        v = _deg(rate)
        out.append({
            "altitude_km": round(h / 1000.0, 6),
            "precession": c.precession,
            "k_res": c.ratio.label,
            "k_res_value": c.ratio.value,
            "omega_crit_deg_s": None if v is None else round(v, 6),
            "causes": list(c.ratio.causes),
            "excitable": c.excitable,
        })
    return out


def critical_json(result: CriticalResult) -> str:
    doc = {
        "satellite": result.satellite,
        "atmosphere": result.atmosphere,
        "ix_bar": result.ix_bar,
        "causes_present": sorted(result.causes_present),
        "units": {"altitude_km": "km", "omega_crit_deg_s": "deg/s"},
        "rows": critical_records(result),
    }
    return json.dumps(doc, indent=1, ensure_ascii=False)


def critical_csv(result: CriticalResult) -> str:
    buf = io.StringIO()
    fields = ["altitude_km", "precession", "k_res", "k_res_value", "omega_crit_deg_s", "causes", "excitable"]
    w = csv.DictWriter(buf, fieldnames=fields, lineterminator="\n")
    w.writeheader()
    for r in critical_records(result):
        r = dict(r, causes=";".join(r["causes"]), omega_crit_deg_s="" if r["omega_crit_deg_s"] is None else r["omega_crit_deg_s"])
        w.writerow(r)
    return buf.getvalue()


def critical_text(result: CriticalResult) -> str:
    """A block per precession type: a row per altitude, a column per ratio, °/s; ``*`` marks excitable ratios."""
    atm = result.atmosphere.get("model", "?")
    lines = [f"Critical longitudinal rates ω_x,kr [°/s] — {result.satellite}, atmosphere {atm}, "
             f"Īx = {result.ix_bar:.4f} (Barinova et al. 2021, eq. (29))",
             f"* excitable: the design has one of the ratio's causes (present: {', '.join(sorted(result.causes_present))})",
             f"{DASH} no real solution"]
    for prec in PRECESSIONS:
        curves = result.curves_for(prec)
        heads = [c.ratio.label + ("*" if c.excitable else "") for c in curves]
        width = max(7, max(len(h) for h in heads) + 1)
        lines.append("")
        lines.append(f"{prec} precession (λ/ω = k_res)")
        lines.append("H [km] " + "".join(h.rjust(width) for h in heads))
        for i, h in enumerate(result.altitudes_m):
            cells = []
            for c in curves:
                v = _deg(float(c.rate_rad_s[i]))
                cells.append((DASH if v is None else f"{v:.3f}").rjust(width))
            lines.append(f"{h / 1000.0:6.1f} " + "".join(cells))
    return "\n".join(lines) + "\n"


def _finding_dict(f) -> dict[str, Any]:
    return {
        "k_res": f.ratio_label,
        "k_res_value": f.ratio_value,
        "precession": f.precession,
        "causes": list(f.causes),
        "violated": f.violated,
        "inside_band": f.inside_band,
        "altitude_intervals_km": [[round(a / 1000.0, 3), round(b / 1000.0, 3)] for a, b in f.intervals_m],
        "closest_altitude_km": round(f.closest_altitude_m / 1000.0, 3),
        "closest_omega_crit_deg_s": round(f.closest_rate_rad_s / DEG, 6),
        "closest_distance_pct": round(100.0 * f.closest_distance, 3),
    }


def check_json(result: CheckResult) -> str:
    doc = {
        "satellite": result.satellite,
        "atmosphere": result.atmosphere,
        "passed": result.passed,
        "spin_deg_s": [round(result.spin_rad_s[0] / DEG, 9), round(result.spin_rad_s[1] / DEG, 9)],
        "altitude_km": [result.altitude_m[0] / 1000.0, result.altitude_m[1] / 1000.0],
        "precession": list(result.precessions),
        "margin_pct": 100.0 * result.margin,
        "violations": [_finding_dict(f) for f in result.violations],
        "excitable": [_finding_dict(f) for f in result.findings],
    }
    return json.dumps(doc, indent=1, ensure_ascii=False)


def check_text(result: CheckResult) -> str:
    lo, hi = (x / DEG for x in result.spin_rad_s)
    a, b = (x / 1000.0 for x in result.altitude_m)
    lines = [f"{result.satellite}: spin {lo:g}–{hi:g} °/s, altitude {a:g}–{b:g} km, "
             f"precession {'+'.join(result.precessions)}, margin {100 * result.margin:g} %"]
    if result.passed:
        lines.append("PASS: no excitable critical curve comes within the margin of the spin band")
    else:
        lines.append(f"FAIL: {len(result.violations)} excitable critical curve(s) within the margin")
    lines.append(f"{'k_res':>6} {'precession':>10} {'status':>9} {'closest':>9} {'at H':>8} {'dist':>8}  altitude intervals [km]")
    for f in result.findings:
        status = "INSIDE" if f.inside_band else ("VIOLATED" if f.violated else "ok")
        iv = ", ".join(f"{x / 1000:.1f}–{y / 1000:.1f}" for x, y in f.intervals_m) or DASH
        lines.append(f"{f.ratio_label:>6} {f.precession:>10} {status:>9} {f.closest_rate_rad_s / DEG:7.3f}°/s "
                     f"{f.closest_altitude_m / 1000:6.1f}km {100 * f.closest_distance:7.1f}%  {iv}")
    return "\n".join(lines) + "\n"
