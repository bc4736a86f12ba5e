"""Raster filling: scanline polygon fill (binary and exact-area), Gouraud triangles, seed fill.

The digest's section 1 ("Filling") as OpenCL kernels. All functions take and return NumPy
arrays (they are materialising steps, see DESIGN). Pixel ``(r, c)`` covers
``[c, c+1) x [r, r+1)`` in pixel units and its centre is ``(c + 0.5, r + 0.5)``, the same
convention as the field API; vertices are ``(x, y)`` pairs, x to the right, y down.

- :func:`fill_polygon`: the digest's ordered (scanline) fill, span-parallel: one work-item per
  band of rows keeps the band's active edge table, so each row handles only the edges that
  cross it. Binary mode samples pixel centres with the top-left rule (a partition of the
  plane among polygons sharing edges); anti-aliased mode gives the exact area of each pixel
  covered by the filled region (nonzero or even-odd), accumulated in fixed point.
- :func:`fill_triangles`: triangles with per-vertex values, interpolated along edges and
  spans (Gouraud, digest section 2.4), with the same ownership rule.
- :func:`seed_fill`: interior- or boundary-defined seed fill, 4- or 8-connected, by
  connected-component labelling (union-find) in a constant number of passes.
"""

from __future__ import annotations

import numbers
import threading
import weakref

import numpy as np
import pyopencl as cl

from ._buffers import OutputBuffer, aligned_empty
from ._device import context_facts, get_queue
from ._kernels import build_program, launch, load_source
from ._validate import check_choice, check_real, check_shape

__all__ = ["fill_polygon", "fill_triangles", "seed_fill"]

_RULES = ("nonzero", "evenodd")
_MAX_PIXELS = 2**31 - 1
_SCRATCH_KEEP = 256 << 20  # bytes of scratch kept per buffer name and context
# Devices without fp64 get float geometry (coarser: exact conventions hold only while the
# coordinates are small); tests set this to run that path on fp64 devices too.
_FORCE_FLOAT32 = False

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

# ---------------------------------------------------------------------------------------------
# Programs, kernels and scratch memory, per context

_lock = threading.Lock()
_kernel_cache: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()
_scratch_cache: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()
_context_locks: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()


def _kernel(context, filename, options, name):
    """The cached ``cl.Kernel`` ``name`` of ``kernels/<filename>`` built with ``options``."""
    key = (filename, options)
    with _lock:
        per_context = _kernel_cache.setdefault(context, {})
        kernels = per_context.get(key)
    if kernels is None:
        program = build_program(context, load_source(filename), options, origin=filename)
        kernels = {k.function_name: k for k in program.all_kernels()}
        with _lock:
            per_context[key] = kernels
    return kernels[name]


def _context_lock(context):
    with _lock:
        lock = _context_locks.get(context)
        if lock is None:
            lock = _context_locks[context] = threading.Lock()
        return lock


