"""The shipped Foxglove layout plots fields that ``simulate``'s MCAP really has, in its frames."""

from __future__ import annotations

import json
from importlib import resources

from cubesat_res.outputs.mcap_simulate import RESONANCE_SCHEMA, STATE_SCHEMA

TOPIC_SCHEMAS = {"/state": STATE_SCHEMA, "/resonance": RESONANCE_SCHEMA}


def _layout() -> dict:
    return json.loads(resources.files("cubesat_res").joinpath("data/foxglove/simulate-layout.json").read_text("utf-8"))


def _field_exists(schema: dict, dotted: str) -> bool:
    node = schema
    for part in dotted.split("."):
        props = node.get("properties", {})
        if part not in props:
            return False
        node = props[part]
    return node.get("type") == "number"


def _panels_in(tree) -> list[str]:
    if isinstance(tree, str):
        return [tree]
    return _panels_in(tree["first"]) + _panels_in(tree["second"])


def test_every_plotted_path_is_a_number_in_the_state_schema():
    cfg = _layout()["configById"]
    plotted = [p["value"] for k, v in cfg.items() if k.startswith("Plot!") for p in v["paths"]]
    assert {"/state.alpha_deg", "/state.altitude_km", "/state.omega_rel_deg_s.x"} <= set(plotted)
    for path in plotted:
        topic, _, dotted = path.partition(".")
        assert topic in TOPIC_SCHEMAS, path
        assert _field_exists(TOPIC_SCHEMAS[topic], dotted), path


def test_the_3d_panel_shows_the_scene_in_the_trajectory_frame():
    import numpy as np

    from cubesat_res.outputs.mcap_simulate import tf_payloads

    tf = json.loads(tf_payloads(np.array([0]), np.array([[1.0, 0.0, 0.0, 0.0]]))[0])  # what /tf carries
    cfg = _layout()["configById"]["3D!satellite"]
    assert cfg["followTf"] == tf["parent_frame_id"] == "trajectory"
    assert {"/scene", "/tf"} <= set(cfg["topics"])
    assert {f"frame:{tf['parent_frame_id']}", f"frame:{tf['child_frame_id']}"} <= set(cfg["transforms"])


def test_the_mosaic_places_every_configured_panel_once():
    layout = _layout()
    placed = _panels_in(layout["layout"])
    assert sorted(placed) == sorted(layout["configById"])
    assert layout["configById"]["RawMessages!resonance"]["topicPath"] in TOPIC_SCHEMAS
