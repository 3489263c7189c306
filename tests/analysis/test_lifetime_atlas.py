"""An atlas's bands in the crossing timeline (analysis/timeline_atlas.py, atlas_file.py, ``--atlas``).

The atlas files here are written by the test from a real scenario (its provenance's effective scenario) with
bands of the measured Fig. 7 shape: the 3/4 reverse band at 300 km in 0.36–0.37 °/s and at 310 km in
0.32–0.33 °/s (tests/analysis/test_atlas.py, the band stepping across altitudes), on a 0.01 °/s grid.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
import yaml
from typer.testing import CliRunner

from cubesat_res.analysis import timeline as tm
from cubesat_res.analysis import timeline_atlas as tla
from cubesat_res.atlas_file import read_atlas_file
from cubesat_res.cli import app
from cubesat_res.config import load_scenario
from cubesat_res.config.overrides import with_overrides
from cubesat_res.errors import ScenarioError
from cubesat_res.models import resonance
from cubesat_res.provenance import scenario_mapping
from cubesat_res.units import deg_to_rad

ROOT = Path(__file__).resolve().parents[2]
SPIN = deg_to_rad(0.345)
BANDS = [  # (altitude km, lo, hi [°/s]) of the 3/4 reverse band
    (300.0, 0.36, 0.37),
    (310.0, 0.32, 0.33),
]


def design(tmp_path: Path, **over) -> Path:
    data = dict(
        name="atlas-timeline",
        satellite=str(ROOT / "configs" / "samsat-218d.yaml"),
        orbit=dict(altitude_km=318.0, inclination_deg=51.6),
        epoch="2026-01-01T00:00:00Z",
        environment=dict(atmosphere=dict(model="ussa76"), orbital_decay=True),
        initial_state=dict(
            alpha_deg=30, psi_deg=0, phi_deg=0, rates_deg_s=dict(x=0.345, y=0, z=0), rates_frame="trajectory"
        ),
        simulation=dict(duration_s=2000, output_step_s=5),
        requirements=dict(spin_deg_s=[0.345, 0.345], altitude_km=[200, 400], margin_pct=0, precession="reverse"),
    )
    data.update(over)
    path = tmp_path / f"{data['name']}.yaml"
    path.write_text(yaml.safe_dump(data), encoding="utf-8")
    return path


def atlas_json(tmp_path: Path, scenario, *, bands=BANDS, altitudes=(300.0, 310.0, 320.0), **over) -> Path:
    doc = dict(
        scenario=scenario.name,
        partial=False,
        grid=dict(altitude_km=list(altitudes), spin_deg_s=[0.30, 0.40], cells=0),
        spin_step_deg_s=0.01,
        bands=[
            dict(altitude_km=h, spin_lo_deg_s=a, spin_hi_deg_s=b, locked_ratio="3/4", precession="reverse")
            for h, a, b in bands
        ],
        provenance=dict(effective_scenario=scenario_mapping(scenario)),
    )
    doc.update(over)
    folder = tmp_path / "atlas-run"
    folder.mkdir(exist_ok=True)
    (folder / "atlas.json").write_text(json.dumps(doc), encoding="utf-8")
    return folder


def omega_a(scenario, h_m):
    sat = scenario.satellite.derived()
    rho = scenario.environment.atmosphere.density_function()(np.asarray(h_m, dtype=float))
    return resonance.omega_a_rad_s(h_m, rho, sat)


def altitude_at(scenario, wa: float) -> float:
    """The altitude [m] where the scenario's ω_a equals ``wa`` (ω_a falls with altitude)."""
    h = np.linspace(250e3, 350e3, 200001)
    return float(np.interp(wa, omega_a(scenario, h)[::-1], h[::-1]))


@pytest.fixture()
def case(tmp_path):
    sc = load_scenario(design(tmp_path))
    return sc, read_atlas_file(atlas_json(tmp_path, sc))


def _atlas_curves(tl, level="profile"):
    return [c for c in tl.for_level(level) if c.source == "atlas"]


