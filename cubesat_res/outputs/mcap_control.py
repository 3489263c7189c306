"""MCAP topics of the control analyses (``damp``, ``reorient``), written with
:func:`cubesat_res.outputs.mcap_log.write_topics`. Units are converted here, at the edge.

- ``/control`` (``cubesat_res.Control``): control torque and dipole of ``damp`` runs;
- ``/planar`` (``cubesat_res.PlanarState``): α, α' of the planar ``damp`` modes;
- ``/tf`` (``foxglove.FrameTransform``): attitude of a spatial B-dot run (as in ``simulate``);
- ``/reorient/<method>`` (``cubesat_res.ReorientSample``): t, α, α', u of each reorientation program.
"""

from __future__ import annotations

import math

from cubesat_res.outputs.mcap_log import FRAME_TRANSFORM_SCHEMA, FRAME_TRANSFORM_SCHEMA_NAME, tf_messages, time_ns

_DEG = 180.0 / math.pi

_VEC3 = {"type": "object", "properties": {k: {"type": "number"} for k in "xyz"}, "required": ["x", "y", "z"]}

CONTROL_SCHEMA_NAME = "cubesat_res.Control"
CONTROL_SCHEMA = {
    "title": CONTROL_SCHEMA_NAME,
    "description": "Control of a damp run (Belokonov & Kramlikh 2022, ch. 2–3)",
    "type": "object",
    "properties": {
        "t_s": {"type": "number", "description": "time [s]"},
        "mode": {"type": "string", "enum": ["passive", "bdot", "relay"]},
        "torque_Nm": dict(_VEC3, description="control torque, body axes [N m] (planar modes: about y)"),
        "dipole_Am2": dict(_VEC3, description="magnetic dipole, body axes [A m^2] (bdot)"),
        "sliding": {"type": "boolean", "description": "relay in a sliding mode"},
        "rate_deg_s": {"type": "number", "description": "|ω| (bdot) [deg/s]"},
        "kinetic_energy_J": {"type": "number", "description": "kinetic energy ½ ωᵀIω (bdot) [J]"},
    },
    "required": ["t_s", "mode", "torque_Nm", "dipole_Am2"],
}

PLANAR_SCHEMA_NAME = "cubesat_res.PlanarState"
PLANAR_SCHEMA = {
    "title": PLANAR_SCHEMA_NAME,
    "description": "State of the planar model (MODEL.md §6)",
    "type": "object",
    "properties": {"t_s": {"type": "number", "description": "time [s]"},
                   "alpha_deg": {"type": "number", "description": "angle of attack α in the orbit plane [deg]"},
                   "alpha_rate_deg_s": {"type": "number", "description": "α' [deg/s]"}},
    "required": ["t_s", "alpha_deg", "alpha_rate_deg_s"],
}

REORIENT_SCHEMA_NAME = "cubesat_res.ReorientSample"
REORIENT_SCHEMA = {
    "title": REORIENT_SCHEMA_NAME,
    "description": "One sample of a planar reorientation program (Belokonov & Kramlikh 2022, §3.3–3.4)",
    "type": "object",
    "properties": {
        "t_s": {"type": "number", "description": "time from the start of the manoeuvre [s]"},
        "alpha_deg": {"type": "number", "description": "angle of attack α in the orbit plane [deg]"},
        "alpha_rate_deg_s": {"type": "number", "description": "rate α' [deg/s]"},
        "torque_Nm": {"type": "number", "description": "control torque u about the orbit normal [N m]"},
    },
    "required": ["t_s", "alpha_deg", "alpha_rate_deg_s", "torque_Nm"],
    "additionalProperties": False,
}


def _vec(v) -> dict:
    return {"x": float(v[0]), "y": float(v[1]), "z": float(v[2])}


def _bdot_control(result):
    run = result.run
    for i in range(run.t_s.size):
        t = float(run.t_s[i])
        yield time_ns(t), {"t_s": t, "mode": "bdot", "torque_Nm": _vec(run.torque_Nm[i]),
                           "dipole_Am2": _vec(run.dipole_Am2[i]), "rate_deg_s": float(run.rate_rad_s[i]) * _DEG,
                           "kinetic_energy_J": float(run.energy_J[i])}


def _planar_control(result, mode: str):
    run = result.run
    for i in range(run.t_s.size):
        r = float(run.rate_rad_s[i])
        if mode == "passive":
            u = -result.damping_per_s * r * result.coefficients.transverse_inertia_kg_m2
            sliding = False
        else:
            u = float(run.torque_Nm[i])
            sliding = bool(run.sliding[i])
        t = float(run.t_s[i])
        yield time_ns(t), {"t_s": t, "mode": mode, "torque_Nm": {"x": 0.0, "y": u, "z": 0.0},
                           "dipole_Am2": {"x": 0.0, "y": 0.0, "z": 0.0}, "sliding": sliding}


def _planar_state(result):
    run = result.run
    for i in range(run.t_s.size):
        t = float(run.t_s[i])
        yield time_ns(t), {"t_s": t, "alpha_deg": float(run.alpha_rad[i]) * _DEG,
                           "alpha_rate_deg_s": float(run.rate_rad_s[i]) * _DEG}


def damp_topics(result, mode: str):
    """``(topic, schema_name, schema, messages)`` entries of a damp result (``mode``: passive | relay | bdot)."""
    if mode == "bdot":
        return [("/control", CONTROL_SCHEMA_NAME, CONTROL_SCHEMA, _bdot_control(result)),
                ("/tf", FRAME_TRANSFORM_SCHEMA_NAME, FRAME_TRANSFORM_SCHEMA,
                 tf_messages(result.run.t_s, result.run.y[:, 0:4]))]
    return [("/control", CONTROL_SCHEMA_NAME, CONTROL_SCHEMA, _planar_control(result, mode)),
            ("/planar", PLANAR_SCHEMA_NAME, PLANAR_SCHEMA, _planar_state(result))]


def reorient_topics(result):
    """``(topic, schema_name, schema, messages)`` entries: one topic ``/reorient/<method>`` per method.

    Log time = manoeuvre time in ns; samples at equal times within a method (the switch instants of
    the relay, recorded on both sides) get strictly increasing log times by 1 ns.
    """
    topics = []
    for key, r in result.methods.items():
        tr = r.trajectory

        def messages(tr=tr):
            last = -1
            for t, a, w, u in zip(tr.time_s.tolist(), tr.alpha_rad.tolist(), tr.rate_rad_s.tolist(),
                                  tr.torque_Nm.tolist()):
                t_ns = max(int(round(t * 1e9)), last + 1)
                last = t_ns
                yield t_ns, {"t_s": t, "alpha_deg": a * _DEG, "alpha_rate_deg_s": w * _DEG, "torque_Nm": u}

        topics.append((f"/reorient/{key}", REORIENT_SCHEMA_NAME, REORIENT_SCHEMA, messages()))
    return topics
