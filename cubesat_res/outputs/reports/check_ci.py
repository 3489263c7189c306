"""``check`` for CI systems: JUnit XML (``--junit-xml``) and GitHub Actions annotations (``--format github``).

A gate becomes test cases, one per requirement the method checks: for ``formula`` one per precession type
of the spin band (per solar-activity level with ``--activity``), for ``monte-carlo`` the P(violation) limit,
for ``atlas`` one per altitude row of cells over the widened spin band. Each violation is a ``<failure>``
of its case (a critical curve within the margin, a probability bound above the limit, a band of resonant
cells) with the margin and the curve. The XML follows the JUnit schema that Jenkins, GitLab and GitHub
readers accept (``testsuites`` / ``testsuite`` / ``testcase`` / ``failure``, counts as attributes).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Iterable, Optional, Sequence

_DEG = 180.0 / math.pi


@dataclass(frozen=True)
class GateCase:
    """One test case: ``requirement`` is the dotted field of the design file it checks (for its line);
    ``failures`` one (message, details) per violation (none: the case passed)."""

    name: str
    classname: str
    requirement: str
    failures: tuple[tuple[str, str], ...] = ()

    @property
    def passed(self) -> bool:
        return not self.failures


def _pct(x: float) -> str:
    return f"{x * 100:.3g} %"


def formula_cases(result, level: Optional[str] = None) -> list[GateCase]:
    """One case per precession type of a :class:`~cubesat_res.analysis.check.CheckResult`; a failure per curve
    within the margin of the spin band."""
    lo, hi = (x * _DEG for x in result.spin_rad_s)
    band = f"spin band {lo:g}–{hi:g} °/s"
    at = f" at {level} solar activity" if level else ""
    cases = []
    for prec in result.precessions:
        failures = []
        for f in result.violations:
            if f.precession != prec:
                continue
            where = "inside the spin band" if f.inside_band else f"{_pct(f.closest_distance)} from the spin band"
            message = (
                f"ratio {f.ratio_label} ({f.precession} precession) comes within the {_pct(result.margin)} "
                f"margin: {where} at {f.closest_altitude_m / 1e3:.1f} km "
                f"(critical rate {f.closest_rate_rad_s * _DEG:.4g} °/s, eq. (29))"
            )
            spans = ", ".join(f"{a / 1e3:.1f}–{b / 1e3:.1f} km" for a, b in f.intervals_m)
            details = (
                f"curve: ratio {f.ratio_label}, {f.precession} precession, causes {', '.join(f.causes) or '-'}\n"
                f"margin required: {_pct(result.margin)}; closest distance: {_pct(f.closest_distance)}\n"
                f"violated over: {spans}"
            )
            failures.append((message, details))
        cases.append(
            GateCase(
                f"{band} x {prec} precession{at}",
                f"check.formula.{result.satellite}",
                "requirements.spin_deg_s",
                tuple(failures),
            )
        )
    return cases


def probability_case(verdict, satellite: str) -> GateCase:
    """The P(violation) limit of ``check --method monte-carlo`` (a
    :class:`~cubesat_res.analysis.check.ProbabilityCheck`)."""
    lo, hi = verdict.ci95
    failures: tuple[tuple[str, str], ...] = ()
    if not verdict.passed:
        message = (
            f"P(violation) = {verdict.p_violation:.4g}: the upper 95 % bound {hi:.4g} exceeds the limit "
            f"{verdict.max_probability:g}"
            if verdict.valid
            else "no valid sample"
        )
        failures = (
            (
                message,
                f"Wilson 95 % interval [{lo:.4g}, {hi:.4g}]; {verdict.violated} violated of "
                f"{verdict.valid} valid samples ({verdict.samples} run)",
            ),
        )
    return GateCase(
        f"P(violation) <= {verdict.max_probability:g}",
        f"check.monte-carlo.{satellite}",
        "requirements.max_violation_probability",
        failures,
    )


def atlas_cases(result) -> list[GateCase]:
    """One case per altitude row of an :class:`~cubesat_res.analysis.atlas_map.AtlasResult`; a failure per band of
    resonant cells with its locked ratio."""
    plan = result.plan
    s_lo, s_hi = plan.spins_deg_s[0], plan.spins_deg_s[-1]
    cases = []
    for h_km, h_m in zip(plan.altitudes_km, plan.altitudes_m):
        failures = []
        for b in result.bands:
            if not math.isclose(b.altitude_m, float(h_m), rel_tol=0.0, abs_tol=1e-6):
                continue
            curve = f"ratio {b.ratio} ({b.precession} precession)" if b.ratio else "no locked ratio"
            eq29 = f", eq. (29) rate {b.eq29_rate_rad_s * _DEG:.4g} °/s" if math.isfinite(b.eq29_rate_rad_s) else ""
            message = (
                f"{b.cells} resonant cell(s) at {h_km:g} km, spin {b.spin_lo_rad_s * _DEG:.4g}–"
                f"{b.spin_hi_rad_s * _DEG:.4g} °/s: {curve}"
            )
            details = (
                f"curve: {curve}{eq29}\npeak α growth {b.peak_growth_rad * _DEG:.3g}° at "
                f"{b.peak_spin_rad_s * _DEG:.4g} °/s (resonant above {plan.growth_rad * _DEG:g}°)"
            )
            failures.append((message, details))
        cases.append(
            GateCase(
                f"altitude {h_km:g} km x spin {s_lo:g}–{s_hi:g} °/s",
                f"check.atlas.{plan.name}",
                "requirements.spin_deg_s",
                tuple(failures),
            )
        )
    return cases


def junit_xml(
    suite: str,
    cases: Sequence[GateCase],
    *,
    file: str,
    lines: dict[str, int],
    time_s: float = 0.0,
    properties: Iterable[tuple[str, str]] = (),
) -> str:
    """The cases as a JUnit XML document: one ``<testsuite>`` in ``<testsuites>``, ``file``/``line`` on each case."""
    import xml.etree.ElementTree as ET

    failed = sum(not c.passed for c in cases)
    counts = dict(tests=str(len(cases)), failures=str(failed), errors="0", time=f"{time_s:.3f}")
    root = ET.Element("testsuites", dict(name="cubesat-res check", **counts))
    ts = ET.SubElement(root, "testsuite", dict(name=suite, skipped="0", **counts))
    props = ET.SubElement(ts, "properties")
    for name, value in properties:
        ET.SubElement(props, "property", name=name, value=value)
    for c in cases:
        attrs = dict(name=c.name, classname=c.classname, file=file, time="0")
        if c.requirement in lines:
            attrs["line"] = str(lines[c.requirement])
        tc = ET.SubElement(ts, "testcase", attrs)
        for message, details in c.failures:
            ET.SubElement(tc, "failure", message=message, type="resonance-margin").text = details
    ET.indent(root)
    return '<?xml version="1.0" encoding="UTF-8"?>\n' + ET.tostring(root, encoding="unicode") + "\n"


def _escape_data(text: str) -> str:
    return text.replace("%", "%25").replace("\r", "%0D").replace("\n", "%0A")


def _escape_property(text: str) -> str:
    return _escape_data(text).replace(":", "%3A").replace(",", "%2C")


def github_annotations(cases: Sequence[GateCase], *, file: str, lines: dict[str, int]) -> str:
    """GitHub Actions workflow commands: an ``::error`` per failure at the line of its requirement, or one
    ``::notice`` when every case passed."""
    out = []
    for c in cases:
        where = f"file={_escape_property(file)}"
        if c.requirement in lines:
            where += f",line={lines[c.requirement]}"
        for message, _ in c.failures:
            out.append(
                f"::error {where},title={_escape_property('cubesat-res check: ' + c.name)}::{_escape_data(message)}"
            )
    if not out:
        line = min(lines.values(), default=None)
        where = f"file={_escape_property(file)}" + (f",line={line}" if line is not None else "")
        out.append(f"::notice {where},title=cubesat-res check::{len(cases)} requirement(s) pass")
    return "\n".join(out)
