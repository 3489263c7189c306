"""The one builder of a spatial run's inputs: its parameter vector and initial state, for every command.

:func:`run_inputs` builds them (:func:`spatial_params`: mass properties, torque switches, the density table, a
control law's block and tables, :class:`ControlBlock`; the density along the orbit, :func:`orbit_density_table`;
the satellite's magnetic elements, :class:`MagneticInputs` of :func:`scenario_magnetics`, with one state per
hysteresis rod). :func:`cubesat_res.analysis.simulate.run.build_setup` (``simulate``, the ensembles, ``check``), the
B-dot spatial runs (:mod:`~cubesat_res.analysis.damping.bdot_runs`) and the reorientation flights
(:mod:`~cubesat_res.analysis.reorient.flight`) all build through it.
"""

from __future__ import annotations

import dataclasses
import datetime as _dt
import math
from collections import OrderedDict
from typing import Any, Callable, Optional

import numpy as np

from cubesat_res.errors import ScenarioError
from cubesat_res.models import dynamics_inputs as dyn_in
from cubesat_res.models.atmosphere.orbit_density import orbit_density_block, tabulate_orbit_density
from cubesat_res.models.atmosphere.ranges import NRLMSIS_RANGE_M
from cubesat_res.models.magnetic_field import field_params


def has_magnetics(scenario) -> bool:
    """Whether the scenario's satellite carries magnetic elements that act (``satellite.magnetic``)."""
    mag = scenario.satellite.magnetic
    design = mag.design() if mag is not None else None
    return design is not None and design.active


@dataclasses.dataclass(frozen=True)
class MagneticInputs:
    """A design's magnetic elements and the field they act in: what
    :func:`cubesat_res.models.dynamics_inputs.with_magnetics` adds to a run (:func:`scenario_magnetics`)."""

    design: Any  # cubesat_res.models.magnetics.layout.MagneticDesign, active
    field: Any  # cubesat_res.models.magnetic_field.FieldParams
    igrf_table: Optional[tuple]  # (coefficient table [T], degree) for an IGRF field, None for the dipole


@dataclasses.dataclass(frozen=True)
class ControlBlock:
    """A control law in the seam of a spatial run (:func:`run_inputs`): a law name of
    :data:`cubesat_res.models.control_laws.registry.LAWS`, its parameter block (as
    :func:`cubesat_res.models.dynamics_inputs.build_params` takes it) and, optionally, ``extend(p) -> p`` that
    appends the law's tables to the parameter vector (the B-dot law's IGRF coefficients, a pitch program's torque
    table), the offsets counted by the law itself."""

    law: str = "none"
    params: Any = None
    extend: Optional[Callable[[np.ndarray], np.ndarray]] = None


def run_inputs(
    sat,
    env,
    altitude_m: float,
    y0: np.ndarray,
    *,
    control: Optional[ControlBlock] = None,
    magnetics: Optional[MagneticInputs] = None,
    density_fn=None,
    orbit_density=None,
    params: Optional[np.ndarray] = None,
) -> tuple[np.ndarray, np.ndarray]:
    """The parameter vector and initial state of a spatial run: the one builder of ``simulate``, the ensembles
    (:func:`build_setup`), the B-dot runs of ``damp`` and the flights of ``reorient --fly spatial``.

    In order: :func:`spatial_params` (mass properties, torque switches, density table, the control law's block),
    the law's tables (``control.extend``), the density along the orbit
    (:func:`cubesat_res.models.dynamics_inputs.with_orbit_density`), and the magnetic elements
    (:func:`cubesat_res.models.dynamics_inputs.with_magnetics`: the magnetic block, the field's table, one state per
    hysteresis rod after the 9 attitude entries of ``y0``).

    Parameters
    ----------
    sat : SatelliteParams
    env : cubesat_res.config.Environment
    altitude_m : float
        Initial altitude [m] (the density table's top).
    y0 : numpy.ndarray, shape (N_STATE,)
        The initial attitude state (:func:`initial_state_y0` or
        :func:`cubesat_res.models.dynamics_inputs.initial_state`).
    control : ControlBlock, optional
        The control law (default: none).
    magnetics : MagneticInputs, optional
        The magnetic elements (:func:`scenario_magnetics`); None: none.
    density_fn : callable, optional
        As :func:`spatial_params`.
    orbit_density : (table, density scale), optional
        A table of the density along the orbit (:func:`orbit_density_table`) and its scale [-].
    params : numpy.ndarray, optional
        A parameter vector already built from the same inputs (an ensemble's template), the magnetic elements not
        yet added: the steps before them are skipped.
    """
    if params is None:
        ctl = control if control is not None else ControlBlock()
        params = spatial_params(
            sat, env, altitude_m, control_law=ctl.law, control_params=ctl.params, density_fn=density_fn
        )
        if ctl.extend is not None:
            params = ctl.extend(params)
        if orbit_density is not None:
            table, scale = orbit_density
            params = dyn_in.with_orbit_density(params, orbit_density_block(table, table.t0_s, scale))
    if magnetics is None:
        return params, y0
    return dyn_in.with_magnetics(params, y0, magnetics.design, magnetics.field, magnetics.igrf_table)


