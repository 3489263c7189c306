"""Dotted paths into a pydantic schema (``initial_state.rates_deg_s.x``): whether one names a numeric field.

Used to check the keys of a ``dispersions`` section against the whole scenario schema, and by the
ensembles to address a field of a scenario.
"""

from __future__ import annotations

from typing import Any, Literal, TypeVar

from pydantic import BaseModel

from cubesat_res.config.fields import model_candidates

V = TypeVar("V")


def numeric_field_exists(root: type[BaseModel], path: str) -> bool:
    """Whether a dotted path (``initial_state.rates_deg_s.x``, ``satellite.components.0.mass_kg``)
    names a numeric field of the schema ``root`` (a field of any member of a tagged union counts)."""
    annotations: list[Any] = [root]
    for part in path.split("."):
        nxt: list[Any] = []
        for ann in annotations:
            if part.isdigit():  # an item of a tuple of models
                nxt.extend(a for a in _leaf_types(ann) if isinstance(a, type) and issubclass(a, BaseModel))
                continue
            for model in model_candidates(ann):
                field = next((f for n, f in model.model_fields.items() if part in (n, f.alias)), None)
                if field is not None:
                    nxt.append(field.annotation)
        if not nxt:
            return False
        annotations = nxt
    return any(a in (float, int) for ann in annotations for a in _leaf_types(ann))


def _leaf_types(ann: Any) -> list[Any]:
    """The types inside an annotation (through Optional, Union, Annotated, tuple[...])."""
    import typing

    out, stack = [], [ann]
    while stack:
        a = stack.pop()
        if isinstance(a, type) and issubclass(a, BaseModel):
            out.append(a)
        elif typing.get_args(a) and typing.get_origin(a) is not Literal:
            stack.extend(typing.get_args(a))
        else:
            out.append(a)
    return out


def check_dispersion_paths(root: type[BaseModel], value: dict[str, V]) -> dict[str, V]:
    """``value`` (a ``dispersions`` section) if every key names a numeric field of ``root`` outside the
    ensemble sections; ValueError naming the first that does not."""
    for path in value:
        if path.split(".")[0] in ("monte_carlo", "dispersions", "name") or not numeric_field_exists(root, path):
            raise ValueError(
                f"{path!r} is not a numeric field of the scenario (a dotted path such as "
                "initial_state.rates_deg_s.x or environment.atmosphere.density_scale)"
            )
    return value
