"""Resampling: bilinear resize, mipmaps, bilinear texture lookup and planar mapping.

From the lecture notes (docs/lectures.md, Texture mapping and Resampling): texture
coordinates, resampling between abstract and pixel texture coordinates, the bilinear formula
``T(a,b) = (1-dx)(1-dy) T[i,j] + dx(1-dy) T[i+1,j] + (1-dx) dy T[i,j+1] + dx dy T[i+1,j+1]``
and planar mapping ``u = u_min + (r - r_min)/(r_max - r_min) (u_max - u_min)``.

Pixel model: half-pixel centres everywhere (pixel ``(r, c)`` of a ``(rows, cols)`` image is
centred at texture coordinates ``((c + 0.5)/cols, (r + 0.5)/rows)``), the convention of
OpenCV INTER_LINEAR, scikit-image, Pillow, OpenImageIO and GPU samplers, and of
:meth:`texlib.Field.render`. Border modes are :mod:`texlib.filters`' (scipy.ndimage names).

Dtypes: arrays are 2-D or ``(rows, cols, channels)``, float32/float64/uint8/uint16, any
strides. :func:`resize_bilinear` and :func:`mipmaps` return the input dtype (floats computed
in their own precision on fp64 devices; integers computed in float32, then rounded to
nearest, ties to even, and clamped); :func:`sample_bilinear` returns float32.
"""

from __future__ import annotations

import contextlib
import functools
from dataclasses import dataclass
from typing import cast

import numpy as np
import pyopencl as cl

from .._runtime.buffers import OutputBuffer, copied_buffer, host_buffer, new_output
from .._runtime.context import ContextArg, Runtime, on_clear_caches, runtime
from .._runtime.launch import Kernel
from .._runtime.memory import opencl_operation
from .._runtime.validate import check_coordinates, check_int, check_items, check_real, check_shape
from ..errors import ArgumentTypeError, InvalidArgumentError
from .arrays import MAX_SIDE, check_array, planes_of, to_layout, work_dtype
from .border import Border, border_index, border_mode

__all__ = [
    "area_weights",
    "linear_weights",
    "mipmaps",
    "planar_uv",
    "resize_bilinear",
    "sample_bilinear",
]

# ---- weight tables ---------------------------------------------------------------------------


def linear_weights(n: int, m: int, mode: str | Border = "nearest") -> tuple[np.ndarray, np.ndarray]:
    """The bilinear table for resizing an axis of ``n`` pixels to ``m``.

    Output ``d`` samples input position ``p = (d + 0.5) n / m - 0.5`` (half-pixel centres),
    between pixels ``floor(p)`` and ``floor(p) + 1`` at fraction ``fx = p - floor(p)``,
    computed in double (float32 images round it once to float32, as
    ``cv2.resize(INTER_LINEAR)`` does).
    In "nearest" mode a position before the first or after the last centre reads that
    pixel with ``fx = 0`` (OpenCV's rule); other modes map both taps through the border
    mode.

    Returns
    -------
    (numpy.ndarray of int32, numpy.ndarray of float64)
        ``(m, 2)`` source indices (-1: cval) and the ``(m,)`` fractions ``fx`` (weight of the
        second tap; the first gets ``1 - fx``).
    """
    mode = border_mode(mode)
    pos = (np.arange(m) + 0.5) * (n / m) - 0.5
    sx = np.floor(pos).astype(np.int64)
    fx = pos - sx
    if mode == Border.NEAREST:
        low, high = sx < 0, sx >= n - 1
        fx[low | high] = 0
        sx[low] = 0
        sx[high] = n - 1
        idx = np.stack([sx, np.minimum(sx + 1, n - 1)], axis=1)
    else:
        idx = border_index(np.stack([sx, sx + 1], axis=1), n, mode)
    return idx.astype(np.int32), fx


