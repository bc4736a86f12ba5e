"""Image arrays: the checks every image operation applies, and their planar layout.

Arrays are 2-D ``(rows, cols)`` or ``(rows, cols, channels)`` of float32, float64, uint8 or
uint16, any strides. Kernels read them as C-contiguous planes ``(channels, rows, cols)`` in a
working precision: the input's own for floats (float64 needs a device with fp64, otherwise
float32), float32 for integers.
"""

from __future__ import annotations

import numpy as np

from .._runtime.context import Runtime
from ..errors import ArgumentTypeError, InvalidArgumentError

__all__ = ["DTYPES", "MAX_SIDE", "check_array", "planes_of", "to_layout", "work_dtype"]

DTYPES = (np.dtype(np.float32), np.dtype(np.float64), np.dtype(np.uint8), np.dtype(np.uint16))
#: Largest side of an image operation's input or output.
MAX_SIDE = 1 << 16


def check_array(image: object, name: str = "image") -> np.ndarray:
    """``image`` as a checked array (lists and tuples converted), else TypeError/ValueError
    naming ``name``."""
    if not isinstance(image, np.ndarray):
        if isinstance(image, (list, tuple)):
            image = np.asarray(image)
        else:
            raise ArgumentTypeError(
                f"{name} must be a numpy array or a texlib Field, got {type(image).__name__}"
            )
    if image.dtype not in DTYPES:
        listed = ", ".join(str(d) for d in DTYPES)
        raise ArgumentTypeError(f"{name} must have dtype {listed}; got {image.dtype}")
    if image.ndim not in (2, 3):
        raise InvalidArgumentError(
            f"{name} must be 2-D (rows, cols) or 3-D (rows, cols, channels), got shape "
            f"{image.shape}"
        )
    if min(image.shape) < 1:
        raise InvalidArgumentError(f"{name} must not be empty, got shape {image.shape}")
    if max(image.shape[:2]) > MAX_SIDE:
        raise InvalidArgumentError(f"{name}: sides must be at most {MAX_SIDE}, got {image.shape}")
    return image


def work_dtype(rt: Runtime, dtype: np.dtype) -> np.dtype:
    """The precision a kernel works in for images of ``dtype`` on ``rt``'s device."""
    if dtype == np.float64 and rt.facts.fp64:
        return np.dtype(np.float64)
    return np.dtype(np.float32)


def planes_of(image: np.ndarray, work: np.typing.DTypeLike) -> np.ndarray:
    """``(P, rows, cols)`` C-contiguous planes of a 2-D or 3-D array (no copy when possible)."""
    if image.ndim == 2:
        return np.ascontiguousarray(image, dtype=work)[None]
    return np.ascontiguousarray(np.moveaxis(image, -1, 0), dtype=work)


def to_layout(
    planes: np.ndarray, channels: int | None, dtype: np.dtype, *, integers: str = "round"
) -> np.ndarray:
    """Planes ``(P, rows, cols)`` -> ``(rows, cols)`` (``channels`` None) or ``(rows, cols,
    channels)`` of ``dtype``. Integer dtypes are rounded to nearest (ties to even) and
    clamped to their range (``integers="round"``), or returned as float32 (``"float"``:
    signed results such as derivatives)."""
    res = planes[0] if channels is None else np.ascontiguousarray(np.moveaxis(planes, 0, -1))
    if dtype.kind == "u":
        if integers == "float":
            return res.astype(np.float32, copy=False)
        info = np.iinfo(dtype)
        rounded: np.ndarray = np.clip(np.rint(res), info.min, info.max)  # ufuncs give Any
        return rounded.astype(dtype)
    return res.astype(dtype, copy=False)
