"""Parameter blocks of the control laws: a typed record per law, its slot offsets computed once.

A law declares its block as a ``typing.NamedTuple`` of floats (field order = slot order in the
right-hand side's control parameters ``cp = p[P_CONTROL:]``); :func:`offsets` gives the slot of
each field, so a law's compiled code reads ``cp[OFFSET]`` with offsets that follow the declaration
instead of numbers kept by hand, and :func:`pack` turns a record into the float vector.
"""

from __future__ import annotations

import numpy as np


def fields(block: type) -> tuple[str, ...]:
    """The field names of a parameter block (a NamedTuple class), in slot order."""
    names: tuple[str, ...] = getattr(block, "_fields")  # noqa: B009 - a NamedTuple class, typed as type
    return names


def offsets(block: type) -> dict[str, int]:
    """Slot of every field of a parameter block (a NamedTuple class): ``{field: index}``."""
    return {name: i for i, name in enumerate(fields(block))}


def size(block: type) -> int:
    """Number of slots of a parameter block."""
    return len(fields(block))


def pack(params: tuple[float, ...]) -> np.ndarray:
    """A parameter block (NamedTuple instance) as the float64 vector the compiled law reads."""
    return np.array(tuple(params), dtype=float)
