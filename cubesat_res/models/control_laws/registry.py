"""The control laws of the spatial right-hand side's control seam: one table, and the compiled dispatch on it.

Each law lives in its own module of :mod:`cubesat_res.models.control_laws` with

- a parameter block: a ``NamedTuple`` of floats whose field order is the slot order in
  ``cp = p[P_CONTROL:]`` (:mod:`~cubesat_res.models.control_laws.layout` computes the offsets);
- an ``@njit(cache=True)`` torque ``law_torque_nb(t, y, cp, r, wrx, wry, wrz, omega0) -> (Mx, My, Mz)``
  [N m, body axes] (see :func:`control_torque_nb` for the arguments).

The table :data:`LAWS` maps a name (scenario ``control`` modes, ``build_params(control_law=...)``) to its
integer id (held in ``p[P_CONTROL_LAW]``; compiled code cannot call through a dict), the block and the
torque. Adding a law: its module, one :data:`LAWS` entry with a new id, and the matching
``elif law == ID`` branch in :func:`control_torque_nb` just below (``tests/models/test_control_laws.py``
checks that the table and the branches agree, both ways, and that every block fits ``N_CONTROL``).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, NamedTuple, Optional

from cubesat_res.models.arrays import FloatArray, Rotation9, State
from cubesat_res.models.control_laws.bdot import BdotParams, bdot_torque_nb
from cubesat_res.models.control_laws.pitch import (
    BangBangParams,
    PitchTableParams,
    pitch_bang_bang_torque_nb,
    pitch_table_torque_nb,
)
from cubesat_res.models.frames import njit


class NoParams(NamedTuple):
    """The empty parameter block of the law "none"."""


@dataclass(frozen=True)
class ControlLaw:
    """One law of the control seam: its name, integer id, parameter block and compiled torque."""

    name: str
    law_id: int
    params: type[NamedTuple]
    torque_nb: Optional[Callable[..., tuple[float, float, float]]]


#: Integer ids (``p[P_CONTROL_LAW]``); 0 is no control.
CONTROL_NONE = 0
CONTROL_BDOT = 1
CONTROL_PITCH_TABLE = 2
CONTROL_PITCH_BANG_BANG = 3

#: The registry: every law of the seam, by name.
LAWS = (
    ControlLaw("none", CONTROL_NONE, NoParams, None),
    ControlLaw("bdot", CONTROL_BDOT, BdotParams, bdot_torque_nb),  # Belokonov & Kramlikh 2022, §3.1
    ControlLaw("pitch-table", CONTROL_PITCH_TABLE, PitchTableParams, pitch_table_torque_nb),  # T (3.16), (3.33)
    ControlLaw("pitch-bang-bang", CONTROL_PITCH_BANG_BANG, BangBangParams, pitch_bang_bang_torque_nb),  # T (3.28)
)
#: name -> law, and name -> id (the integer the compiled code dispatches on).
LAWS_BY_NAME = {law.name: law for law in LAWS}
CONTROL_LAWS = {law.name: law.law_id for law in LAWS}


@njit(cache=True)
def control_torque_nb(
    law: int, t: float, y: State, cp: FloatArray, r: Rotation9, wrx: float, wry: float, wrz: float, omega0: float
) -> tuple[float, float, float]:
    """Control torque in body axes [N m] of the law with id ``law`` (the control seam; :data:`LAWS`).

    Parameters
    ----------
    law : int
        A law id of :data:`LAWS` (``p[P_CONTROL_LAW]``); an unknown id gives no torque.
    t : float
        Time [s].
    y : numpy.ndarray or tuple, shape (N_STATE,)
        State (:mod:`cubesat_res.models.dynamics`): ``y[4:7]`` the absolute rate [rad/s], ``y[7]`` the
        altitude [m], ``y[8]`` the argument of latitude u [rad].
    cp : numpy.ndarray
        ``p[P_CONTROL:]``: the law's parameter block in its first slots; a law may keep a table further on.
    r : tuple of 9 float
        ``R = B^T`` body → trajectory, row-major: ``v_traj = R v_body``, ``v_body = R^T v_traj``.
    wrx, wry, wrz : float
        ω_rel, body axes [rad/s].
    omega0 : float
        Current orbital rate [rad/s].

    Returns
    -------
    tuple of 3 float
        (M_x, M_y, M_z) [N m].
    """
    if law == CONTROL_BDOT:
        return bdot_torque_nb(t, y, cp, r, wrx, wry, wrz, omega0)
    elif law == CONTROL_PITCH_TABLE:
        return pitch_table_torque_nb(t, y, cp, r, wrx, wry, wrz, omega0)
    elif law == CONTROL_PITCH_BANG_BANG:
        return pitch_bang_bang_torque_nb(t, y, cp, r, wrx, wry, wrz, omega0)
    return 0.0, 0.0, 0.0
