"""Image filters: gaussian, box, sharpen, sobel, laplacian, median (materialising steps).

Digest section 3 names filtering ("smoothing, blur, edge detection, averaging") as a source
of procedural textures. Every filter here takes an array, or a :class:`~texlib.field.Field`
with ``shape=`` (and ``region=``), and returns an array; each matches the
:mod:`scipy.ndimage` function of the same meaning in every border mode (the tests hold them
to named float32 tolerances).

Border modes
------------
One meaning everywhere in texlib, with scipy.ndimage's names (:class:`Border`; kernels
``kernels/common/border.cl``). Extending ``a b c d``:

============  ======================  ==============  =======================  ==========
texlib        extension               numpy.pad       OpenCV                   GL sampler
============  ======================  ==============  =======================  ==========
``reflect``   ``d c b a | a b c d``   ``symmetric``   ``BORDER_REFLECT``       MIRRORED_REPEAT
``mirror``    ``d c b | a b c d``     ``reflect``     ``BORDER_REFLECT_101``   --
``nearest``   ``a a a | a b c d``     ``edge``        ``BORDER_REPLICATE``     CLAMP_TO_EDGE
``wrap``      ``b c d | a b c d``     ``wrap``        ``BORDER_WRAP``          REPEAT
``constant``  ``k k k | a b c d``     ``constant``    ``BORDER_CONSTANT``      CLAMP_TO_BORDER
============  ======================  ==============  =======================  ==========

scikit-image's filters use scipy's names; ``skimage.transform`` uses numpy's (its
``reflect`` is texlib's ``mirror``). OpenCV's default is ``mirror``, scipy's and texlib's is
``reflect``. OpenCV refuses ``BORDER_WRAP`` in GaussianBlur and Sobel; here ``wrap`` runs at
the speed of every other mode, so tileable textures stay tileable.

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
halo the filter needs and filters it. The image being filtered is the field over the unit
square on the output's pixel grid (``1 / pitch`` pixels across), extended past the unit
square by ``mode``; so a region's result equals the same pixels of the whole image's
result, bit for bit, and ``wrap`` gives a periodic (tileable) result for any field. Halo
pixels outside the unit square are rendered where the mode maps them (for ``wrap``, the
opposite side), never extrapolated, so the result does not depend on whether the field
happens to be tileable. The region's pixel pitch must divide the unit square.
"""

from __future__ import annotations

import enum
import threading
import weakref
from dataclasses import dataclass

import numpy as np
import pyopencl as cl

from ._buffers import OutputBuffer, aligned_empty
from ._device import context_facts, get_queue
from ._grid import check_region
from ._kernels import build_program, launch, load_source
from ._validate import check_int, check_real, check_shape
from .field import Field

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


class Border(enum.IntEnum):
    """Border modes (the ``TL_BORDER_*`` values of ``kernels/common/border.cl``).

    Names and meanings are scipy.ndimage's; see the module docstring for the equivalents in
    numpy, OpenCV and GL.
    """

    REFLECT = 0  #: ``d c b a | a b c d | d c b a`` (edge sample repeated)
    MIRROR = 1  #: ``d c b | a b c d | c b a`` (edge sample not repeated)
    NEAREST = 2  #: ``a a a | a b c d | d d d``
    WRAP = 3  #: ``b c d | a b c d | a b c`` (periodic)
    CONSTANT = 4  #: ``k k k | a b c d | k k k`` (``cval``)


#: The accepted mode names, in :class:`Border` order.
MODES = tuple(m.name.lower() for m in Border)

_ALIASES = {
    "symmetric": "reflect (numpy's 'symmetric', OpenCV's BORDER_REFLECT)",
    "edge": "nearest (numpy's 'edge', OpenCV's BORDER_REPLICATE)",
    "replicate": "nearest (OpenCV's BORDER_REPLICATE)",
    "reflect_101": "mirror (OpenCV's BORDER_REFLECT_101, numpy's 'reflect')",
    "reflect101": "mirror (OpenCV's BORDER_REFLECT_101, numpy's 'reflect')",
    "grid-wrap": "wrap",
    "grid-mirror": "reflect",
    "grid-constant": "constant",
    "periodic": "wrap",
    "clamp": "nearest",
}


