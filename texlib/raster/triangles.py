"""Triangles with per-vertex values, filled by the scanline rule with Gouraud interpolation."""

from __future__ import annotations

import contextlib
from typing import Any

import numpy as np

from .._runtime.buffers import OutputBuffer, copied_buffer, new_output
from .._runtime.context import ContextArg, Runtime, runtime
from .._runtime.memory import opencl_operation
from .._runtime.validate import check_shape
from ..errors import ArgumentTypeError, InvalidArgumentError
from ._shared import (
    Plan,
    as_real_array,
    band_local,
    check_out,
    kernel,
    real_dtype,
    sample_rows,
)

__all__ = ["check_triangles", "fill_triangles"]


@opencl_operation("fill_triangles")
def fill_triangles(
    shape: tuple[int, int],
    vertices: np.typing.ArrayLike,
    triangles: np.typing.ArrayLike,
    values: np.typing.ArrayLike,
    *,
    out: np.ndarray | None = None,
    depth: np.typing.ArrayLike | None = None,
    zbuffer: np.ndarray | None = None,
    ctx: ContextArg = None,
) -> np.ndarray:
    """Fill triangles with per-vertex values, interpolated by Gouraud's scheme.

    Parameters
    ----------
    shape : (int, int)
        ``(rows, cols)`` of the canvas, each in [1, 65536].
    vertices : array_like, shape (V, 2)
        Vertex positions ``(x, y)`` in pixel units (finite; anywhere, also off the canvas).
    triangles : array_like of int, shape (T, 3)
        Vertex indices in ``[0, V)`` of each triangle (T may be 0). Orientation does not
        matter; degenerate triangles own no pixel.
    values : array_like, shape (V,) or (V, C)
        Finite value of each vertex, 1 to 4 channels.
    out : numpy.ndarray of float32, optional
        Canvas to draw onto, of the result's shape; the pixels the triangles own are
        overwritten, the others kept. Updated in place and returned. Default: zeros.
    depth : array_like, shape (V,), optional
        Each vertex's depth (finite; smaller is nearer), interpolated like the values: a
        pixel is painted only where the triangle is nearer than ``zbuffer`` holds there (a
        z-buffer; at equal depth the triangle painted first stays), so overlapping
        triangles resolve by depth, not by index. Needs values of 1 to 3 channels.
    zbuffer : numpy.ndarray of float32, shape (rows, cols), optional
        The depth buffer, read and updated in place (with ``depth``); default a fresh one
        of +inf.
    ctx : pyopencl.Context or pyopencl.CommandQueue, optional
        Device to run on; default texlib's default device.

    Returns
    -------
    numpy.ndarray of float32
        ``(rows, cols)`` for 1-D ``values``, ``(rows, cols, C)`` for 2-D ``values``.

    Raises
    ------
    TypeError
        If ``vertices`` or ``values`` are not real numbers, ``triangles`` not integers, or
        ``out`` not a float32 array.
    ValueError
        If ``shape`` is out of range, an array has the wrong shape, a value is NaN or
        infinite, an index is out of range, there are more than 4 channels, or ``out`` has
        the wrong shape.

    Notes
    -----
    The lecture notes' scanline fill with their Gouraud interpolation (docs/lectures.md, Filling
    and Gouraud shading), values interpolated along each edge at the row's crossing and then
    along the span, which over a triangle is the barycentric interpolation of the vertex values.
    A pixel belongs to a triangle when its centre does under the top-left rule of
    :func:`fill_polygon` (the same crossings), so triangles sharing an edge own every pixel once
    and a mesh has no gaps or double cover; where triangles overlap, the later one (larger
    index) wins. Geometry and interpolation in double where the device has fp64.

    Examples
    --------
    >>> import numpy as np
    >>> from texlib.raster import fill_triangles
    >>> v = np.array([(0, 0), (4, 0), (0, 4), (4, 4)])
    >>> img = fill_triangles((4, 4), v, [(0, 1, 2), (1, 3, 2)], [0.0, 1.0, 1.0, 2.0])
    >>> img[0].tolist()
    [0.25, 0.5, 0.75, 1.0]
    """
    rows, cols = check_shape("shape", shape)
    xy = as_real_array("vertices", vertices)
    if xy.ndim != 2 or xy.shape[1] != 2:
        raise InvalidArgumentError(
            f"vertices must be a (V, 2) array of (x, y), got shape {xy.shape}"
        )
    if not np.isfinite(xy).all():
        raise InvalidArgumentError("vertices must be finite (no NaN or inf)")
    tri = check_triangles(triangles, len(xy))
    vals = as_real_array("values", values)
    if vals.ndim not in (1, 2) or vals.shape[0] != len(xy):
        raise InvalidArgumentError(
            f"values must have shape ({len(xy)},) or ({len(xy)}, C), got {vals.shape}"
        )
    channels = 1 if vals.ndim == 1 else vals.shape[1]
    if not 1 <= channels <= 4:
        raise InvalidArgumentError(f"values must have 1 to 4 channels, got {channels}")
    if not np.isfinite(vals).all():
        raise InvalidArgumentError("values must be finite (no NaN or inf)")
    result_shape = (rows, cols) if vals.ndim == 1 else (rows, cols, channels)
    out = check_out(out, result_shape)
    z = None
    if depth is not None:
        z = as_real_array("depth", depth)
        if z.shape != (len(xy),) or not np.isfinite(z).all():
            raise InvalidArgumentError(
                f"depth must be {len(xy)} finite numbers, one per vertex, got shape {z.shape}"
            )
        if channels > 3:
            raise InvalidArgumentError("with depth, values may have 1 to 3 channels")
        if zbuffer is None:
            zbuffer = np.full((rows, cols), np.inf, np.float32)
        elif (
            not isinstance(zbuffer, np.ndarray)
            or zbuffer.dtype != np.float32
            or zbuffer.shape != (rows, cols)
            or not zbuffer.flags.c_contiguous
        ):
            raise InvalidArgumentError(
                f"zbuffer must be a C-contiguous float32 array of shape {(rows, cols)}"
            )
    elif zbuffer is not None:
        raise InvalidArgumentError("zbuffer needs depth= (the vertices' depths)")
    rt = runtime(ctx)
    if out is None:
        canvas = new_output(rt, "triangle canvas", result_shape, np.float32, zeroed=True)
    else:
        canvas = out if out.flags.c_contiguous else np.ascontiguousarray(out)
    tri = tri.astype(np.int64)
    ty = xy[:, 1][tri]
    r0, r1 = sample_rows(ty.min(axis=1), ty.max(axis=1), rows)
    tx = xy[:, 0][tri]
    keep = np.flatnonzero((r1 > r0) & (tx.min(axis=1) < cols) & (tx.max(axis=1) > 0))
    if keep.size:
        _paint_triangles(
            rt, canvas, xy, tri[keep], keep, r0[keep], r1[keep], vals, channels, z, zbuffer
        )
    if out is None:
        return canvas
    if canvas is not out:
        out[...] = canvas
    return out


