"""``lifetime``: the decays and the crossing timeline as text, CSV and JSON (dates in UTC, altitudes in km, rates
in °/s)."""

from __future__ import annotations

import csv
import io
import math
from typing import Any, Optional

from cubesat_res.analysis.lifetime import DecayRun, LifetimeResult, date_of
from cubesat_res.analysis.timeline import TimelineResult
from cubesat_res.outputs.files import dumps_json
from cubesat_res.outputs.reports.verdict import verdict_lines
from cubesat_res.units import rad_to_deg

_DAY_S = 86400.0
_YEAR_S = 365.25 * _DAY_S


def _date(res: LifetimeResult, t_s: Optional[float]) -> str:
    return "—" if t_s is None else date_of(res.epoch_utc, t_s).strftime("%Y-%m-%d")


def _iso(res: LifetimeResult, t_s: Optional[float]) -> Optional[str]:
    return None if t_s is None else date_of(res.epoch_utc, t_s).strftime("%Y-%m-%dT%H:%M:%SZ")


def _atmosphere(res: LifetimeResult) -> str:
    a = res.atmosphere
    if res.mode == "profile":
        return f"{a['model']} (a profile of altitude alone: no solar cycle)"
    if res.mode == "fixed":
        return f"nrlmsis along the orbit, revolution mean, F10.7 = {a['f107']:g}, F10.7a = {a['f107a']:g}, Ap = {a['ap']:g}"
    sc = a["solar_cycle"]
    return f"nrlmsis along the orbit, revolution mean, solar-cycle table: {sc['table']}"


def _run_row(res: LifetimeResult, r: DecayRun) -> dict[str, Any]:
    return {
        "level": r.level,
        "percentile": r.percentile,
        "reached_floor": r.reached_floor,
        "lifetime_days": None if r.lifetime_s is None else round(r.lifetime_s / _DAY_S, 2),
        "lifetime_years": None if r.lifetime_s is None else round(r.lifetime_s / _YEAR_S, 3),
        "reentry_utc": _iso(res, r.lifetime_s),
        "final_altitude_km": round(float(r.altitude_m[-1]) / 1e3, 3),
    }


def lifetime_header(res: LifetimeResult) -> str:
    return (
        f"Orbit lifetime — {res.satellite}, from {res.initial_altitude_m / 1e3:.1f} km on "
        f"{res.epoch_utc.strftime('%Y-%m-%d %H:%M UTC')} to {res.floor_altitude_m / 1e3:g} km "
        f"(orbit-only decay, Barinova et al. 2021 eq. (12))\n"
        f"σ = c0 S̃ S / m = {res.sigma_m2_kg:.5g} m²/kg (attitude {res.attitude}); atmosphere {_atmosphere(res)}"
    )


def lifetime_text(res: LifetimeResult, tl: Optional[TimelineResult] = None) -> str:
    """The decay table (one row per level) and, with a timeline, the first entry of each curve into the margin."""
    lines = [lifetime_header(res), "", f"{'level':<8} {'lifetime [days]':>15} {'[years]':>8}  re-entry (UTC)"]
    for r in res.runs:
        if r.lifetime_s is None:
            years = res.max_duration_s / _YEAR_S
            lines.append(
                f"{r.level:<8} {'> ' + format(years * 365.25, '.0f'):>15} {'':>8}  "
                f"not reached: {r.altitude_m[-1] / 1e3:.1f} km after {years:g} years"
            )
        else:
            lines.append(
                f"{r.level:<8} {r.lifetime_s / _DAY_S:>15.1f} {r.lifetime_s / _YEAR_S:>8.2f}  {_date(res, r.lifetime_s)}"
            )
    if tl is not None:
        lines += ["", timeline_text(tl)]
    return "\n".join(lines)


def timeline_text(tl: TimelineResult) -> str:
    """Per curve (sorted by the gate level's first entry), the date and altitude it comes within the margin."""
    res = tl.lifetime
    lo, hi = (rad_to_deg(x) for x in tl.spin_rad_s)
    band = f"{lo:g} °/s" if lo == hi else f"{lo:g}–{hi:g} °/s"
    which = "every curve of eq. (29)" if tl.all_curves else "the excitable curves of eq. (29)"
    if tl.atlas_source is not None:
        which += f" and the bands of {tl.atlas_source} (atlas)"
    head = f"Crossing timeline: {which} within {tl.margin * 100:g} % of the spin band {band} (date UTC, altitude [km])"
    levels = [r.level for r in res.runs]
    gate = res.gate_run.level
    order = {}
    for c in tl.curves:
        key = (c.ratio_label, c.precession, c.source)
        first = c.first
        if c.level == gate:
            value = c.ratio_value if math.isfinite(c.ratio_value) else 0.0
            order[key] = (first.start_s if first is not None else float("inf"), -value, c.source)
    rows = sorted(order, key=lambda k: order[k])
    by = {(c.ratio_label, c.precession, c.source, c.level): c for c in tl.curves}
    cols = "".join(f"  {lv + ' entry':<23}" for lv in levels)
    src = tl.atlas_source is not None
    rw = 8 if src else 6  # "unlocked" (an atlas's bands) needs 8
    lines = [head, f"{'ratio':>{rw}} {'precession':<10}" + (f" {'source':<6}" if src else "") + cols]
    for label, prec, source in rows:
        cells = []
        for lv in levels:
            got = by.get((label, prec, source, lv))
            w = got.first if got is not None else None
            if w is None:
                cells.append(f"  {'—':<23}")
            else:
                mark = " (at start)" if w.at_start else ""
                cells.append(f"  {_date(res, w.start_s) + f' {w.start_altitude_m / 1e3:.1f}{mark}':<23}")
        star = "*" if tl.all_curves and by[(label, prec, source, gate)].excitable else ""
        where = f" {source:<6}" if src else ""
        lines.append(f"{label + star:>{rw}} {prec or '—':<10}{where}{''.join(cells)}")
    if not any(c.windows for c in tl.curves):
        lines.append("no curve comes within the margin before the end of the run, at any level")
    elif all(order[k][0] == float("inf") for k in rows):
        lines.append(f"no curve comes within the margin before the end of the {gate} run (other levels above)")
    if tl.all_curves:
        lines.append("* excitable: the design has one of the ratio's causes")
    return "\n".join(x.rstrip() for x in lines)


