"""What a neighbourhood operation reads: an array, or a field rendered with exactly its halo.

A filter of a :class:`~texlib.Field` with ``shape=`` (and ``region=``) filters the field over
the unit square on the output's pixel grid (``1 / pitch`` pixels across), extended past the
unit square by the border mode. So a region's result equals the same pixels of the whole
image's result, bit for bit, and ``wrap`` gives a periodic (tileable) result for any field.
A region whose halo lies inside the unit square is one halo render
(:meth:`Field.render(..., halo=k) <texlib.Field.render>`); halo pixels outside the unit
square are rendered where the mode maps them (for ``wrap``, the opposite side), never
extrapolated, so the result does not depend on whether the field happens to be tileable.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._runtime.context import Runtime
from .._runtime.validate import check_shape
from ..errors import ArgumentTypeError, InvalidArgumentError
from ..graph.field import Field
from ..graph.grid import check_region
from .arrays import MAX_SIDE, check_array, planes_of, work_dtype
from .border import Border, border_index

__all__ = ["Source", "source_of", "whole_grid"]

Taps = tuple[tuple[int, int], tuple[int, int]]


@dataclass
class Source:
    """What a kernel reads: planes ``(P, in_rows, in_cols)`` in the working dtype, the
    output shape, and where output pixel (0, 0) lies in the input (``offset``)."""

    planes: np.ndarray
    out_shape: tuple[int, int]
    offset: tuple[int, int]
    channels: int | None
    dtype: np.dtype  # of the result (the input's dtype; float32 for fields)

    @property
    def in_shape(self) -> tuple[int, int]:
        """``(in_rows, in_cols)``."""
        return self.planes.shape[1:]


def source_of(
    rt: Runtime,
    image: object,
    shape: tuple[int, int] | None,
    region: tuple[float, float, float, float] | None,
    taps: Taps,
    mode: Border,
    cval: float,
    name: str = "image",
) -> Source:
    """Prepare what the kernel reads. ``taps = ((dy_min, dy_max), (dx_min, dx_max))`` are the
    input offsets an output pixel reads (the halo).

    Raises
    ------
    TypeError
        ``shape`` missing for a field, or ``shape``/``region`` given with an array.
    ValueError
        A region whose pixel pitch does not divide the unit square.
    """
    if isinstance(image, Field):
        if shape is None:
            raise ArgumentTypeError(f"shape=(rows, cols) is required when {name} is a Field")
        return _field_source(rt, image, shape, region, taps, mode, cval)
    if shape is not None or region is not None:
        raise ArgumentTypeError(f"shape= and region= apply only when {name} is a Field")
    image = check_array(image, name)
    planes = planes_of(image, work_dtype(rt, image.dtype))
    channels = image.shape[2] if image.ndim == 3 else None
    return Source(planes, image.shape[:2], (0, 0), channels, image.dtype)


def whole_grid(lo: float, hi: float, n: int, axis: str) -> tuple[int, int]:
    """Pixels across the unit square (N) and the region's first global pixel (g0).

    Raises
    ------
    ValueError
        If the pitch does not divide the unit square or the region is off its grid.
    """
    count = n / (hi - lo)
    whole = round(count)
    g0 = round(lo * whole) if whole >= 1 else 0
    if (
        whole < 1
        or whole > (1 << 24)
        or abs(count - whole) > 1e-9 * max(count, 1.0)
        or abs(lo * whole - g0) > 1e-6
    ):
        raise InvalidArgumentError(
            f"region: along {axis} the pixel pitch {(hi - lo) / n!r} must divide the unit "
            f"square (1/pitch an integer up to 2^24) and the region must start on that grid, "
            f"so that the filtered image is defined; got {n} pixels over [{lo!r}, {hi!r})"
        )
    return whole, g0


def _runs(values: np.ndarray) -> list[tuple[int, int, int]]:
    """Split sorted unique ints into ``(start, stop, position)`` runs of consecutive values."""
    breaks = np.flatnonzero(np.diff(values) != 1) + 1
    starts = np.concatenate(([0], breaks))
    stops = np.concatenate((breaks, [len(values)]))
    return [
        (int(values[a]), int(values[b - 1]) + 1, int(a)) for a, b in zip(starts, stops, strict=True)
    ]


def _field_source(
    rt: Runtime,
    field: Field,
    shape: tuple[int, int],
    region: tuple[float, float, float, float] | None,
    taps: Taps,
    mode: Border,
    cval: float,
) -> Source:
    rows, cols = check_shape("shape", shape, max_side=MAX_SIDE)
    x0, y0, x1, y1 = check_region(region)
    (ny, gy0), (nx, gx0) = whole_grid(y0, y1, rows, "y"), whole_grid(x0, x1, cols, "x")
    channels = field.channels if field.channels > 1 else None
    work = np.dtype(np.float32)
    halo = max(0, -taps[0][0], taps[0][1], -taps[1][0], taps[1][1])
    if gy0 >= halo and gy0 + rows + halo <= ny and gx0 >= halo and gx0 + cols + halo <= nx:
        # every pixel the kernel reads lies inside the unit square: one halo render (the
        # region rebuilt from its pixel indices, on the unit square's canonical grid)
        square = (gx0 / nx, gy0 / ny, (gx0 + cols) / nx, (gy0 + rows) / ny)
        block = field.render((rows, cols), region=square, halo=halo, ctx=rt)
        return Source(planes_of(block, work), (rows, cols), (halo, halo), channels, work)
    plan = []
    for whole, g0, n, (dmin, dmax) in ((ny, gy0, rows, taps[0]), (nx, gx0, cols, taps[1])):
        first, last = g0 + dmin, g0 + n - 1 + dmax
        if mode == Border.CONSTANT:
            # The part of the halo inside the unit square; the kernel supplies cval past
            # the square's edges itself, exactly as for the whole image (scipy's two 1-D
            # passes see cval, not a filtered cval, beyond the edge).
            a, b = max(first, 0), min(last, whole - 1)
            if a <= b and b - a + 1 < whole:
                plan.append((whole, np.arange(a, b + 1), g0 - a))
            else:
                plan.append((whole, np.arange(whole), g0))
        elif last - first + 1 < whole:
            # Halo: the needed pixels, mapped into the unit square by the mode.
            index = border_index(np.arange(first, last + 1), whole, mode)
            plan.append((whole, index, -dmin))
        else:
            # The halo covers the whole axis: render it once, the kernel maps the borders.
            plan.append((whole, np.arange(whole), g0))
    (ny, iy, oy), (nx, ix, ox) = plan
    uy, ux = np.unique(iy[iy >= 0]), np.unique(ix[ix >= 0])
    tail = (field.channels,) if channels else ()
    padded = np.full((len(iy), len(ix), *tail), cval, np.float32)
    if uy.size and ux.size:
        compact = np.empty((len(uy), len(ux), *tail), np.float32)
        for ya, yb, yp in _runs(uy):
            for xa, xb, xp in _runs(ux):
                block = field.render(
                    (yb - ya, xb - xa), region=(xa / nx, ya / ny, xb / nx, yb / ny), ctx=rt
                )
                compact[yp : yp + yb - ya, xp : xp + xb - xa] = block
        ry, rx = np.flatnonzero(iy >= 0), np.flatnonzero(ix >= 0)
        padded[np.ix_(ry, rx)] = compact[
            np.ix_(np.searchsorted(uy, iy[ry]), np.searchsorted(ux, ix[rx]))
        ]
    return Source(planes_of(padded, work), (rows, cols), (oy, ox), channels, work)
