"""Every number of docs/validation.md's run tables, recomputed and compared at its printed precision.

The paper's simulated cases (Barinova et al. 2021, Figs 4, 7–10: end altitude, first-period α max, onset,
α max, the flagged resonances), the Fig. 7 density sensitivity, the planar model (T appendix A), the passive
damping design, B-dot detumbling and relay rows (Belokonov & Kramlikh 2022). The values are this project's
own results, printed in the docs; the tolerance is half a unit in the last printed digit (a change of the
model that moves a printed digit fails here, and the docs must be regenerated with
``python tools/validation_report.py``, whose functions compute them). The critical-rate and reorientation
tables are checked by tests/test_docs.py.
"""

from __future__ import annotations

import functools
import re
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
DOC = (ROOT / "docs" / "validation.md").read_text(encoding="utf-8")

sys.path.insert(0, str(ROOT / "tools"))
import validation_report as vr  # noqa: E402

pytestmark = pytest.mark.slow  # ≈ 40 s with a warm numba cache (≈ 40 runs); CI runs it

_NUM = r"[-+−]?\d[\d ]*(?:\.\d+)?(?:e[-+−]?\d+)?"


def _numbers(cell: str) -> list[str]:
    """Every number printed in a cell, thousands spaces removed ('86 400' -> '86400'), minus normalised."""
    return [m.replace(" ", "").replace("−", "-") for m in re.findall(_NUM, cell.replace("\u2212", "-"), re.I)]


def _half_unit(printed: str) -> float:
    mant, _, exp = printed.lower().partition("e")
    decimals = len(mant.split(".")[1]) if "." in mant else 0
    return 0.5 * 10.0 ** (-decimals) * (10.0 ** int(exp) if exp else 1.0)


def assert_printed(value: float, printed: str, what: str) -> None:
    """``value`` rounds to ``printed`` (half a unit in its last digit; 1e-9 relative for the float round-off)."""
    p = float(printed)
    assert abs(value - p) <= _half_unit(printed) * (1 + 1e-9) + 1e-12 * abs(p), (
        f"{what}: computed {value!r}, printed {printed}"
    )


def _table(header_start: str) -> list[list[str]]:
    lines = DOC.splitlines()
    i = next(k for k, line in enumerate(lines) if line.startswith(header_start))
    rows = []
    for line in lines[i + 2 :]:
        if not line.startswith("|"):
            break
        rows.append([c.strip() for c in re.split(r"(?<!\\)\|", line.strip())[1:-1]])
    assert rows
    return rows


def _sentence(pattern: str) -> re.Match:
    m = re.search(pattern, " ".join(DOC.split()))
    assert m, f"docs/validation.md no longer says {pattern!r}"
    return m


def _name(cell: str) -> str:
    return re.search(r"`([^`]+)`", cell).group(1)


@functools.lru_cache(maxsize=None)
def _case(name: str, density_factor: float = 1.0):
    return vr.run_case(name, density_factor)


@functools.lru_cache(maxsize=None)
def _damp(name: str, design: bool = False) -> dict:
    return vr.damp_summary(name, design)


# ------------------------------------------------------------------------------------------
# the paper's simulated cases
# ------------------------------------------------------------------------------------------
FIGS_HEADER = "| scenario | H [km] | duration [s] | first-period α max | onset [s] | α max | flagged |"


def _flagged(cell: str) -> list[tuple]:
    """(t [s], ratio, precession, excitable) of the events a 'flagged' cell lists ('—': none). Two forms:
    '1 895 s, 0 direct' and '1 785 s 3/4, 3 570 s 2/3 (not excitable), … (reverse)'."""
    if cell in ("—", "-"):
        return []
    common = re.search(r"\((direct|reverse)\)\s*$", cell)
    items = re.findall(r"(\d[\d ]*) s,? ([-−]?\d+(?:/\d+)?)( direct| reverse)?( \(not excitable\))?", cell)
    assert items, cell
    return [
        (float(t.replace(" ", "")), ratio.replace("−", "-"), (prec.strip() or common.group(1)), not ne)
        for t, ratio, prec, ne in items
    ]


def test_every_paper_case_of_the_table_is_checked():
    assert sorted(_name(r[0]) for r in _table(FIGS_HEADER)) == sorted(vr.FIG_SCENARIOS)