def area_weights(n: int, m: int) -> tuple[np.ndarray, np.ndarray]:
    """Exact area-average table for an axis of ``n`` pixels to ``m`` (cv2 INTER_AREA).

    Output pixel ``i`` covers input ``[i n/m, (i+1) n/m)``; input pixel ``j`` covers
    ``[j, j+1)``; the weight is the overlap divided by ``n/m``, computed exactly in integers
    (in units of ``1/m``) and rounded once.

    Returns
    -------
    (numpy.ndarray of int32, numpy.ndarray of float64)
        ``(m, k)`` source indices and weights, ``k <= ceil(n/m) + 1`` (unused taps repeat a
        valid index with weight 0); each row of weights sums to 1.
    """
    i = np.arange(m, dtype=np.int64)[:, None]
    lo, hi = i * n, (i + 1) * n  # in units of 1/m
    first = lo // m
    k = int(((hi + m - 1) // m - first).max())
    j = first + np.arange(k)[None, :]
    overlap = np.maximum(np.minimum(hi, (j + 1) * m) - np.maximum(lo, j * m), 0)
    return np.minimum(j, n - 1).astype(np.int32), overlap / n


@dataclass(frozen=True)
class _Table:
    kind: str  # "half" (exact 2x average, stored as linear), "linear" or "area"
    idx: np.ndarray
    weights: np.ndarray  # fx for "linear", (m, k) weights for "area"

    def general(self) -> tuple[np.ndarray, np.ndarray]:
        """(idx, weights) of shape (m, k) for the general table kernel."""
        if self.kind == "area":
            return self.idx, self.weights
        fx = self.weights
        return self.idx, np.stack([1.0 - fx, fx], axis=1)


@functools.lru_cache(maxsize=128)
def _table(n: int, m: int, antialias: bool, mode: int) -> _Table:
    mode = Border(mode)
    if antialias and m < n:
        table = _Table("area", *area_weights(n, m))
    else:
        table = _Table("linear", *linear_weights(n, m, mode))
    if n == 2 * m:
        two = np.arange(m) * 2
        if table.kind == "area":
            half = table.idx.shape[1] == 2 and np.all(table.weights == 0.5)
        else:
            half = np.all(table.weights == 0.5)
        if half and np.array_equal(table.idx, np.stack([two, two + 1], axis=1)):
            # Stored in the linear form (fx = 1/2) for kernels that mix it with another axis.
            table = _Table("half", table.idx[:, :2], np.full(m, 0.5))
    for array in (table.idx, table.weights):
        array.flags.writeable = False
    return table


on_clear_caches(_table.cache_clear)

_STRIP_ROWS = 32
_HOST_MIP_PIXELS = 1 << 14  # input pixels of a level below which the host averages it

# ---- kernels ---------------------------------------------------------------------------------


def _kernels(rt: Runtime, file: str, *, double: bool) -> dict[str, Kernel]:
    facts = rt.facts
    return rt.kernels(
        file,
        TL_W=facts.vector_width_double if double else facts.vector_width,
        TL_REAL_DOUBLE=int(double),
        TL_COORD_DOUBLE=int(facts.fp64),
        TL_FAST=0,
    )


def _resize_planes(
    rt: Runtime, planes: np.ndarray, out_shape: tuple[int, int], ty: _Table, tx: _Table, cval: float
) -> np.ndarray:
    """Run the kernel the two axis tables call for; return the output planes."""
    out = new_output(rt, "resized image", (planes.shape[0], *out_shape), planes.dtype)
    with OutputBuffer(rt, out) as buf:
        _enqueue_resize(
            rt,
            host_buffer(rt.context, planes),
            planes.shape,
            buf.buffer,
            out_shape,
            ty,
            tx,
            cval,
            planes.dtype,
        )
    return out


def _enqueue_resize(
    rt: Runtime,
    in_buf: cl.Buffer,
    in_shape: tuple[int, int, int],
    out_buf: cl.Buffer,
    out_shape: tuple[int, int],
    ty: _Table,
    tx: _Table,
    cval: float,
    work: np.dtype,
) -> None:
    """Enqueue (without waiting) the kernel the two axis tables call for: planes
    ``in_shape = (P, rows, cols)`` of ``in_buf`` into ``(P, *out_shape)`` of ``out_buf``."""
    count, rows, cols = in_shape
    out_rows, out_cols = out_shape
    double = work == np.float64
    facts = rt.facts
    width = facts.vector_width_double if double else facts.vector_width
    cpu = facts.grid_local_size is not None
    # PoCL, table kernels: a fixed shape (one compile), 2048 outputs per work-group
    local: tuple[int, ...] | None = (16, 1, 1) if cpu else None
    ctx = rt.context
    args: dict[str, object] = {
        "out": out_buf,
        "out_rows": out_rows,
        "out_cols": out_cols,
        "src": in_buf,
        "rows": rows,
        "cols": cols,
    }
    vectors = -(-out_cols // width)
    grid = (vectors, out_rows, count)
    if ty.kind == "half" and tx.kind == "half":
        kernel = _kernels(rt, "resample/mip.cl", double=double)["mip2_grid"]
        # CPUs: a work-item (and work-group) walks a whole output row; GPUs: one vector.
        span = vectors if cpu else 1
        args["span"] = span
        grid = (-(-vectors // span), out_rows, count)
        local = (1, 1, 1) if cpu else None
    elif ty.kind != "area" and tx.kind != "area":
        kernel = _kernels(rt, "resample/bilinear.cl", double=double)["resize_linear_grid"]
        pad = -(-out_cols // width) * width - out_cols
        x0, x1, fx = (np.pad(a, (0, pad), mode="edge") for a in (*tx.idx.T, tx.weights))
        args.update(
            y0s=copied_buffer(ctx, ty.idx[:, 0].astype(np.int32)),
            y1s=copied_buffer(ctx, ty.idx[:, 1].astype(np.int32)),
            fys=copied_buffer(ctx, ty.weights.astype(work)),
            x0s=copied_buffer(ctx, x0.astype(np.int32)),
            x1s=copied_buffer(ctx, x1.astype(np.int32)),
            fxs=copied_buffer(ctx, fx.astype(work)),
            cval=cval,
            strip_rows=_STRIP_ROWS,
            use_cval=int(bool((ty.idx < 0).any() or (tx.idx < 0).any())),
        )
        grid = (grid[0], -(-out_rows // _STRIP_ROWS), count)
    else:
        kernel = _kernels(rt, "resample/bilinear.cl", double=double)["resize_grid"]
        (iy, wy), (ix, wx) = ty.general(), tx.general()
        args.update(
            iy=copied_buffer(ctx, iy.astype(np.int32)),
            wy=copied_buffer(ctx, wy.astype(work)),
            ky=iy.shape[1],
            ix=copied_buffer(ctx, ix.astype(np.int32)),
            wx=copied_buffer(ctx, wx.astype(work)),
            kx=ix.shape[1],
            cval=cval,
        )
    kernel.launch(rt.queue, grid, local_size=local, wait=False, **args)


def _mip_tables(in_shape: tuple[int, int], out_shape: tuple[int, int]) -> tuple[_Table, _Table]:
    # a table per axis
    return cast(
        "tuple[_Table, _Table]",
        tuple(
            _table(n, m, True, int(Border.NEAREST))
            for n, m in zip(in_shape, out_shape, strict=True)
        ),
    )


def _device_level(in_shape: tuple[int, int]) -> bool | int:
    """Whether a mip level is computed on the device (else on the host, when it is small
    and even: a launch would cost more than the arithmetic)."""
    rows, cols = in_shape
    return rows * cols > _HOST_MIP_PIXELS or rows % 2 or cols % 2


# ---- public functions --------------------------------------------------------------------------


@opencl_operation("resize_bilinear")
def resize_bilinear(
    image: np.typing.ArrayLike,
    shape: tuple[int, int],
    *,
    antialias: bool = True,
    mode: str | Border = "nearest",
    cval: float = 0.0,
    ctx: ContextArg = None,
) -> np.ndarray:
    """Resize with half-pixel centres: bilinear, area-averaged where it shrinks.

    Parameters
    ----------
    image : numpy.ndarray
        ``(rows, cols)`` or ``(rows, cols, channels)``; float32, float64, uint8 or uint16.
    shape : (int, int)
        Output ``(rows, cols)``, each in [1, 65536].
    antialias : bool
        False: plain bilinear (2x2 taps) everywhere, equal to
        ``cv2.resize(image, (cols, rows), interpolation=cv2.INTER_LINEAR)`` and to
        ``skimage.transform.resize(image, shape, order=1, anti_aliasing=False,
        mode="edge")``; it aliases when shrinking by more than 2 (``[1,0,0,0]*4 -> 4`` gives
        0). True (default): along each axis that shrinks, each output pixel is the exact
        average of the input area it covers (a box prefilter of the output pixel's
        footprint over the piecewise-constant input: ``cv2.INTER_AREA``,
        ``skimage.transform.resize_local_mean``), so ``[1,0,0,0]*4 -> 4`` gives 0.25; axes
        that grow or keep their size are bilinear as with False.
    mode : {"nearest", "reflect", "mirror", "wrap", "constant"} or Border
        Where a bilinear tap falls outside the image (within half a pixel of an edge):
        "nearest" (default, OpenCV's and skimage "edge" behaviour), "wrap" for tileable
        images. Area averages never leave the image.
    cval : float
        Value outside the image for "constant".
    ctx : pyopencl.Context or pyopencl.CommandQueue, optional
        Device.

    Returns
    -------
    numpy.ndarray
        ``shape`` (plus the channel axis), the input's dtype (integers rounded to nearest
        and clamped; OpenCV's uint8 path uses 11-bit fixed-point weights and can differ by
        1).

    Raises
    ------
    TypeError
        ``image`` not an array of a supported dtype; ``antialias`` not a bool.
    ValueError
        Bad ``shape`` or ``mode``; ``image`` not 2-D/3-D.

    Notes
    -----
    The lecture notes' bilinear formula (docs/lectures.md, Resampling), applied separably;
    an exact halving averages 2x2 blocks.

    Examples
    --------
    >>> import numpy as np
    >>> from texlib.resample import resize_bilinear
    >>> row = np.array([[1, 0, 0, 0] * 4], np.float32)
    >>> resize_bilinear(row, (1, 4)).tolist()
    [[0.25, 0.25, 0.25, 0.25]]
    >>> resize_bilinear(row, (1, 4), antialias=False).tolist()
    [[0.0, 0.0, 0.0, 0.0]]
    """
    image = check_array(image)
    out_rows, out_cols = check_shape("shape", shape, max_side=MAX_SIDE)
    if not isinstance(antialias, bool):
        raise ArgumentTypeError(f"antialias must be True or False, got {antialias!r}")
    mode = border_mode(mode)
    cval = check_real("cval", cval)
    rt = runtime(ctx)
    rows, cols = image.shape[:2]
    work = work_dtype(rt, image.dtype)
    planes = planes_of(image, work)
    ty = _table(rows, out_rows, antialias, int(mode))
    tx = _table(cols, out_cols, antialias, int(mode))
    out = _resize_planes(rt, planes, (out_rows, out_cols), ty, tx, cval)
    return to_layout(out, image.shape[2] if image.ndim == 3 else None, image.dtype)


@opencl_operation("mipmaps")
def mipmaps(
    image: np.typing.ArrayLike,
    *,
    levels: int | None = None,
    mode: str | Border = "wrap",
    ctx: ContextArg = None,
) -> list[np.ndarray]:
    """The mip chain ``[image, half, quarter, ..., 1x1]`` by exact area averages.

    Parameters
    ----------
    image : numpy.ndarray
        ``(rows, cols)`` or ``(rows, cols, channels)``; float32, float64, uint8 or uint16.
    levels : int, optional
        How many levels to return, counting level 0, in [1, full]; default all of them
        (down to 1x1: ``1 + floor(log2(max(rows, cols)))``).
    mode : {"wrap", "reflect", "mirror", "nearest", "constant"} or Border
        The image's border mode, checked and kept for API symmetry: every footprint of an
        exact area average lies inside the image, so no level depends on it. Tileable
        images stay tileable in every mode (each level partitions the period exactly).
    ctx : pyopencl.Context or pyopencl.CommandQueue, optional
        Device.

    Returns
    -------
    list of numpy.ndarray
        Level 0 is ``image`` itself (not a copy); level k+1 has sides
        ``max(side // 2, 1)`` of level k. Output pixel ``i`` of a level covers input
        ``[i n/m, (i+1) n/m)`` of the one above (odd sizes: fractional footprints, as
        ``cv2.resize(..., interpolation=cv2.INTER_AREA)``). Levels have the input's dtype;
        integer levels are each rounded (ties to even) from the rounded level above.

    Raises
    ------
    TypeError, ValueError
        Bad ``image`` (as :func:`resize_bilinear`), ``levels`` or ``mode``.

    Notes
    -----
    Even sides average ``((a + b) + (c + d)) / 4``; odd sides use the exact area weights.
    The lecture notes' resampling (docs/lectures.md, Resampling).
    :func:`texlib.io.write_tiled` streams the same levels band by band, with the same bits.

    Examples
    --------
    >>> import numpy as np
    >>> from texlib.resample import mipmaps
    >>> [m.shape for m in mipmaps(np.zeros((5, 8), np.float32))]
    [(5, 8), (2, 4), (1, 2), (1, 1)]
    """
    image = check_array(image)
    border_mode(mode)
    rows, cols = image.shape[:2]
    full = 1 + int(max(rows, cols)).bit_length() - 1
    if levels is None:
        levels = full
    levels = check_int("levels", levels, low=1, high=full)
    rt = runtime(ctx)
    work = work_dtype(rt, image.dtype)
    channels = image.shape[2] if image.ndim == 3 else None
    chain = [image]
    planes = planes_of(image, work)
    integer = image.dtype.kind == "u"
    shapes = [planes.shape[1:]]
    for _ in range(levels - 1):
        rows, cols = shapes[-1]
        shapes.append((max(rows // 2, 1), max(cols // 2, 1)))
    if integer:
        # each level is rounded before the next is averaged from it: one level at a time
        for out_shape in shapes[1:]:
            planes = _resize_planes(
                rt, planes, out_shape, *_mip_tables(planes.shape[1:], out_shape), 0.0
            )
            level = to_layout(planes, channels, image.dtype)
            planes = planes_of(level, work)
            chain.append(level)
        return chain
    # Float levels: the device levels are enqueued back to back, each kernel reading the
    # previous level's buffer, with one wait at the end (a wait per level cost more than the
    # small levels' arithmetic); then the small even levels are averaged on the host.
    device = [planes]
    k = 1
    with contextlib.ExitStack() as stack:
        in_buf = host_buffer(rt.context, planes)
        while k < len(shapes) and _device_level(shapes[k - 1]):
            out = new_output(rt, "mipmap level", (planes.shape[0], *shapes[k]), work)
            buf = stack.enter_context(OutputBuffer(rt, out))
            _enqueue_resize(
                rt,
                in_buf,
                device[-1].shape,
                buf.buffer,
                shapes[k],
                *_mip_tables(shapes[k - 1], shapes[k]),
                0.0,
                work,
            )
            device.append(out)
            in_buf = buf.buffer
            k += 1
    planes = device[-1]
    levels_planes = device[1:]
    for out_shape in shapes[k:]:
        rows, cols = planes.shape[1:]
        if rows % 2 == 0 and cols % 2 == 0:
            # the same float operations as mip2_grid: bit-identical results
            quads = planes.reshape(-1, out_shape[0], 2, out_shape[1], 2)
            top = quads[:, :, 0, :, 0] + quads[:, :, 0, :, 1]
            bottom = quads[:, :, 1, :, 0] + quads[:, :, 1, :, 1]
            planes = (top + bottom) * work.type(0.25)
        else:
            planes = _resize_planes(
                rt, planes, out_shape, *_mip_tables((rows, cols), out_shape), 0.0
            )
        levels_planes.append(planes)
    chain.extend(to_layout(p, channels, image.dtype) for p in levels_planes)
    return chain


@opencl_operation("sample_bilinear")
def sample_bilinear(
    image: np.typing.ArrayLike,
    u: np.typing.ArrayLike,
    v: np.typing.ArrayLike,
    *,
    mode: str | Border = "wrap",
    cval: float = 0.0,
    ctx: ContextArg = None,
) -> np.ndarray:
    """Bilinear lookup at texture coordinates, by the lecture notes' formula (docs/lectures.md).

    Parameters
    ----------
    image : numpy.ndarray
        ``(rows, cols)`` or ``(rows, cols, channels)``; float32, float64, uint8 or uint16
        (values are read as float32).
    u, v : array_like of float
        Texture coordinates (u to the right along columns, v down along rows; the unit
        square covers the image, pixel ``(r, c)`` centred at ``((c+0.5)/cols,
        (r+0.5)/rows)``), broadcast against each other; any finite value (NaN or an
        infinity gives NaN).
    mode : {"wrap", "reflect", "mirror", "nearest", "constant"} or Border
        Taps outside the image; default "wrap" (the texture repeats).
    cval : float
        Value outside the image for "constant".
    ctx : pyopencl.Context or pyopencl.CommandQueue, optional
        Device.

    Returns
    -------
    numpy.ndarray of float32
        The broadcast shape of ``u`` and ``v``, plus the channel axis for a 3-D image.

    Raises
    ------
    TypeError, ValueError
        Bad ``image``, ``mode`` or ``cval``; more than 2^31 - 1 points.

    Notes
    -----
    The lecture notes' bilinear formula: ``a = u cols - 0.5``, ``i = floor(a)``, ``dx = a - i``
    (likewise ``b, j, dy`` from ``v`` and rows), then ``(1-dx)(1-dy) T[i,j] + dx(1-dy) T[i+1,j]
    + (1-dx) dy T[i,j+1] + dx dy T[i+1,j+1]`` with ``T[i, j]`` the pixel of column i, row j.
    Coordinates and weights are double on fp64 devices: within 1e-6 of the float64 formula for
    values in [0, 1].

    Examples
    --------
    >>> import numpy as np
    >>> from texlib.resample import sample_bilinear
    >>> img = np.array([[0, 1], [2, 3]], np.float32)
    >>> sample_bilinear(img, [0.5, 0.25], [0.5, 0.25]).tolist()
    [1.5, 0.0]
    """
    image = check_array(image)
    mode = border_mode(mode)
    cval = check_real("cval", cval)
    us, vs = check_coordinates("u, v", u, v)
    shape = us.shape
    n = us.size
    if n >= 2**31:
        raise InvalidArgumentError(f"u, v: at most {2**31 - 1} points per call, got {n}")
    rt = runtime(ctx)
    facts = rt.facts
    coord = np.float64 if facts.fp64 else np.float32
    rows, cols = image.shape[:2]
    channels = image.shape[2] if image.ndim == 3 else 1
    img = np.ascontiguousarray(image, dtype=np.float32)
    out = new_output(rt, "sampled values", (max(n, 1), channels), np.float32)
    kernel = _kernels(rt, "resample/bilinear.cl", double=False)["sample_points"]
    with OutputBuffer(rt, out) as buf:
        kernel.launch(
            rt.queue,
            (max(n, 1),),
            local_size=facts.points_local_size,
            wait=False,
            out=buf.buffer,
            n=n,
            us=copied_buffer(rt.context, us.reshape(-1).astype(coord)),
            vs=copied_buffer(rt.context, vs.reshape(-1).astype(coord)),
            img=host_buffer(rt.context, img),
            rows=rows,
            cols=cols,
            channels=channels,
            mode=int(mode),
            cval=cval,
        )
    result = out[:n].reshape(shape + ((channels,) if image.ndim == 3 else ()))
    return result


def _bounds(name: str, value: object) -> tuple[float, float, float, float]:
    values = check_items(name, value, 4, "a tuple (r_min, s_min, r_max, s_max)")
    r0, s0, r1, s1 = (check_real(f"{name}[{i}]", v) for i, v in enumerate(values))
    return r0, s0, r1, s1


def planar_uv(
    points: np.typing.ArrayLike,
    bounds: tuple[float, float, float, float],
    *,
    uv: tuple[float, float, float, float] = (0.0, 0.0, 1.0, 1.0),
) -> tuple[np.ndarray, np.ndarray]:
    """Planar mapping of surface points to texture coordinates (docs/lectures.md, Texture mapping).

    ``u = u_min + (r - r_min) / (r_max - r_min) * (u_max - u_min)`` and likewise ``v`` from
    ``s``: the rectangle ``bounds`` of the surface's (r, s) plane maps linearly onto the
    rectangle ``uv`` of texture space.

    Parameters
    ----------
    points : array_like of float, shape (..., 2)
        Surface coordinates ``(r, s)`` (for example x and y of points on a plane).
    bounds : (float, float, float, float)
        ``(r_min, s_min, r_max, s_max)``, with ``r_max != r_min`` and ``s_max != s_min``
        (reversed bounds flip the texture).
    uv : (float, float, float, float)
        ``(u_min, v_min, u_max, v_max)``; default the unit square.

    Returns
    -------
    (numpy.ndarray, numpy.ndarray)
        ``u`` and ``v``, float64, of shape ``points.shape[:-1]``; feed them to
        :func:`sample_bilinear`.

    Raises
    ------
    TypeError
        If ``bounds``/``uv`` are not four numbers.
    ValueError
        If ``points`` does not end in an axis of 2, or a bound range is empty.

    Examples
    --------
    >>> from texlib.resample import planar_uv
    >>> u, v = planar_uv([[5.0, 10.0], [10.0, 20.0]], (0, 0, 10, 20))
    >>> u.tolist(), v.tolist()
    ([0.5, 1.0], [0.5, 1.0])
    """
    pts = np.asarray(points, dtype=np.float64)
    if pts.ndim < 1 or pts.shape[-1] != 2:
        raise InvalidArgumentError(f"points must have shape (..., 2) of (r, s), got {pts.shape}")
    r0, s0, r1, s1 = _bounds("bounds", bounds)
    u0, v0, u1, v1 = _bounds("uv", uv)
    if r1 == r0 or s1 == s0:
        raise InvalidArgumentError(
            f"bounds must have r_max != r_min and s_max != s_min, got {bounds!r}"
        )
    r, s = pts[..., 0], pts[..., 1]
    u = u0 + (r - r0) / (r1 - r0) * (u1 - u0)
    v = v0 + (s - s0) / (s1 - s0) * (v1 - v0)
    return u, v


# ---- mip levels by bands (streamed pyramids) ---------------------------------------------------


def mip_shape(shape: tuple[int, int]) -> tuple[int, int]:
    """The shape of the mip level below a level of ``shape``: sides ``max(side // 2, 1)``."""
    return max(shape[0] // 2, 1), max(shape[1] // 2, 1)


def mip_footprints(in_shape: tuple[int, int]) -> tuple[np.ndarray, np.ndarray]:
    """For every row of the mip level below a level of ``in_shape``, the first and one past
    the last row of that level it reads (both non-decreasing)."""
    ty, _ = _mip_tables(in_shape, mip_shape(in_shape))
    return ty.idx.min(axis=1), ty.idx.max(axis=1) + 1


def mip_footprint(in_shape: tuple[int, int], r0: int, r1: int) -> tuple[int, int]:
    """The rows ``[lo, hi)`` of a level of ``in_shape`` that rows ``[r0, r1)`` of the level
    below read (exact area footprints: two rows for even sides, up to three for odd)."""
    ty, _ = _mip_tables(in_shape, mip_shape(in_shape))
    rows = ty.idx[r0:r1]
    return int(rows.min()), int(rows.max()) + 1


@opencl_operation("mip_rows")
def mip_rows(
    band: np.ndarray,
    band_start: int,
    in_shape: tuple[int, int],
    r0: int,
    r1: int,
    *,
    ctx: ContextArg = None,
) -> np.ndarray:
    """Rows ``[r0, r1)`` of the mip level below a level of ``in_shape``, from ``band``: the
    rows ``band_start:`` of that level (all its columns, at least :func:`mip_footprint`).

    The per-row tables are the whole level's, so the rows have the bits of
    :func:`mipmaps`' level (integers rounded, ties to even, as there): a pyramid can be
    streamed band by band with the result of one whole :func:`mipmaps` call.
    """
    band = check_array(band, "band")
    out_shape = mip_shape(in_shape)
    lo, hi = mip_footprint(in_shape, r0, r1)
    if band.shape[1] != in_shape[1] or band_start > lo or band_start + band.shape[0] < hi:
        raise InvalidArgumentError(
            f"band must hold rows [{lo}, {hi}) and all {in_shape[1]} columns of the level, "
            f"got rows [{band_start}, {band_start + band.shape[0]}) x {band.shape[1]}"
        )
    rt = runtime(ctx)
    work = work_dtype(rt, band.dtype)
    ty, tx = _mip_tables(in_shape, out_shape)
    rows = _Table(ty.kind, ty.idx[r0:r1] - band_start, ty.weights[r0:r1])
    planes = planes_of(np.ascontiguousarray(band), work)
    out = _resize_planes(rt, planes, (r1 - r0, out_shape[1]), rows, tx, 0.0)
    return to_layout(out, band.shape[2] if band.ndim == 3 else None, band.dtype)
