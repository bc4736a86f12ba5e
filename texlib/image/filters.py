"""Image filters: gaussian, box, sharpen, sobel, laplacian, median (materialising steps).

The lecture notes name filtering (smoothing, blur, edge detection, averaging) as a source of
procedural textures (docs/lectures.md, Filtering). Every filter here takes an array, or a
:class:`~texlib.field.Field` with ``shape=`` (and ``region=``), and returns an array; each
matches the :mod:`scipy.ndimage` function of the same meaning in every border mode (the
tests hold them to named float32 tolerances).

Border modes are :mod:`texlib.image.border`'s: scipy.ndimage's names and meanings, with a
table of the other libraries' names.

Dtypes
------
Arrays are 2-D ``(rows, cols)`` or ``(rows, cols, channels)`` (channels filtered
independently) of float32, float64, uint8 or uint16, any strides. Float inputs are filtered
in their own precision (float64 needs a device with fp64; otherwise it is computed in
float32) and returned in their dtype. Integer inputs are filtered in float32; smoothing
filters (gaussian, box, sharpen, median) return the input dtype, **rounded to nearest (ties
to even) and clamped** to its range (scipy truncates toward zero and wraps around instead);
sobel and laplacian return float32, signed, in the input's units (scipy wraps them into the
unsigned type).

Fields
------
``gaussian(field, 2.0, shape=(256, 256), region=...)`` renders the field with exactly the
halo the filter needs and filters it (:mod:`texlib.image.sources`): a region's result equals
the same pixels of the whole image's result, bit for bit, and ``wrap`` gives a tileable
result for any field. The region's pixel pitch must divide the unit square.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, TypeVar, cast

import numpy as np
import pyopencl as cl

from .._runtime.buffers import OutputBuffer, copied_buffer, host_buffer, new_output
from .._runtime.context import ContextArg, Runtime, runtime
from .._runtime.launch import Kernel, LaunchArgs
from .._runtime.memory import opencl_operation
from .._runtime.validate import check_int, check_real, is_dask_array
from ..errors import InvalidArgumentError
from .arrays import to_layout
from .border import MODES, Border, border_index, border_mode
from .sources import Source, Taps, source_of

if TYPE_CHECKING:
    import dask.array

    from ..graph.field import Field

__all__ = [
    "MODES",
    "Border",
    "border_index",
    "border_mode",
    "box",
    "gaussian",
    "gaussian_weights",
    "laplacian",
    "median",
    "sharpen",
    "sobel",
]


_T = TypeVar("_T")

# ---- kernels, devices -------------------------------------------------------------------------


def _kernels(rt: Runtime, file: str, work: np.dtype) -> dict[str, Kernel]:
    """The kernels of ``kernels/<file>`` for images in the working precision ``work``."""
    double = work == np.float64
    facts = rt.facts
    return rt.kernels(
        file,
        TL_W=facts.vector_width_double if double else facts.vector_width,
        TL_REAL_DOUBLE=int(double),
        TL_COORD_DOUBLE=0,
        TL_FAST=0,
    )


@dataclass(frozen=True)
class _Tiles:
    width: int  # TL_W
    local: tuple[int, int]  # (gx, gy)
    tile_rows: int
    local_bytes: int  # local memory a launch may use


def _tiles(rt: Runtime, itemsize: int) -> _Tiles:
    facts = rt.facts
    width = facts.vector_width_double if itemsize == 8 else facts.vector_width
    if facts.grid_local_size is not None:
        # CPU (PoCL): one fixed shape (PoCL compiles once per shape), measured fastest for
        # 5-25 tap blurs (docs/performance.md)
        local, tile_rows = (8, 1), 32
    else:
        local, tile_rows = (max(1, 32 // width), 8), 32
    limit = int(rt.queue.device.local_mem_size) - 1024
    return _Tiles(width, local, tile_rows, limit)


# ---- inputs and outputs ----------------------------------------------------------------------


def _finish(out: np.ndarray, src: Source, kind: str) -> np.ndarray:
    """Planes ``(P, rows, cols)`` -> the caller's layout and dtype (see the module notes)."""
    return to_layout(out, src.channels, src.dtype, integers="float" if kind == "float" else "round")


