"""What the fills share: argument checks, the active-edge-table plan, kernels and buffers."""

from __future__ import annotations

import numbers

import numpy as np
import pyopencl as cl

from .._runtime.buffers import copied_buffer
from .._runtime.context import Runtime
from .._runtime.device import DeviceFacts
from .._runtime.launch import Kernel, LaunchArgs
from .._runtime.validate import check_real
from ..errors import ArgumentTypeError, InvalidArgumentError

__all__ = [
    "Contours",
    "Plan",
    "as_contours",
    "as_real_array",
    "band_local",
    "check_out",
    "check_value",
    "fp64",
    "kernel",
    "real_dtype",
    "sample_rows",
]


def fp64(facts: DeviceFacts) -> bool:
    """Whether the kernels carry geometry in double (devices with fp64; devices without get
    float geometry, coarser: exact conventions hold only while the coordinates are small)."""
    return facts.fp64


def real_dtype(facts: DeviceFacts) -> np.dtype:
    """The geometry's NumPy type on a device with ``facts``."""
    return np.dtype(np.float64) if fp64(facts) else np.dtype(np.float32)


def kernel(rt: Runtime, file: str, name: str, **defines: int | str) -> Kernel:
    """Kernel ``name`` of ``kernels/raster/<file>`` for ``rt``'s device, with ``defines``."""
    return rt.kernels(f"raster/{file}", TL_RASTER_FP64=int(fp64(rt.facts)), **defines)[name]


def band_local(facts: DeviceFacts) -> tuple[int, ...] | None:
    """One band per work-group on CPUs (bands are long, uneven sequential jobs; PoCL compiles
    once per work-group shape, so the shape is fixed); the driver's choice elsewhere."""
    return (1,) if facts.points_local_size is not None else None


def as_real_array(name: str, value: object) -> np.ndarray:
    try:
        arr = np.asarray(value)
    except (ValueError, TypeError):
        raise ArgumentTypeError(f"{name} must be an array of real numbers, got {value!r}") from None
    if arr.dtype == object or arr.dtype.kind not in "biuf":
        raise ArgumentTypeError(f"{name} must hold real numbers, got dtype {arr.dtype}")
    return arr.astype(np.float64)


