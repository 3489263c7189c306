"""One-line description of the atmosphere model of a result, for text headers (critical, inspect)."""

from __future__ import annotations


def atmosphere_label(describe: dict) -> str:
    """The model name; for NRLMSIS with its space-weather inputs and place, for a table with its source.

    Parameters
    ----------
    describe : dict
        The atmosphere section as written in the file (``Atmosphere.describe()``, JSON-ready; degrees and
        sfu as in the file).
    """
    model = str(describe.get("model", "?"))
    if model == "nrlmsis":
        if describe.get("f107") is None:  # a solar-activity preset instead of the indices
            indices = f"{describe.get('activity', 'moderate')} solar activity (ECSS-E-ST-10-04C preset)"
        else:
            indices = (f"F10.7 = {describe.get('f107'):g} sfu, F10.7a = {describe.get('f107a'):g} sfu, "
                       f"Ap = {describe.get('ap'):g}")
        return (f"nrlmsis ({indices}, {describe.get('date')} UTC, "
                f"lat {describe.get('latitude_deg', 0.0):g}°, lon {describe.get('longitude_deg', 0.0):g}°)")
    if model == "table":
        alt = describe.get("altitude_km") or ()
        src = describe.get("file") or "inline"
        return f"table ({src}, {len(alt)} rows)" if alt else f"table ({src})"
    return model
