"""Evaluating a field: renders on pixel grids (with a halo), samples at points, the source.

:meth:`Field.render <texlib.graph.field.Field.render>` and :meth:`Field.sample
<texlib.graph.field.Field.sample>` are implemented here: generate (or fetch) the graph's
program, build (or fetch) its kernels for the context, pack the graph's numbers and launch
``field_grid`` or ``field_points`` (``kernels/field/entry.cl``).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence

import numpy as np
import pyopencl as cl

from .._runtime.buffers import OutputBuffer, aligned_empty, row_pitch
from .._runtime.context import ContextArg, Runtime, runtime
from .._runtime.memory import check_memory, opencl_operation
from .._runtime.validate import check_choice, check_coordinates, check_int, check_shape
from ..errors import ArgumentTypeError, InvalidArgumentError
from . import codegen
from .derivatives import resolve_footprints, share_jets
from .field import Field
from .grid import AxisGrid, axis_grid, check_region

__all__ = ["MAX_SIDE", "compile_field", "render", "sample", "show_source"]

#: Largest side of a render (and of its halo).
MAX_SIDE = 1 << 16


def compile_field(
    field: Field,
    ctx: ContextArg,
    precision: str,
    dtype: np.typing.DTypeLike,
    *,
    entry: str = "grid",
) -> tuple[Runtime, codegen.Generated, list[Field]]:
    """Check ``precision`` and ``dtype``; return the runtime, the generated program (of the
    ``entry`` kernel: ``"grid"`` for renders, ``"points"`` for samples) and the graph's
    nodes in order."""
    check_choice("precision", precision, codegen.PRECISIONS)
    try:
        dtype = np.dtype(dtype)
    except TypeError:
        raise ArgumentTypeError(
            f"dtype must be numpy.float32 or numpy.float64, got {dtype!r}"
        ) from None
    if dtype not in (np.float32, np.float64):
        raise ArgumentTypeError(f"dtype must be numpy.float32 or numpy.float64, got {dtype}")
    rt = runtime(ctx)
    facts = rt.facts
    if not facts.fp64 and (precision == "float64" or dtype == np.float64):
        raise InvalidArgumentError(
            f"precision='float64' and dtype=float64 need a device with fp64; "
            f"{facts.name!r} has none (use precision='float32', dtype=float32)"
        )
    field = resolve_footprints(field)  # band-limited fractals: their lattice's stretch
    field = share_jets(field)  # a node and its derivatives' jet: evaluated once
    order = codegen.topo_order(field)
    generated = codegen.generate(field, facts, precision, dtype, entry=entry, order=order)
    return rt, generated, order


def _grown(grid: AxisGrid, halo: int) -> AxisGrid:
    """The same pixel grid starting ``halo`` pixels earlier (shared pixels: same numbers)."""
    return dataclasses.replace(grid, offset=grid.offset - halo)


def _integer_dtype(dtype: object) -> np.dtype | None:
    """``dtype`` as uint8 or uint16 when it is one of them, else None."""
    try:
        found = np.dtype(dtype)  # type: ignore[call-overload]
    except TypeError:
        return None
    return found if found in (np.uint8, np.uint16) else None


def _to_integer(values: np.ndarray, dtype: np.dtype, out: np.ndarray | None) -> np.ndarray:
    """Values in [0, 1] to ``dtype``: scaled by its maximum, rounded half to even, clamped;
    NaN becomes 0."""
    top = float(np.iinfo(dtype).max)
    scaled = np.nan_to_num(values.astype(np.float64), nan=0.0) * top
    np.rint(scaled, out=scaled)
    np.clip(scaled, 0.0, top, out=scaled)
    if out is None:
        return scaled.astype(dtype)
    if out.shape != scaled.shape:
        raise InvalidArgumentError(f"out must have shape {scaled.shape}, got {out.shape}")
    out[...] = scaled
    return out


def _check_out(out: np.ndarray, shape: tuple[int, ...], dtype: np.dtype) -> np.ndarray:
    """``out`` if it is a writeable ``dtype`` array of ``shape`` whose rows are each
    contiguous: C-contiguous, or rows of a larger array (a rect of an atlas page)."""
    if not (
        isinstance(out, np.ndarray)
        and out.shape == shape
        and out.dtype == dtype
        and out.flags.writeable
    ):
        raise InvalidArgumentError(
            f"out must be a writeable {dtype} array of shape {shape} (C-contiguous, or rows "
            f"of a C-contiguous array), got "
            f"{getattr(out, 'dtype', type(out).__name__)} {getattr(out, 'shape', '')}"
        )
    row_pitch(out)  # refuses other layouts by name
    return out


@opencl_operation("Field.render")
def render(
    field: Field,
    shape: tuple[int, int],
    *,
    region: Sequence[float] | None = None,
    halo: int = 0,
    dtype: np.typing.DTypeLike = np.float32,
    ctx: ContextArg = None,
    precision: str = "float32",
    out: np.ndarray | None = None,
) -> np.ndarray:
    """Render ``field``; see :meth:`texlib.Field.render`."""
    integer = _integer_dtype(dtype)
    if integer is not None:  # rendered in float, then scaled, rounded and clamped
        if out is not None:
            _check_out(out, out.shape, integer)
        work = np.float64 if precision == "float64" else np.float32
        values = render(
            field, shape, region=region, halo=halo, dtype=work, ctx=ctx, precision=precision
        )
        return _to_integer(values, integer, out)
    rows, cols = check_shape("shape", shape, max_side=MAX_SIDE)
    halo = check_int("halo", halo, low=0, high=MAX_SIDE)
    x0, y0, x1, y1 = check_region(region)
    rt, gen, order = compile_field(field, ctx, precision, dtype)
    gx = _grown(axis_grid(x0, x1, cols), halo)
    gy = _grown(axis_grid(y0, y1, rows), halo)
    return _render_grids(rt, gen, order, gx, gy, rows + 2 * halo, cols + 2 * halo, out)


def render_window(
    field: Field,
    shape: tuple[int, int],
    window: tuple[int, int, int, int],
    *,
    region: Sequence[float] | None = None,
    dtype: np.typing.DTypeLike = np.float32,
    ctx: ContextArg = None,
    precision: str = "float32",
) -> np.ndarray:
    """Rows ``r0:r1`` and columns ``c0:c1`` (``window = (r0, r1, c0, c1)``) of the render
    of ``field`` at ``shape`` over ``region``, with the bits of those pixels of the whole
    render on any pixel grid (the window is an offset on the whole render's grid, not a
    region of its own). ``shape`` may exceed what one render allocates: only the window is
    computed. Rows and columns may also extend past the render (``r0 < 0``), as a halo."""
    rows, cols = check_shape("shape", shape, max_side=1 << 40)
    r0, r1, c0, c1 = (int(v) for v in window)
    if not (r1 > r0 and c1 > c0):
        raise InvalidArgumentError(f"window must have r1 > r0 and c1 > c0, got {window!r}")
    x0, y0, x1, y1 = check_region(region)
    rt, gen, order = compile_field(field, ctx, precision, dtype)
    gx = _grown(axis_grid(x0, x1, cols), -c0)
    gy = _grown(axis_grid(y0, y1, rows), -r0)
    return _render_grids(rt, gen, order, gx, gy, r1 - r0, c1 - c0, None)


def _render_grids(
    rt: Runtime,
    gen: codegen.Generated,
    order: list[Field],
    gx: AxisGrid,
    gy: AxisGrid,
    rows: int,
    cols: int,
    out: np.ndarray | None,
) -> np.ndarray:
    """Render ``rows`` x ``cols`` pixels of the grids ``gx``, ``gy`` into ``out`` (or a new
    array), in bands of rows where one buffer of the whole would pass the device's largest
    allocation: the bands are offsets on the same grid, so the result has the same bits."""
    out_shape = (rows, cols) if gen.channels == 1 else (rows, cols, gen.channels)
    row_bytes = cols * gen.channels * gen.out_dtype.itemsize
    band = _band_rows(rt.facts.max_alloc_bytes, row_bytes, rows)
    what = f"{rows}x{cols} render"
    if out is None:
        # the device sees one band at a time; the host holds the whole result
        check_memory(rt.facts, what, host=[rows * row_bytes], inputs=[band * row_bytes])
        out = aligned_empty(out_shape, gen.out_dtype)
    else:
        out = _check_out(out, out_shape, gen.out_dtype)
        check_memory(rt.facts, what, inputs=[band * row_bytes])
    pitch = row_pitch(out)
    coord = gen.coord_dtype.type
    kernel = codegen.kernel_for(rt, gen)
    bx, by = codegen.field_block(gen.facts)
    arguments = codegen.pack_arguments(rt, gen, order)
    for r0 in range(0, rows, band):
        n = min(band, rows - r0)
        with OutputBuffer(rt, out[r0 : r0 + n]) as buf:
            kernel.launch(
                rt.queue,
                (-(-cols // (gen.width * bx)), -(-n // (gen.facts.grid_rows * by))),
                local_size=codegen.grid_local_size(gen.facts),
                out=buf.buffer,
                rows=n,
                cols=cols,
                pitch=pitch,
                gx=gx.offset,
                gy=gy.offset + r0,
                x0=coord(gx.origin),
                y0=coord(gy.origin),
                dx=coord(gx.pitch),
                dy=coord(gy.pitch),
                **arguments,
            )
    return out


# bands start on 32-row boundaries, so every band's data stays 128-byte aligned
_BAND_QUANTUM = 32


def _band_rows(max_alloc: int, row_bytes: int, rows: int) -> int:
    """Rows per launch: all of them when they fit one buffer, else the most that do (a
    multiple of 32). A single row beyond the limit is refused by the memory check."""
    if rows * row_bytes <= max_alloc:
        return rows
    fit = max_alloc // row_bytes
    return max(fit - fit % _BAND_QUANTUM, min(fit, 1), 1)


@opencl_operation("Field.sample")
def sample(
    field: Field,
    x: np.typing.ArrayLike,
    y: np.typing.ArrayLike,
    *,
    ctx: ContextArg = None,
    precision: str = "float32",
) -> np.ndarray:
    """Evaluate ``field`` at points; see :meth:`texlib.Field.sample`."""
    xs, ys = check_coordinates("x, y", x, y)
    shape = xs.shape
    rt, gen, order = compile_field(field, ctx, precision, np.float32, entry="points")
    n = xs.size
    per_item = gen.width * gen.rows  # points per cell
    padded = max(-(-n // per_item) * per_item, per_item)
    if padded >= 2**31:
        raise InvalidArgumentError(f"x, y: at most {2**31 - 1 - per_item} points per call, got {n}")
    coord_bytes = padded * gen.coord_dtype.itemsize
    check_memory(
        rt.facts,
        f"sample of {n} points",
        outputs=[padded * gen.channels * 4, coord_bytes, coord_bytes],
        scratch=[coord_bytes, coord_bytes],
    )
    coords = []
    for values in (xs, ys):
        flat = np.zeros(padded, gen.coord_dtype)
        flat[:n] = values.reshape(-1)
        coords.append(flat)
    out = aligned_empty((padded, gen.channels), np.float32)
    kernel = codegen.kernel_for(rt, gen)
    block = codegen.points_block(gen.facts)
    mf = cl.mem_flags
    with OutputBuffer(rt, out) as buf:
        xb, yb = (cl.Buffer(rt.context, mf.READ_ONLY | mf.COPY_HOST_PTR, hostbuf=c) for c in coords)
        kernel.launch(
            rt.queue,
            (-(-padded // (per_item * block)),),
            local_size=codegen.points_local_size(gen.facts),
            out=buf.buffer,
            n=padded,
            xs=xb,
            ys=yb,
            **codegen.pack_arguments(rt, gen, order),
        )
    result = out[:n].reshape(shape + ((gen.channels,) if gen.channels > 1 else ()))
    return result.copy() if n < padded else result


def show_source(field: Field, *, precision: str = "float32", ctx: ContextArg = None) -> str:
    """Return the OpenCL C that :meth:`Field.render` builds for ``field`` (includes inlined).

    The numbers of the graph do not appear: they are the arrays ``P`` and ``U``.

    Examples
    --------
    >>> import texlib as tl
    >>> "field_grid" in tl.show_source(tl.perlin(scale=4))
    True
    """
    if not isinstance(field, Field):
        raise ArgumentTypeError(f"field must be a texlib Field, got {type(field).__name__}")
    return compile_field(field, ctx, precision, np.float32)[1].source