@pytest.mark.parametrize("name", vr.FIG_SCENARIOS)
def test_paper_case_row(name):
    row = next(r for r in _table(FIGS_HEADER) if _name(r[0]) == name)
    _, h_cell, dur_cell, ref_cell, onset_cell, amax_cell, flagged_cell = row[:7]
    r = _case(name)
    t_on, ref = vr.onset_s(r)
    h = _numbers(h_cell)
    assert_printed(r.altitude_m[0] / 1e3, h[0], f"{name}: start altitude")
    assert_printed(r.altitude_m[-1] / 1e3, h[-1], f"{name}: end altitude")  # '319' for a fixed altitude
    assert_printed(r.t_end_s, _numbers(dur_cell)[0], f"{name}: duration")
    assert_printed(ref, _numbers(ref_cell)[0], f"{name}: first-period α max")
    if onset_cell == "none":
        assert t_on != t_on, f"{name}: onset at {t_on} s, printed none"  # NaN
    else:
        assert_printed(t_on, _numbers(onset_cell)[0], f"{name}: onset")
    assert_printed(vr.rad_to_deg(r.alpha_max_rad), _numbers(amax_cell)[0], f"{name}: α max")
    events = [(e.t_s, e.label, e.precession, bool(e.excitable)) for e in r.detection.events]
    printed = _flagged(flagged_cell)
    assert [(e[1], e[2], e[3]) for e in events] == [(p[1], p[2], p[3]) for p in printed], name
    for e, p in zip(events, printed):
        assert_printed(e[0], f"{p[0]:.0f}", f"{name}: event {p[1]} start")


def test_fig07_alpha_max_milestones():
    m = _sentence(
        r"In the Fig\. 7 decay run α max reaches ([\d.]+)° by 2 ks, ([\d.]+)° by 5 ks and ([\d.]+)° by "
        r"10 ks"
    )
    r = _case("fig07-reverse-3-4")
    for printed, t in zip(m.groups(), (2000.0, 5000.0, 10000.0)):
        assert_printed(vr.alpha_max_by_deg(r, t), printed, f"Fig. 7 α max by {t:g} s")


DENSITY_HEADER = "| density × | ω_x,kr at 312.5 km [°/s] |"


@pytest.mark.parametrize("factor", vr.DENSITY_FACTORS)
def test_density_sensitivity_row(factor):
    row = next(r for r in _table(DENSITY_HEADER) if float(r[0]) == factor)
    sat = vr.samsat()
    assert_printed(vr.critical_rate_deg_s(sat, "3/4", "reverse", 312.5, factor), row[1], f"×{factor} rate 312.5 km")
    assert_printed(vr.critical_rate_deg_s(sat, "3/4", "reverse", 311.0, factor), row[2], f"×{factor} rate 311 km")
    decay, fixed = _case("fig07-reverse-3-4", factor), _case("fig07-reverse-3-4-fixed", factor)
    for result, cell, what in ((decay, row[3], "onset decay"), (fixed, row[4], "onset fixed")):
        t_on = vr.onset_s(result)[0]
        if cell == "none":
            assert t_on != t_on, f"×{factor} {what}: {t_on} s, printed none"
        else:
            assert_printed(t_on, _numbers(cell)[0], f"×{factor} {what}")
    assert_printed(vr.rad_to_deg(decay.alpha_max_rad), _numbers(row[5])[0], f"×{factor} α max decay")
    assert_printed(vr.rad_to_deg(fixed.alpha_max_rad), _numbers(row[6])[0], f"×{factor} α max fixed")


def test_density_table_covers_every_factor():
    assert [float(r[0]) for r in _table(DENSITY_HEADER)] == list(vr.DENSITY_FACTORS)


# ------------------------------------------------------------------------------------------
# textbook cases: planar model, passive design, B-dot, relay
# ------------------------------------------------------------------------------------------
def test_planar_model_numbers():
    m = _sentence(
        r"the balancing angle is ([\d.]+)° \(T: ≈ 62–63°\), stiffness ([\d.e-]+) s⁻², frequency ([\d.]+) rad/s"
    )
    s = vr.planar_summary()
    well = next(e for e in s["equilibria"] if e["kind"] == "balancing")
    assert_printed(s["balancing_angle_deg"], m.group(1), "balancing angle")
    assert_printed(well["stiffness_per_s2"], m.group(2), "stiffness")
    assert_printed(well["frequency_rad_s"], m.group(3), "frequency")


PASSIVE_HEADER = "| scenario | equilibrium, Δk [1/s²] | T [s] | designed k_d [1/s] |"


@pytest.mark.parametrize("name", vr.PASSIVE_SCENARIOS)
def test_passive_design_row(name):
    row = next(r for r in _table(PASSIVE_HEADER) if _name(r[0]) == name)
    s = _damp(name, True)
    eq, stiff = _numbers(row[1])
    assert_printed(s["equilibrium_deg"], eq, f"{name}: equilibrium")
    assert_printed(s["stiffness_per_s2"], stiff, f"{name}: stiffness")
    assert_printed(s["duration_s"], _numbers(row[2])[0], f"{name}: T")
    assert_printed(s["damping_per_s"], _numbers(row[3])[0], f"{name}: designed k_d")
    angle, rate = _numbers(row[5])
    assert_printed(s["final_angle_amplitude_deg"], angle, f"{name}: amplitude")
    assert_printed(s["final_rate_amplitude_deg_s"], rate, f"{name}: rate amplitude")
    assert row[6].startswith("yes" if s["target_met"] else "no"), (name, row[6], s["target_met"])
    if not s["target_met"]:
        assert_printed(100 * (s["angle_ratio_to_target"] - 1), _numbers(row[6])[0], f"{name}: % over")