def _pair(name: str, value: object, check: Callable[[str, object], _T]) -> tuple[_T, _T]:
    """A number or a pair of numbers -> (axis 0, axis 1), each checked by ``check``."""
    if isinstance(value, (tuple, list, np.ndarray)):
        values = tuple(value)
        if len(values) != 2:
            raise InvalidArgumentError(
                f"{name} must be a number or a pair (rows, cols), got {value!r}"
            )
        # two values, checked above
        return cast("tuple[_T, _T]", tuple(check(f"{name}[{i}]", v) for i, v in enumerate(values)))
    return (check(name, value), check(name, value))


def _cval(value: object) -> float:
    return check_real("cval", value)


# ---- separable correlation -------------------------------------------------------------------

_MAX_TAPS = 1 << 24


def _fold(
    weights: np.ndarray, origin: int, n: int, mode: Border, pmin: int, pmax: int
) -> tuple[np.ndarray, int]:
    """Fold taps that reach past a whole period of the extension (or wholly past an edge in
    nearest/constant mode) so that a kernel longer than the image costs at most ~2n taps.

    ``weights[k]`` reads offset ``k - origin`` from output positions ``pmin..pmax`` of an
    axis of length ``n``. Returns ``(weights, origin)``; exact up to float64 summation.
    """
    w = np.asarray(weights, np.float64)
    offsets = np.arange(len(w)) - origin
    if mode == Border.MIRROR and n == 1:
        mode = Border.NEAREST
    if mode in (Border.REFLECT, Border.MIRROR, Border.WRAP):
        period = {Border.REFLECT: 2 * n, Border.MIRROR: 2 * n - 2, Border.WRAP: n}[mode]
        if len(w) <= period:
            return w, origin
        folded = np.zeros(period)
        np.add.at(folded, np.mod(offsets + origin, period), w)
        return folded, origin
    lo, hi = -pmax - 1, n - pmin
    if offsets[0] >= lo and offsets[-1] <= hi:
        return w, origin
    clipped = np.clip(offsets, lo, hi)
    first = int(clipped.min())
    folded = np.zeros(int(clipped.max()) - first + 1)
    np.add.at(folded, clipped - first, w)
    return folded, -first


