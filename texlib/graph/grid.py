"""Pixel-centre grids: where each pixel of a render samples the field.

Pixel ``(r, c)`` of a ``(rows, cols)`` render over ``region = (x0, y0, x1, y1)`` samples

    x = x0 + (c + 0.5) * ((x1 - x0) / cols),   y = y0 + (r + 0.5) * ((y1 - y0) / rows)

(docs/noise_spec.md section 1). Exact regions need a tile and the whole
render to compute *the same float64 numbers* for shared pixels, but ``0.3 + (c + 0.5) * 0.002``
and ``(c + 150.5) * 0.002`` differ in the last bit. So when the pitch is a simple fraction and
``x0`` lies on the pitch grid (within 1e-6 of a pixel), the axis is put in the canonical form
``x = (g0 + c + 0.5) * pitch`` with an integer pixel offset ``g0`` and the pitch rounded once
from that fraction. Every region cut from one grid then shares ``pitch`` and differs only in
``g0``, so shared pixels get identical coordinates, bit for bit.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from fractions import Fraction

from .._runtime.validate import check_real
from ..errors import ArgumentTypeError, InvalidArgumentError

__all__ = ["AxisGrid", "axis_grid", "check_region"]

_MAX_DENOMINATOR = 1 << 24
_ON_GRID_PIXELS = 1e-6


@dataclass(frozen=True)
class AxisGrid:
    """Sample positions ``origin + (offset + i + 0.5) * pitch`` for ``i`` in ``[0, n)``."""

    origin: float
    offset: int
    pitch: float

    def positions(self, n):
        """Return the float64 positions of samples ``0 .. n-1`` (as the kernel computes)."""
        import numpy as np

        idx = (np.arange(n, dtype=np.int64) + self.offset).astype(np.float64)
        return self.origin + (idx + 0.5) * self.pitch


def axis_grid(lo: float, hi: float, n: int) -> AxisGrid:
    """Return the canonical :class:`AxisGrid` of ``n`` pixels over ``[lo, hi)``."""
    step = (hi - lo) / n
    simple = Fraction(step).limit_denominator(_MAX_DENOMINATOR)
    pitch = float(simple)
    if pitch > 0 and abs(pitch - step) <= 4 * math.ulp(step):
        g = lo / pitch
        g0 = round(g)
        if abs(g - g0) <= _ON_GRID_PIXELS and abs(g0) < 2**52:
            return AxisGrid(0.0, int(g0), pitch)
    return AxisGrid(lo, 0, step)


def check_region(region):
    """Validate ``region = (x0, y0, x1, y1)``; return it as floats (default the unit square).

    Raises
    ------
    TypeError
        If it is not a sequence of four real numbers.
    ValueError
        If a bound is not finite or ``x1 <= x0`` or ``y1 <= y0``.
    """
    if region is None:
        return (0.0, 0.0, 1.0, 1.0)
    try:
        values = tuple(region)
    except TypeError:
        raise ArgumentTypeError(
            f"region must be a tuple (x0, y0, x1, y1), got {region!r}"
        ) from None
    if len(values) != 4:
        raise ArgumentTypeError(f"region must be a tuple (x0, y0, x1, y1), got {region!r}")
    x0, y0, x1, y1 = (check_real(f"region[{i}]", v) for i, v in enumerate(values))
    if not (x1 > x0 and y1 > y0):
        raise InvalidArgumentError(
            f"region must have x1 > x0 and y1 > y0, got (x0, y0, x1, y1) = {values!r}"
        )
    return (x0, y0, x1, y1)
