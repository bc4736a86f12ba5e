"""Streamed tiled files: a field, Dask array or array written band by band, with MIP levels.

The source is read in bands of whole tile rows (a field through exact window renders, a
Dask array through its scheduler, which may be a distributed cluster), each band written as
tiles and, for a pyramid, reduced into the next level's rows on the fly (exact area
averages, the bits of :func:`texlib.mipmaps`). A level's rows go to a raw temporary file
next to the output while the file format wants the levels in order, so memory holds a few
bands, never a level. Formats by suffix:

``.exr``   OpenEXR, tiled; a pyramid is a MIP-mapped tiled file (a ready texture).
``.tif``   TIFF, tiled; a pyramid is a MIP-mapped texture as OpenImageIO's ``make_texture``
``.tiff`` writes one: the levels are the file's directories, each marked ``textureformat``
           "Plain Texture", which OpenImageIO reads as MIP levels.
``.zarr``  A Zarr group: arrays ``"0"`` (the image), ``"1"``, ... (the levels), chunked by
           tile, with ``multiscales`` metadata listing them.

Like :func:`texlib.io.write_image` the file is written under a hidden temporary name,
flushed, checked (every level's size and its last band read back) and renamed, so a failure
keeps the old file.
"""

from __future__ import annotations

import concurrent.futures
import contextlib
import errno
import os
import secrets
import shutil
import sys
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import TYPE_CHECKING, Any, cast

import numpy as np

from .._runtime.validate import check_choice, check_int, check_shape, is_dask_array
from ..errors import ArgumentTypeError, FileError, InvalidArgumentError, MissingFileError
from ..graph.codegen import PRECISIONS
from ..graph.field import Field
from ..graph.grid import check_region
from ..graph.render import render_window
from ..image.resample import mip_footprints, mip_rows, mip_shape
from ..io import _convert as convert
from ..io import _sync as sync_path

if TYPE_CHECKING:
    from typing_extensions import Buffer
    from zarr.types import AnyArray

__all__ = ["write_tiled"]

_STORED = {
    ".exr": (np.float16, np.float32),
    ".tif": (np.uint8, np.uint16, np.float32),
    ".tiff": (np.uint8, np.uint16, np.float32),
    ".zarr": (np.uint8, np.uint16, np.float16, np.float32, np.float64),
}
_OIIO_TYPE = {np.uint8: "uint8", np.uint16: "uint16", np.float16: "half", np.float32: "float"}
# a field band is rendered in windows of at most this many pixels (bounded memory)
_WINDOW_PIXELS = 1 << 24


# ---- sources -----------------------------------------------------------------------------------


class _Source:
    """Bands of rows of what is written; ``rows``: the band height it reads best in (a Dask
    array's chunk rows, so no chunk is computed twice), or 0 for any."""

    def __init__(
        self,
        read: Callable[[int, int], np.ndarray],
        shape: tuple[int, int],
        channels: int,
        dtype: np.dtype,
        rows: int = 0,
    ) -> None:
        self.read, self.shape, self.channels, self.dtype = read, shape, channels, dtype
        self.rows = rows