def border_mode(mode):
    """Return ``mode`` (a name from :data:`MODES` or a :class:`Border`) as a :class:`Border`.

    Raises
    ------
    ValueError
        If ``mode`` is not one of scipy.ndimage's names; another library's name for a mode
        gets a message naming texlib's.
    """
    if isinstance(mode, Border):
        return mode
    if isinstance(mode, str):
        key = mode.lower()
        if key in MODES:
            return Border[key.upper()]
        if key in _ALIASES:
            raise ValueError(
                f"mode={mode!r} is not a texlib mode name; texlib uses scipy.ndimage's names: "
                f"use {_ALIASES[key]}"
            )
    listed = ", ".join(repr(m) for m in MODES)
    raise ValueError(f"mode must be one of {listed}, got {mode!r}")


def border_index(index, n, mode):
    """NumPy twin of ``tl_border_index``: map indices to ``[0, n)`` under ``mode``.

    Parameters
    ----------
    index : array_like of int
        Any integers.
    n : int
        Length of the axis, >= 1.
    mode : str or Border

    Returns
    -------
    numpy.ndarray of int64
        The index each one reads; -1 where ``mode`` is ``constant`` and the index lies
        outside ``[0, n)``.
    """
    mode = border_mode(mode)
    i = np.asarray(index, dtype=np.int64)
    inside = (i >= 0) & (i < n)
    if mode == Border.NEAREST or (mode == Border.MIRROR and n == 1):
        out = np.clip(i, 0, n - 1)
    elif mode == Border.CONSTANT:
        out = np.where(inside, i, -1)
    elif mode == Border.WRAP:
        out = np.mod(i, n)
    elif mode == Border.MIRROR:
        p = 2 * n - 2
        m = np.mod(i, p)
        out = np.where(m >= n, p - m, m)
    else:
        p = 2 * n
        m = np.mod(i, p)
        out = np.where(m >= n, p - 1 - m, m)
    return np.where(inside, i, out)


# ---- kernels, devices -------------------------------------------------------------------------

_lock = threading.Lock()
_kernel_cache: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()


def program_kernels(queue, file, *, double=False, coord_double=False):
    """Return ``{name: pyopencl.Kernel}`` of ``kernels/<file>``, built once per context.

    ``double`` builds the ``real_t = double`` variant (``TL_REAL_DOUBLE``); ``coord_double``
    sets ``TL_COORD_DOUBLE``. Kernel objects are cached too (pyopencl warns on repeated
    retrieval).
    """
    context = queue.context
    facts = context_facts(context)
    width = facts.vector_width_double if double else facts.vector_width
    options = (
        f"-DTL_W={width}",
        f"-DTL_REAL_DOUBLE={int(double)}",
        f"-DTL_COORD_DOUBLE={int(coord_double)}",
        "-DTL_FAST=0",
    )
    key = (file, options)
    with _lock:
        hit = _kernel_cache.setdefault(context, {}).get(key)
    if hit is not None:
        return hit
    program = build_program(context, load_source(file), options, origin=file)
    kernels = {k.function_name: k for k in program.all_kernels()}
    with _lock:
        _kernel_cache[context][key] = kernels
    return kernels


@dataclass(frozen=True)
class _Tiles:
    width: int  # TL_W
    local: tuple  # (gx, gy)
    tile_rows: int
    local_bytes: int  # local memory a launch may use


