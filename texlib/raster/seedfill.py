"""Seed fill ("fill from a starting point") by connected-component labelling."""

from __future__ import annotations

import numbers
from collections.abc import Sequence

import numpy as np
import pyopencl as cl

from .._runtime.buffers import OutputBuffer, copied_buffer, new_output
from .._runtime.context import ContextArg, runtime
from .._runtime.memory import opencl_operation
from .._runtime.validate import check_choice, check_real
from ..errors import ArgumentTypeError, InvalidArgumentError
from ._shared import as_real_array, band_local, fp64, kernel, real_dtype

__all__ = ["seed_fill"]

_MAX_PIXELS = 2**31 - 1

_PIXEL_TYPES = {
    np.dtype(np.float32): "float",
    np.dtype(np.float64): "double",
    np.dtype(np.uint8): "uchar",
    np.dtype(np.int8): "char",
    np.dtype(np.uint16): "ushort",
    np.dtype(np.int16): "short",
    np.dtype(np.uint32): "uint",
    np.dtype(np.int32): "int",
    np.dtype(np.uint64): "ulong",
    np.dtype(np.int64): "long",
}


def _channel_values(
    name: str, value: object, channels: int, dtype: np.dtype, *, representable: bool
) -> np.ndarray:
    """``value`` (a number or one per channel) as a float64 array of ``channels``."""
    if isinstance(value, numbers.Real) and not isinstance(value, bool):
        arr = np.full(channels, check_real(name, value))
    else:
        arr = as_real_array(name, value)
        if arr.ndim == 0:
            arr = np.full(channels, check_real(name, float(arr)))
        elif arr.shape != (channels,):
            raise InvalidArgumentError(
                f"{name} must be a number or {channels} channel values, got {value!r}"
            )
        elif not np.isfinite(arr).all():
            raise InvalidArgumentError(f"{name} must be finite, got {value!r}")
    if representable and dtype.kind in "iub":
        info = np.iinfo(np.uint8 if dtype.kind == "b" else dtype)
        low, high = (0, 1) if dtype.kind == "b" else (info.min, info.max)
        if (arr != np.round(arr)).any() or (arr < low).any() or (arr > high).any():
            raise InvalidArgumentError(
                f"{name} must be integers in [{low}, {high}] for a {dtype} image, got {value!r}"
            )
    return arr


