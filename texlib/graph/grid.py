"""Pixel-centre grids: where each pixel of a render samples the field.

Pixel ``(r, c)`` of a ``(rows, cols)`` render over ``region = (x0, y0, x1, y1)`` samples

    x = x0 + (c + 0.5) * ((x1 - x0) / cols),   y = y0 + (r + 0.5) * ((y1 - y0) / rows)

(docs/noise_spec.md section 1). Exact regions need a tile and the whole render to compute
*the same float64 numbers* for shared pixels, but ``0.3 + (c + 0.5) * 0.002`` and
``(c + 150.5) * 0.002`` differ in the last bit. So each axis is put, where it can be, in the
canonical form ``x = (g0 + c + 0.5) * pitch``, with an integer pixel offset ``g0`` and a pitch
that depends only on the grid, not on the region cut from it:

- the pitch is the simplest fraction ``p/q`` (smallest ``q``, at most 2^24) within the
  rounding that ``(x1 - x0) / cols`` carries: a few ulps of the step, plus the ulps of ``x0``
  and ``x1`` themselves divided by ``cols`` (at ``x0 = 1e8`` the bounds are only known to
  1.5e-8), rounded once to float64;
- ``g0 = x0 / pitch`` must be within 1e-6 of an integer, or within the float64 rounding of
  ``x0`` (in pixels) where that is larger, and that rounding must stay below 1e-3 pixel;
- or the grid is shifted by a simple phase: ``x0 / pitch`` is within that rounding (below
  1e-4 pixel then) of ``g0 + a/b`` with ``b <= 32``, and the axis is
  ``x = phase + (g0 + c + 0.5) * pitch`` with ``phase = (a/b) * pitch`` rounded once.

Every region cut from one such grid then shares ``pitch`` (and ``phase``) and differs only in
``g0``, so shared pixels get identical coordinates, bit for bit. The limits make the snap
unambiguous: two fractions within the tolerance of one value cannot both qualify. An axis
that is not of this form (its pitch no fraction with a denominator up to 2^24, or its start
neither on the pitch grid nor a simple phase off it) keeps the plain formula: a region of it
is accurate, but not promised to match another render's bits.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass
from fractions import Fraction
from typing import TYPE_CHECKING

from .._runtime.validate import check_items, check_real
from ..errors import InvalidArgumentError

if TYPE_CHECKING:
    import numpy as np

__all__ = ["AxisGrid", "axis_grid", "check_region"]

_MAX_DENOMINATOR = 1 << 24  # of the pitch
_MAX_PHASE_DENOMINATOR = 32  # of the grid's phase, in pixels
_ON_GRID_PIXELS = 1e-6  # how far from its fraction a grid may be measured, at least
_MAX_SNAP_PIXELS = 1e-3  # ... at most, for a grid on pitch multiples
_MAX_PHASE_SNAP_PIXELS = 1e-4  # ... at most, for a grid with a phase (1/32**2 > 4e-4)


@dataclass(frozen=True)
class AxisGrid:
    """Sample positions ``origin + (offset + i + 0.5) * pitch`` for ``i`` in ``[0, n)``.

    ``exact``: the axis is canonical (``origin`` and ``pitch`` depend only on the grid, not
    on the region cut from it), so other regions of the grid give the same bits."""

    origin: float
    offset: int
    pitch: float
    exact: bool = False

    def positions(self, n: int) -> np.ndarray:
        """Return the float64 positions of samples ``0 .. n-1`` (as the kernel computes)."""
        import numpy as np

        idx = (np.arange(n, dtype=np.int64) + self.offset).astype(np.float64)
        return self.origin + (idx + 0.5) * self.pitch


def _simplest_fraction(lo: Fraction, hi: Fraction, limit: int, depth: int = 0) -> Fraction | None:
    """The fraction with the smallest denominator in ``[lo, hi]`` (``0 < lo <= hi``), by
    continued fractions (the Stern-Brocot descent); None past a denominator of ``limit``."""
    whole = math.floor(lo)
    if whole == lo:
        return Fraction(whole)
    if whole + 1 <= hi:
        return Fraction(whole + 1)
    if depth > 64:
        return None
    inner = _simplest_fraction(1 / (hi - whole), 1 / (lo - whole), limit, depth + 1)
    if inner is None:
        return None
    found = whole + 1 / inner
    return found if found.denominator <= limit else None


@functools.lru_cache(maxsize=4096)  # a render's axes are asked for again and again
def axis_grid(lo: float, hi: float, n: int) -> AxisGrid:
    """Return the canonical :class:`AxisGrid` of ``n`` pixels over ``[lo, hi)`` where the axis
    has one (see the module docstring), else the plain one."""
    step = (hi - lo) / n
    plain = AxisGrid(lo, 0, step)
    if not step > 0:
        return plain
    slack = 4 * math.ulp(step) + 2 * (math.ulp(lo) + math.ulp(hi)) / n
    simple = _simplest_fraction(Fraction(step - slack), Fraction(step + slack), _MAX_DENOMINATOR)
    if simple is None:
        return plain
    pitch = float(simple)
    g = lo / pitch
    tolerance = max(_ON_GRID_PIXELS, 4 * math.ulp(lo) / pitch)
    g0 = round(g)
    if abs(g0) >= 2**52 or tolerance > _MAX_SNAP_PIXELS:
        return plain
    if abs(g - g0) <= tolerance:
        return AxisGrid(0.0, int(g0), pitch, exact=True)
    if tolerance > _MAX_PHASE_SNAP_PIXELS:
        return plain
    # a grid shifted by a simple fraction of a pixel (x0 = 10000.123 at 300 pixels per unit)
    g0 = math.floor(g)
    frac = g - g0
    phase = _simplest_fraction(
        Fraction(frac - tolerance), Fraction(frac + tolerance), _MAX_PHASE_DENOMINATOR
    )
    if phase is None or not 0 < phase < 1:
        return plain
    return AxisGrid(float(phase * simple), int(g0), pitch, exact=True)


def check_region(region: object) -> tuple[float, float, float, float]:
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
    values = check_items("region", region, 4, "a tuple (x0, y0, x1, y1)")
    x0, y0, x1, y1 = (check_real(f"region[{i}]", v) for i, v in enumerate(values))
    if not (x1 > x0 and y1 > y0):
        raise InvalidArgumentError(
            f"region must have x1 > x0 and y1 > y0, got (x0, y0, x1, y1) = {values!r}"
        )
    return (x0, y0, x1, y1)