def check_timeline_text(result, verdict, tl: TimelineResult, horizon: str) -> str:
    """``check --until`` / ``--lifetime``: the settings, the verdict lines, the decays and the timeline."""
    lo, hi = (rad_to_deg(x) for x in result.spin_rad_s)
    a, b = (x / 1000.0 for x in result.altitude_m)
    lines = [
        f"{result.satellite}: spin {lo:g}–{hi:g} °/s, altitude {a:g}–{b:g} km, "
        f"precession {'+'.join(result.precessions)}, margin {100 * result.margin:g} %, until {horizon} "
        f"(the curves judged while the decaying orbit is within {a:g}–{b:g} km)",
        *verdict_lines(verdict),
        "",
        lifetime_text(tl.lifetime, tl),
    ]
    return "\n".join(lines) + "\n"


def _windows(tl: TimelineResult) -> list[dict[str, Any]]:
    res = tl.lifetime
    out = []
    for c in tl.curves:
        for w in c.windows:
            out.append(
                {
                    "level": c.level,
                    "ratio": c.ratio_label,
                    "source": c.source,
                    "k_res_value": c.ratio_value if math.isfinite(c.ratio_value) else None,
                    "precession": c.precession,
                    "excitable": c.excitable,
                    "causes": list(c.causes),
                    "entry_utc": _iso(res, w.start_s),
                    "entry_days": round(w.start_s / _DAY_S, 3),
                    "entry_altitude_km": round(w.start_altitude_m / 1e3, 3),
                    "entry_rate_deg_s": round(float(rad_to_deg(w.start_rate_rad_s)), 5),
                    "exit_utc": _iso(res, w.end_s),
                    "exit_altitude_km": round(w.end_altitude_m / 1e3, 3),
                    "at_start": w.at_start,
                }
            )
    return sorted(out, key=lambda x: (x["level"], x["entry_days"]))


def lifetime_dict(res: LifetimeResult, tl: Optional[TimelineResult] = None) -> dict[str, Any]:
    doc: dict[str, Any] = {
        "satellite": res.satellite,
        "epoch_utc": res.epoch_utc.strftime("%Y-%m-%dT%H:%M:%SZ"),
        "initial_altitude_km": round(res.initial_altitude_m / 1e3, 4),
        "floor_altitude_km": res.floor_altitude_m / 1e3,
        "sigma_m2_kg": res.sigma_m2_kg,
        "attitude": res.attitude,
        "density_mode": res.mode,
        "atmosphere": res.atmosphere,
        "runs": [_run_row(res, r) for r in res.runs],
    }
    if tl is not None:
        doc["timeline"] = {
            "spin_band_deg_s": [float(rad_to_deg(x)) for x in tl.spin_rad_s],
            "margin_pct": tl.margin * 100.0,
            "precessions": list(tl.precessions),
            "all_curves": tl.all_curves,
            "atlas": tl.atlas_source,
            "windows": _windows(tl),
        }
    return doc


def lifetime_json(res: LifetimeResult, tl: Optional[TimelineResult] = None) -> str:
    return dumps_json(lifetime_dict(res, tl))


def lifetime_csv(res: LifetimeResult, tl: Optional[TimelineResult] = None) -> str:
    """One row per run (``kind`` = lifetime) and, with a timeline, one per window of a curve (``kind`` = crossing)."""
    buf = io.StringIO()
    fields = [
        "kind",
        "level",
        "lifetime_days",
        "reentry_utc",
        "ratio",
        "precession",
        "excitable",
        "entry_utc",
        "entry_altitude_km",
        "exit_utc",
        "exit_altitude_km",
        "source",
    ]
    w = csv.DictWriter(buf, fieldnames=fields, lineterminator="\n", extrasaction="ignore")
    w.writeheader()
    for r in res.runs:
        row = _run_row(res, r)
        w.writerow({"kind": "lifetime", **{k: ("" if v is None else v) for k, v in row.items()}})
    if tl is not None:
        for x in _windows(tl):
            w.writerow({"kind": "crossing", **x})
    return buf.getvalue()