def _correlate(
    rt: Runtime,
    src: Source,
    wy: np.ndarray,
    ry0: int,
    wx: np.ndarray,
    rx0: int,
    mode: Border,
    cval: float,
    *,
    force_direct: bool = False,
) -> np.ndarray:
    """Run the separable correlation of ``filter/convolve.cl``; return output planes."""
    work = src.planes.dtype
    planes, in_rows, in_cols = src.planes.shape
    rows, cols = src.out_shape
    oy, ox = src.offset
    wy, ry0 = _fold(wy, ry0, in_rows, mode, oy, oy + rows - 1)
    wx, rx0 = _fold(wx, rx0, in_cols, mode, ox, ox + cols - 1)
    wy, wx = wy.astype(work), wx.astype(work)
    ny, nx = len(wy), len(wx)
    kernels = _kernels(rt, "filter/convolve.cl", work)
    tiles = _tiles(rt, work.itemsize)
    gx, gy = tiles.local
    tw = gx * tiles.width
    pitch = -(-(tw + nx - 1) // tiles.width) * tiles.width
    th = tiles.tile_rows
    stage_bytes = (th + ny - 1) * pitch * work.itemsize
    mid_bytes = th * pitch * work.itemsize
    out = new_output(rt, "filter output", (planes, rows, cols), work)
    in_buf = host_buffer(rt.context, src.planes)
    wy_buf, wx_buf = copied_buffer(rt.context, wy), copied_buffer(rt.context, wx)
    common: LaunchArgs = {
        "src": in_buf,
        "rows": in_rows,
        "cols": in_cols,
        "mode": int(mode),
        "cval": cval,
    }
    if not force_direct and stage_bytes + mid_bytes <= tiles.local_bytes:
        with OutputBuffer(rt, out) as buf:
            kernels["correlate_grid"].launch(
                rt.queue,
                (-(-cols // tw) * gx, -(-rows // th) * gy, planes),
                local_size=(gx, gy, 1),
                wait=False,
                out=buf.buffer,
                out_rows=rows,
                out_cols=cols,
                oy=oy,
                ox=ox,
                wy=wy_buf,
                ry0=ry0,
                ny=ny,
                wx=wx_buf,
                rx0=rx0,
                nx=nx,
                tile_rows=th,
                stage=cl.LocalMemory(stage_bytes),
                mid=cl.LocalMemory(mid_bytes),
                **common,
            )
        return out
    # Fallback: axis 0 into an intermediate as wide as the input, then axis 1.
    kernel = kernels["correlate1d_grid"]
    mid = new_output(rt, "filter's first pass", (planes, rows, in_cols), work)
    with OutputBuffer(rt, mid) as buf:
        kernel.launch(
            rt.queue,
            (in_cols, rows, planes),
            wait=False,
            out=buf.buffer,
            out_rows=rows,
            out_cols=in_cols,
            oy=oy,
            ox=0,
            w=wy_buf,
            r0=ry0,
            n=ny,
            axis=0,
            **common,
        )
    with OutputBuffer(rt, out) as buf:
        kernel.launch(
            rt.queue,
            (cols, rows, planes),
            wait=False,
            out=buf.buffer,
            out_rows=rows,
            out_cols=cols,
            oy=0,
            ox=ox,
            w=wx_buf,
            r0=rx0,
            n=nx,
            axis=1,
            **{**common, "src": host_buffer(rt.context, mid), "rows": rows},
        )
    return out


def _taps(weights: np.ndarray, origin: int) -> tuple[int, int]:
    return (-origin, len(weights) - 1 - origin)


def _on_dask(
    func: Callable[..., np.ndarray],
    image: dask.array.Array,
    taps: Sequence[tuple[int, int]],
    mode: Border,
    **kwargs: object,
) -> dask.array.Array:
    """``func`` over the blocks of a Dask array ``image``, each grown by the halo ``taps``."""
    from ..tiles.arrays import filter_dask

    # taps has one pair per axis: (rows, cols)
    depth = cast("tuple[int, int]", tuple(max(-lo, hi, 0) for lo, hi in taps))
    return filter_dask(func, image, depth, mode.name.lower(), kwargs)


def gaussian_weights(sigma: float, truncate: float = 4.0) -> tuple[np.ndarray, int]:
    """The 1-D Gaussian weights texlib (and scipy.ndimage.gaussian_filter) use.

    Returns
    -------
    (numpy.ndarray of float64, int)
        ``2 r + 1`` weights summing to 1, ``r = int(truncate * sigma + 0.5)``, and the
        origin ``r`` (the weight of offset 0). ``sigma <= 1e-15`` gives ``([1.0], 0)``: the
        axis is left alone, as scipy does.
    """
    if sigma <= 1e-15:
        return np.ones(1), 0
    radius = int(truncate * sigma + 0.5)
    if 2 * radius + 1 > _MAX_TAPS:
        raise InvalidArgumentError(
            f"sigma * truncate = {sigma * truncate!r} gives {2 * radius + 1} taps; at most "
            f"{_MAX_TAPS} are supported"
        )
    x = np.arange(-radius, radius + 1, dtype=np.float64)
    phi = np.exp(-0.5 / (sigma * sigma) * x * x)
    return phi / phi.sum(), radius


def _sigma(name: str, value: object) -> float:
    return check_real(name, value, low=0.0)


def _run_gaussian(
    rt: Runtime,
    src: Source,
    sigmas: tuple[float, float],
    truncate: float,
    mode: Border,
    cval: float,
) -> np.ndarray:
    (wy, ry0), (wx, rx0) = (gaussian_weights(s, truncate) for s in sigmas)
    return _correlate(rt, src, wy, ry0, wx, rx0, mode, cval)


def _gaussian_taps(sigmas: tuple[float, float], truncate: float) -> Taps:
    # one pair of taps per axis
    return cast("Taps", tuple(_taps(*gaussian_weights(s, truncate)) for s in sigmas))


@opencl_operation("gaussian")
def gaussian(
    image: np.typing.ArrayLike | Field,
    sigma: float | Sequence[float],
    *,
    mode: str | Border = "reflect",
    truncate: float = 4.0,
    cval: float = 0.0,
    shape: tuple[int, int] | None = None,
    region: tuple[float, float, float, float] | None = None,
    ctx: ContextArg = None,
) -> np.ndarray | Any:
    """Gaussian blur, separable, as ``scipy.ndimage.gaussian_filter``.

    Parameters
    ----------
    image : numpy.ndarray or Field
        ``(rows, cols)`` or ``(rows, cols, channels)`` float32/float64/uint8/uint16 array
        (any strides), or a field rendered on ``shape``/``region``.
    sigma : float or (float, float)
        Standard deviation in pixels, >= 0, one for both axes or ``(rows, cols)``. 0 leaves
        an axis unfiltered.
    mode : {"reflect", "mirror", "nearest", "wrap", "constant"} or Border
        Border mode (scipy.ndimage's names; see the module docstring). Default "reflect".
    truncate : float
        Kernel radius in sigmas, > 0: the radius is ``int(truncate * sigma + 0.5)`` pixels.
    cval : float
        The value outside the image in "constant" mode.
    shape : (int, int), optional
        Output ``(rows, cols)`` when ``image`` is a Field (required then, refused otherwise).
    region : (float, float, float, float), optional
        ``(x0, y0, x1, y1)`` of a Field render (default the unit square).
    ctx : pyopencl.Context or pyopencl.CommandQueue, optional
        Device; default texlib's default device.

    Returns
    -------
    numpy.ndarray
        Same shape and dtype as ``image`` (integers rounded and clamped); float32 for a
        field.

    Raises
    ------
    TypeError
        If ``image`` is not an array of a supported dtype or a Field, or ``shape``/
        ``region`` do not match it.
    ValueError
        If ``sigma < 0``, ``truncate <= 0``, ``mode`` is unknown or the array is not 2-D/3-D.

    Notes
    -----
    The lecture notes' smoothing and blur: weights ``exp(-x^2 / (2 sigma^2))`` normalised to sum
    1, applied along axis 0 then axis 1. A radius larger than the image is exact in every mode
    (taps past a whole period of the extension are folded). NaN pixels spread only to the pixels
    whose window holds them. Accuracy against scipy (float32): <= 1e-6 for values in [0, 1].

    Examples
    --------
    >>> import numpy as np
    >>> from texlib.filters import gaussian
    >>> img = np.zeros((5, 5), np.float32); img[2, 2] = 1
    >>> round(float(gaussian(img, 1.0).sum()), 5)
    1.0
    """
    sigmas = _pair("sigma", sigma, _sigma)
    truncate = check_real("truncate", truncate, low=0.0, low_open=True)
    mode = border_mode(mode)
    cval = _cval(cval)
    taps = _gaussian_taps(sigmas, truncate)
    if is_dask_array(image):
        return _on_dask(
            gaussian,
            image,
            taps,
            mode,
            sigma=sigmas,
            truncate=truncate,
            cval=cval,
            shape=shape,
            region=region,
            ctx=ctx,
        )
    rt = runtime(ctx)
    src = source_of(rt, image, shape, region, taps, mode, cval)
    return _finish(_run_gaussian(rt, src, sigmas, truncate, mode, cval), src, "same")


def _size(name: str, value: object) -> int:
    return check_int(name, value, low=1, high=_MAX_TAPS)


@opencl_operation("box")
def box(
    image: np.typing.ArrayLike | Field,
    size: int | Sequence[int],
    *,
    mode: str | Border = "reflect",
    cval: float = 0.0,
    shape: tuple[int, int] | None = None,
    region: tuple[float, float, float, float] | None = None,
    ctx: ContextArg = None,
) -> np.ndarray | Any:
    """Box (moving average) filter, as ``scipy.ndimage.uniform_filter``.

    Parameters
    ----------
    image : numpy.ndarray or Field
        As in :func:`gaussian`.
    size : int or (int, int)
        Window side in pixels, >= 1 (``(rows, cols)`` for a rectangle). The window of pixel
        ``i`` is ``[i - size // 2, i - size // 2 + size)``: an even size reaches one pixel
        further back, as scipy and ``cv2.blur``.
    mode, cval, shape, region, ctx
        As in :func:`gaussian`.

    Returns
    -------
    numpy.ndarray
        Same shape and dtype as ``image`` (integers rounded and clamped).

    Raises
    ------
    TypeError, ValueError
        As in :func:`gaussian`; ``size < 1``.

    Notes
    -----
    The lecture notes' averaging: weights ``1/size`` per axis. scipy sums with a running sum, so
    there one NaN spoils the rest of its row; here a NaN reaches only the windows that hold it.

    Examples
    --------
    >>> import numpy as np
    >>> from texlib.filters import box
    >>> box(np.array([[0, 0, 3, 0, 0]], np.float32), (1, 3)).tolist()
    [[0.0, 1.0, 1.0, 1.0, 0.0]]
    """
    sizes = _pair("size", size, _size)
    mode = border_mode(mode)
    cval = _cval(cval)
    weights = [(np.full(s, 1.0 / s), s // 2) for s in sizes]
    taps = cast("Taps", tuple(_taps(*w) for w in weights))  # one pair per axis
    if is_dask_array(image):
        return _on_dask(
            box, image, taps, mode, size=sizes, cval=cval, shape=shape, region=region, ctx=ctx
        )
    rt = runtime(ctx)
    src = source_of(rt, image, shape, region, taps, mode, cval)
    (wy, ry0), (wx, rx0) = weights
    return _finish(_correlate(rt, src, wy, ry0, wx, rx0, mode, cval), src, "same")


def _centre(src: Source, mode: Border, cval: float) -> np.ndarray:
    """The input pixel under each output pixel, planes ``(P, rows, cols)``."""
    rows, cols = src.out_shape
    oy, ox = src.offset
    in_rows, in_cols = src.in_shape
    iy = border_index(np.arange(oy, oy + rows), in_rows, mode)
    ix = border_index(np.arange(ox, ox + cols), in_cols, mode)
    centre: np.ndarray = src.planes[:, np.maximum(iy, 0)][:, :, np.maximum(ix, 0)]
    if mode == Border.CONSTANT:
        centre[:, iy < 0] = cval
        centre[:, :, ix < 0] = cval
    return centre


@opencl_operation("sharpen")
def sharpen(
    image: np.typing.ArrayLike | Field,
    sigma: float | Sequence[float],
    amount: float = 1.0,
    *,
    mode: str | Border = "reflect",
    truncate: float = 4.0,
    cval: float = 0.0,
    shape: tuple[int, int] | None = None,
    region: tuple[float, float, float, float] | None = None,
    ctx: ContextArg = None,
) -> np.ndarray | Any:
    """Unsharp mask: ``image + amount * (image - gaussian(image, sigma))``.

    Parameters
    ----------
    image : numpy.ndarray or Field
        As in :func:`gaussian`.
    sigma : float or (float, float)
        Blur radius in pixels, >= 0.
    amount : float
        Strength (finite; 0 returns the image, negative values blur).
    mode, truncate, cval, shape, region, ctx
        As in :func:`gaussian`.

    Returns
    -------
    numpy.ndarray
        Same shape and dtype as ``image``; integers rounded and clamped to their range (the
        overshoot at edges is clipped), floats not clipped.

    Raises
    ------
    TypeError, ValueError
        As in :func:`gaussian`; a non-finite ``amount``.

    Notes
    -----
    The blur is :func:`gaussian`; ``image + amount * (image - blurred)`` is computed in the
    working precision. Same formula as
    ``skimage.filters.unsharp_mask(..., preserve_range=True)`` without its clipping.

    Examples
    --------
    >>> import numpy as np
    >>> from texlib.filters import sharpen
    >>> flat = np.full((4, 4), 0.5, np.float32)
    >>> bool(np.allclose(sharpen(flat, 1.0, 2.0), 0.5))
    True
    """
    sigmas = _pair("sigma", sigma, _sigma)
    amount = check_real("amount", amount)
    truncate = check_real("truncate", truncate, low=0.0, low_open=True)
    mode = border_mode(mode)
    cval = _cval(cval)
    taps = _gaussian_taps(sigmas, truncate)
    if is_dask_array(image):
        return _on_dask(
            sharpen,
            image,
            taps,
            mode,
            sigma=sigmas,
            amount=amount,
            truncate=truncate,
            cval=cval,
            shape=shape,
            region=region,
            ctx=ctx,
        )
    rt = runtime(ctx)
    src = source_of(rt, image, shape, region, taps, mode, cval)
    blurred = _run_gaussian(rt, src, sigmas, truncate, mode, cval)
    centre = _centre(src, mode, cval)
    real = src.planes.dtype.type
    out = centre + real(amount) * (centre - blurred)
    return _finish(out, src, "same")


# ---- edges -------------------------------------------------------------------------------------

_SOBEL0, _SOBEL1, _MAGNITUDE, _LAPLACE = 0, 1, 2, 3


def _run_tile_kernel(
    rt: Runtime,
    src: Source,
    file: str,
    name: str,
    halo: tuple[int, int],
    extra: dict[str, int],
    mode: Border,
    cval: float,
) -> np.ndarray:
    """Launch a tile kernel of ``file`` whose stage is ``(tile_rows + hy) x (tw + hx)``."""
    work = src.planes.dtype
    planes, in_rows, in_cols = src.planes.shape
    rows, cols = src.out_shape
    oy, ox = src.offset
    tiles = _tiles(rt, work.itemsize)
    gx, gy = tiles.local
    tw = gx * tiles.width
    hy, hx = halo
    pitch = -(-(tw + hx) // tiles.width) * tiles.width
    th = tiles.tile_rows
    out = new_output(rt, "filter output", (planes, rows, cols), work)
    with OutputBuffer(rt, out) as buf:
        _kernels(rt, file, work)[name].launch(
            rt.queue,
            (-(-cols // tw) * gx, -(-rows // th) * gy, planes),
            local_size=(gx, gy, 1),
            wait=False,
            out=buf.buffer,
            out_rows=rows,
            out_cols=cols,
            src=host_buffer(rt.context, src.planes),
            rows=in_rows,
            cols=in_cols,
            oy=oy,
            ox=ox,
            mode=int(mode),
            cval=cval,
            tile_rows=th,
            stage=cl.LocalMemory((th + hy) * pitch * work.itemsize),
            **extra,
        )
    return out


def _edges(
    image: object,
    op: int,
    mode: object,
    cval: float,
    shape: tuple[int, int] | None,
    region: tuple[float, float, float, float] | None,
    ctx: ContextArg,
) -> np.ndarray | Any:
    mode = border_mode(mode)
    cval = _cval(cval)
    if is_dask_array(image):
        func = laplacian if op == _LAPLACE else sobel
        extra = {} if op == _LAPLACE else {"axis": {_SOBEL0: 0, _SOBEL1: 1}.get(op)}
        return _on_dask(
            func,
            image,
            ((-1, 1), (-1, 1)),
            mode,
            cval=cval,
            shape=shape,
            region=region,
            ctx=ctx,
            **extra,
        )
    rt = runtime(ctx)
    src = source_of(rt, image, shape, region, ((-1, 1), (-1, 1)), mode, cval)
    out = _run_tile_kernel(rt, src, "filter/edges.cl", "edges_grid", (2, 2), {"op": op}, mode, cval)
    return _finish(out, src, "float")


@opencl_operation("sobel")
def sobel(
    image: np.typing.ArrayLike | Field,
    *,
    axis: int | None = None,
    mode: str | Border = "reflect",
    cval: float = 0.0,
    shape: tuple[int, int] | None = None,
    region: tuple[float, float, float, float] | None = None,
    ctx: ContextArg = None,
) -> np.ndarray | Any:
    """Sobel derivative along an axis, or the gradient magnitude, scaled as scipy.

    Parameters
    ----------
    image : numpy.ndarray or Field
        As in :func:`gaussian`.
    axis : {None, 0, 1, -1, -2}
        0: derivative down the rows (``scipy.ndimage.sobel(image, axis=0)``), 1: along the
        columns; None (default): the magnitude ``hypot(sobel0, sobel1)``.
    mode, cval, shape, region, ctx
        As in :func:`gaussian`.

    Returns
    -------
    numpy.ndarray
        float32 (float64 for float64 input), same shape as ``image``. Unnormalised: a ramp
        rising by 1 per pixel gives 8 (as scipy and ``cv2.Sobel``; skimage divides by 4).

    Raises
    ------
    TypeError, ValueError
        As in :func:`gaussian`; an ``axis`` not listed above.

    Notes
    -----
    The lecture notes' edge detection: ``[-1, 0, 1]`` along ``axis`` and ``[1, 2, 1]`` across
    it, the two 1-D passes with scipy's border semantics. Accuracy against scipy (float32): <=
    2e-6 for values in [0, 1].

    Examples
    --------
    >>> import numpy as np
    >>> from texlib.filters import sobel
    >>> ramp = np.tile(np.arange(5, dtype=np.float32), (3, 1))
    >>> sobel(ramp, axis=1)[1].tolist()
    [4.0, 8.0, 8.0, 8.0, 4.0]
    """
    if axis is None:
        op = _MAGNITUDE
    elif isinstance(axis, (int, np.integer)) and not isinstance(axis, bool) and -2 <= axis <= 1:
        op = _SOBEL0 if axis % 2 == 0 else _SOBEL1
    else:
        raise InvalidArgumentError(f"axis must be None, 0, 1, -1 or -2, got {axis!r}")
    return _edges(image, op, mode, cval, shape, region, ctx)


@opencl_operation("laplacian")
def laplacian(
    image: np.typing.ArrayLike | Field,
    *,
    mode: str | Border = "reflect",
    cval: float = 0.0,
    shape: tuple[int, int] | None = None,
    region: tuple[float, float, float, float] | None = None,
    ctx: ContextArg = None,
) -> np.ndarray | Any:
    """The 5-point Laplacian ``d2/dy2 + d2/dx2``, as ``scipy.ndimage.laplace``.

    Parameters
    ----------
    image : numpy.ndarray or Field
        As in :func:`gaussian`.
    mode, cval, shape, region, ctx
        As in :func:`gaussian`.

    Returns
    -------
    numpy.ndarray
        float32 (float64 for float64 input), same shape as ``image``.

    Raises
    ------
    TypeError, ValueError
        As in :func:`gaussian`.

    Notes
    -----
    The lecture notes' edge detection: ``[1, -2, 1]`` along each axis, summed. Accuracy against
    scipy (float32): <= 2e-6 for values in [0, 1].

    Examples
    --------
    >>> import numpy as np
    >>> from texlib.filters import laplacian
    >>> img = np.zeros((3, 3), np.float32); img[1, 1] = 1
    >>> laplacian(img, mode="constant")[1].tolist()
    [1.0, -4.0, 1.0]
    """
    return _edges(image, _LAPLACE, mode, cval, shape, region, ctx)


_MEDIAN_MAX = 7


def _median_size(name: str, value: object) -> int:
    return check_int(name, value, low=1, high=_MEDIAN_MAX)


@opencl_operation("median")
def median(
    image: np.typing.ArrayLike | Field,
    size: int | Sequence[int],
    *,
    mode: str | Border = "reflect",
    cval: float = 0.0,
    shape: tuple[int, int] | None = None,
    region: tuple[float, float, float, float] | None = None,
    ctx: ContextArg = None,
) -> np.ndarray | Any:
    """Median filter over a small window, as ``scipy.ndimage.median_filter``.

    Parameters
    ----------
    image : numpy.ndarray or Field
        As in :func:`gaussian`.
    size : int or (int, int)
        Window side(s), each in [1, 7]. The window of pixel ``i`` is
        ``[i - size // 2, i - size // 2 + size)`` per axis; an even count of values gives
        the upper median (rank ``n // 2`` of ``n``), as scipy.
    mode, cval, shape, region, ctx
        As in :func:`gaussian`.

    Returns
    -------
    numpy.ndarray
        Same shape and dtype as ``image`` (every output value is one of the inputs, or
        ``cval``). A window holding a NaN gives NaN.

    Raises
    ------
    TypeError, ValueError
        As in :func:`gaussian`; a side outside [1, 7].

    Notes
    -----
    The lecture notes' smoothing by rank: each output is the middle value of its window
    (no arithmetic), so results equal scipy's exactly.

    Examples
    --------
    >>> import numpy as np
    >>> from texlib.filters import median
    >>> median(np.array([[0, 9, 0, 1, 1]], np.float32), (1, 3)).tolist()
    [[0.0, 0.0, 1.0, 1.0, 1.0]]
    """
    ky, kx = _pair("size", size, _median_size)
    mode = border_mode(mode)
    cval = _cval(cval)
    taps = ((-(ky // 2), ky - 1 - ky // 2), (-(kx // 2), kx - 1 - kx // 2))
    if is_dask_array(image):
        return _on_dask(
            median, image, taps, mode, size=(ky, kx), cval=cval, shape=shape, region=region, ctx=ctx
        )
    rt = runtime(ctx)
    src = source_of(rt, image, shape, region, taps, mode, cval)
    if ky == kx == 3:
        name, extra = "median3_grid", {}
    else:
        name, extra = "median_grid", {"ky": ky, "kx": kx}
    out = _run_tile_kernel(rt, src, "filter/median.cl", name, (ky - 1, kx - 1), extra, mode, cval)
    return _finish(out, src, "same")
