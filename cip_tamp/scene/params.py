"""Randomisable parameters: a field typed :data:`Value` is either a number or a ``[low, high]`` range.

Why in the schema itself: a domain YAML then reads like a drawing (``width: 0.30`` or
``width: [0.28, 0.32]``) and one generic :func:`resolve` turns a spec into a concrete one per seed.
"""

from __future__ import annotations

import dataclasses
from typing import Any, TypeVar, get_type_hints

import numpy as np

from cip_tamp.schema import require

Value = float | tuple[float, float]
# a field declared ``field(metadata=CHOICE)`` may hold a tuple of options, one drawn per seed
CHOICE = {"choice": True}
T = TypeVar("T")


def lo(v: Value) -> float:
    return float(v[0]) if isinstance(v, tuple) else float(v)


def hi(v: Value) -> float:
    return float(v[1]) if isinstance(v, tuple) else float(v)


def check_value(v: Value, field: str, minimum: float | None = 0.0, strict: bool = True) -> None:
    """A range must not be inverted; with ``minimum`` both ends must exceed it (sizes, masses)."""
    if isinstance(v, tuple):
        require(v[0] <= v[1], field, f"range is inverted ([{v[0]}, {v[1]}]); expected [low, high]")
    if minimum is not None:
        ok = lo(v) > minimum if strict else lo(v) >= minimum
        require(ok, field, f"expected a value {'>' if strict else '>='} {minimum}, got {v}")


def check_positive(spec: Any, *names: str) -> None:
    for name in names:
        check_value(getattr(spec, name), name)


def resolve(spec: T, rng: np.random.Generator) -> T:
    """A copy of ``spec`` with every :data:`Value` range drawn uniformly and every :data:`CHOICE` tuple's
    option drawn with equal odds, in field order (deterministic; a plain value draws nothing)."""
    hints = get_type_hints(type(spec))
    changes = {}
    for f in dataclasses.fields(spec):
        v = getattr(spec, f.name)
        if hints[f.name] == Value and isinstance(v, tuple):
            changes[f.name] = float(rng.uniform(v[0], v[1]))
        elif f.metadata.get("choice") and isinstance(v, tuple):
            changes[f.name] = v[int(rng.integers(len(v)))]
        elif dataclasses.is_dataclass(v):
            changes[f.name] = resolve(v, rng)
    return dataclasses.replace(spec, **changes)


def value(v: Value) -> float:
    """A resolved value (after :func:`resolve`); ranges here are a programming error."""
    if isinstance(v, tuple):
        raise TypeError("unresolved range; call resolve() first")
    return float(v)
