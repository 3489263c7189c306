"""Domain errors are structured (source file, field, allowed values, message) and rendered to one line."""

from __future__ import annotations

import pickle

import pytest

from cubesat_res.errors import InfeasibleError, ParameterError, ScenarioError, attach_source, param


def test_the_parts_render_as_one_line_and_survive_a_process_boundary():
    exc = ScenarioError(
        "must be in 150..1000 km, got 90", source="sat.yaml", field="orbit.altitude_km", allowed="150..1000"
    )
    assert str(exc) == "sat.yaml: orbit.altitude_km: must be in 150..1000 km, got 90"
    assert exc.render(source="") == "orbit.altitude_km: must be in 150..1000 km, got 90"
    back = pickle.loads(pickle.dumps(exc))  # an ensemble worker's error reaches the parent whole
    assert (type(back), back.source, back.field, back.allowed, str(back)) == (
        ScenarioError,
        "sat.yaml",
        "orbit.altitude_km",
        "150..1000",
        str(exc),
    )


def test_parameters_are_spelled_by_the_caller_in_the_field_and_the_message():
    exc = ParameterError(f"must be > 0 s (or give {param('samples')})", source="mc.yaml", field=param("duration_s"))
    assert str(exc) == "mc.yaml: duration_s: must be > 0 s (or give samples)"
    assert (
        exc.render({"duration_s": "--duration", "samples": "--samples"})
        == "mc.yaml: --duration: must be > 0 s (or give --samples)"
    )
    assert exc.parameters == ("samples",)


def test_a_pipeline_attributes_an_error_about_the_scenario_to_its_file():
    with pytest.raises(InfeasibleError) as info, attach_source("demo", "scenarios/demo.yaml"):
        raise InfeasibleError("inverse dynamics: no duration keeps |u| <= 1e-05 N m", source="demo")
    assert str(info.value) == "scenarios/demo.yaml: inverse dynamics: no duration keeps |u| <= 1e-05 N m"
    with pytest.raises(ScenarioError) as other, attach_source("demo", "scenarios/demo.yaml"):
        raise ScenarioError("x", source="another")
    assert other.value.source == "another"


def test_a_validation_error_names_file_field_and_allowed_keys(tmp_path):
    from cubesat_res.config import load_scenario

    path = tmp_path / "s.yaml"
    path.write_text("name: s\nsatellite: {mass_kg: 2}\norbit: {altitude_km: 300, bogus: 1}\n", encoding="utf-8")
    with pytest.raises(ScenarioError) as info:
        load_scenario(path)
    exc = info.value
    assert exc.source == str(path) and exc.field == "orbit.bogus" and exc.allowed and "altitude_km" in exc.allowed
    assert str(exc).startswith(f"{path}: orbit.bogus: unknown key")