def _scratch(context, name, nbytes):
    """A device buffer of at least ``nbytes`` kept per context and reused across calls (a new
    buffer costs a page fault per 4 KiB on CPU devices); buffers above ``_SCRATCH_KEEP``
    bytes are not kept. Callers hold the context lock."""
    nbytes = max(int(nbytes), 16)
    if nbytes > _SCRATCH_KEEP:
        return cl.Buffer(context, cl.mem_flags.READ_WRITE, nbytes)
    with _lock:
        pool = _scratch_cache.setdefault(context, {})
        buf = pool.get(name)
    if buf is None or buf.size < nbytes:
        if buf is not None:
            buf.release()
        buf = cl.Buffer(context, cl.mem_flags.READ_WRITE, nbytes + nbytes // 4)
        with _lock:
            pool[name] = buf
    return buf


def _fp64(facts):
    """Whether the kernels carry geometry in double (devices with fp64, unless the float32
    fallback is forced for testing through ``_FORCE_FLOAT32``)."""
    return facts.fp64 and not _FORCE_FLOAT32


def _real_dtype(facts):
    return np.dtype(np.float64) if _fp64(facts) else np.dtype(np.float32)


def _options(facts, **defines):
    opts = [f"-DTL_RASTER_FP64={1 if _fp64(facts) else 0}"]
    opts += [f"-D{k}={v}" for k, v in sorted(defines.items())]
    return tuple(opts)


def _in_buffer(context, array):
    return cl.Buffer(
        context,
        cl.mem_flags.READ_ONLY | cl.mem_flags.COPY_HOST_PTR,
        hostbuf=np.ascontiguousarray(array) if array.size else np.zeros(1, array.dtype),
    )


# ---------------------------------------------------------------------------------------------
# Argument checks


def _as_real_array(name, value):
    try:
        arr = np.asarray(value)
    except (ValueError, TypeError):
        raise TypeError(f"{name} must be an array of real numbers, got {value!r}") from None
    if arr.dtype == object or arr.dtype.kind not in "biuf":
        raise TypeError(f"{name} must hold real numbers, got dtype {arr.dtype}")
    return arr.astype(np.float64)


class _Contours:
    """Closed contours as one float64 vertex array ``xy`` (V, 2) and each contour's first
    vertex index ``start`` and vertex count ``count``."""

    def __init__(self, xy, start, count):
        self.xy, self.start, self.count = xy, start, count

    def edges(self):
        """Every edge (x0, y0, x1, y1), each contour closed by its last-to-first edge."""
        n = len(self.xy)
        nxt = np.arange(1, n + 1)
        nxt[self.start + self.count - 1] = self.start
        x, y = self.xy[:, 0], self.xy[:, 1]
        return x, y, x[nxt], y[nxt]


def _check_contour(name, arr):
    if arr.ndim != 2 or arr.shape[1] != 2:
        raise ValueError(
            f"{name} must be an (N, 2) array of (x, y) vertices, got shape {arr.shape}"
        )
    if arr.shape[0] < 3:
        raise ValueError(f"{name} must have at least 3 vertices, got {arr.shape[0]}")
    if not np.isfinite(arr).all():
        raise ValueError(f"{name} must hold finite vertices (no NaN or inf)")
    return arr


def _stacked(name, arr):
    """Contours from a (K, N, 2) array, checked at once."""
    if arr.shape[0] == 0:
        raise ValueError(f"{name} must hold at least one contour, got shape {arr.shape}")
    if arr.shape[2] != 2:
        raise ValueError(
            f"{name}[0] must be an (N, 2) array of (x, y) vertices, got shape {arr.shape[1:]}"
        )
    if arr.shape[1] < 3:
        raise ValueError(f"{name}[0] must have at least 3 vertices, got {arr.shape[1]}")
    bad = ~np.isfinite(arr).all(axis=(1, 2))
    if bad.any():
        raise ValueError(f"{name}[{int(np.argmax(bad))}] must hold finite vertices (no NaN or inf)")
    k, n = arr.shape[:2]
    return _Contours(arr.reshape(-1, 2), np.arange(k) * n, np.full(k, n))


def _as_contours(polygons, name="polygons"):
    """``polygons`` as :class:`_Contours`, or an error naming it."""
    if isinstance(polygons, (list, tuple)):
        if len(polygons) == 0:
            raise ValueError(f"{name} must hold at least one contour, got an empty sequence")
        try:
            arr = np.asarray(polygons, dtype=np.float64)
        except (ValueError, TypeError):
            arr = None  # ragged: a list of contours
        if arr is not None and arr.ndim == 2:
            xy = _check_contour(name, arr)
            return _Contours(xy, np.array([0]), np.array([len(xy)]))
        if arr is not None and arr.ndim == 3:
            return _stacked(name, arr)
        parts = [
            _check_contour(f"{name}[{i}]", _as_real_array(f"{name}[{i}]", p))
            for i, p in enumerate(polygons)
        ]
        count = np.array([len(p) for p in parts])
        return _Contours(np.concatenate(parts), np.cumsum(count) - count, count)
    arr = _as_real_array(name, polygons)
    if arr.ndim == 3:
        return _stacked(name, arr)
    xy = _check_contour(name, arr)
    return _Contours(xy, np.array([0]), np.array([len(xy)]))


def _check_value(name, value):
    """A real scalar (returns ``(array of 1, None)``) or a 1-D sequence of channel values
    (returns ``(array, channels)``)."""
    if isinstance(value, numbers.Real) and not isinstance(value, bool):
        return np.array([check_real(name, value)]), None
    arr = _as_real_array(name, value)
    if arr.ndim == 0:
        return np.array([check_real(name, float(arr))]), None
    if arr.ndim != 1 or arr.size == 0:
        raise ValueError(
            f"{name} must be a number or a 1-D sequence of channel values, got {value!r}"
        )
    if not np.isfinite(arr).all():
        raise ValueError(f"{name} must be finite, got {value!r}")
    return arr, arr.size


def _check_out(out, shape):
    if out is None:
        return None
    if not isinstance(out, np.ndarray):
        raise TypeError(f"out must be a numpy.ndarray or None, got {type(out).__name__}")
    if out.dtype != np.float32:
        raise TypeError(f"out must have dtype float32, got {out.dtype}")
    if out.shape != tuple(shape):
        raise ValueError(f"out must have shape {tuple(shape)}, got {out.shape}")
    if not out.flags.writeable:
        raise ValueError("out must be writeable")
    return out


class _Plan:
    """The active-edge-table plan of a fill: items (edges, pieces, triangles) sorted by their
    first row, and the rows cut into bands of ``band_rows``, one work-item each.

    Attributes: ``order`` (the items' permutation into table order), ``tables`` (device
    buffers range, row_start, init_off, init_cnt, init_ids, act_off), ``slots`` (scratch
    positions over all bands), ``band0`` and ``nbands`` (the bands with work).
    """

    def __init__(self, context, r0, r1, rows):
        # rows <= 65536 (check_shape): 16-bit keys get NumPy's radix sort
        order = np.argsort(r0.astype(np.uint16), kind="stable")
        r0, r1 = r0[order].astype(np.int64), r1[order].astype(np.int64)
        band_rows = max(1, min(32, rows // 64))
        nb = -(-rows // band_rows)
        row_start = np.searchsorted(r0, np.arange(rows + 1), side="left")
        # init lists: item e joins band j when it began above the band's first row j*B and
        # is still active there: r0 < j*B < r1
        jlo = r0 // band_rows + 1
        cnt = np.maximum((r1 - 1) // band_rows - jlo + 1, 0)
        total = int(cnt.sum())
        ids = np.repeat(np.arange(len(r0)), cnt)
        band = np.repeat(jlo, cnt) + (np.arange(total) - np.repeat(np.cumsum(cnt) - cnt, cnt))
        by_band = np.argsort(band.astype(np.uint16), kind="stable")
        ids, band = ids[by_band], band[by_band]
        init_cnt = np.bincount(band, minlength=nb)[:nb]
        init_off = np.cumsum(init_cnt) - init_cnt
        first_row = np.arange(nb) * band_rows
        starters = row_start[np.minimum(first_row + band_rows, rows)] - row_start[first_row]
        cap = init_cnt + starters
        act_off = np.cumsum(cap) - cap
        slots = int(cap.sum())
        if slots >= 2**31 or len(r0) >= 2**31:
            raise ValueError(f"too many edges for one fill ({len(r0)} edges, {slots} slots)")
        busy = np.flatnonzero(cap)
        self.order = order
        self.band_rows = band_rows
        self.band0 = int(busy[0]) if busy.size else 0
        self.nbands = int(busy[-1]) + 1 - self.band0 if busy.size else 0
        self.slots = slots
        self.tables = [
            _in_buffer(context, a.astype(np.int32))
            for a in (np.stack([r0, r1], axis=1), row_start, init_off, init_cnt, ids, act_off)
        ]

    def args(self, rows):
        """The band arguments: rows, band_rows, band0, nbands."""
        return (
            np.int32(rows),
            np.int32(self.band_rows),
            np.int32(self.band0),
            np.int32(self.nbands),
        )


def _band_local(facts):
    # one band per work-group on CPUs (bands are long, uneven sequential jobs); PoCL compiles
    # once per work-group shape, so the shape is fixed
    return (1,) if facts.points_local_size is not None else None


# ---------------------------------------------------------------------------------------------
# Edge tables (host side, float64)


def _oriented(x0, y0, x1, y1):
    """Non-horizontal edges oriented top to bottom, with direction +1 (down) / -1 (up)."""
    keep = y0 != y1
    x0, y0, x1, y1 = x0[keep], y0[keep], x1[keep], y1[keep]
    down = y1 > y0
    xt, yt = np.where(down, x0, x1), np.where(down, y0, y1)
    xb, yb = np.where(down, x1, x0), np.where(down, y1, y0)
    return xt, yt, xb, yb, np.where(down, 1, -1).astype(np.int32)


def _sample_rows(ylo, yhi, rows):
    """Rows r whose sample y = r + 0.5 satisfies ylo <= y < yhi, as [r0, r1) clipped."""
    r0 = np.clip(np.ceil(ylo - 0.5), 0, rows).astype(np.int64)
    r1 = np.clip(np.ceil(yhi - 0.5), 0, rows).astype(np.int64)
    return r0, r1


def _binary_table(contours, rows, cols):
    """The edges of the binary fill: (edges (E, 4) = xt, yt, xb, yb; directions; first and
    end sample rows)."""
    xt, yt, xb, yb, d = _oriented(*contours.edges())
    r0, r1 = _sample_rows(yt, yb, rows)
    # a crossing at x >= cols is right of every pixel centre: it changes nothing
    keep = (r1 > r0) & (np.minimum(xt, xb) < cols)
    edges = np.stack([xt, yt, xb, yb], axis=1)[keep]
    return edges, d[keep], r0[keep], r1[keep]


def _cover_table(contours, rows, cols):
    """The pieces of the coverage fill: (pieces (P, 4) = x0, y0, y1, slope, or xmin, y, y,
    xmax for horizontal edges; directions (0 for horizontal); first and end strips).

    Edges are clipped to y in [0, rows] and clamped to x in [0, cols] (split where they cross
    x = 0 or x = cols). Neither changes the coverage of any pixel nor the winding number of
    any point inside the canvas; pieces right of the canvas are dropped.
    """
    x0, y0, x1, y1 = contours.edges()
    parts = []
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

    def x_at(y):
        return xt + (xb - xt) * ((y - yt) / (yb - yt))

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

        def line_x(y):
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


# ---------------------------------------------------------------------------------------------
# Launches


def _paint_binary(queue, canvas, contours, rows, cols, evenodd, values):
    """Paint the spans of the binary fill with ``values`` into the C-contiguous float32
    ``canvas`` ((rows, cols) or (rows, cols, ch)), leaving other pixels as they are."""
    context = queue.context
    facts = context_facts(context)
    edges, dirs, r0, r1 = _binary_table(contours, rows, cols)
    if len(edges) == 0:
        return
    plan = _Plan(context, r0, r1, rows)
    if plan.nbands == 0:
        return
    ch = 1 if canvas.ndim == 2 else canvas.shape[2]
    kernel = _kernel(context, "raster/scanline.cl", _options(facts), "scanline_fill_spans")
    rows_, band_rows, band0, nbands = plan.args(rows)
    e_buf = _in_buffer(context, edges[plan.order].astype(_real_dtype(facts)))
    d_buf = _in_buffer(context, dirs[plan.order])
    v_buf = _in_buffer(context, values.astype(np.float32))
    with _context_lock(context), OutputBuffer(queue, canvas, keep_contents=True) as cv:
        act = _scratch(context, "act", 4 * plan.slots)
        key = _scratch(context, "key", 4 * plan.slots)
        launch(
            queue,
            kernel,
            (plan.nbands,),
            cv.buffer,
            rows_,
            np.int32(cols),
            np.int32(ch),
            band_rows,
            band0,
            nbands,
            e_buf,
            d_buf,
            *plan.tables,
            act,
            key,
            np.int32(evenodd),
            v_buf,
            local_size=_band_local(facts),
        )


def _cover(queue, contours, rows, cols, evenodd, value):
    """A new float32 (rows, cols) canvas: value times the exact coverage of each pixel."""
    context = queue.context
    facts = context_facts(context)
    rdt = _real_dtype(facts)
    canvas = aligned_empty((rows, cols), np.float32, zeroed=True)
    pieces, dirs, r0, r1 = _cover_table(contours, rows, cols)
    if len(pieces) == 0:
        return canvas
    plan = _Plan(context, r0, r1, rows)
    if plan.nbands == 0:
        return canvas
    kernel = _kernel(context, "raster/scanline.cl", _options(facts), "scanline_cover_spans")
    rows_, band_rows, band0, nbands = plan.args(rows)
    p_buf = _in_buffer(context, pieces[plan.order].astype(rdt))
    d_buf = _in_buffer(context, dirs[plan.order])
    rsz = rdt.itemsize
    with _context_lock(context), OutputBuffer(queue, canvas, keep_contents=True) as cv:
        scratch = [
            _scratch(context, name, size * plan.slots)
            for name, size in (
                ("act", 4),
                ("key", 4),
                ("sb", 4),
                ("so", 4),
                ("sact", 4),
                ("k1", rsz),
                ("k2", rsz),
                ("sya", rsz),
                ("syb", rsz),
                ("scur", 4),
                ("yop", rsz),
            )
        ]
        launch(
            queue,
            kernel,
            (plan.nbands,),
            cv.buffer,
            rows_,
            np.int32(cols),
            band_rows,
            band0,
            nbands,
            p_buf,
            d_buf,
            *plan.tables,
            *scratch[:2],
            np.int32(evenodd),
            np.float32(value),
            *scratch[2:],
            local_size=_band_local(facts),
        )
    return canvas


# ---------------------------------------------------------------------------------------------
# Public API


def fill_polygon(
    shape, polygons, *, rule="nonzero", value=1.0, antialias=False, out=None, ctx=None
):
    """Fill polygons with the digest's scanline ("ordered") fill, binary or anti-aliased.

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
    Kernels ``scanline_fill_spans`` and ``scanline_cover_spans`` in
    ``kernels/raster/scanline.cl``, digest section 1.1 ("ordered fill") in parallel form:
    the edge table is built on the host, sorted by Y, without horizontal edges (step 6);
    the rows are cut into bands, and one work-item per band runs the digest's loop over its
    rows with an active edge table (edges join on the row they start and leave on the row
    they end, steps 4-5 and 9), so each row only touches the edges that cross it; it sorts
    the row's crossings (insertion sort on the previous row's order) and fills the spans
    (step 7). Binary crossings sit at ``x = xt + (xb - xt) * ((y - yt) / (yb - yt))`` for
    the row's sample ``y = r + 0.5`` and cover the pixels from ``ceil(x - 0.5)``. The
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
    contours = _as_contours(polygons)
    check_choice("rule", rule, _RULES)
    if not isinstance(antialias, bool):
        raise TypeError(f"antialias must be True or False, got {antialias!r}")
    values, channels = _check_value("value", value)
    result_shape = (rows, cols) if channels is None else (rows, cols, channels)
    out = _check_out(out, result_shape)
    queue = get_queue(ctx)
    evenodd = rule == "evenodd"
    if not antialias:
        if out is None:
            canvas = aligned_empty(result_shape, np.float32, zeroed=True)
        else:
            canvas = out if out.flags.c_contiguous else np.ascontiguousarray(out)
        _paint_binary(queue, canvas, contours, rows, cols, evenodd, values)
        if out is None:
            return canvas
        if canvas is not out:
            out[...] = canvas
        return out
    scalar = channels is None
    cover = _cover(
        queue, contours, rows, cols, evenodd, values[0] if scalar and out is None else 1.0
    )
    if out is None:
        return cover if scalar else cover[..., None] * values.astype(np.float32)
    cov = cover if scalar else cover[..., None]
    out *= 1 - cov
    out += cov * values.astype(np.float32)
    return out


def fill_triangles(shape, vertices, triangles, values, *, out=None, ctx=None):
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
    Kernel ``triangle_gouraud_spans`` in ``kernels/raster/triangles.cl``: the scanline fill
    of digest section 1.1 with the Gouraud interpolation of section 2.4, values interpolated
    along each edge at the row's crossing and then along the span, which over a triangle is
    the barycentric interpolation of the vertex values. A pixel belongs to a triangle when
    its centre does under the top-left rule of :func:`fill_polygon` (the same crossings), so
    triangles sharing an edge own every pixel once and a mesh has no gaps or double cover;
    where triangles overlap, the later one (larger index) wins. Geometry and interpolation
    in double where the device has fp64.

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
    xy = _as_real_array("vertices", vertices)
    if xy.ndim != 2 or xy.shape[1] != 2:
        raise ValueError(f"vertices must be a (V, 2) array of (x, y), got shape {xy.shape}")
    if not np.isfinite(xy).all():
        raise ValueError("vertices must be finite (no NaN or inf)")
    tri = np.asarray(triangles)
    if tri.size == 0:
        tri = tri.reshape(0, 3)
    if tri.dtype == object or tri.dtype.kind not in "iu":
        raise TypeError(f"triangles must hold integer vertex indices, got dtype {tri.dtype}")
    if tri.ndim != 2 or tri.shape[1] != 3:
        raise ValueError(
            f"triangles must be a (T, 3) array of vertex indices, got shape {tri.shape}"
        )
    if tri.size and (tri.min() < 0 or tri.max() >= len(xy)):
        raise ValueError(
            f"triangles must hold vertex indices in [0, {len(xy) - 1}], got "
            f"[{tri.min()}, {tri.max()}]"
        )
    vals = _as_real_array("values", values)
    if vals.ndim not in (1, 2) or vals.shape[0] != len(xy):
        raise ValueError(f"values must have shape ({len(xy)},) or ({len(xy)}, C), got {vals.shape}")
    channels = 1 if vals.ndim == 1 else vals.shape[1]
    if not 1 <= channels <= 4:
        raise ValueError(f"values must have 1 to 4 channels, got {channels}")
    if not np.isfinite(vals).all():
        raise ValueError("values must be finite (no NaN or inf)")
    result_shape = (rows, cols) if vals.ndim == 1 else (rows, cols, channels)
    out = _check_out(out, result_shape)
    queue = get_queue(ctx)
    if out is None:
        canvas = aligned_empty(result_shape, np.float32, zeroed=True)
    else:
        canvas = out if out.flags.c_contiguous else np.ascontiguousarray(out)
    tri = tri.astype(np.int64)
    ty = xy[:, 1][tri]
    r0, r1 = _sample_rows(ty.min(axis=1), ty.max(axis=1), rows)
    tx = xy[:, 0][tri]
    keep = np.flatnonzero((r1 > r0) & (tx.min(axis=1) < cols) & (tx.max(axis=1) > 0))
    if keep.size:
        _paint_triangles(queue, canvas, xy, tri[keep], keep, r0[keep], r1[keep], vals, channels)
    if out is None:
        return canvas
    if canvas is not out:
        out[...] = canvas
    return out


def _paint_triangles(queue, canvas, xy, tri, index, r0, r1, vals, channels):
    context = queue.context
    facts = context_facts(context)
    rdt = _real_dtype(facts)
    rows, cols = canvas.shape[:2]
    plan = _Plan(context, r0, r1, rows)
    if plan.nbands == 0:
        return
    kernel = _kernel(context, "raster/triangles.cl", _options(facts), "triangle_gouraud_spans")
    rows_, band_rows, band0, nbands = plan.args(rows)
    val4 = np.zeros((len(xy), 4), rdt)
    val4[:, :channels] = vals.reshape(len(xy), channels)
    bufs = [
        _in_buffer(context, xy.astype(rdt)),
        _in_buffer(context, tri[plan.order].astype(np.int32)),
        _in_buffer(context, index[plan.order].astype(np.int32)),
        _in_buffer(context, val4),
    ]
    with _context_lock(context), OutputBuffer(queue, canvas, keep_contents=True) as cv:
        act = _scratch(context, "act", 4 * plan.slots)
        key = _scratch(context, "key", 4 * plan.slots)
        launch(
            queue,
            kernel,
            (plan.nbands,),
            cv.buffer,
            rows_,
            np.int32(cols),
            np.int32(channels),
            band_rows,
            band0,
            nbands,
            *plan.tables,
            act,
            key,
            *bufs,
            local_size=_band_local(facts),
        )


def _channel_values(name, value, channels, dtype, *, representable):
    """``value`` (a number or one per channel) as a float64 array of ``channels``."""
    if isinstance(value, numbers.Real) and not isinstance(value, bool):
        arr = np.full(channels, check_real(name, value))
    else:
        arr = _as_real_array(name, value)
        if arr.ndim == 0:
            arr = np.full(channels, check_real(name, float(arr)))
        elif arr.shape != (channels,):
            raise ValueError(f"{name} must be a number or {channels} channel values, got {value!r}")
        elif not np.isfinite(arr).all():
            raise ValueError(f"{name} must be finite, got {value!r}")
    if representable and dtype.kind in "iub":
        info = np.iinfo(np.uint8 if dtype.kind == "b" else dtype)
        low, high = (0, 1) if dtype.kind == "b" else (info.min, info.max)
        if (arr != np.round(arr)).any() or (arr < low).any() or (arr > high).any():
            raise ValueError(
                f"{name} must be integers in [{low}, {high}] for a {dtype} image, got {value!r}"
            )
    return arr


def seed_fill(image, seed, value, *, connectivity=4, boundary=None, tolerance=0.0, ctx=None):
    """Fill the region connected to a seed pixel (the digest's "fill from a starting point").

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
        already has the fill value, as in the digest's stack algorithm; inner boundaries are
        not crossed.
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
    TypeError
        If ``image`` is not a real-valued array, or ``seed`` not a pair of integers.
    ValueError
        If ``image`` is empty, not 2-D or 3-D, or too large; ``seed`` is outside it;
        ``connectivity`` is not 4 or 8; ``tolerance`` is negative or not finite; ``value``
        or ``boundary`` has the wrong length, is not finite or not representable.

    Notes
    -----
    Kernels in ``kernels/raster/seedfill.cl`` (digest section 1.2): connected-component
    labelling of the pixels the fill may enter, in three passes whatever the region's shape
    (runs along each row; a lock-free union-find of the runs that touch across rows; the
    seed's component painted), so a spiral or a maze costs no more passes than a square
    (a flag propagated one pixel per pass would need as many passes as the region is long).
    Interior-defined results equal ``skimage.segmentation.flood_fill`` with
    ``connectivity=1`` (4) or ``2`` (8) and the same tolerance on single-channel images
    (float bounds ``seed -+ tolerance`` are rounded to the image's float type, as there;
    for integer images the bounds are rounded inwards, where skimage truncates a
    fractional bound toward zero); boundary-defined ones equal the digest's stack
    algorithm. 8-connected fills leak through
    diagonal gaps in a boundary that 4-connected fills respect (digest 1.2). Comparisons are
    in double where the device has fp64: integers up to 2^53 compare exactly.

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
        raise TypeError(f"image must hold real numbers, got dtype {image.dtype}")
    if image.ndim not in (2, 3):
        raise ValueError(
            f"image must be (rows, cols) or (rows, cols, channels), got shape {image.shape}"
        )
    if image.size == 0:
        raise ValueError(f"image must not be empty, got shape {image.shape}")
    rows, cols = image.shape[:2]
    if rows * cols > _MAX_PIXELS:
        raise ValueError(f"image must have fewer than 2^31 pixels, got {rows} x {cols}")
    channels = 1 if image.ndim == 2 else image.shape[2]
    try:
        r, c = seed
    except (TypeError, ValueError):
        raise TypeError(f"seed must be a pair (row, col), got {seed!r}") from None
    for label, v, n in (("seed[0] (row)", r, rows), ("seed[1] (col)", c, cols)):
        if isinstance(v, bool) or not isinstance(v, numbers.Integral):
            raise TypeError(f"{label} must be an integer, got {type(v).__name__} {v!r}")
        if not 0 <= v < n:
            raise ValueError(
                f"{label} must be in [0, {n - 1}] (the seed must be inside the image), got {v!r}"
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

    queue = get_queue(ctx)
    context = queue.context
    facts = context_facts(context)
    if dtype == np.float64 and not _fp64(facts):
        raise ValueError(f"float64 images need a device with fp64; {facts.name!r} has none")
    opts = _options(
        facts,
        TL_PIX=_PIXEL_TYPES[dtype],
        TL_CH=channels,
        TL_BOUNDARY=int(boundary is not None),
        TL_CONN=connectivity,
    )
    k_runs, k_stitch, k_paint = (
        _kernel(context, "raster/seedfill.cl", opts, name)
        for name in ("seedfill_runs_spans", "seedfill_stitch_spans", "seedfill_paint_spans")
    )
    rdt = _real_dtype(facts)
    work = np.ascontiguousarray(work)
    out = aligned_empty(work.shape, dtype)
    mf = cl.mem_flags
    flags = mf.READ_ONLY | (mf.USE_HOST_PTR if facts.host_unified_memory else mf.COPY_HOST_PTR)
    local = _band_local(facts)
    seed_index = np.int32(r * cols + c)
    with _context_lock(context), OutputBuffer(queue, out) as ob:
        img_buf = cl.Buffer(context, flags, hostbuf=work)
        lo_buf, hi_buf = _in_buffer(context, lo.astype(rdt)), _in_buffer(context, hi.astype(rdt))
        paint_buf = _in_buffer(context, paint.astype(dtype))
        label = _scratch(context, "seed_label", 4 * rows * cols)
        n_rows, n_cols = np.int32(rows), np.int32(cols)
        # blocks of rows: unions inside a block need no atomics (see seedfill.cl)
        block = max(1, min(16, rows // 64))
        nblocks = -(-rows // block)
        launch(
            queue,
            k_runs,
            (nblocks,),
            img_buf,
            n_rows,
            n_cols,
            np.int32(block),
            seed_index,
            lo_buf,
            hi_buf,
            paint_buf,
            label,
            local_size=local,
            wait=False,
        )
        if nblocks > 1:
            launch(
                queue,
                k_stitch,
                (nblocks - 1,),
                label,
                n_rows,
                n_cols,
                np.int32(block),
                local_size=local,
                wait=False,
            )
        launch(
            queue,
            k_paint,
            (rows,),
            img_buf,
            ob.buffer,
            label,
            n_rows,
            n_cols,
            seed_index,
            paint_buf,
            local_size=local,
        )
        img_buf.release()
    if image.dtype == np.float16:
        return out.astype(np.float16)
    if image.dtype == np.bool_:
        return out.view(np.bool_)
    return out