class Contours:
    """Closed contours as one float64 vertex array ``xy`` (V, 2) and each contour's first
    vertex index ``start`` and vertex count ``count``."""

    def __init__(self, xy: np.ndarray, start: np.ndarray, count: np.ndarray) -> None:
        self.xy, self.start, self.count = xy, start, count

    def edges(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Every edge (x0, y0, x1, y1), each contour closed by its last-to-first edge."""
        n = len(self.xy)
        nxt = np.arange(1, n + 1)
        nxt[self.start + self.count - 1] = self.start
        x, y = self.xy[:, 0], self.xy[:, 1]
        return x, y, x[nxt], y[nxt]


def _check_contour(name: str, arr: np.ndarray) -> np.ndarray:
    if arr.ndim != 2 or arr.shape[1] != 2:
        raise InvalidArgumentError(
            f"{name} must be an (N, 2) array of (x, y) vertices, got shape {arr.shape}"
        )
    if arr.shape[0] < 3:
        raise InvalidArgumentError(f"{name} must have at least 3 vertices, got {arr.shape[0]}")
    if not np.isfinite(arr).all():
        raise InvalidArgumentError(f"{name} must hold finite vertices (no NaN or inf)")
    return arr


def _stacked(name: str, arr: np.ndarray) -> Contours:
    """Contours from a (K, N, 2) array, checked at once."""
    if arr.shape[0] == 0:
        raise InvalidArgumentError(f"{name} must hold at least one contour, got shape {arr.shape}")
    if arr.shape[2] != 2:
        raise InvalidArgumentError(
            f"{name}[0] must be an (N, 2) array of (x, y) vertices, got shape {arr.shape[1:]}"
        )
    if arr.shape[1] < 3:
        raise InvalidArgumentError(f"{name}[0] must have at least 3 vertices, got {arr.shape[1]}")
    bad = ~np.isfinite(arr).all(axis=(1, 2))
    if bad.any():
        raise InvalidArgumentError(
            f"{name}[{int(np.argmax(bad))}] must hold finite vertices (no NaN or inf)"
        )
    k, n = arr.shape[:2]
    return Contours(arr.reshape(-1, 2), np.arange(k) * n, np.full(k, n))


def as_contours(polygons: object, name: str = "polygons") -> Contours:
    """``polygons`` as :class:`Contours`, or an error naming it."""
    if isinstance(polygons, (list, tuple)):
        if len(polygons) == 0:
            raise InvalidArgumentError(
                f"{name} must hold at least one contour, got an empty sequence"
            )
        try:
            arr = np.asarray(polygons, dtype=np.float64)
        except (ValueError, TypeError):
            arr = None  # ragged: a list of contours
        if arr is not None and arr.ndim == 2:
            xy = _check_contour(name, arr)
            return Contours(xy, np.array([0]), np.array([len(xy)]))
        if arr is not None and arr.ndim == 3:
            return _stacked(name, arr)
        parts = [
            _check_contour(f"{name}[{i}]", as_real_array(f"{name}[{i}]", p))
            for i, p in enumerate(polygons)
        ]
        count = np.array([len(p) for p in parts])
        return Contours(np.concatenate(parts), np.cumsum(count) - count, count)
    arr = as_real_array(name, polygons)
    if arr.ndim == 3:
        return _stacked(name, arr)
    xy = _check_contour(name, arr)
    return Contours(xy, np.array([0]), np.array([len(xy)]))


def check_value(name: str, value: object) -> tuple[np.ndarray, int | None]:
    """A real scalar (returns ``(array of 1, None)``) or a 1-D sequence of channel values
    (returns ``(array, channels)``)."""
    if isinstance(value, numbers.Real) and not isinstance(value, bool):
        return _in_float32(name, np.array([check_real(name, value)])), None
    arr = as_real_array(name, value)
    if arr.ndim == 0:
        return _in_float32(name, np.array([check_real(name, float(arr))])), None
    if arr.ndim != 1 or arr.size == 0:
        raise InvalidArgumentError(
            f"{name} must be a number or a 1-D sequence of channel values, got {value!r}"
        )
    if not np.isfinite(arr).all():
        raise InvalidArgumentError(f"{name} must be finite, got {value!r}")
    return _in_float32(name, arr), arr.size


_FLOAT32_MAX = float(np.finfo(np.float32).max)


def _in_float32(name: str, arr: np.ndarray) -> np.ndarray:
    """``arr`` after checking that the float32 canvas can hold its values."""
    if np.abs(arr).max(initial=0.0) > _FLOAT32_MAX:
        raise InvalidArgumentError(
            f"{name} must fit float32 (|value| <= {_FLOAT32_MAX:.4g}), the canvas's type; "
            f"got {arr.tolist()!r}"
        )
    return arr


def check_out(out: object, shape: tuple[int, ...]) -> np.ndarray | None:
    if out is None:
        return None
    if not isinstance(out, np.ndarray):
        raise ArgumentTypeError(f"out must be a numpy.ndarray or None, got {type(out).__name__}")
    if out.dtype != np.float32:
        raise ArgumentTypeError(f"out must have dtype float32, got {out.dtype}")
    if out.shape != tuple(shape):
        raise InvalidArgumentError(f"out must have shape {tuple(shape)}, got {out.shape}")
    if not out.flags.writeable:
        raise InvalidArgumentError("out must be writeable")
    return out


class Plan:
    """The active-edge-table plan of a fill: items (edges, pieces, triangles) sorted by their
    first row, and the rows cut into bands of ``band_rows``, one work-item each.

    Attributes: ``order`` (the items' permutation into table order), ``tables`` (device
    buffers range, row_start, init_off, init_cnt, init_ids, act_off), ``slots`` (scratch
    positions over all bands), ``band0`` and ``nbands`` (the bands with work).
    """

    def __init__(self, context: cl.Context, r0: np.ndarray, r1: np.ndarray, rows: int) -> None:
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
            raise InvalidArgumentError(
                f"too many edges for one fill ({len(r0)} edges, {slots} slots)"
            )
        busy = np.flatnonzero(cap)
        self.order = order
        self.band_rows = band_rows
        self.band0 = int(busy[0]) if busy.size else 0
        self.nbands = int(busy[-1]) + 1 - self.band0 if busy.size else 0
        self.slots = slots
        names = ("range", "row_start", "init_off", "init_cnt", "init_ids", "act_off")
        tables = (np.stack([r0, r1], axis=1), row_start, init_off, init_cnt, ids, act_off)
        self.tables = {
            name: copied_buffer(context, a.astype(np.int32))
            for name, a in zip(names, tables, strict=True)
        }

    def args(self, rows: int) -> LaunchArgs:
        """The kernels' band arguments, by name: rows, band_rows, band0, nbands and the
        tables."""
        return {
            "rows": rows,
            "band_rows": self.band_rows,
            "band0": self.band0,
            "nbands": self.nbands,
            **self.tables,
        }


def sample_rows(ylo: np.ndarray, yhi: np.ndarray, rows: int) -> tuple[np.ndarray, np.ndarray]:
    """Rows r whose sample y = r + 0.5 satisfies ylo <= y < yhi, as [r0, r1) clipped."""
    r0 = np.clip(np.ceil(ylo - 0.5), 0, rows).astype(np.int64)
    r1 = np.clip(np.ceil(yhi - 0.5), 0, rows).astype(np.int64)
    return r0, r1