def test_the_band_sweeps_the_spin_between_its_two_rows(case):
    """Widened by half the 0.01 °/s step the band is 0.315–0.335 °/s at 310 km and 0.355–0.375 °/s at 300 km,
    moving linearly in ω_a: 0.345 °/s is inside from a quarter to three quarters of the way (f = 0.25 … 0.75)."""
    sc, atlas = case
    res, tl = tm.lifetime_and_timeline(sc, tm.LifetimeOptions(atlas=atlas, precession="reverse"))
    (curve,) = _atlas_curves(tl)
    assert curve.ratio_label == "3/4" and curve.precession == "reverse" and curve.excitable
    (w,) = curve.windows
    w310, w300 = (float(omega_a(sc, np.array([h * 1e3]))[0]) for h in (310.0, 300.0))
    entry = altitude_at(sc, w310 + 0.25 * (w300 - w310))
    leave = altitude_at(sc, w310 + 0.75 * (w300 - w310))
    # the gaps linear in time between the decay's samples (a day, ~0.8 km apart here); measured within 0.1 km
    assert w.start_altitude_m == pytest.approx(entry, abs=200.0)
    assert w.end_altitude_m == pytest.approx(leave, abs=200.0)
    assert 300e3 < w.end_altitude_m < w.start_altitude_m < 310e3
    # the band's edge at the entry is the spin; interpolated between a sample below the spin and one at it: 0.3 %
    assert w.start_rate_rad_s == pytest.approx(SPIN, rel=3e-3)
    # the eq. (29) curves are the same with and without the atlas
    _, plain = tm.lifetime_and_timeline(sc, tm.LifetimeOptions(precession="reverse"))
    eq = [(c.ratio_label, [x.start_s for x in c.windows]) for c in tl.curves if c.source == "eq29"]
    assert eq == [(c.ratio_label, [x.start_s for x in c.windows]) for c in plain.curves]
    assert tl.atlas_source is not None and plain.atlas_source is None


def test_a_band_seen_at_one_row_stands_half_way(tmp_path):
    """Only at 310 km: the band is there for the ω_a from half-way to 320 km to half-way to 300 km, no further."""
    sc = load_scenario(design(tmp_path))
    amap = tla.atlas_map(read_atlas_file(atlas_json(tmp_path, sc, bands=[(310.0, 0.32, 0.33)])), sc)
    (g,) = amap.groups
    wa = omega_a(sc, np.array([300e3, 304e3, 306e3, 310e3, 314e3, 316e3, 320e3]))
    lo, hi = tla.group_along(amap, g, wa)
    w320, w310, w300 = omega_a(sc, np.array([320e3, 310e3, 300e3]))
    inside = (wa >= 0.5 * (w320 + w310)) & (wa <= 0.5 * (w310 + w300))
    assert np.array_equal(np.isfinite(lo), inside)
    assert np.allclose(lo[inside], deg_to_rad(0.315)) and np.allclose(hi[inside], deg_to_rad(0.335))
    # beyond the grid's ends: half a spacing, then nothing
    lo_end, _ = tla.group_along(amap, g, np.array([w320 - 0.6 * (w310 - w320), w300 + 0.6 * (w300 - w310)]))
    assert np.all(np.isnan(lo_end))


def test_a_denser_atmosphere_meets_the_band_higher_up(tmp_path):
    """The band is carried by ω_a, not altitude: at density_scale 1.5 the design meets the atlas's ω_a where
    1.5 ρ(h') = ρ(h) of the atlas, i.e. higher (the atlas made at scale 1; the dense run starts at 340 km so that it
    begins above the band)."""
    sc = load_scenario(design(tmp_path))
    atlas = read_atlas_file(atlas_json(tmp_path, sc))
    dense = with_overrides(sc, {"environment.atmosphere.density_scale": 1.5, "orbit.altitude_km": 340.0})
    _, tl1 = tm.lifetime_and_timeline(sc, tm.LifetimeOptions(atlas=atlas, precession="reverse"))
    _, tl2 = tm.lifetime_and_timeline(dense, tm.LifetimeOptions(atlas=atlas, precession="reverse"))
    h1 = _atlas_curves(tl1)[0].windows[0].start_altitude_m
    h2 = _atlas_curves(tl2)[0].windows[0].start_altitude_m
    w_entry = float(omega_a(sc, np.array([h1]))[0])
    expected = altitude_at(dense, w_entry)
    assert h2 > h1 + 5e3  # ln 1.5 of a density scale height (~40 km here): ~15 km higher
    assert h2 == pytest.approx(expected, abs=300.0)  # sampling, as above, at both ends


