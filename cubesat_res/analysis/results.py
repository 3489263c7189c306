"""What every result object shares: a short ``repr`` that summarises arrays and long collections.

A result of a long run holds arrays of a million samples; its default dataclass ``repr`` would print them
all. :func:`compact_repr` replaces it by one line per object, arrays shown by shape and dtype, long
sequences and mappings by their length, nested result objects one level deep.
"""

from __future__ import annotations

import dataclasses
from typing import Any, Callable, TypeVar

T = TypeVar("T")

#: Items of a tuple or list shown before "… N more"; characters of a string.
_ITEMS = 3
_CHARS = 60


def summary(value: Any, depth: int = 1) -> str:
    """A short text for one value: arrays by shape and dtype, long collections by length."""
    shape = getattr(value, "shape", None)
    if shape is not None and hasattr(value, "dtype"):
        return f"array(shape={tuple(shape)}, dtype={value.dtype})"
    if isinstance(value, float):
        return f"{value:.6g}"
    if isinstance(value, str):
        return repr(value if len(value) <= _CHARS else value[:_CHARS] + "…")
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        return compact(value, depth - 1)
    if isinstance(value, dict):
        keys = ", ".join(summary(k, 0) for k in list(value)[:_ITEMS])
        more = f", … {len(value) - _ITEMS} more" if len(value) > _ITEMS else ""
        return f"{{{len(value)} keys: {keys}{more}}}" if value else "{}"
    if isinstance(value, (tuple, list, frozenset, set)):
        items = list(value)
        if depth < 0:
            return f"<{type(value).__name__} of {len(items)}>"
        shown = ", ".join(summary(v, depth - 1) for v in items[:_ITEMS])
        more = f", … {len(items) - _ITEMS} more" if len(items) > _ITEMS else ""
        open_, close = {list: ("[", "]"), tuple: ("(", ")")}.get(type(value), ("{", "}"))
        trail = "," if isinstance(value, tuple) and len(items) == 1 else ""
        return f"{open_}{shown}{more}{trail}{close}"
    if callable(value):
        return f"<{getattr(value, '__name__', type(value).__name__)}>"
    text = repr(value)
    return text if len(text) <= _CHARS else text[:_CHARS] + "…"


def compact(obj: Any, depth: int = 1) -> str:
    """``ClassName(field=summary, …)`` of a dataclass instance; ``ClassName(…)`` below ``depth`` 0."""
    name = type(obj).__name__
    if depth < 0:
        return f"{name}(…)"
    fields = [f"{f.name}={summary(getattr(obj, f.name), depth)}" for f in dataclasses.fields(obj) if f.repr]
    fields += [f"{p}={summary(getattr(obj, p), depth)}" for p in getattr(type(obj), "_repr_properties", ())]
    return f"{name}({', '.join(fields)})"


def compact_repr(cls: type[T]) -> type[T]:
    """Class decorator: a dataclass's ``repr`` becomes :func:`compact` (properties named in the class's
    ``_repr_properties`` are shown after the fields)."""

    def __repr__(self: Any) -> str:
        return compact(self)

    method: Callable[[Any], str] = __repr__
    setattr(cls, "__repr__", method)  # noqa: B010 - mypy refuses assigning a method
    return cls
