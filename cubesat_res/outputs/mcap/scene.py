"""``/scene`` (``foxglove.SceneUpdate``) of a spatial run: the satellite as a box and the incoming flow.

The satellite is a box of its dimensions with the front (+x) face marked, attached to ``body`` (whose
origin is the centre of mass: the box is centred on the geometric centre, at −Δ = −``com_offset_m``), and
the incoming flow an arrow along −X_k in ``trajectory`` (the angle between the long axis and the arrow's
reverse is the angle of attack α). Lengths in metres, rounded to 1 nm. Written by ``simulate``
(:class:`cubesat_res.outputs.mcap.simulate.SimulationLog`) and ``damp`` (:mod:`cubesat_res.outputs.mcap.control`).
"""

from __future__ import annotations

from typing import NamedTuple

from cubesat_res.outputs.mcap.writer import foxglove_time

#: ``/scene`` is repeated at this log-time interval so that a player that seeks still shows it [s].
SCENE_INTERVAL_S = 600.0

#: Scene lengths are rounded to this many decimals of a metre (1 nm): no float noise in the sizes.
_SCENE_DECIMALS = 9


class SatelliteBox(NamedTuple):
    """The satellite drawn as a box: edge lengths (x, y, z) [m] and the geometric centre in the body
    frame (origin at the centre of mass) [m]."""

    size_m: tuple[float, float, float]
    centre_m: tuple[float, float, float] = (0.0, 0.0, 0.0)


def satellite_box(sat) -> SatelliteBox:
    """The box of a satellite: l along x, the side face l·w = k_s·S, the front face w·h = S, centred on the
    geometric centre −Δ (``com_offset_m`` is the centre of mass relative to it, body axes)."""
    w = sat.side_area_ratio * sat.reference_area_m2 / sat.length_m
    size = (float(sat.length_m), float(w), float(sat.reference_area_m2 / w))
    sx, sy, sz = (_len(v) for v in size)
    cx, cy, cz = (_len(-float(c)) for c in sat.com_offset_m)
    return SatelliteBox((sx, sy, sz), (cx, cy, cz))


def _len(x: float) -> float:
    return round(float(x), _SCENE_DECIMALS) + 0.0  # + 0.0: no -0.0


def _pose(x=0.0, y=0.0, z=0.0, q=(1.0, 0.0, 0.0, 0.0)) -> dict:
    return {"position": {"x": x, "y": y, "z": z}, "orientation": {"x": q[1], "y": q[2], "z": q[3], "w": q[0]}}


def _color(r, g, b, a=1.0) -> dict:
    return {"r": r, "g": g, "b": b, "a": a}


def _entity(stamp: dict, frame: str, ident: str, **prims) -> dict:
    e = {
        "timestamp": stamp,
        "frame_id": frame,
        "id": ident,
        "lifetime": {"sec": 0, "nsec": 0},
        "frame_locked": True,
        "metadata": prims.pop("metadata", []),
    }
    for key in ("arrows", "cubes", "spheres", "cylinders", "lines", "triangles", "texts", "models"):
        e[key] = prims.get(key, [])
    return e


def scene_message(log_time_ns: int, box: SatelliteBox) -> dict:
    """``foxglove.SceneUpdate``: the satellite box (front face red) in ``body``, the flow arrow in ``trajectory``.

    The flow arrow points along −X_k (the air meets the satellite from ahead) and ends just ahead of
    the box; its length is the box length. Lengths in metres, rounded to 1 nm.
    """
    (lx, ly, lz), (cx, cy, cz) = box
    stamp = foxglove_time(log_time_ns)
    plate = _len(0.04 * lx)
    body = _entity(
        stamp,
        "body",
        "satellite",
        cubes=[
            {"pose": _pose(cx, cy, cz), "size": {"x": lx, "y": ly, "z": lz}, "color": _color(0.75, 0.75, 0.8, 0.85)},
            {
                "pose": _pose(_len(cx + 0.5 * lx + 0.5 * plate), cy, cz),
                "size": {"x": plate, "y": _len(0.9 * ly), "z": _len(0.9 * lz)},
                "color": _color(0.85, 0.1, 0.1, 1.0),
            },
        ],
        metadata=[{"key": "front_face", "value": "+x (red)"}],
    )
    tip = 0.6 * lx + 0.5 * max(ly, lz)
    flow = _entity(
        stamp,
        "trajectory",
        "flow",
        arrows=[
            {
                "pose": _pose(x=_len(tip + 1.3 * lx), q=(0.0, 0.0, 0.0, 1.0)),
                "shaft_length": lx,
                "shaft_diameter": _len(0.06 * lx),
                "head_length": _len(0.3 * lx),
                "head_diameter": _len(0.15 * lx),
                "color": _color(0.1, 0.4, 0.95, 1.0),
            },
        ],
        metadata=[{"key": "direction", "value": "-X_k: incoming flow relative to the body"}],
    )
    return {"deletions": [], "entities": [body, flow]}


def scene_times_ns(t0_ns: int, t1_ns: int) -> list[int]:
    """Log times of ``/scene`` over ``[t0, t1]`` [ns]: the start, then every :data:`SCENE_INTERVAL_S`."""
    step = int(SCENE_INTERVAL_S * 1e9)
    return list(range(int(t0_ns), int(t1_ns) + 1, step))