def _tiles(queue, itemsize):
    facts = context_facts(queue.context)
    width = facts.vector_width_double if itemsize == 8 else facts.vector_width
    if facts.grid_local_size is not None:
        # CPU (PoCL): one fixed shape (PoCL compiles once per shape); 8 x 16 columns by 32
        # rows measured fastest for 5-25 tap blurs on 2048x2048.
        local, tile_rows = (8, 1), 32
    else:
        local, tile_rows = (max(1, 32 // width), 8), 32
    limit = int(queue.device.local_mem_size) - 1024
    return _Tiles(width, local, tile_rows, limit)


def _work_dtype(queue, dtype):
    if dtype == np.float64 and context_facts(queue.context).fp64:
        return np.dtype(np.float64)
    return np.dtype(np.float32)


# ---- inputs and outputs ----------------------------------------------------------------------

_DTYPES = (np.dtype(np.float32), np.dtype(np.float64), np.dtype(np.uint8), np.dtype(np.uint16))
_MAX_SIDE = 1 << 16


@dataclass
class _Source:
    """What a filter kernel reads: planes ``(P, in_rows, in_cols)`` in the working dtype,
    the output shape, and where output pixel (0, 0) lies in the input (``offset``)."""

    planes: np.ndarray
    out_shape: tuple
    offset: tuple
    channels: int | None
    dtype: np.dtype  # of the result (the input's dtype; float32 for fields)

    @property
    def in_shape(self):
        return self.planes.shape[1:]


def _check_array(image, name="image"):
    if not isinstance(image, np.ndarray):
        if isinstance(image, (list, tuple)):
            image = np.asarray(image)
        else:
            raise TypeError(
                f"{name} must be a numpy array or a texlib Field, got {type(image).__name__}"
            )
    if image.dtype not in _DTYPES:
        listed = ", ".join(str(d) for d in _DTYPES)
        raise TypeError(f"{name} must have dtype {listed}; got {image.dtype}")
    if image.ndim not in (2, 3):
        raise ValueError(
            f"{name} must be 2-D (rows, cols) or 3-D (rows, cols, channels), got shape "
            f"{image.shape}"
        )
    if min(image.shape) < 1:
        raise ValueError(f"{name} must not be empty, got shape {image.shape}")
    if max(image.shape[:2]) > _MAX_SIDE:
        raise ValueError(f"{name}: sides must be at most {_MAX_SIDE}, got {image.shape}")
    return image


def _planes_of(image, work):
    """``(P, rows, cols)`` C-contiguous planes of a 2-D or 3-D array (no copy when possible)."""
    if image.ndim == 2:
        return np.ascontiguousarray(image, dtype=work)[None]
    return np.ascontiguousarray(np.moveaxis(image, -1, 0), dtype=work)


def _source(queue, image, shape, region, taps, mode, cval, name="image"):
    """Prepare what the kernel reads. ``taps = ((dy_min, dy_max), (dx_min, dx_max))`` are the
    input offsets an output pixel reads (the halo)."""
    if isinstance(image, Field):
        if shape is None:
            raise TypeError(f"shape=(rows, cols) is required when {name} is a Field")
        return _field_source(queue, image, shape, region, taps, mode, cval)
    if shape is not None or region is not None:
        raise TypeError(f"shape= and region= apply only when {name} is a Field")
    image = _check_array(image, name)
    work = _work_dtype(queue, image.dtype)
    planes = _planes_of(image, work)
    channels = image.shape[2] if image.ndim == 3 else None
    return _Source(planes, image.shape[:2], (0, 0), channels, image.dtype)


def _whole_grid(lo, hi, n, axis):
    """Pixels across the unit square (N) and the region's first global pixel (g0)."""
    count = n / (hi - lo)
    whole = round(count)
    g0 = round(lo * whole) if whole >= 1 else 0
    if (
        whole < 1
        or whole > (1 << 24)
        or abs(count - whole) > 1e-9 * max(count, 1.0)
        or abs(lo * whole - g0) > 1e-6
    ):
        raise ValueError(
            f"region: along {axis} the pixel pitch {(hi - lo) / n!r} must divide the unit "
            f"square (1/pitch an integer up to 2^24) and the region must start on that grid, "
            f"so that the filtered image is defined; got {n} pixels over [{lo!r}, {hi!r})"
        )
    return whole, g0


def _runs(values):
    """Split sorted unique ints into ``(start, stop, position)`` runs of consecutive values."""
    breaks = np.flatnonzero(np.diff(values) != 1) + 1
    starts = np.concatenate(([0], breaks))
    stops = np.concatenate((breaks, [len(values)]))
    return [
        (int(values[a]), int(values[b - 1]) + 1, int(a)) for a, b in zip(starts, stops, strict=True)
    ]


def _field_source(queue, field, shape, region, taps, mode, cval):
    rows, cols = check_shape("shape", shape, max_side=_MAX_SIDE)
    x0, y0, x1, y1 = check_region(region)
    plan = []
    for lo, hi, n, (dmin, dmax), axis in (
        (y0, y1, rows, taps[0], "y"),
        (x0, x1, cols, taps[1], "x"),
    ):
        whole, g0 = _whole_grid(lo, hi, n, axis)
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
    channels = field.channels if field.channels > 1 else None
    tail = (field.channels,) if channels else ()
    padded = np.full((len(iy), len(ix), *tail), cval, np.float32)
    if uy.size and ux.size:
        compact = np.empty((len(uy), len(ux), *tail), np.float32)
        for ya, yb, yp in _runs(uy):
            for xa, xb, xp in _runs(ux):
                block = field.render(
                    (yb - ya, xb - xa), region=(xa / nx, ya / ny, xb / nx, yb / ny), ctx=queue
                )
                compact[yp : yp + yb - ya, xp : xp + xb - xa] = block
        ry, rx = np.flatnonzero(iy >= 0), np.flatnonzero(ix >= 0)
        padded[np.ix_(ry, rx)] = compact[
            np.ix_(np.searchsorted(uy, iy[ry]), np.searchsorted(ux, ix[rx]))
        ]
    work = np.dtype(np.float32)
    return _Source(_planes_of(padded, work), (rows, cols), (oy, ox), channels, work)


def _finish(out, src, kind):
    """Planes ``(P, rows, cols)`` -> the caller's layout and dtype (see the module notes)."""
    res = out[0] if src.channels is None else np.ascontiguousarray(np.moveaxis(out, 0, -1))
    dtype = src.dtype
    if dtype.kind == "u":
        if kind == "float":
            return res.astype(np.float32, copy=False)
        info = np.iinfo(dtype)
        return np.clip(np.rint(res), info.min, info.max).astype(dtype)
    return res.astype(dtype, copy=False)


def _pair(name, value, check):
    """A number or a pair of numbers -> (axis 0, axis 1), each checked by ``check``."""
    if isinstance(value, (tuple, list, np.ndarray)):
        values = tuple(value)
        if len(values) != 2:
            raise ValueError(f"{name} must be a number or a pair (rows, cols), got {value!r}")
        return tuple(check(f"{name}[{i}]", v) for i, v in enumerate(values))
    return (check(name, value), check(name, value))


def _cval(value):
    return check_real("cval", value)


# ---- separable correlation -------------------------------------------------------------------

_MAX_TAPS = 1 << 24


def _fold(weights, origin, n, mode, pmin, pmax):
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


def _buffer_in(context, array):
    mf = cl.mem_flags
    return cl.Buffer(context, mf.READ_ONLY | mf.USE_HOST_PTR, hostbuf=array)


def _buffer_const(context, array):
    mf = cl.mem_flags
    return cl.Buffer(context, mf.READ_ONLY | mf.COPY_HOST_PTR, hostbuf=np.ascontiguousarray(array))


def _correlate(queue, src, wy, ry0, wx, rx0, mode, cval, *, force_direct=False):
    """Run the separable correlation of ``filter/convolve.cl``; return output planes."""
    work = src.planes.dtype
    planes, in_rows, in_cols = src.planes.shape
    rows, cols = src.out_shape
    oy, ox = src.offset
    wy, ry0 = _fold(wy, ry0, in_rows, mode, oy, oy + rows - 1)
    wx, rx0 = _fold(wx, rx0, in_cols, mode, ox, ox + cols - 1)
    wy, wx = wy.astype(work), wx.astype(work)
    ny, nx = len(wy), len(wx)
    kernels = program_kernels(queue, "filter/convolve.cl", double=work == np.float64)
    tiles = _tiles(queue, work.itemsize)
    gx, gy = tiles.local
    tw = gx * tiles.width
    pitch = -(-(tw + nx - 1) // tiles.width) * tiles.width
    th = tiles.tile_rows
    stage_bytes = (th + ny - 1) * pitch * work.itemsize
    mid_bytes = th * pitch * work.itemsize
    ctx = queue.context
    real = work.type
    out = aligned_empty((planes, rows, cols), work)
    in_buf = _buffer_in(ctx, src.planes)
    wy_buf, wx_buf = _buffer_const(ctx, wy), _buffer_const(ctx, wx)
    if not force_direct and stage_bytes + mid_bytes <= tiles.local_bytes:
        with OutputBuffer(queue, out) as buf:
            launch(
                queue,
                kernels["correlate_grid"],
                (-(-cols // tw) * gx, -(-rows // th) * gy, planes),
                buf.buffer,
                np.int32(rows),
                np.int32(cols),
                in_buf,
                np.int32(in_rows),
                np.int32(in_cols),
                np.int32(oy),
                np.int32(ox),
                wy_buf,
                np.int32(ry0),
                np.int32(ny),
                wx_buf,
                np.int32(rx0),
                np.int32(nx),
                np.int32(mode),
                real(cval),
                np.int32(th),
                cl.LocalMemory(stage_bytes),
                cl.LocalMemory(mid_bytes),
                local_size=(gx, gy, 1),
                wait=False,
            )
        return out
    # Fallback: axis 0 into an intermediate as wide as the input, then axis 1.
    kernel = kernels["correlate1d_grid"]
    mid = aligned_empty((planes, rows, in_cols), work)
    with OutputBuffer(queue, mid) as buf:
        launch(
            queue,
            kernel,
            (in_cols, rows, planes),
            buf.buffer,
            np.int32(rows),
            np.int32(in_cols),
            in_buf,
            np.int32(in_rows),
            np.int32(in_cols),
            np.int32(oy),
            np.int32(0),
            wy_buf,
            np.int32(ry0),
            np.int32(ny),
            np.int32(0),
            np.int32(mode),
            real(cval),
            wait=False,
        )
    mid_buf = _buffer_in(ctx, mid)
    with OutputBuffer(queue, out) as buf:
        launch(
            queue,
            kernel,
            (cols, rows, planes),
            buf.buffer,
            np.int32(rows),
            np.int32(cols),
            mid_buf,
            np.int32(rows),
            np.int32(in_cols),
            np.int32(0),
            np.int32(ox),
            wx_buf,
            np.int32(rx0),
            np.int32(nx),
            np.int32(1),
            np.int32(mode),
            real(cval),
            wait=False,
        )
    return out


def _taps(weights, origin):
    return (-origin, len(weights) - 1 - origin)


def gaussian_weights(sigma, truncate=4.0):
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
        raise ValueError(
            f"sigma * truncate = {sigma * truncate!r} gives {2 * radius + 1} taps; at most "
            f"{_MAX_TAPS} are supported"
        )
    x = np.arange(-radius, radius + 1, dtype=np.float64)
    phi = np.exp(-0.5 / (sigma * sigma) * x * x)
    return phi / phi.sum(), radius


def _sigma(name, value):
    return check_real(name, value, low=0.0)


def _run_gaussian(queue, src, sigmas, truncate, mode, cval):
    (wy, ry0), (wx, rx0) = (gaussian_weights(s, truncate) for s in sigmas)
    return _correlate(queue, src, wy, ry0, wx, rx0, mode, cval)


def _gaussian_taps(sigmas, truncate):
    return tuple(_taps(*gaussian_weights(s, truncate)) for s in sigmas)


def gaussian(
    image, sigma, *, mode="reflect", truncate=4.0, cval=0.0, shape=None, region=None, ctx=None
):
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
    Kernel ``kernels/filter/convolve.cl`` (digest section 3, filtering as smoothing/blur):
    weights ``exp(-x^2 / (2 sigma^2))`` normalised to sum 1, applied along axis 0 then axis
    1 from a local-memory tile. A radius larger than the image is exact in every mode (taps
    past a whole period of the extension are folded). NaN pixels spread only to the pixels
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
    queue = get_queue(ctx)
    taps = _gaussian_taps(sigmas, truncate)
    src = _source(queue, image, shape, region, taps, mode, cval)
    return _finish(_run_gaussian(queue, src, sigmas, truncate, mode, cval), src, "same")


def _size(name, value):
    return check_int(name, value, low=1, high=_MAX_TAPS)


def box(image, size, *, mode="reflect", cval=0.0, shape=None, region=None, ctx=None):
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
    Kernel ``kernels/filter/convolve.cl`` (digest section 3, averaging), weights ``1/size``
    per axis. scipy sums with a running sum, so there one NaN spoils the rest of its row;
    here a NaN reaches only the windows that hold it.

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
    queue = get_queue(ctx)
    weights = [(np.full(s, 1.0 / s), s // 2) for s in sizes]
    taps = tuple(_taps(*w) for w in weights)
    src = _source(queue, image, shape, region, taps, mode, cval)
    (wy, ry0), (wx, rx0) = weights
    return _finish(_correlate(queue, src, wy, ry0, wx, rx0, mode, cval), src, "same")


def _centre(src, mode, cval):
    """The input pixel under each output pixel, planes ``(P, rows, cols)``."""
    rows, cols = src.out_shape
    oy, ox = src.offset
    in_rows, in_cols = src.in_shape
    iy = border_index(np.arange(oy, oy + rows), in_rows, mode)
    ix = border_index(np.arange(ox, ox + cols), in_cols, mode)
    centre = src.planes[:, np.maximum(iy, 0)][:, :, np.maximum(ix, 0)]
    if mode == Border.CONSTANT:
        centre[:, iy < 0] = cval
        centre[:, :, ix < 0] = cval
    return centre


def sharpen(
    image,
    sigma,
    amount=1.0,
    *,
    mode="reflect",
    truncate=4.0,
    cval=0.0,
    shape=None,
    region=None,
    ctx=None,
):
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
    The blur is :func:`gaussian` (``kernels/filter/convolve.cl``), the combination is done
    in the working precision on the host. Same formula as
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
    queue = get_queue(ctx)
    src = _source(queue, image, shape, region, _gaussian_taps(sigmas, truncate), mode, cval)
    blurred = _run_gaussian(queue, src, sigmas, truncate, mode, cval)
    centre = _centre(src, mode, cval)
    real = src.planes.dtype.type
    out = centre + real(amount) * (centre - blurred)
    return _finish(out, src, "same")


# ---- edges -------------------------------------------------------------------------------------

_SOBEL0, _SOBEL1, _MAGNITUDE, _LAPLACE = 0, 1, 2, 3


def _run_tile_kernel(queue, src, file, name, halo, extra, mode, cval):
    """Launch a tile kernel of ``file`` whose stage is ``(tile_rows + hy) x (tw + hx)``."""
    work = src.planes.dtype
    planes, in_rows, in_cols = src.planes.shape
    rows, cols = src.out_shape
    oy, ox = src.offset
    kernels = program_kernels(queue, file, double=work == np.float64)
    tiles = _tiles(queue, work.itemsize)
    gx, gy = tiles.local
    tw = gx * tiles.width
    hy, hx = halo
    pitch = -(-(tw + hx) // tiles.width) * tiles.width
    th = tiles.tile_rows
    out = aligned_empty((planes, rows, cols), work)
    with OutputBuffer(queue, out) as buf:
        launch(
            queue,
            kernels[name],
            (-(-cols // tw) * gx, -(-rows // th) * gy, planes),
            buf.buffer,
            np.int32(rows),
            np.int32(cols),
            _buffer_in(queue.context, src.planes),
            np.int32(in_rows),
            np.int32(in_cols),
            np.int32(oy),
            np.int32(ox),
            *extra,
            np.int32(mode),
            work.type(cval),
            np.int32(th),
            cl.LocalMemory((th + hy) * pitch * work.itemsize),
            local_size=(gx, gy, 1),
            wait=False,
        )
    return out


def _edges(image, op, mode, cval, shape, region, ctx):
    mode = border_mode(mode)
    cval = _cval(cval)
    queue = get_queue(ctx)
    src = _source(queue, image, shape, region, ((-1, 1), (-1, 1)), mode, cval)
    out = _run_tile_kernel(
        queue, src, "filter/edges.cl", "edges_grid", (2, 2), (np.int32(op),), mode, cval
    )
    return _finish(out, src, "float")


def sobel(image, *, axis=None, mode="reflect", cval=0.0, shape=None, region=None, ctx=None):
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
    Kernel ``kernels/filter/edges.cl`` (digest section 3, edge detection): ``[-1, 0, 1]``
    along ``axis`` and ``[1, 2, 1]`` across it, the two 1-D passes with scipy's border
    semantics. Accuracy against scipy (float32): <= 2e-6 for values in [0, 1].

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
        raise ValueError(f"axis must be None, 0, 1, -1 or -2, got {axis!r}")
    return _edges(image, op, mode, cval, shape, region, ctx)


def laplacian(image, *, mode="reflect", cval=0.0, shape=None, region=None, ctx=None):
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
    Kernel ``kernels/filter/edges.cl`` (digest section 3, edge detection): ``[1, -2, 1]``
    along each axis, summed. Accuracy against scipy (float32): <= 2e-6 for values in [0, 1].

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


def _median_size(name, value):
    return check_int(name, value, low=1, high=_MEDIAN_MAX)


def median(image, size, *, mode="reflect", cval=0.0, shape=None, region=None, ctx=None):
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
    Kernel ``kernels/filter/median.cl`` (digest section 3, smoothing): per pixel, the
    ``n // 2 + 1`` smallest window values kept sorted by branch-free vector
    compare-exchanges, from a local-memory tile. Equal to scipy exactly (no arithmetic).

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
    queue = get_queue(ctx)
    taps = ((-(ky // 2), ky - 1 - ky // 2), (-(kx // 2), kx - 1 - kx // 2))
    src = _source(queue, image, shape, region, taps, mode, cval)
    if ky == kx == 3:
        name, extra = "median3_grid", ()
    else:
        name, extra = "median_grid", (np.int32(ky), np.int32(kx))
    out = _run_tile_kernel(
        queue, src, "filter/median.cl", name, (ky - 1, kx - 1), extra, mode, cval
    )
    return _finish(out, src, "same")