def scenario_magnetics(scenario, *, inclination_rad: Optional[float] = None) -> Optional[MagneticInputs]:
    """The scenario's magnetic elements (``satellite.magnetic``) in its field (``environment.magnetic_field`` at the
    orbit and epoch, :func:`scenario_field`; ``inclination_rad`` [rad] replaces the orbit's), or None without magnetic
    elements that act. Raises ScenarioError for an epoch the IGRF does not cover."""
    if not has_magnetics(scenario):
        return None
    field, table = scenario_field(scenario, inclination_rad=inclination_rad)
    return MagneticInputs(scenario.satellite.magnetic.design(), field, table)


def scenario_field(scenario, *, inclination_rad: Optional[float] = None):
    """The geomagnetic field of ``environment.magnetic_field`` on the scenario's orbit at its epoch: the
    :class:`~cubesat_res.models.magnetic_field.FieldParams` block and, for IGRF, ``(coefficient table, degree)``
    (None for the dipole); ``inclination_rad`` [rad] replaces the orbit's inclination. Raises ScenarioError for an
    epoch the IGRF does not cover."""
    fm = scenario.environment.field_model()
    orbit = scenario.orbit
    table, earth_angle0 = None, 0.0
    if fm.model == "igrf":
        from cubesat_res.analysis.geomagnetic import igrf_coefficients, julian_date
        from cubesat_res.models.igrf import gmst_rad

        try:
            coefs = igrf_coefficients(scenario.epoch)
        except ValueError as exc:
            raise ScenarioError(
                f"{exc} (the IGRF field of the magnetic elements or the avoidance loop)",
                source=scenario.name,
                field="epoch",
            ) from None
        table, earth_angle0 = (coefs.table(), coefs.nmax), gmst_rad(julian_date(scenario.epoch))
    field = field_params(
        float(orbit.inclination_rad if inclination_rad is None else inclination_rad),
        float(orbit.raan_rad),
        fm.tilt_rad,
        field_model=fm.model,
        earth_angle0_rad=earth_angle0,
    )
    return field, table


def spatial_params(sat, env, altitude_m: float, *, control_law: str = "none", control_params=None, density_fn=None):
    """The spatial right-hand side's parameter vector for a scenario environment starting at ``altitude_m``.

    With orbital decay the density is tabulated from 1 km below the floor (or the bottom of the
    atmosphere model) up to ``altitude_m``; without it, the density is the one at ``altitude_m``.
    ``density_fn`` (ρ(H) [kg/m^3] of H [m]) replaces the atmosphere's profile (:func:`build_setup`: the
    revolution mean of a density along the orbit); the density along the orbit itself is not added here
    (:func:`build_setup` appends it).

    Parameters
    ----------
    sat : SatelliteParams
    env : cubesat_res.config.Environment
        Atmosphere, torque switches, floor.
    altitude_m : float
        Initial altitude [m].
    control_law, control_params
        As :func:`cubesat_res.models.dynamics_inputs.build_params`.
    """
    lo, _ = env.atmosphere.altitude_range_m()
    floor = float(env.floor_altitude_km) * 1e3 if env.floor_altitude_km is not None else float(lo)
    table_lo = max(float(lo), min(floor - 1e3, altitude_m))
    h = float(altitude_m)
    return dyn_in.build_params(
        sat,
        env.atmosphere.density_function() if density_fn is None else density_fn,
        (table_lo, h) if env.orbital_decay else (h, h),
        aerodynamics=env.aerodynamics,
        gravity_gradient=env.gravity_gradient,
        orbital_decay=env.orbital_decay,
        control_law=control_law,
        control_params=control_params,
    )


