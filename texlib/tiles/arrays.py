"""Fields and filters as Dask arrays: every block an exact window of the whole render.

A block of :func:`field_to_dask` is rendered by
:func:`texlib.graph.render.render_window`: an offset on the whole render's pixel grid, so
every block has the bits of those pixels of one whole render, on any grid. The task graph
holds the pickled field graph (numbers, and the images of texture nodes), never an OpenCL
object: each worker process builds its own context and kernels on first use and keeps them.

Filters on Dask arrays run the same NumPy-array filter on each block grown by the filter's
halo (``map_overlap``): the blocks at the image's edges end at the edge, where the filter's
own border mode applies as on the whole image (``wrap`` borrows the opposite edge through
Dask's periodic boundary), so results equal the whole-image filter.
"""

from __future__ import annotations

import pickle
from collections.abc import Callable, Sequence
from types import ModuleType
from typing import TYPE_CHECKING, Any, cast

import numpy as np

from .._runtime.validate import check_choice, check_int, check_items, check_shape, is_dask_array
from ..errors import ArgumentTypeError, InvalidArgumentError
from ..graph.codegen import PRECISIONS
from ..graph.grid import check_region
from ..graph.render import render_window

if TYPE_CHECKING:
    import dask.array

    from ..graph.field import Field

__all__ = ["field_to_dask", "filter_dask", "is_dask_array"]

# the largest side of a virtual render (its blocks are what is allocated)
MAX_VIRTUAL_SIDE = 1 << 40


def _dask() -> ModuleType:
    try:
        import dask.array as da
    except ImportError:  # pragma: no cover - the tiles extra is part of the test extras
        raise ImportError(
            "tiled rendering needs Dask: pip install 'texlib[tiles]' (dask, distributed, zarr)"
        ) from None
    return da


def _render_block(
    block_info: dict[int | None, dict[str, Any]] | None = None,
    *,
    field: Field,
    shape: tuple[int, int],
    region: tuple[float, float, float, float],
    out_dtype: np.dtype,
    precision: str,
) -> np.ndarray:
    # Dask passes block_info to a function that takes it (the default is for its signature)
    location = cast("dict[int | None, dict[str, Any]]", block_info)[None]["array-location"]
    (r0, r1), (c0, c1) = location[:2]
    return render_window(
        field, shape, (r0, r1, c0, c1), region=region, dtype=out_dtype, precision=precision
    )


def _check_chunks(chunks: object) -> tuple[int, int]:
    if isinstance(chunks, (int, np.integer)) and not isinstance(chunks, bool):
        chunks = (chunks, chunks)
    pair = check_items("chunks", chunks, 2, "an int or (rows, cols)")
    rows, cols = (check_int(f"chunks[{i}]", v, low=1, high=1 << 16) for i, v in enumerate(pair))
    return rows, cols


def field_to_dask(
    field: Field,
    shape: tuple[int, int],
    *,
    chunks: int | tuple[int, int] = 2048,
    region: Sequence[float] | None = None,
    dtype: np.typing.DTypeLike = np.float32,
    precision: str = "float32",
) -> dask.array.Array:
    """The render of ``field`` at ``shape`` as a lazy Dask array; see
    :meth:`texlib.Field.to_dask`."""
    from ..graph.field import Field

    if not isinstance(field, Field):
        raise ArgumentTypeError(f"field must be a texlib Field, got {type(field).__name__}")
    rows, cols = check_shape("shape", shape, max_side=MAX_VIRTUAL_SIDE)
    region = check_region(region)
    check_choice("precision", precision, PRECISIONS)
    try:
        dtype = np.dtype(dtype)
    except TypeError:
        raise ArgumentTypeError(f"dtype must be float32 or float64, got {dtype!r}") from None
    if dtype not in (np.float32, np.float64):
        raise ArgumentTypeError(f"dtype must be float32 or float64, got {dtype}")
    chunk_rows, chunk_cols = _check_chunks(chunks)
    da = _dask()
    from dask.array.core import normalize_chunks
    from dask.base import tokenize

    # normalize_chunks and the Array methods used here are unannotated in Dask
    blocks = normalize_chunks((chunk_rows, chunk_cols), (rows, cols))  # type: ignore[no-untyped-call]
    if field.channels > 1:
        blocks = (*blocks, (field.channels,))
    token = tokenize(pickle.dumps(field), rows, cols, region, str(dtype), precision, blocks)
    # da is the module _dask() returns, whose functions are Any to mypy
    return da.map_blocks(  # type: ignore[no-any-return]
        _render_block,
        name=f"texlib-render-{token}",
        chunks=blocks,
        dtype=dtype,
        meta=np.empty((0,) * len(blocks), dtype),
        field=field,
        shape=(rows, cols),
        region=region,
        out_dtype=dtype,
        precision=precision,
    )


def filter_dask(
    func: Callable[..., np.ndarray],
    image: dask.array.Array,
    depth: tuple[int, int],
    mode: str,
    kwargs: dict[str, Any],
) -> dask.array.Array:
    """``func(block, mode=mode, **kwargs)`` over the blocks of ``image`` grown by ``depth =
    (rows, cols)`` pixels, trimmed back: the whole-image filter, block by block."""
    if kwargs.get("shape") is not None or kwargs.get("region") is not None:
        raise InvalidArgumentError("shape and region apply to fields, not to Dask arrays")
    kwargs = {k: v for k, v in kwargs.items() if k not in ("shape", "region")}
    if image.ndim not in (2, 3):
        raise InvalidArgumentError(
            f"image must be (rows, cols) or (rows, cols, channels), got shape {image.shape}"
        )
    if image.ndim == 3 and len(image.chunks[2]) > 1:
        # channels are filtered together (rechunk, map_overlap: unannotated in Dask)
        image = image.rechunk({2: -1})  # type: ignore[no-untyped-call]
    dy, dx = depth
    # a block must hold the halo it lends to its neighbours
    small = [
        axis
        for axis, d in ((0, dy), (1, dx))
        if d and min(image.chunks[axis]) < d and len(image.chunks[axis]) > 1
    ]
    if small:
        image = image.rechunk(  # type: ignore[no-untyped-call]
            {axis: max(max(image.chunks[axis]), depth[axis]) for axis in small}
        )
    axes_depth = {0: dy, 1: dx} if image.ndim == 2 else {0: dy, 1: dx, 2: 0}
    boundary = "periodic" if mode == "wrap" else "none"
    return image.map_overlap(  # type: ignore[no-untyped-call, no-any-return]
        lambda block: func(block, mode=mode, **kwargs),
        depth=axes_depth,
        boundary=boundary,
        trim=True,
        dtype=image.dtype,
        meta=np.empty((0,) * image.ndim, image.dtype),
    )
