"""The sRGB transfer functions (IEC 61966-2-1), element-wise on every channel.

    linear = c / 12.92                      for c <= 0.04045
             ((c + 0.055) / 1.055) ** 2.4   above
    srgb   = 12.92 l                        for l <= 0.0031308
             1.055 l ** (1 / 2.4) - 0.055   above

Negative values map through the linear segment (no clamping).
"""

from __future__ import annotations

from ..graph import ops
from ..graph.field import Field

__all__ = ["linear_to_srgb", "srgb_to_linear"]


def srgb_to_linear(c: object) -> Field:
    """sRGB-encoded values (e.g. a colour picked in an image editor) to linear light.

    Examples
    --------
    >>> import texlib as tl
    >>> round(float(tl.srgb_to_linear(0.5).render((1, 1))[0, 0]), 6)
    0.214041
    """
    value = ops.as_field(c, "c")
    curve = ((ops.maximum(value, 0.04045) + 0.055) / 1.055) ** 2.4
    return ops.select(value <= 0.04045, value / 12.92, curve)


def linear_to_srgb(v: object) -> Field:
    """Linear light to sRGB-encoded values (what an 8-bit image file holds).

    Examples
    --------
    >>> import texlib as tl
    >>> round(float(tl.linear_to_srgb(0.214041).render((1, 1))[0, 0]), 5)
    0.5
    """
    value = ops.as_field(v, "v")
    curve = 1.055 * ops.maximum(value, 0.0031308) ** (1 / 2.4) - 0.055
    return ops.select(value <= 0.0031308, 12.92 * value, curve)
