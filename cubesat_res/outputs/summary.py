"""Atomic JSON writing (temporary file in the same directory, then ``os.replace``)."""

from __future__ import annotations

import json
import math
import os
import tempfile
from pathlib import Path
from typing import Any


def _clean(obj: Any) -> Any:
    """JSON-safe copy: NaN/inf -> None, numpy scalars and arrays -> Python, tuples -> lists."""
    if isinstance(obj, dict):
        return {str(k): _clean(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_clean(v) for v in obj]
    if hasattr(obj, "tolist") and not isinstance(obj, (str, bytes)):  # numpy arrays and scalars
        return _clean(obj.tolist())
    if isinstance(obj, float):
        return obj if math.isfinite(obj) else None
    if isinstance(obj, Path):
        return str(obj)
    return obj


def write_json_atomic(path, obj: Any, *, indent: int = 2) -> Path:
    """Write ``obj`` as JSON to ``path`` atomically; NaN and infinities become null.

    Parameters
    ----------
    path : path-like
        Destination; its directory is created if needed.
    obj : any
        JSON-serialisable data (numpy values are converted).

    Returns
    -------
    pathlib.Path
        ``path``.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=path.name + ".", suffix=".part", dir=path.parent)
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as fh:
            json.dump(_clean(obj), fh, indent=indent, allow_nan=False)
            fh.write("\n")
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)
        os.replace(tmp, path)
    except BaseException:
        try:
            os.remove(tmp)
        except FileNotFoundError:
            pass
        raise
    return path


def simulation_summary(result, *, scenario_name: str, interrupted: bool = False) -> dict:
    """The ``summary.json`` content of a ``simulate`` run (units in the key names).

    Parameters
    ----------
    result : cubesat_res.analysis.simulate.SimulationResult
        The run.
    scenario_name : str
        Scenario name.
    interrupted : bool
        The run was stopped by the user (Ctrl-C).
    """
    deg = 180.0 / math.pi
    det = result.detection
    reason = {"completed": "completed", "altitude_floor": "altitude floor reached",
              "interrupted": "interrupted"}.get(result.stop_reason, result.stop_reason)
    return {
        "scenario": scenario_name,
        "integrator": result.integrator,
        "duration_requested_s": result.duration_requested_s,
        "duration_s": result.t_end_s,
        "integration_wall_s": result.integration_wall_s,
        "rhs_evaluations": result.n_rhs,
        "steps": result.n_steps,
        "rejected_steps": result.n_rejected,
        "start_altitude_km": float(result.altitude_m[0]) / 1e3 if result.altitude_m.size else None,
        "end_altitude_km": float(result.altitude_m[-1]) / 1e3 if result.altitude_m.size else None,
        "floor_altitude_km": result.floor_altitude_m / 1e3,
        "alpha_max_deg": result.alpha_max_rad * deg,
        "precession_start": result.precession_start,
        "quaternion_norm_drift": result.quaternion_norm_drift,
        "window_s": det.window_s,
        "windows": [{"t_start_s": w.t_start_s, "t_end_s": w.t_end_s, "altitude_km": w.altitude_m / 1e3,
                     "alpha_max_deg": w.alpha_max_rad * deg, "alpha_min_deg": w.alpha_min_rad * deg,
                     "lambda_over_omega": w.ratio, "nearest_ratio": w.nearest_label} for w in det.windows],
        "resonances": [{"t_s": e.t_s, "t_end_s": e.t_end_s, "altitude_km": e.altitude_m / 1e3, "ratio": e.label,
                        "precession": e.precession, "alpha_max_before_deg": e.alpha_max_start_rad * deg,
                        "alpha_max_peak_deg": e.alpha_max_peak_rad * deg,
                        "amplitude_growth_deg": e.growth_rad * deg} for e in det.events],
        "stop_reason": reason,
        "interrupted": bool(interrupted or result.stop_reason == "interrupted"),
    }