def test_the_atlas_must_be_this_designs_finished_atlas(tmp_path):
    sc = load_scenario(design(tmp_path))
    other = with_overrides(sc, {"satellite.mass_kg": 2.0})
    with pytest.raises(ScenarioError, match=r"another satellite \(satellite.mass_kg: 2.0 there, 1.8 here\)"):
        tla.atlas_map(read_atlas_file(atlas_json(tmp_path, other)), sc)
    with pytest.raises(ScenarioError, match="partial atlas"):
        read_atlas_file(atlas_json(tmp_path, sc, partial=True))
    with pytest.raises(ScenarioError, match="at least two altitudes"):
        read_atlas_file(atlas_json(tmp_path, sc, altitudes=(310.0,), bands=[(310.0, 0.32, 0.33)]))
    with pytest.raises(ScenarioError, match="not an altitude of the grid"):
        read_atlas_file(atlas_json(tmp_path, sc, bands=[(305.0, 0.32, 0.33)]))
    with pytest.raises(ScenarioError, match="no such file"):
        read_atlas_file(tmp_path / "nowhere")
    (tmp_path / "x.json").write_text("{}", encoding="utf-8")
    with pytest.raises(ScenarioError, match="not an atlas.json"):
        read_atlas_file(tmp_path / "x.json")


def _one_line_error(r, code=2) -> str:
    assert r.exit_code == code, (r.exit_code, r.stdout, r.stderr)
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in r.stderr, r.stderr
    return lines[0]


def test_lifetime_and_check_take_the_atlas(tmp_path):
    path = design(tmp_path)
    sc = load_scenario(path)
    folder = atlas_json(tmp_path, sc)
    runner = CliRunner()
    r = runner.invoke(app, ["lifetime", str(path), "--atlas", str(folder), "-f", "json"])
    assert r.exit_code == 0, r.stderr
    doc = json.loads(r.stdout)["timeline"]
    assert doc["atlas"] == str(folder / "atlas.json")
    atlas_rows = [w for w in doc["windows"] if w["source"] == "atlas"]
    assert [(w["ratio"], w["precession"]) for w in atlas_rows] == [("3/4", "reverse")]
    assert 300.0 < atlas_rows[0]["entry_altitude_km"] < 310.0
    r = runner.invoke(app, ["lifetime", str(path), "--atlas", str(folder)])
    assert r.exit_code == 0 and "atlas" in r.stdout and "3/4" in r.stdout
    # the gate: the atlas band fails the design; the text, JSON and JUnit say so, exit 1
    junit = tmp_path / "junit.xml"
    r = runner.invoke(app, ["check", str(path), "--lifetime", "--atlas", str(folder), "--junit-xml", str(junit)])
    assert r.exit_code == 1, (r.stdout, r.stderr)
    assert "the atlas's 3/4 band (reverse precession) comes within the 0 % margin" in r.stdout
    assert "the atlas's 3/4 band" in junit.read_text(encoding="utf-8")
    # without the atlas the same design fails on eq. (29)'s 3/4 reverse curve only (no atlas word)
    r = runner.invoke(app, ["check", str(path), "--lifetime"])
    assert "atlas" not in r.stdout
    # errors: a one-line exit 2 naming the flag or the file
    msg = _one_line_error(runner.invoke(app, ["check", str(path), "--atlas", str(folder)]))
    assert "--atlas: only with --until or --lifetime" in msg
    msg = _one_line_error(runner.invoke(app, ["lifetime", str(path), "--atlas", str(tmp_path / "none")]))
    assert "none" in msg and "no such file" in msg
    nospin = design(tmp_path, name="nospin", requirements=None)
    msg = _one_line_error(runner.invoke(app, ["lifetime", str(nospin), "--atlas", str(folder)]))
    assert "--atlas: the timeline needs a spin band" in msg


def test_an_unstable_design_with_an_atlas_fails_on_stability_not_on_the_atlas(tmp_path):
    """Δx < 0 (centre of mass behind the centre of pressure): `check --lifetime --atlas` gives the stability
    failure (exit 1, the verdict), not an input error about the atlas (exit 2)."""
    import yaml as _yaml

    sat = _yaml.safe_load((ROOT / "configs" / "samsat-218d.yaml").read_text(encoding="utf-8"))
    sat["com_offset_m"]["x"] = -0.01
    (tmp_path / "aft-sat.yaml").write_text(_yaml.safe_dump(sat), encoding="utf-8")
    path = design(tmp_path, name="aft", satellite=str(tmp_path / "aft-sat.yaml"))
    sc = load_scenario(path)
    folder = atlas_json(tmp_path, sc)
    r = CliRunner().invoke(app, ["check", str(path), "--lifetime", "--atlas", str(folder), "-f", "json"])
    assert r.exit_code == 1, (r.stdout, r.stderr)
    doc = json.loads(r.stdout)
    assert doc["passed"] is False
