"""The ``damp`` command: dispatch on ``control.mode`` to one analysis each.

- passive: :mod:`cubesat_res.analysis.passive_design` (Belokonov & Kramlikh 2022, §2.4);
- relay: :mod:`cubesat_res.analysis.stabilise` (T §3.2);
- bdot: :mod:`cubesat_res.analysis.detumble` (T §3.1).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from cubesat_res.analysis.detumble import analyse_bdot
from cubesat_res.analysis.passive_design import analyse_passive
from cubesat_res.analysis.stabilise import analyse_relay
from cubesat_res.errors import ParameterError, ScenarioError, param
from cubesat_res.units import rad_to_deg

#: The damp modes: control.mode -> analysis function (scenario, design) -> result.
#: ``on_phase(name)`` is told the sub-phase a long analysis enters (bdot: design, spatial run, ...).
DAMP_MODES: dict[str, Callable[..., Any]] = {
    "passive": lambda scenario, design=False, on_phase=None: analyse_passive(scenario, design=design),
    "bdot": analyse_bdot,
    "relay": lambda scenario, design=False, on_phase=None: analyse_relay(scenario),
}


def analyse_damp(scenario, design: bool = False, on_phase=None):
    """Dispatch ``damp`` on ``control.mode`` (:data:`DAMP_MODES`); ``on_phase`` receives sub-phase names."""
    mode = scenario.control.mode
    if mode not in DAMP_MODES:
        raise ScenarioError(f"control.mode: damp needs one of {sorted(DAMP_MODES)}, got {mode!r}", source=scenario.name)
    if design and mode == "relay":
        raise ParameterError(
            f"{param('design')} is for passive and bdot; relay takes its gains from the file", source=scenario.name
        )
    return DAMP_MODES[mode](scenario, design=design, on_phase=on_phase)


def damp_verdict(result) -> str | None:
    """The failure message of a ``--design`` whose reported design misses its target (exit 1), else None.

    The designs verify their candidates on the run that reports them (:func:`cubesat_res.analysis.detumble.design_bdot_gain`,
    :func:`cubesat_res.analysis.passive_design.verified_damping`), so this is the last check of that promise: a design
    is reported as met only when the run written to the outputs met it. A run of a given gain or k_d (no
    ``--design``) is an evaluation, not a verdict: ``target_met`` is reported and the exit code is 0.
    """
    if not getattr(result, "designed", False) or result.target_met is not False:
        return None
    if hasattr(result, "gain"):
        t = result.run.time_to_target_s
        when = "is never reached for good" if t is None else f"is reached for good only at {t:.0f} s"
        return (
            f"{result.scenario_name}: design k = {result.gain:.5g} A m^2 s/T missed the target: "
            f"{rad_to_deg(result.target_rate_rad_s):g} °/s {when}, the target time is {result.target_time_s:g} s"
        )
    return (
        f"{result.scenario_name}: design k_d = {result.damping_per_s:.5g} 1/s missed the target on the nonlinear "
        f"model: {rad_to_deg(result.run.final_angle_amplitude_rad):.4g}° / "
        f"{rad_to_deg(result.run.final_rate_amplitude_rad_s):.4g} °/s after {result.duration_s:.0f} s"
    )