#: [m] Altitude step of a table of the density along the orbit; its nodes are whole multiples of it, so the runs of
#: an ensemble whose start altitudes differ by less share a table (:func:`orbit_density_table`).
ORBIT_TABLE_STEP_M = 5.0e3

#: [s] Time step of that table (3 h: within 2 % of NRLMSIS point by point, docs/validation.md).
ORBIT_TABLE_TIME_STEP_S = 3.0 * 3600.0

#: The tables of the latest runs, by what they are made of (:func:`orbit_density_table`): the samples of an
#: ensemble sharing the sky and the orbit tabulate once per process.
_ORBIT_TABLES: "OrderedDict[tuple, Any]" = OrderedDict()
_ORBIT_TABLES_MAX = 8


def along_orbit(atmosphere) -> bool:
    """Whether a scenario's atmosphere asks for the density along the orbit (``nrlmsis`` with ``along_orbit``)."""
    return bool(getattr(atmosphere, "along_orbit", False))


def orbit_density_table(scenario, duration_s: float, lo_m: float, hi_m: float):
    """NRLMSIS along the scenario's orbit from its epoch over ``duration_s``, H from ``lo_m`` to ``hi_m`` (outward
    to whole :data:`ORBIT_TABLE_STEP_M`, one step above ``hi_m``), without the density scale
    (:func:`cubesat_res.models.atmosphere.orbit_density.tabulate_orbit_density`, Δt = 3 h, Δu = 10°, the fixed
    orbit plane of the spatial model: Ω' = 0). Cached by the atmosphere (its indices), epoch, plane, span and
    altitudes.

    Raises
    ------
    ScenarioError
        NRLMSIS refuses the epoch or an index of the span (the solar-cycle table's message).
    """
    atm = scenario.environment.atmosphere
    step = ORBIT_TABLE_STEP_M
    n_lo, n_hi = NRLMSIS_RANGE_M
    lo = max(n_lo, math.floor(lo_m / step) * step)
    hi = min(n_hi, (math.floor(hi_m / step) + 1) * step)
    epoch_s = (scenario.epoch - _dt.datetime(1970, 1, 1, tzinfo=_dt.timezone.utc)).total_seconds()
    orbit = scenario.orbit
    key = (
        atm.model_copy(update={"density_scale": 1.0}).model_dump_json(),
        epoch_s,
        float(orbit.inclination_rad),
        float(orbit.raan_rad),
        float(duration_s),
        lo,
        hi,
    )
    table = _ORBIT_TABLES.get(key)
    if table is not None:
        _ORBIT_TABLES.move_to_end(key)
        return table
    try:
        table = tabulate_orbit_density(
            epoch_s,
            float(orbit.inclination_rad),
            float(orbit.raan_rad),
            float(duration_s),
            atm.indices_function(),
            altitude_range_m=(lo, hi),
            altitude_step_m=step,
            step_s=ORBIT_TABLE_TIME_STEP_S,
        )
    except ValueError as exc:
        raise ScenarioError(
            f"{exc} (NRLMSIS along the orbit over the run)", source=scenario.name, field="environment.atmosphere"
        ) from None
    _ORBIT_TABLES[key] = table
    while len(_ORBIT_TABLES) > _ORBIT_TABLES_MAX:
        _ORBIT_TABLES.popitem(last=False)
    return table
