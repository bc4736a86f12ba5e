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

from .._runtime.buffers import OutputBuffer, aligned_empty
from .._runtime.context import Runtime, runtime
from .._runtime.memory import check_memory, opencl_operation
from .._runtime.validate import check_choice, check_coordinates, check_int, check_shape
from ..errors import ArgumentTypeError, InvalidArgumentError
from . import codegen
from .field import Field
from .grid import AxisGrid, axis_grid, check_region

__all__ = ["MAX_SIDE", "compile_field", "render", "sample", "show_source"]

#: Largest side of a render (and of its halo).
MAX_SIDE = 1 << 16


def compile_field(
    field: Field,
    ctx: object,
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
    order = codegen.topo_order(field)
    generated = codegen.generate(field, facts, precision, dtype, entry=entry, order=order)
    return rt, generated, order


def _grown(grid: AxisGrid, halo: int) -> AxisGrid:
    """The same pixel grid starting ``halo`` pixels earlier (shared pixels: same numbers)."""
    return dataclasses.replace(grid, offset=grid.offset - halo)


def _check_out(out: np.ndarray, shape: tuple[int, ...], dtype: np.dtype) -> np.ndarray:
    if not (
        isinstance(out, np.ndarray)
        and out.shape == shape
        and out.dtype == dtype
        and out.flags.c_contiguous
        and out.flags.writeable
    ):
        raise InvalidArgumentError(
            f"out must be a writeable C-contiguous {dtype} array of shape {shape}, got "
            f"{getattr(out, 'dtype', type(out).__name__)} {getattr(out, 'shape', '')}"
        )
    return out


@opencl_operation("Field.render")
def render(
    field: Field,
    shape: tuple[int, int],
    *,
    region: Sequence[float] | None = None,
    halo: int = 0,
    dtype: np.typing.DTypeLike = np.float32,
    ctx: object = None,
    precision: str = "float32",
    out: np.ndarray | None = None,
) -> np.ndarray:
    """Render ``field``; see :meth:`texlib.Field.render`."""
    rows, cols = check_shape("shape", shape, max_side=MAX_SIDE)
    halo = check_int("halo", halo, low=0, high=MAX_SIDE)
    x0, y0, x1, y1 = check_region(region)
    rt, gen, order = compile_field(field, ctx, precision, dtype)
    gx = _grown(axis_grid(x0, x1, cols), halo)
    gy = _grown(axis_grid(y0, y1, rows), halo)
    rows, cols = rows + 2 * halo, cols + 2 * halo
    out_shape = (rows, cols) if gen.channels == 1 else (rows, cols, gen.channels)
    if out is None:
        nbytes = rows * cols * gen.channels * gen.out_dtype.itemsize
        check_memory(rt.facts, f"{rows}x{cols} render", outputs=[nbytes])
        out = aligned_empty(out_shape, gen.out_dtype)
    else:
        out = _check_out(out, out_shape, gen.out_dtype)
        check_memory(rt.facts, f"{rows}x{cols} render", inputs=[out.nbytes])
    coord = gen.coord_dtype.type
    kernel = codegen.kernel_for(rt, gen)
    bx, by = codegen.field_block(gen.facts)
    with OutputBuffer(rt, out) as buf:
        kernel.launch(
            rt.queue,
            (-(-cols // (gen.width * bx)), -(-rows // (gen.facts.grid_rows * by))),
            local_size=codegen.grid_local_size(gen.facts),
            out=buf.buffer,
            rows=rows,
            cols=cols,
            gx=gx.offset,
            gy=gy.offset,
            x0=coord(gx.origin),
            y0=coord(gy.origin),
            dx=coord(gx.pitch),
            dy=coord(gy.pitch),
            **codegen.pack_arguments(rt, gen, order),
        )
    return out


@opencl_operation("Field.sample")
def sample(
    field: Field,
    x: np.typing.ArrayLike,
    y: np.typing.ArrayLike,
    *,
    ctx: object = None,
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


def show_source(field: Field, *, precision: str = "float32", ctx: object = None) -> str:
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
