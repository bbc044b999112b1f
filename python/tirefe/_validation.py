"""Input checks shared by the public API: each error names the field, the value and the rule."""

from __future__ import annotations

import math
import numbers
from typing import Any


def finite(name: str, value: Any) -> float:
    """Return ``value`` as a float, or raise ``ValueError`` if it is not a finite real number."""
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise ValueError(f"{name} = {value!r} is not a real number")
    v = float(value)
    if not math.isfinite(v):
        raise ValueError(f"{name} = {v!r} must be finite (not NaN or infinite)")
    return v


def positive(name: str, value: Any) -> float:
    """A finite number > 0."""
    v = finite(name, value)
    if v <= 0.0:
        raise ValueError(f"{name} = {v!r} must be > 0")
    return v


def nonnegative(name: str, value: Any) -> float:
    """A finite number >= 0."""
    v = finite(name, value)
    if v < 0.0:
        raise ValueError(f"{name} = {v!r} must be >= 0")
    return v


def in_open_interval(name: str, value: Any, low: float, high: float, unit: str = "") -> float:
    """A finite number strictly between ``low`` and ``high``."""
    v = finite(name, value)
    if not low < v < high:
        raise ValueError(f"{name} = {v!r}{unit} must lie strictly between {low:g} and {high:g}")
    return v


def harmonic(name: str, value: Any) -> int:
    """A circumferential wave number: an integer >= 0 (floats such as 2.0 are not accepted)."""
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        raise ValueError(f"{name} = {value!r} must be an integer >= 0")
    n = int(value)
    if n < 0:
        raise ValueError(f"{name} = {n} must be an integer >= 0")
    return n


def harmonics(name: str, values: Any) -> list[int]:
    """One wave number or an iterable of them."""
    if isinstance(values, numbers.Integral) and not isinstance(values, bool):
        return [harmonic(name, values)]
    try:
        items = list(values)
    except TypeError:
        raise ValueError(f"{name} = {values!r} must be an integer >= 0 or a list of them") from None
    if not items:
        raise ValueError(f"{name} is empty: give at least one wave number")
    return [harmonic(f"{name}[{i}]", v) for i, v in enumerate(items)]


def choice(name: str, value: Any, allowed: tuple[str, ...]) -> str:
    """One of a fixed set of strings."""
    if value not in allowed:
        raise ValueError(f"{name} = {value!r} must be one of {', '.join(map(repr, allowed))}")
    return str(value)


def count(name: str, value: Any, minimum: int = 1) -> int:
    """An integer >= ``minimum`` (bools are not accepted)."""
    if isinstance(value, bool) or not isinstance(value, numbers.Integral) or value < minimum:
        raise ValueError(f"{name} = {value!r} must be an integer >= {minimum}")
    return int(value)
