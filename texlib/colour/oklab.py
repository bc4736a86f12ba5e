"""Oklab (Ottosson 2020, "A perceptual color space for image processing"): linear sRGB to
a perceptual lightness L and opponent axes a, b, and back, as graph nodes.

    lms  = M1 rgb,   lms' = cbrt(lms),   Lab = M2 lms'
    rgb  = M1^-1 (M2^-1 Lab)^3

Constant colours convert in Python (:func:`oklab_of`), fields in the kernel.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from ..graph import ops
from ..graph.field import Field

__all__ = ["from_oklab", "oklab_of", "to_oklab"]

_M1 = (
    (0.4122214708, 0.5363325363, 0.0514459929),
    (0.2119034982, 0.6806995451, 0.1073969566),
    (0.0883024619, 0.2817188376, 0.6299787005),
)
_M2 = (
    (0.2104542553, 0.7936177850, -0.0040720468),
    (1.9779984951, -2.4285922050, 0.4505937099),
    (0.0259040371, 0.7827717662, -0.8086757660),
)
_M2_INVERSE = (
    (1.0, 0.3963377774, 0.2158037573),
    (1.0, -0.1055613458, -0.0638541728),
    (1.0, -0.0894841775, -1.2914855480),
)
_M1_INVERSE = (
    (4.0767416621, -3.3077115913, 0.2309699292),
    (-1.2684380046, 2.6097574011, -0.3413193965),
    (-0.0041960863, -0.7034186147, 1.7076147010),
)


def _apply(matrix: Sequence[Sequence[float]], v: Sequence[Any]) -> list[Any]:
    """``matrix v`` for three fields or three numbers."""
    return [row[0] * v[0] + row[1] * v[1] + row[2] * v[2] for row in matrix]


def _cbrt(v: Field) -> Field:
    """The real cube root (negative for negative values)."""
    magnitude = ops.abs(v) ** (1.0 / 3.0)
    return ops.select(v < 0, -magnitude, magnitude)


def to_oklab(rgb: Field) -> Field:
    """Linear sRGB (3 channels) to Oklab ``(L, a, b)``."""
    lms = _apply(_M1, ops.split(rgb))
    return ops.stack(*_apply(_M2, [_cbrt(c) for c in lms]))


def from_oklab(lab: Field) -> Field:
    """Oklab ``(L, a, b)`` to linear sRGB (3 channels)."""
    lms = [c**3 for c in _apply(_M2_INVERSE, ops.split(lab))]
    return ops.stack(*_apply(_M1_INVERSE, lms))


def oklab_of(rgb: Sequence[float]) -> tuple[float, float, float]:
    """A constant linear sRGB colour in Oklab."""
    cubes = [abs(c) ** (1 / 3) * (1 if c >= 0 else -1) for c in _apply(_M1, rgb)]
    lightness, a, b = _apply(_M2, cubes)
    return lightness, a, b