@opencl_operation("seed_fill")
def seed_fill(
    image: np.typing.ArrayLike,
    seed: tuple[int, int],
    value: float | Sequence[float],
    *,
    connectivity: int = 4,
    boundary: float | Sequence[float] | None = None,
    tolerance: float | None = 0.0,
    ctx: ContextArg = None,
) -> np.ndarray:
    """Fill the region connected to a seed pixel (the lecture notes' "fill from a starting point").

    Parameters
    ----------
    image : numpy.ndarray
        ``(rows, cols)`` or ``(rows, cols, C)`` (C channels compared as a whole pixel, a
        colour), of a real dtype (bool, int8-64, uint8-64, float16/32/64); rows * cols
        below 2^31.
    seed : (int, int)
        ``(row, col)`` of the seed, inside the image (negative indices are errors).
    value : float or sequence of float
        Fill value, one number or one per channel; it must be representable in the image's
        dtype (integers in range for integer images).
    connectivity : {4, 8}
        Pixels are neighbours across edges (4) or across edges and corners (8).
    boundary : float or sequence of float, optional
        None: interior-defined region, the pixels connected to the seed whose every channel
        is within ``tolerance`` of the seed's value (inclusive; NaN never matches). A value:
        boundary-defined region, every pixel connected to the seed without crossing a
        boundary pixel (every channel within ``tolerance`` of ``boundary``) or a pixel that
        already has the fill value, as in the lecture notes' stack algorithm; inner boundaries are
        not crossed. The seed must not be a boundary pixel (an error: it is inside no
        region). A seed that already has the fill value is filled from as any other.
    tolerance : float or None
        Non-negative, finite, in the image's units; None (as in scikit-image) means 0, an
        exact match.
    ctx : pyopencl.Context or pyopencl.CommandQueue, optional
        Device to run on; default texlib's default device.

    Returns
    -------
    numpy.ndarray
        A filled copy of ``image`` (same dtype and shape). The seed pixel is always filled.

    Raises
    ------
    texlib.ArgumentTypeError
        (a ``TypeError``) If ``image`` is not a real-valued array, or ``seed`` not a pair of
        integers.
    texlib.InvalidArgumentError
        (a ``ValueError``) If ``image`` is empty, not 2-D or 3-D, or too large; ``seed``
        is outside it or, with ``boundary``, a boundary pixel; ``connectivity`` is not 4
        or 8; ``tolerance`` is negative or not finite; ``value`` or ``boundary`` has the
        wrong length, is not finite or not representable.

    Notes
    -----
    The region is found by connected-component labelling of the pixels the fill may enter
    (docs/lectures.md, Seed fill), in a fixed number of passes whatever its shape: a spiral
    or a maze costs no more passes than a square.
    Interior-defined results equal ``skimage.segmentation.flood_fill`` with
    ``connectivity=1`` (4) or ``2`` (8) and the same tolerance on single-channel images
    (float bounds ``seed -+ tolerance`` are rounded to the image's float type, as there;
    for integer images the bounds are rounded inwards, where skimage truncates a
    fractional bound toward zero); boundary-defined ones equal the lecture notes' stack
    algorithm. 8-connected fills leak through
    diagonal gaps in a boundary that 4-connected fills respect (docs/lectures.md, Seed fill).
    Comparisons are in double where the device has fp64: integers up to 2^53 compare exactly.

    Examples
    --------
    >>> import numpy as np
    >>> from texlib.raster import seed_fill
    >>> img = np.array([[0, 0, 1, 0],
    ...                 [0, 1, 0, 0],
    ...                 [1, 0, 0, 0]], np.uint8)
    >>> seed_fill(img, (0, 0), 7).tolist()
    [[7, 7, 1, 0], [7, 1, 0, 0], [1, 0, 0, 0]]
    >>> seed_fill(img, (0, 0), 7, connectivity=8, boundary=1).tolist()
    [[7, 7, 1, 7], [7, 1, 7, 7], [1, 7, 7, 7]]
    """
    if not isinstance(image, np.ndarray):
        image = np.asarray(image)
    if image.dtype == object or image.dtype.kind not in "biuf":
        raise ArgumentTypeError(f"image must hold real numbers, got dtype {image.dtype}")
    if image.ndim not in (2, 3):
        raise InvalidArgumentError(
            f"image must be (rows, cols) or (rows, cols, channels), got shape {image.shape}"
        )
    if image.size == 0:
        raise InvalidArgumentError(f"image must not be empty, got shape {image.shape}")
    rows, cols = image.shape[:2]
    if rows * cols > _MAX_PIXELS:
        raise InvalidArgumentError(f"image must have fewer than 2^31 pixels, got {rows} x {cols}")
    channels = 1 if image.ndim == 2 else image.shape[2]
    try:
        r, c = seed
    except (TypeError, ValueError):
        raise ArgumentTypeError(f"seed must be a pair (row, col), got {seed!r}") from None
    for name, v, n in (("seed[0] (row)", r, rows), ("seed[1] (col)", c, cols)):
        if isinstance(v, bool) or not isinstance(v, numbers.Integral):
            raise ArgumentTypeError(f"{name} must be an integer, got {type(v).__name__} {v!r}")
        if not 0 <= v < n:
            raise InvalidArgumentError(
                f"{name} must be in [0, {n - 1}] (the seed must be inside the image), got {v!r}"
            )
    r, c = int(r), int(c)
    check_choice("connectivity", connectivity, (4, 8))
    tolerance = 0.0 if tolerance is None else check_real("tolerance", tolerance, low=0.0)

    work = image
    if image.dtype == np.float16:
        work = image.astype(np.float32)
    elif image.dtype == np.bool_:
        work = image.view(np.uint8)
    dtype = work.dtype
    paint = _channel_values("value", value, channels, image.dtype, representable=True)
    if boundary is None:
        ref = work[r, c].astype(np.float64).reshape(channels)
    else:
        ref = _channel_values("boundary", boundary, channels, image.dtype, representable=False)
    lo, hi = ref - tolerance, ref + tolerance
    if dtype.kind in "iu":  # the integers within the bounds
        lo, hi = np.ceil(lo), np.floor(hi)
    else:  # bounds in the image's precision, as a comparison in that type (and skimage) has
        lo, hi = lo.astype(dtype).astype(np.float64), hi.astype(dtype).astype(np.float64)

    if boundary is not None:
        at_seed = work[r, c].astype(np.float64).reshape(channels)
        if np.all((at_seed >= lo) & (at_seed <= hi)):
            raise InvalidArgumentError(
                f"seed {(r, c)} is a boundary pixel (within tolerance of boundary={boundary!r}): "
                "a boundary-defined fill starts inside the region it fills; a seed on the "
                "boundary belongs to no region (the stack algorithm would flood both sides)"
            )

    rt = runtime(ctx)
    facts = rt.facts
    if dtype == np.float64 and not fp64(facts):
        raise InvalidArgumentError(
            f"float64 images need a device with fp64; {facts.name!r} has none"
        )
    defines = {
        "TL_PIX": _PIXEL_TYPES[dtype],
        "TL_CH": channels,
        "TL_BOUNDARY": int(boundary is not None),
        "TL_CONN": connectivity,
    }
    k_runs, k_stitch, k_paint = (
        kernel(rt, "seedfill.cl", name, **defines)
        for name in ("seedfill_runs_spans", "seedfill_stitch_spans", "seedfill_paint_spans")
    )
    rdt = real_dtype(facts)
    work = np.ascontiguousarray(work)
    out = new_output(rt, "seed fill output", work.shape, dtype)
    mf = cl.mem_flags
    flags = mf.READ_ONLY | (mf.USE_HOST_PTR if facts.host_unified_memory else mf.COPY_HOST_PTR)
    local = band_local(facts)
    seed_index = r * cols + c
    cache = rt.cache
    with cache.scratch_lock, OutputBuffer(rt, out) as ob:
        img_buf = cl.Buffer(rt.context, flags, hostbuf=work)
        paint_buf = copied_buffer(rt.context, paint.astype(dtype))
        label = cache.scratch("seed_label", 4 * rows * cols)
        # blocks of rows: unions inside a block need no atomics (see seedfill.cl)
        block = max(1, min(16, rows // 64))
        nblocks = -(-rows // block)
        k_runs.launch(
            rt.queue,
            (nblocks,),
            local_size=local,
            wait=False,
            img=img_buf,
            rows=rows,
            cols=cols,
            block_rows=block,
            seed=seed_index,
            lo=copied_buffer(rt.context, lo.astype(rdt)),
            hi=copied_buffer(rt.context, hi.astype(rdt)),
            paint=paint_buf,
            label=label,
        )
        if nblocks > 1:
            k_stitch.launch(
                rt.queue,
                (nblocks - 1,),
                local_size=local,
                wait=False,
                label=label,
                rows=rows,
                cols=cols,
                block_rows=block,
            )
        k_paint.launch(
            rt.queue,
            (rows,),
            local_size=local,
            img=img_buf,
            out=ob.buffer,
            label=label,
            rows=rows,
            cols=cols,
            seed=seed_index,
            paint=paint_buf,
        )
        img_buf.release()
    if image.dtype == np.float16:
        return out.astype(np.float16)
    if image.dtype == np.bool_:
        return out.view(np.bool_)
    return out