def check_triangles(triangles: np.typing.ArrayLike, n_vertices: int) -> np.ndarray:
    """``triangles`` as a (T, 3) integer array of indices in ``[0, n_vertices)``, else a
    TypeError or ValueError naming ``triangles``."""
    tri = np.asarray(triangles)
    if tri.size == 0:
        tri = tri.reshape(0, 3)
    if tri.dtype == object or tri.dtype.kind not in "iu":
        raise ArgumentTypeError(
            f"triangles must hold integer vertex indices, got dtype {tri.dtype}"
        )
    if tri.ndim != 2 or tri.shape[1] != 3:
        raise InvalidArgumentError(
            f"triangles must be a (T, 3) array of vertex indices, got shape {tri.shape}"
        )
    if tri.size and (tri.min() < 0 or tri.max() >= n_vertices):
        raise InvalidArgumentError(
            f"triangles must hold vertex indices in [0, {n_vertices - 1}], got "
            f"[{tri.min()}, {tri.max()}]"
        )
    return tri


def _paint_triangles(
    rt: Runtime,
    canvas: np.ndarray,
    xy: np.ndarray,
    tri: np.ndarray,
    index: np.ndarray,
    r0: np.ndarray,
    r1: np.ndarray,
    vals: np.ndarray,
    channels: int,
    depth: np.ndarray | None = None,
    zbuffer: np.ndarray | None = None,
) -> None:
    facts = rt.facts
    rdt = real_dtype(facts)
    rows, cols = canvas.shape[:2]
    plan = Plan(rt.context, r0, r1, rows)
    if plan.nbands == 0:
        return
    tested = depth is not None and zbuffer is not None
    gouraud = kernel(rt, "triangles.cl", "triangle_gouraud_spans", TL_DEPTH_TEST=int(tested))
    val4 = np.zeros((len(xy), 4), rdt)
    val4[:, :channels] = vals.reshape(len(xy), channels)
    extra: dict[str, Any] = {}  # the depth buffer, for the z-buffered variant
    if tested:
        val4[:, 3] = depth
    cache = rt.cache
    with contextlib.ExitStack() as stack:
        stack.enter_context(cache.scratch_lock)
        cv = stack.enter_context(OutputBuffer(rt, canvas, keep_contents=True))
        if tested:
            assert zbuffer is not None
            zb = stack.enter_context(OutputBuffer(rt, zbuffer, keep_contents=True))
            extra["depth"] = zb.buffer
        gouraud.launch(
            rt.queue,
            (plan.nbands,),
            local_size=band_local(facts),
            canvas=cv.buffer,
            cols=cols,
            ch=channels,
            act=cache.scratch("act", 4 * plan.slots),
            key=cache.scratch("key", 4 * plan.slots),
            vxy=copied_buffer(rt.context, xy.astype(rdt)),
            tri=copied_buffer(rt.context, tri[plan.order].astype(np.int32)),
            tid=copied_buffer(rt.context, index[plan.order].astype(np.int32)),
            val=copied_buffer(rt.context, val4),
            **plan.args(rows),
            **extra,
        )
