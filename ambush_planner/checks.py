"""Checked reading of user-supplied input: numbers (map headers, planner settings), JSON files."""
from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any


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


def read_json(path: str | Path, error: type[Exception]) -> Any:
    """The JSON document in ``path``, else ``error`` saying why it cannot be read or parsed."""
    try:
        return json.loads(Path(path).read_text())
    except OSError as exc:
        raise error(f'cannot read {path}: {exc.strerror}') from None
    except (json.JSONDecodeError, UnicodeDecodeError) as exc:
        raise error(f'{path} is not valid JSON: {exc}') from None
