"""Scanline polygon fill, binary (top-left rule) or anti-aliased (exact pixel coverage)."""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, cast

import numpy as np

from .._runtime.buffers import OutputBuffer, copied_buffer, new_output
from .._runtime.context import ContextArg, Runtime, runtime
from .._runtime.memory import opencl_operation
from .._runtime.validate import check_choice, check_shape
from ..errors import ArgumentTypeError
from ._shared import (
    Contours,
    Plan,
    as_contours,
    band_local,
    check_out,
    check_value,
    kernel,
    real_dtype,
    sample_rows,
)

if TYPE_CHECKING:
    from .._runtime.launch import LaunchArgs

__all__ = ["fill_polygon"]

_RULES = ("nonzero", "evenodd")


# ---- edge tables (host side, float64) ----------------------------------------------------------


def _oriented(
    x0: np.ndarray, y0: np.ndarray, x1: np.ndarray, y1: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Non-horizontal edges oriented top to bottom, with direction +1 (down) / -1 (up)."""
    keep = y0 != y1
    x0, y0, x1, y1 = x0[keep], y0[keep], x1[keep], y1[keep]
    down = y1 > y0
    xt, yt = np.where(down, x0, x1), np.where(down, y0, y1)
    xb, yb = np.where(down, x1, x0), np.where(down, y1, y0)
    return xt, yt, xb, yb, np.where(down, 1, -1).astype(np.int32)


def _binary_table(
    contours: Contours, rows: int, cols: int
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The edges of the binary fill: (edges (E, 4) = xt, yt, xb, yb; directions; first and
    end sample rows)."""
    xt, yt, xb, yb, d = _oriented(*contours.edges())
    r0, r1 = sample_rows(yt, yb, rows)
    # a crossing at x >= cols is right of every pixel centre: it changes nothing
    keep = (r1 > r0) & (np.minimum(xt, xb) < cols)
    edges = np.stack([xt, yt, xb, yb], axis=1)[keep]
    return edges, d[keep], r0[keep], r1[keep]


def _cover_table(
    contours: Contours, rows: int, cols: int
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The pieces of the coverage fill: (pieces (P, 4) = x0, y0, y1, slope, or xmin, y, y,
    xmax for horizontal edges; directions (0 for horizontal); first and end strips).

    Edges are clipped to y in [0, rows] and clamped to x in [0, cols] (split where they cross
    x = 0 or x = cols). Neither changes the coverage of any pixel nor the winding number of
    any point inside the canvas; pieces right of the canvas are dropped.
    """
    x0, y0, x1, y1 = contours.edges()
    parts: list[tuple[np.ndarray, np.ndarray, np.ndarray]] = []
    # horizontal edges strictly inside a strip: they only join clusters
    hz = (y0 == y1) & (y0 > 0) & (y0 < rows) & (y0 != np.floor(y0))
    if hz.any():
        xl = np.clip(np.minimum(x0[hz], x1[hz]), 0, cols)
        xr = np.clip(np.maximum(x0[hz], x1[hz]), 0, cols)
        y = y0[hz]
        ok = xl < cols
        r = np.floor(y[ok]).astype(np.int64)
        parts.append(
            (
                np.stack([xl[ok], y[ok], y[ok], xr[ok]], axis=1),
                np.zeros(int(ok.sum()), np.int32),
                np.stack([r, r + 1], axis=1),
            )
        )
    xt, yt, xb, yb, d = _oriented(x0, y0, x1, y1)
    keep = (yb > 0) & (yt < rows)
    xt, yt, xb, yb, d = xt[keep], yt[keep], xb[keep], yb[keep], d[keep]

    def x_at(y: np.ndarray) -> np.ndarray:
        x: np.ndarray = xt + (xb - xt) * ((y - yt) / (yb - yt))  # NumPy's operators give Any
        return x

    ya, yz = np.maximum(yt, 0.0), np.minimum(yb, float(rows))
    with np.errstate(invalid="ignore", divide="ignore"):
        xa = np.where(ya != yt, x_at(ya), xt)
        xz = np.where(yz != yb, x_at(yz), xb)
        breaks = [ya]
        for bound in (0.0, float(cols)):
            t = (bound - xa) / (xz - xa)
            inner = (t > 0) & (t < 1)
            breaks.append(np.where(inner, ya + (yz - ya) * t, yz))
        breaks.append(yz)
        ys = np.sort(np.stack(breaks, axis=1), axis=1)
        height = yz - ya

        def line_x(y: np.ndarray) -> np.ndarray:
            return np.where(
                y == ya, xa, np.where(y == yz, xz, xa + (xz - xa) * ((y - ya) / height))
            )

        for k in range(3):
            pa, pb = ys[:, k], ys[:, k + 1]
            sa, sb = np.clip(line_x(pa), 0, cols), np.clip(line_x(pb), 0, cols)
            ok = (pb > pa) & (np.minimum(sa, sb) < cols)
            if not ok.any():
                continue
            pa, pb, sa, sb = pa[ok], pb[ok], sa[ok], sb[ok]
            slope = (sb - sa) / (pb - pa)
            r0 = np.clip(np.floor(pa), 0, rows).astype(np.int64)
            r1 = np.clip(np.ceil(pb), 0, rows).astype(np.int64)
            parts.append((np.stack([sa, pa, pb, slope], axis=1), d[ok], np.stack([r0, r1], axis=1)))
    if not parts:
        return np.zeros((0, 4)), np.zeros(0, np.int32), np.zeros(0, np.int64), np.zeros(0, np.int64)
    pieces = np.concatenate([p[0] for p in parts])
    dirs = np.concatenate([p[1] for p in parts]).astype(np.int32)
    ranges = np.concatenate([p[2] for p in parts])
    return pieces, dirs, ranges[:, 0], ranges[:, 1]


# ---- launches --------------------------------------------------------------------------------


def _paint_binary(
    rt: Runtime,
    canvas: np.ndarray,
    contours: Contours,
    rows: int,
    cols: int,
    evenodd: bool,
    values: np.ndarray,
) -> None:
    """Paint the spans of the binary fill with ``values`` into the C-contiguous float32
    ``canvas`` ((rows, cols) or (rows, cols, ch)), leaving other pixels as they are."""
    facts = rt.facts
    edges, dirs, r0, r1 = _binary_table(contours, rows, cols)
    if len(edges) == 0:
        return
    plan = Plan(rt.context, r0, r1, rows)
    if plan.nbands == 0:
        return
    ch = 1 if canvas.ndim == 2 else canvas.shape[2]
    fill = kernel(rt, "scanline.cl", "scanline_fill_spans")
    cache = rt.cache
    with cache.scratch_lock, OutputBuffer(rt, canvas, keep_contents=True) as cv:
        fill.launch(
            rt.queue,
            (plan.nbands,),
            local_size=band_local(facts),
            canvas=cv.buffer,
            cols=cols,
            ch=ch,
            edge=copied_buffer(rt.context, edges[plan.order].astype(real_dtype(facts))),
            edir=copied_buffer(rt.context, dirs[plan.order]),
            act=cache.scratch("act", 4 * plan.slots),
            key=cache.scratch("key", 4 * plan.slots),
            evenodd=int(evenodd),
            value=copied_buffer(rt.context, values.astype(np.float32)),
            **plan.args(rows),
        )


def _cover(
    rt: Runtime, contours: Contours, rows: int, cols: int, evenodd: bool, value: float
) -> np.ndarray:
    """A new float32 (rows, cols) canvas: value times the exact coverage of each pixel."""
    facts = rt.facts
    rdt = real_dtype(facts)
    canvas = new_output(rt, "polygon coverage", (rows, cols), np.float32, zeroed=True)
    pieces, dirs, r0, r1 = _cover_table(contours, rows, cols)
    if len(pieces) == 0:
        return canvas
    plan = Plan(rt.context, r0, r1, rows)
    if plan.nbands == 0:
        return canvas
    cover = kernel(rt, "scanline.cl", "scanline_cover_spans")
    cache = rt.cache
    sizes = {"act": 4, "key": 4, "sb": 4, "so": 4, "sact": 4, "k1": rdt.itemsize}
    sizes.update(k2=rdt.itemsize, sya=rdt.itemsize, syb=rdt.itemsize, scur=4, yop=rdt.itemsize)
    with cache.scratch_lock, OutputBuffer(rt, canvas, keep_contents=True) as cv:
        cover.launch(
            rt.queue,
            (plan.nbands,),
            local_size=band_local(facts),
            canvas=cv.buffer,
            cols=cols,
            edge=copied_buffer(rt.context, pieces[plan.order].astype(rdt)),
            edir=copied_buffer(rt.context, dirs[plan.order]),
            evenodd=int(evenodd),
            value=value,
            # a dict of buffers, splatted (see LaunchArgs)
            **cast(
                "LaunchArgs",
                {name: cache.scratch(name, size * plan.slots) for name, size in sizes.items()},
            ),
            **plan.args(rows),
        )
    return canvas


# ---- public API ------------------------------------------------------------------------------


@opencl_operation("fill_polygon")
def fill_polygon(
    shape: tuple[int, int],
    polygons: np.typing.ArrayLike,
    *,
    rule: str = "nonzero",
    value: float | Sequence[float] = 1.0,
    antialias: bool = False,
    out: np.ndarray | None = None,
    ctx: ContextArg = None,
) -> np.ndarray:
    """Fill polygons with the lecture notes' scanline ("ordered") fill, binary or anti-aliased.

    Parameters
    ----------
    shape : (int, int)
        ``(rows, cols)`` of the canvas, each in [1, 65536].
    polygons : array_like or sequence of array_like
        One ``(N, 2)`` array of ``(x, y)`` vertices (pixel units, N >= 3, finite), or a
        sequence of them (contours, closed implicitly); contours combine under ``rule``, so
        holes are contours inside others (oppositely oriented for ``"nonzero"``). A
        ``(K, N, 2)`` array is K contours. Vertices may lie anywhere, far outside the canvas
        too. Pixel ``(r, c)`` covers ``[c, c+1) x [r, r+1)``, its centre is
        ``(c + 0.5, r + 0.5)``.
    rule : {"nonzero", "evenodd"}
        Fill rule on the winding number of the contours.
    value : float or sequence of float
        Fill value (finite); a sequence of C values gives a ``(rows, cols, C)`` result.
    antialias : bool
        False: binary. A pixel is inside when its centre is; a centre exactly on an edge
        follows the top-left rule (inside on a left or top edge, outside on a right or
        bottom edge), so polygons sharing an edge own every pixel once. True: the exact
        area of the pixel covered by the filled region, in [0, 1] (error below 1e-7 per
        pixel), times ``value``.
    out : numpy.ndarray of float32, optional
        Canvas to draw onto, of the result's shape: binary fills set the inside pixels to
        ``value``; anti-aliased fills blend, ``out = out * (1 - coverage) + value *
        coverage``. It is updated in place and returned. Default: a new zero canvas.
    ctx : pyopencl.Context or pyopencl.CommandQueue, optional
        Device to run on; default texlib's default device.

    Returns
    -------
    numpy.ndarray of float32
        ``(rows, cols)``, or ``(rows, cols, C)`` for a sequence ``value``.

    Raises
    ------
    TypeError
        If an argument has the wrong type (``polygons`` not real numbers, ``antialias`` not
        a bool, ``out`` not a float32 array).
    ValueError
        If ``shape`` is out of range, a contour has fewer than 3 vertices, a wrong shape or
        NaN / infinite vertices, ``rule`` is unknown, ``value`` is not finite, or ``out``
        has the wrong shape.

    Notes
    -----
    The lecture notes' "ordered fill" (docs/lectures.md, Filling, steps 1-9), run on bands
    of rows in parallel: each row touches only the edges that cross it. Binary crossings sit at
    ``x = (xt (yb - y) + xb (y - yt)) / (yb - yt)`` for the row's sample ``y = r + 0.5``
    and cover the pixels from ``ceil(x - 0.5)``; for vertices on a moderate binary grid
    (integers, halves, ... 1/256ths below 2^16) that quotient is the exact crossing rounded
    once, so centres on an edge follow the top-left rule exactly and a zero-area
    (collinear) contour owns no pixel. The
    coverage mode sweeps each row strip between piece ends and crossings, so overlapping and
    self-intersecting contours follow ``rule`` exactly, and integrates every piece's covered
    area in closed form; the terms are summed in fixed point (2^-28), so the result does not
    depend on the order of the work, and abutting polygons add up to their union. With no
    centre on an edge, the binary fill equals ``skimage.draw.polygon`` of the same vertices
    shifted by half a pixel (``rule="evenodd"``). Many contours (e.g. 10,000 triangles) go
    in one launch. Geometry is in double where the device has fp64.

    Examples
    --------
    >>> import numpy as np
    >>> from texlib.raster import fill_polygon
    >>> square = np.array([(1, 1), (4, 1), (4, 4), (1, 4)])
    >>> int(fill_polygon((6, 6), square).sum())
    9
    >>> half = fill_polygon((6, 6), square + 0.5, antialias=True)
    >>> float(half.sum()), float(half[1, 1]), float(half[2, 2])
    (9.0, 0.25, 1.0)
    """
    rows, cols = check_shape("shape", shape)
    contours = as_contours(polygons)
    check_choice("rule", rule, _RULES)
    if not isinstance(antialias, bool):
        raise ArgumentTypeError(f"antialias must be True or False, got {antialias!r}")
    values, channels = check_value("value", value)
    result_shape = (rows, cols) if channels is None else (rows, cols, channels)
    out = check_out(out, result_shape)
    rt = runtime(ctx)
    evenodd = rule == "evenodd"
    if not antialias:
        if out is None:
            canvas = new_output(rt, "polygon canvas", result_shape, np.float32, zeroed=True)
        else:
            canvas = out if out.flags.c_contiguous else np.ascontiguousarray(out)
        _paint_binary(rt, canvas, contours, rows, cols, evenodd, values)
        if out is None:
            return canvas
        if canvas is not out:
            out[...] = canvas
        return out
    scalar = channels is None
    cover = _cover(rt, contours, rows, cols, evenodd, values[0] if scalar and out is None else 1.0)
    if out is None:
        return cover if scalar else cover[..., None] * values.astype(np.float32)
    cov = cover if scalar else cover[..., None]
    out *= 1 - cov
    out += cov * values.astype(np.float32)
    return out