def test_passive_design_prose():
    m = _sentence(r"The 16-orbit value is within (\d+)–(\d+) % of the textbook's 5\.58e-5")
    pct = sorted(100 * (_damp(n, True)["damping_per_s"] / 5.58e-5 - 1) for n in vr.PASSIVE_SCENARIOS if "16" in n)
    assert_printed(pct[0], m.group(1), "16-orbit k_d, smallest difference from the textbook")
    assert_printed(pct[-1], m.group(2), "16-orbit k_d, largest difference from the textbook")
    m = _sentence(r"should roughly double \(([\d.e-]+) → ([\d.e-]+)\)")
    assert_printed(_damp("damp-passive-high-16orbits", True)["damping_per_s"], m.group(1), "high 16-orbit k_d")
    assert_printed(_damp("damp-passive-high-8orbits", True)["damping_per_s"], m.group(2), "high 8-orbit k_d")
    m = _sentence(r"With 0\.9·k_d the target is missed \(high orbit, 16 orbits: ([\d.]+)°\)")
    check = _damp("damp-passive-high-16orbits", True)["reduced_check"]
    assert check["target_met"] is False
    assert_printed(check["final_angle_amplitude_deg"], m.group(1), "0.9 k_d amplitude")


BDOT_HEADER = "| model | inclination | to 1 °/s | to 0.5 °/s | to 0.1 °/s | to 0.005 °/s | final rate (12 ks) |"


def _time_cell(value, cell: str, what: str) -> None:
    if cell == "":
        return  # not printed
    if cell in ("—", "not reached"):
        assert value is None, f"{what}: {value} s, printed {cell}"
        return
    assert value is not None, f"{what}: not reached, printed {cell}"
    assert_printed(value, _numbers(cell)[0], what)


def test_bdot_rows():
    s = _damp(vr.BDOT_SCENARIO)
    by_incl = {round(x["inclination_deg"], 6): x for x in s["inclinations"]}
    rows = _table(BDOT_HEADER)
    assert len(rows) == 9
    for model, incl_cell, *cells in rows:
        x = by_incl[round(float(_numbers(incl_cell)[0]), 6)]
        what = f"B-dot {model} {incl_cell}"
        if model.startswith("spatial"):
            m, target, final = x["spatial_milestones_s"], x["spatial_time_to_target_s"], x["spatial_final_rate_deg_s"]
        else:
            target, final = x["planar_time_to_target_s"], x["planar_final_rate_deg_s"]
            m = s["planar_textbook_model"]["milestones_s"] if cells[0] else {}
            if cells[0]:
                assert x["inclination_deg"] == pytest.approx(s["inclination_deg"])  # milestones: the scenario's
        for key, cell in zip(("1", "0.5", "0.1"), cells[:3]):
            _time_cell(m.get(key), cell, f"{what} to {key} °/s")
        _time_cell(target, cells[3], f"{what} to 0.005 °/s")
        assert_printed(final, _numbers(cells[4])[0], f"{what} final rate")


def test_bdot_design_and_relay_numbers():
    m = _sentence(r"finds \$k\$ = ([\d ]+) for 0\.5 °/s within ([\d ]+) s \(reached at ([\d ]+) s\)")
    d = _damp(vr.BDOT_DESIGN_SCENARIO, True)
    assert d["target_met"] is True
    assert_printed(d["gain"], m.group(1).replace(" ", ""), "B-dot designed gain")
    assert_printed(d["target"]["time_s"], m.group(2).replace(" ", ""), "B-dot design target time")
    assert_printed(d["time_to_target_s"], m.group(3).replace(" ", ""), "B-dot design time to target")
    m = _sentence(
        r"\$M\$ = ([\d.e-]+) N·m \(twice the peak gravity-gradient torque\), (\d+) switches, a sliding "
        r"mode, target box entered after ([\d .]+) s"
    )
    r = _damp(vr.RELAY_SCENARIO)
    assert_printed(r["max_torque_Nm"], m.group(1), "relay M")
    assert r["switches"] == int(m.group(2)) and r["sliding_mode"] is True
    assert_printed(r["time_to_target_s"], m.group(3).replace(" ", ""), "relay time to the target box")
