"""Argument checks whose errors name the parameter, the value received and the allowed range."""

from __future__ import annotations

import math
import numbers
import operator
from collections.abc import Collection, Iterable
from typing import TYPE_CHECKING, SupportsIndex, TypeGuard, TypeVar, cast

import numpy as np

from ..errors import ArgumentTypeError, InvalidArgumentError

if TYPE_CHECKING:
    import dask.array

__all__ = ["check_choice", "check_int", "check_real", "check_shape", "check_vector"]

_T = TypeVar("_T")


def check_real(
    name: str,
    value: object,
    *,
    low: float | None = None,
    high: float | None = None,
    low_open: bool = False,
    high_open: bool = False,
) -> float:
    """Return ``value`` as a finite Python float inside the given bounds, else raise.

    Raises
    ------
    TypeError
        If ``value`` is not a real number (bool is refused).
    ValueError
        If it is not finite or lies outside ``[low, high]`` (open ends as flagged).
    """
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise ArgumentTypeError(
            f"{name} must be a real number, got {type(value).__name__} {value!r}"
        )
    value = float(value)
    lo = "(" if low_open else "["
    hi = ")" if high_open else "]"
    allowed = f"{lo}{'-inf' if low is None else low}, {'inf' if high is None else high}{hi}"
    bad = not math.isfinite(value)
    if low is not None:
        bad = bad or value < low or (low_open and value == low)
    if high is not None:
        bad = bad or value > high or (high_open and value == high)
    if bad:
        raise InvalidArgumentError(f"{name} must be finite and in {allowed}, got {value!r}")
    return value


def check_int(name: str, value: object, *, low: int | None = None, high: int | None = None) -> int:
    """Return ``value`` as a Python int in ``[low, high]``, else raise TypeError/ValueError."""
    if isinstance(value, bool):
        raise ArgumentTypeError(f"{name} must be an integer, got bool {value!r}")
    try:
        # operator.index raises the TypeError for anything that is no SupportsIndex
        value = operator.index(cast("SupportsIndex", value))
    except TypeError:
        raise ArgumentTypeError(
            f"{name} must be an integer, got {type(value).__name__} {value!r}"
        ) from None
    if (low is not None and value < low) or (high is not None and value > high):
        raise InvalidArgumentError(
            f"{name} must be an integer in [{'-inf' if low is None else low}, "
            f"{'inf' if high is None else high}], got {value!r}"
        )
    return value


def check_choice(name: str, value: _T, choices: Collection[object]) -> _T:
    """Return ``value`` if it is one of ``choices``, else raise ValueError listing them."""
    try:
        hash(value)  # an array or a list is no choice (and `in` would compare it element-wise)
        known = value in choices
    except TypeError:
        known = False
    if not known:
        listed = ", ".join(repr(c) for c in choices)
        raise InvalidArgumentError(f"{name} must be one of {listed}, got {value!r}")
    return value


def check_items(name: str, value: object, count: int, form: str) -> tuple[object, ...]:
    """``value`` as a tuple of ``count`` items (unchecked), else a TypeError saying ``name``
    must be ``form`` (e.g. ``"a tuple (x0, y0, x1, y1)"``)."""
    try:
        # tuple() raises the TypeError handled below for anything not iterable
        items = tuple(cast("Iterable[object]", value))
    except TypeError:
        items = ()
    if len(items) != count:
        raise ArgumentTypeError(f"{name} must be {form}, got {value!r}")
    return items


def check_vector(name: str, value: object) -> tuple[float, float, float]:
    """``value`` as three finite floats ``(x, y, z)`` (any sequence or array of three real
    numbers), else an error naming ``name`` and the offending component."""
    if isinstance(value, str):
        raise ArgumentTypeError(f"{name} must be three numbers (x, y, z), got {value!r}")
    items = check_items(name, value, 3, "three numbers (x, y, z)")
    x, y, z = (check_real(f"{name}[{i}]", v) for i, v in enumerate(items))
    return x, y, z


def check_shape(name: str, shape: object, *, max_side: int = 1 << 16) -> tuple[int, int]:
    """Return ``(rows, cols)`` as Python ints, each in ``[1, max_side]``.

    Raises
    ------
    TypeError
        If ``shape`` is not a pair of integers.
    ValueError
        If a side is zero, negative or larger than ``max_side``.
    """
    try:
        # unpacking raises the TypeError or ValueError handled below
        rows, cols = cast("Iterable[object]", shape)
    except (TypeError, ValueError):
        raise ArgumentTypeError(f"{name} must be a pair (rows, cols), got {shape!r}") from None
    rows = check_int(f"{name}[0] (rows)", rows, low=1, high=max_side)
    cols = check_int(f"{name}[1] (cols)", cols, low=1, high=max_side)
    return rows, cols


def check_coordinates(names: str, *values: object) -> tuple[np.ndarray, ...]:
    """Real coordinate arrays ``values`` (array_like) as broadcast float64 arrays; ``names``
    names them together (``"x, y"``) in the errors."""
    arrays = []
    for value in values:
        try:
            arr = np.asarray(value)
        except (TypeError, ValueError):
            arr = None
        if arr is None or arr.dtype == object or arr.dtype.kind not in "biuf":
            shown = type(value).__name__ if arr is None else f"dtype {arr.dtype}"
            raise ArgumentTypeError(f"{names} must be arrays of real numbers, got {shown}")
        arrays.append(arr.astype(np.float64, copy=False))
    try:
        return np.broadcast_arrays(*arrays)
    except ValueError:
        shapes = ", ".join(str(a.shape) for a in arrays)
        raise InvalidArgumentError(
            f"{names} must broadcast together, got shapes {shapes}"
        ) from None


def is_dask_array(value: object) -> TypeGuard[dask.array.Array]:
    """Whether ``value`` is a ``dask.array.Array`` (without importing Dask)."""
    return type(value).__module__.startswith("dask.") and hasattr(value, "map_overlap")