def _source(
    source: Any,
    shape: tuple[int, int] | None,
    region: tuple[float, float, float, float] | None,
    precision: str,
    dtype: np.typing.DTypeLike | None,
) -> _Source:
    if isinstance(source, Field):
        if shape is None:
            raise InvalidArgumentError("shape is required when source is a Field")
        rows, cols = check_shape("shape", shape, max_side=1 << 31)
        region = check_region(region)
        check_choice("precision", precision, PRECISIONS)

        def read(r0: int, r1: int) -> np.ndarray:
            step = max(1, _WINDOW_PIXELS // (r1 - r0))  # columns per window
            parts = [
                render_window(
                    source,
                    (rows, cols),
                    (r0, r1, c0, min(c0 + step, cols)),
                    region=region,
                    precision=precision,
                )
                for c0 in range(0, cols, step)
            ]
            return parts[0] if len(parts) == 1 else np.concatenate(parts, axis=1)

        return _Source(read, (rows, cols), source.channels, np.dtype(np.float32))
    if shape is not None or region is not None:
        raise InvalidArgumentError("shape and region apply to Field sources only")
    if is_dask_array(source):
        # a Dask or a NumPy array, used through what both have (Dask's methods are untyped)
        array: Any = source
        read = lambda r0, r1: np.asarray(array[r0:r1].compute())  # noqa: E731
    elif isinstance(source, np.ndarray):
        array = source
        read = lambda r0, r1: array[r0:r1]  # noqa: E731
    else:
        raise ArgumentTypeError(
            f"source must be a texlib Field, a dask array or a numpy array, got "
            f"{type(source).__name__}"
        )
    if array.ndim not in (2, 3) or array.size == 0 or (array.ndim == 3 and array.shape[2] > 4):
        raise InvalidArgumentError(
            f"source must be (rows, cols) or (rows, cols, 1-4 channels), got {array.shape}"
        )
    if np.dtype(array.dtype).type not in (np.uint8, np.uint16, np.float16, np.float32, np.float64):
        raise ArgumentTypeError(f"source must be uint8, uint16 or float, got {array.dtype}")
    channels = 1 if array.ndim == 2 else array.shape[2]
    rows = max(array.chunks[0]) if is_dask_array(array) else 0
    return _Source(read, tuple(array.shape[:2]), channels, np.dtype(array.dtype), rows)


def _stored_dtype(
    suffix: str, source_dtype: np.dtype, dtype: np.typing.DTypeLike | None
) -> np.dtype:
    allowed = _STORED[suffix]
    if dtype is None:
        wanted = source_dtype.type
        if wanted not in allowed:
            wanted = np.float32 if source_dtype.kind == "f" else allowed[-1]
        return np.dtype(wanted)
    try:
        stored = np.dtype(dtype)
    except TypeError:
        raise ArgumentTypeError(f"dtype must be a numpy dtype, got {dtype!r}") from None
    if stored.type not in allowed:
        names = ", ".join(np.dtype(t).name for t in allowed)
        raise InvalidArgumentError(f"dtype for {suffix} files must be one of {names}, got {stored}")
    return stored


def _convert(band: np.ndarray, stored: np.dtype) -> np.ndarray:
    return np.ascontiguousarray(convert(band, stored.type))  # as write_image converts


# ---- sinks ---------------------------------------------------------------------------------


class _OiioSink:
    """A tiled OpenImageIO file, its levels appended in order."""

    def __init__(
        self, final: Path, tmp: Path, tile: int, compression: str | None, pyramid: bool
    ) -> None:
        import OpenImageIO as oiio  # noqa: N813

        self.oiio, self.tmp, self.tile, self.compression = oiio, tmp, tile, compression
        self.out = oiio.ImageOutput.create(str(final))
        if self.out is None:
            raise FileError(f"OpenImageIO has no writer for {str(final)!r}: {oiio.geterror()}")
        self.exr = final.suffix.lower() == ".exr"
        self.pyramid = pyramid
        self.levels = 0

    def begin(self, shape: tuple[int, int], channels: int, dtype: np.dtype) -> None:
        assert self.out is not None  # open from __init__ until close()
        spec = self.oiio.ImageSpec(shape[1], shape[0], channels, _OIIO_TYPE[dtype.type])
        spec.tile_width = spec.tile_height = self.tile
        spec.attribute("oiio:UnassociatedAlpha", 1)
        if self.compression:
            spec.attribute("compression", self.compression)
        if self.levels == 0:
            if self.pyramid:
                spec.attribute("textureformat", "Plain Texture")  # a MIP-mapped file
            ok = self.out.open(str(self.tmp), spec, "Create")
        else:
            # TIFF has no MIP levels of its own: each level is a directory of its own, marked
            # as a texture's like the first, and read back as a MIP level
            if not self.exr:
                spec.attribute("textureformat", "Plain Texture")
            ok = self.out.open(
                str(self.tmp), spec, "AppendMIPLevel" if self.exr else "AppendSubimage"
            )
        message = self.out.geterror()  # TIFF reports a harmless Exif note on append
        if not ok:
            raise FileError(f"OpenImageIO could not open level {self.levels}: {message}")
        self.width = shape[1]
        self.levels += 1

    def write(self, r0: int, band: np.ndarray) -> None:
        assert self.out is not None  # open from __init__ until close()
        pixels = band.reshape(band.shape[0], band.shape[1], -1)
        # NumPy's stubs give ndarray the buffer protocol (__buffer__) only from Python 3.12
        if memoryview(cast("Buffer", pixels)).format[0] in "@=<>!":
            # a view of an array Dask's distributed protocol rebuilt exports "=f": OpenImageIO
            # takes only plain formats ("f"), which a copy has
            pixels = pixels.copy()
        ok = self.out.write_tiles(0, self.width, r0, r0 + band.shape[0], 0, 1, pixels)
        message = self.out.geterror()
        if not ok:
            raise FileError(f"OpenImageIO could not write tiles at row {r0}: {message}")

    def close(self) -> None:
        assert self.out is not None  # open from __init__ until close()
        ok = self.out.close()
        message = self.out.geterror()
        # OpenEXR finishes a MIP-mapped file (its last levels) only when the output object
        # is destroyed, not at close()
        self.out = None
        if not ok:
            raise FileError(f"OpenImageIO could not finish the file: {message}")

    def read_back(self, level: int, r0: int, r1: int) -> tuple[tuple[int, int], np.ndarray]:
        inp = self.oiio.ImageInput.open(str(self.tmp))
        if inp is None:
            raise FileError(f"the new file cannot be read back: {self.oiio.geterror()}")
        subimage, miplevel = 0, level
        try:
            if not inp.seek_subimage(subimage, miplevel):
                raise FileError(f"the new file lacks level {level}: {inp.geterror()}")
            spec = inp.spec()
            pixels = inp.read_tiles(
                subimage, miplevel, 0, spec.width, r0, r1, 0, 1, 0, spec.nchannels, spec.format
            )
            message = inp.geterror()
        finally:
            inp.close()
        if pixels is None:
            raise FileError(f"level {level} of the new file does not read back: {message}")
        return (spec.height, spec.width), pixels


class _ZarrSink:
    """A Zarr group of one array per level."""

    def __init__(self, tmp: Path, tile: int, compression: str | None) -> None:
        import zarr

        self.zarr, self.tmp, self.tile = zarr, tmp, tile
        self.compression = compression
        self.group = zarr.open_group(str(tmp), mode="w")
        self.levels = 0
        self.array: AnyArray | None = None

    def begin(self, shape: tuple[int, int], channels: int, dtype: np.dtype) -> None:
        full = shape if channels == 1 else (*shape, channels)
        chunks = (self.tile, self.tile) if channels == 1 else (self.tile, self.tile, channels)
        kwargs: dict[str, Any] = {}
        if self.compression == "none":
            kwargs["compressors"] = None
        self.array = self.group.create_array(
            str(self.levels), shape=full, chunks=chunks, dtype=dtype, **kwargs
        )
        self.levels += 1

    def write(self, r0: int, band: np.ndarray) -> None:
        assert self.array is not None  # created by begin()
        self.array[r0 : r0 + band.shape[0]] = band

    def close(self) -> None:
        datasets = [{"path": str(k), "scale": 2**k} for k in range(self.levels)]
        self.group.attrs["multiscales"] = [{"version": "texlib-1", "datasets": datasets}]

    def read_back(self, level: int, r0: int, r1: int) -> tuple[tuple[int, ...], np.ndarray]:
        group = self.zarr.open_group(str(self.tmp), mode="r")
        array = cast("AnyArray", group[str(level)])  # the group holds begin()'s arrays
        return tuple(array.shape[:2]), np.asarray(array[r0:r1])


# ---- levels ------------------------------------------------------------------------------------


class _RawLevel:
    """A level's rows in a raw temporary file, appended in order and read back in bands
    with plain reads (not mapped, so they never count as resident memory)."""

    def __init__(
        self, folder: Path, shape: tuple[int, int], channels: int, dtype: np.dtype
    ) -> None:
        self.shape, self.channels, self.dtype = shape, channels, dtype
        self.row = shape[1] * channels
        self.path = folder / f".texlib-level-{secrets.token_hex(6)}.raw"
        self.file = open(self.path, "w+b")  # noqa: SIM115 (closed by drop())
        self.rows = 0

    def append(self, band: np.ndarray) -> None:
        self.file.write(np.ascontiguousarray(band, self.dtype).tobytes())
        self.rows += band.shape[0]

    def read(self, r0: int, r1: int) -> np.ndarray:
        self.file.flush()
        self.file.seek(r0 * self.row * self.dtype.itemsize)
        data = np.fromfile(self.file, self.dtype, (r1 - r0) * self.row)
        shape = (r1 - r0, self.shape[1]) + ((self.channels,) if self.channels > 1 else ())
        return data.reshape(shape)

    def drop(self) -> None:
        self.file.close()
        with contextlib.suppress(OSError):
            self.path.unlink()


class _Reducer:
    """Turns the rows of a level, arriving in bands, into the rows of the level below."""

    def __init__(self, in_shape: tuple[int, int], sink: _RawLevel) -> None:
        self.in_shape, self.sink = in_shape, sink
        self.out_rows = mip_shape(in_shape)[0]
        self.first, self.end = mip_footprints(in_shape)  # rows each output row reads
        self.done = 0  # rows of the level below emitted
        self.held: np.ndarray | None = None  # rows [held_start, ...) of this level
        self.held_start = 0

    def feed(self, r0: int, band: np.ndarray) -> None:
        if self.held is None:
            self.held, self.held_start = band, r0
        else:
            self.held = np.concatenate([self.held, band])
        have = self.held_start + self.held.shape[0]
        last = int(np.searchsorted(self.end, have, side="right"))  # rows whose input is here
        if last > self.done:
            held = self.held
            if held.dtype == np.float16:  # half levels: averaged in float, stored as half
                held = held.astype(np.float32)
            rows = mip_rows(held, self.held_start, self.in_shape, self.done, last)
            self.sink.append(rows.astype(self.held.dtype, copy=False))
            self.done = last
        if self.done < self.out_rows:  # keep only what the next rows read
            lo = int(self.first[self.done])
            self.held = self.held[lo - self.held_start :]
            self.held_start = lo


# ---- the writer ----------------------------------------------------------------------------


def _progress_printer(
    enabled: bool | Callable[[int, int], None] | None,
) -> Callable[[int, int], None]:
    if callable(enabled):
        return enabled
    if enabled is None:
        enabled = sys.stderr.isatty()
    if not enabled:
        return lambda done, total: None

    def show(done: int, total: int) -> None:
        width = 30
        filled = width * done // max(total, 1)
        end = "\n" if done >= total else ""
        bar = "#" * filled + "-" * (width - filled)
        sys.stderr.write(f"\rwriting tiles [{bar}] {100 * done // max(total, 1):3d}%{end}")
        sys.stderr.flush()

    return show


def _temp_name(path: Path) -> Path:
    for _ in range(100):
        tmp = path.with_name(f".{path.name}.{secrets.token_hex(4)}.tmp")
        if not tmp.exists():
            return tmp
    raise FileError(errno.EEXIST, "no free temporary name", str(path))


def _bands(rows: int, band: int) -> Iterator[tuple[int, int]]:
    for r0 in range(0, rows, band):
        yield r0, min(r0 + band, rows)


def write_tiled(
    path: str | os.PathLike[str],
    source: Any,
    *,
    shape: tuple[int, int] | None = None,
    region: tuple[float, float, float, float] | None = None,
    tile: int = 512,
    pyramid: bool = False,
    compression: str | None = None,
    dtype: np.typing.DTypeLike | None = None,
    precision: str = "float32",
    progress: bool | Callable[[int, int], None] | None = None,
) -> Path:
    """Write a field, Dask array or NumPy array as a tiled file, streamed in bands.

    Parameters
    ----------
    path : str or os.PathLike
        Target ending in ``.exr``, ``.tif``, ``.tiff`` or ``.zarr`` (see the module
        docstring for what each holds). Its folder must exist; an existing target is
        replaced only when the new one is complete.
    source : Field, dask.array.Array or numpy.ndarray
        What to write: ``(rows, cols)`` or ``(rows, cols, channels)``, 1-4 channels. A field
        is rendered in exact windows (the bits of one whole render); a Dask array is
        computed band by band with its scheduler (a distributed client if one is active).
    shape : (int, int), optional
        ``(rows, cols)`` of a field's render (required for fields, each side up to 2**31).
    region : (x0, y0, x1, y1), optional
        A field's region, as in :meth:`texlib.Field.render`.
    tile : int
        Tile side in pixels, a multiple of 16 in [16, 4096] (default 512).
    pyramid : bool
        Add the MIP levels down to 1x1, each the exact area average of the level above
        (the bits of :func:`texlib.mipmaps`).
    compression : str, optional
        The format's compression name (OpenImageIO's: ``"zip"``, ``"none"``, ...; for Zarr
        ``"none"`` turns its default compressor off); default the format's default.
    dtype : numpy dtype, optional
        Stored type: EXR half or float; TIFF uint8, uint16 or float32; Zarr any of uint8,
        uint16, float16, float32, float64. Default the source's (float32 for fields),
        converted as :func:`texlib.io.write_image` converts.
    precision : {"float32", "fast", "float64"}
        A field's render precision.
    progress : bool or callable, optional
        ``True`` draws a bar on stderr, ``False`` nothing, a callable gets ``(rows done,
        rows in all)``; default a bar when stderr is a terminal.

    Returns
    -------
    pathlib.Path
        ``path``.

    Raises
    ------
    texlib.ArgumentTypeError, texlib.InvalidArgumentError
        For a bad source, shape, tile, dtype, suffix or precision.
    texlib.MissingFileError
        If the folder of ``path`` does not exist.
    texlib.FileError
        If writing fails or the new file does not read back (the old file is kept).

    Notes
    -----
    Memory stays at a few bands of ``tile`` rows (a band of a 65536-wide float32 image at
    512 rows is 128 MiB); MIP levels wait in raw temporary files next to the target.
    """
    path = Path(path)
    suffix = path.suffix.lower()
    if suffix not in _STORED:
        raise InvalidArgumentError(
            f"unsupported tiled file extension {path.suffix!r}; use .exr, .tif, .tiff or .zarr"
        )
    tile = check_int("tile", tile, low=16, high=4096)
    if tile % 16:
        raise InvalidArgumentError(f"tile must be a multiple of 16, got {tile}")
    if not isinstance(pyramid, bool):
        raise ArgumentTypeError(f"pyramid must be True or False, got {pyramid!r}")
    if compression is not None and not isinstance(compression, str):
        raise ArgumentTypeError(f"compression must be a string or None, got {compression!r}")
    src = _source(source, shape, region, precision, dtype)
    stored = _stored_dtype(suffix, src.dtype, dtype)
    if not path.parent.is_dir():
        raise MissingFileError(
            errno.ENOENT,
            "directory does not exist (write_tiled creates no directories)",
            str(path.parent),
        )
    tmp = _temp_name(path)
    sink = (
        _ZarrSink(tmp, tile, compression)
        if suffix == ".zarr"
        else _OiioSink(path, tmp, tile, compression, pyramid)
    )
    levels = [src.shape]
    while pyramid and levels[-1] != (1, 1):
        levels.append(mip_shape(levels[-1]))
    total = sum(rows for rows, _ in levels)
    show = _progress_printer(progress)
    raws: list[_RawLevel] = []
    last_bands: list[tuple[int, np.ndarray]] = []
    done = 0
    pending = None
    writer = concurrent.futures.ThreadPoolExecutor(1, thread_name_prefix="texlib-write")
    try:
        reader: Callable[[int, int], np.ndarray] = lambda r0, r1: _convert(  # noqa: E731
            src.read(r0, r1), stored
        )
        for k, level in enumerate(levels):
            sink.begin(level, src.channels, stored)
            below = None
            if k + 1 < len(levels):
                below = _RawLevel(path.parent, levels[k + 1], src.channels, stored)
                raws.append(below)
                reducer = _Reducer(level, below)
            else:
                reducer = None
            band = None
            # level 0 in the source's own bands (whole tile rows), the levels below by tile
            step = -(-src.rows // tile) * tile if k == 0 and src.rows else tile
            for r0, r1 in _bands(level[0], step):
                band = reader(r0, r1)  # while the band before is written (one in flight)
                if pending is not None:
                    pending.result()
                pending = writer.submit(_put, sink, reducer, r0, band)
                done += r1 - r0
                show(done, total)
            # every level has at least one band
            assert pending is not None
            assert band is not None
            pending.result()
            pending = None
            last_bands.append((level[0] - band.shape[0], band))
            if below is not None:
                reader = below.read
        sink.close()
        _sync(tmp)
        for k, (r0, band) in enumerate(last_bands):
            got_shape, back = sink.read_back(k, r0, r0 + band.shape[0])
            if got_shape != levels[k] or back.tobytes() != band.tobytes():
                raise FileError(f"level {k} of the new file does not read back intact")
        _replace(tmp, path)
    except BaseException:
        writer.shutdown(wait=True)  # nothing may still write to the temporary file
        _remove(tmp)
        raise
    finally:
        writer.shutdown(wait=True)
        for raw in raws:
            raw.drop()
    return path


def _put(sink: _OiioSink | _ZarrSink, reducer: _Reducer | None, r0: int, band: np.ndarray) -> None:
    """Write a band and feed it to the next level (in the writer thread, in band order)."""
    sink.write(r0, band)
    if reducer is not None:
        reducer.feed(r0, band)


def _sync(path: Path) -> None:
    """Flush a written file, or every file of a written folder (Zarr), to storage."""
    targets = [path] if path.is_file() else [p for p in path.rglob("*") if p.is_file()]
    for target in targets:
        sync_path(target)


def _remove(path: Path) -> None:
    with contextlib.suppress(OSError):
        if path.is_dir():
            shutil.rmtree(path)
        else:
            path.unlink()


def _replace(tmp: Path, path: Path) -> None:
    """Put ``tmp`` at ``path``: one rename for files; a folder (Zarr) replaces an old one by
    renaming it aside first and removing it after."""
    if tmp.is_dir() and path.exists():
        aside = _temp_name(path)
        os.replace(path, aside)
        try:
            os.replace(tmp, path)
        except BaseException:
            os.replace(aside, path)
            raise
        _remove(aside)
    else:
        os.replace(tmp, path)
    with contextlib.suppress(OSError):  # the rename is done; a folder flush is a courtesy
        sync_path(path.parent)
