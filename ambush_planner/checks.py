"""Checked conversion of user-supplied numbers (map headers, planner settings)."""
from __future__ import annotations

import math


def finite_float(value: object, name: str, error: type[Exception]) -> float:
    """``value`` as a finite float, else ``error`` naming ``name`` (booleans are refused)."""
    if isinstance(value, bool):
        raise error(f'{name} must be a number, got {value!r}')
    try:
        number = float(value)  # type: ignore[arg-type]
    except (TypeError, ValueError):
        raise error(f'{name} must be a number, got {value!r}') from None
    if not math.isfinite(number):
        raise error(f'{name} must be finite, got {value!r}')
    return number
