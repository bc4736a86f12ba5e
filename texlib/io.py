"""Image file I/O through OpenImageIO, with atomic writes.

Supported formats, chosen from the file extension (case-insensitive):

========  ============================================  ==============================
Suffix    Stored as (``bits``)                          Default ``bits``
========  ============================================  ==============================
``.png``  8 or 16-bit unsigned integer                  8
``.tif``  8 or 16-bit unsigned, or 32-bit float         16 for float input, otherwise
``.tiff``                                               the input's own width (8/16)
``.exr``  16-bit half or 32-bit float                   32
========  ============================================  ==============================

There is no colour management: nothing is gamma-encoded or decoded, and alpha
is never premultiplied or un-premultiplied (OpenImageIO would otherwise do
that for PNG files, see ``oiio:UnassociatedAlpha``). A written file first goes to a
hidden temporary file next to the target, which then replaces the target in
one ``os.replace`` call once it has been flushed and read back intact, so readers never
see a half-written image and a failed write (a full disk included) keeps the old file.

Examples
--------
>>> import numpy as np
>>> from texlib import io as tio
>>> ramp = np.linspace(0.0, 1.0, 12).reshape(3, 4)
>>> path = tio.write_image("ramp.png", ramp)  # float [0, 1] -> 8-bit PNG
>>> tio.read_image(path)[0]
array([ 0, 23, 46, 70], dtype=uint8)
"""

from __future__ import annotations

import contextlib
import errno
import os
import secrets
from pathlib import Path
from typing import Any, cast

import numpy as np
import numpy.typing as npt
import OpenImageIO as oiio  # noqa: N813 (the name its own docs use)

from .errors import ArgumentTypeError, FileError, InvalidArgumentError, MissingFileError

__all__ = ["read_image", "write_image", "write_tiled"]

# bits -> stored NumPy dtype, per supported suffix.
_STORAGE: dict[str, dict[int, type[np.generic]]] = {
    ".png": {8: np.uint8, 16: np.uint16},
    ".tif": {8: np.uint8, 16: np.uint16, 32: np.float32},
    ".tiff": {8: np.uint8, 16: np.uint16, 32: np.float32},
    ".exr": {16: np.float16, 32: np.float32},
}
_OIIO_TYPE = {np.uint8: "uint8", np.uint16: "uint16", np.float16: "half", np.float32: "float"}
_INPUT_DTYPES = (np.uint8, np.uint16, np.float16, np.float32, np.float64)
# Write and read channel values verbatim: no (un)premultiplication by alpha.
_UNASSOCIATED = "oiio:UnassociatedAlpha"


def write_image(
    path: str | os.PathLike[str],
    image: np.ndarray,
    *,
    bits: int | None = None,
    colorspace: str | None = None,
) -> Path:
    """Write an image atomically, in the format given by the file extension.

    Parameters
    ----------
    path : str or os.PathLike
        Target file ending in ``.png``, ``.tif``, ``.tiff`` or ``.exr``. Its
        directory must exist. An existing file is replaced only once the new
        one is complete; if writing fails it is left untouched.
    image : numpy.ndarray
        Shape ``(rows, cols)`` or ``(rows, cols, channels)`` with 1-4 channels
        (gray, gray+alpha for PNG / two plain channels otherwise, RGB, RGBA).
        Dtype uint8, uint16, float16, float32 or float64. For integer formats
        float values are taken as [0, 1]: clipped, scaled by 255 or 65535 and
        rounded to nearest (NaN is an error); uint8/uint16 values are written
        as is when the width matches, else rescaled exactly (``v * 257`` for
        8 -> 16 bits, ``round(v / 257)`` for 16 -> 8). For float formats
        floats are stored unchanged (NaN and inf included) and integers are
        scaled to [0, 1].
    bits : {8, 16, 32}, optional
        Stored bit depth: 8 or 16 for PNG (default 8); 8, 16 or 32 (float)
        for TIFF (default 16 for float input, else the input's own width);
        16 (half) or 32 (float) for EXR (default 32).
    colorspace : {None, "linear", "srgb"}, optional
        What the values are. ``None`` (default): nothing is converted and the file
        names no colour space. ``"linear"``: linear light; an 8- or 16-bit file
        stores the sRGB encoding of the colour channels (IEC 61966-2-1; alpha, the
        second of two or fourth of four channels, stays linear) and says ``sRGB`` in
        its metadata (``oiio:ColorSpace``), a float file stores the values as they are
        and says ``linear``. ``"srgb"``: already sRGB-encoded, stored as they are and
        labelled ``sRGB``. :func:`read_image` returns the stored values.

    Returns
    -------
    pathlib.Path
        ``path`` as a :class:`~pathlib.Path`.

    Raises
    ------
    texlib.ArgumentTypeError
        (a ``TypeError``) If ``image`` has an unsupported dtype (bool, int64,
        complex, ...).
    texlib.InvalidArgumentError
        (a ``ValueError``) If the extension is not supported, ``bits`` is not
        allowed for the format, or ``image`` is empty, has the wrong number of
        dimensions or channels, or holds NaN while an integer format is written.
    texlib.MissingFileError
        (a ``FileNotFoundError``) If the directory of ``path`` does not exist.
    texlib.FileError
        (an ``OSError``) If OpenImageIO fails, or the new file does not read
        back bit for bit (a full disk), with OpenImageIO's message. Any
        ``OSError`` of the flush or the final rename is raised as it is. In
        every case an existing file at ``path`` is left untouched.

    Notes
    -----
    The new file is flushed to storage (``fsync``) and read back in full
    before it replaces the old one: OpenImageIO's PNG writer reports success
    on a full disk, so only reading the file proves it whole. This costs one
    decode of the written image.

    Examples
    --------
    >>> import numpy as np
    >>> from texlib import io as tio
    >>> rgba = np.zeros((13, 7, 4), np.float32)
    >>> tio.write_image("rgba.exr", rgba, bits=16).name  # half-float OpenEXR
    'rgba.exr'
    """
    path = Path(path)
    suffix = path.suffix.lower()
    if suffix not in _STORAGE:
        supported = ", ".join(sorted(_STORAGE))
        raise InvalidArgumentError(
            f"unsupported image file extension {path.suffix!r} in {str(path)!r}; "
            f"supported extensions: {supported}"
        )
    pixels = _check_image(image)
    allowed = _STORAGE[suffix]
    if bits is None:
        if suffix == ".png":
            bits = 8
        elif suffix == ".exr":
            bits = 32
        else:
            bits = 16 if pixels.dtype.kind == "f" else pixels.dtype.itemsize * 8
    elif isinstance(bits, bool) or not isinstance(bits, (int, np.integer)) or bits not in allowed:
        raise InvalidArgumentError(
            f"bits must be one of {sorted(allowed)} for {suffix} files, got {bits!r}"
        )
    stored = allowed[bits]
    label = _colorspace_label(colorspace, stored)
    if colorspace == "linear" and np.dtype(stored).kind == "u":
        pixels = encode_srgb(pixels)
    data = np.ascontiguousarray(_convert(pixels, stored))

    if not path.parent.is_dir():
        raise MissingFileError(
            errno.ENOENT,
            "directory does not exist (write_image creates no directories)",
            str(path.parent),
        )
    if path.is_dir():
        raise FileError(errno.EISDIR, "is a directory, not an image file", str(path))
    tmp = _reserve_temp(path)
    try:
        _write_oiio(path, tmp, data, label)
        _sync(tmp)
        _verify(path, tmp, data)
        try:
            os.replace(tmp, path)
        except OSError as err:  # named by the user's path, not the hidden temporary one
            raise FileError(err.errno, f"cannot replace it: {err.strerror}", str(path)) from err
        _sync(path.parent)
    except BaseException:
        with contextlib.suppress(OSError):
            tmp.unlink()
        raise
    return path


def read_image(path: str | os.PathLike[str], *, dtype: npt.DTypeLike | None = None) -> np.ndarray:
    """Read an image file (the first subimage) with OpenImageIO.

    Parameters
    ----------
    path : str or os.PathLike
        Image file in any format OpenImageIO reads.
    dtype : {None, numpy.float32, numpy.float64}, optional
        ``None`` (default) keeps the file's type: uint8 and uint16 are
        returned as is, everything else (half, float, other integer widths,
        normalized to [0, 1] by OpenImageIO) as float32. ``numpy.float32``
        or ``numpy.float64`` (as scikit-image's ``img_as_float``) return that
        type with integer images scaled to [0, 1].

    Returns
    -------
    numpy.ndarray
        Shape ``(rows, cols)`` for one-channel files, otherwise
        ``(rows, cols, channels)``. Channel values are as stored (no alpha
        premultiplication).

    Raises
    ------
    texlib.MissingFileError
        (a ``FileNotFoundError``) If ``path`` does not exist.
    texlib.FileError
        (an ``OSError``) If OpenImageIO cannot read the file (with its message).
    texlib.InvalidArgumentError
        (a ``ValueError``) If ``dtype`` is not ``None``, ``numpy.float32`` or
        ``numpy.float64``.

    Examples
    --------
    >>> import numpy as np
    >>> from texlib import io as tio
    >>> path = tio.write_image("gray.tif", np.full((13, 7), 1000, np.uint16))
    >>> tio.read_image(path).dtype, tio.read_image(path).shape
    (dtype('uint16'), (13, 7))
    >>> tio.read_image(path, dtype=np.float32).max()  # 1000 / 65535
    np.float32(0.015259022)
    """
    if dtype is not None:
        try:
            wanted = np.dtype(dtype)
        except TypeError:
            wanted = None
        if wanted not in (np.float32, np.float64):
            raise InvalidArgumentError(
                f"dtype must be None, numpy.float32 or numpy.float64, got {dtype!r}"
            )
    path = Path(path)
    if not path.exists():
        raise MissingFileError(errno.ENOENT, "no such image file", str(path))
    config = oiio.ImageSpec()
    config.attribute(_UNASSOCIATED, 1)
    inp = oiio.ImageInput.open(str(path), config)
    if inp is None:
        raise FileError(f"cannot read image {str(path)!r}: {oiio.geterror() or 'unknown error'}")
    try:
        native = str(inp.spec().format)
        pixels = inp.read_image(native if native in ("uint8", "uint16") else "float")
        message = inp.geterror()
    finally:
        inp.close()
    if pixels is None:
        raise FileError(f"cannot read image {str(path)!r}: {message or 'unknown error'}")
    if pixels.shape[-1] == 1:
        pixels = pixels.reshape(pixels.shape[:-1])
    if dtype is not None and pixels.dtype.kind == "u":
        # wanted was checked above: a float dtype whenever dtype is not None
        scale = cast("np.dtype", wanted).type(np.iinfo(pixels.dtype).max)
        pixels = pixels.astype(wanted)
        pixels /= scale
    elif dtype is not None:
        pixels = pixels.astype(wanted, copy=False)
    return pixels


def _check_image(image: np.ndarray) -> np.ndarray:
    """Return ``image`` as an array after checking its dtype and shape."""
    image = np.asarray(image)
    if image.dtype.type not in _INPUT_DTYPES:
        names = ", ".join(np.dtype(t).name for t in _INPUT_DTYPES)
        raise ArgumentTypeError(f"image must have dtype {names}; got {image.dtype}")
    if image.ndim not in (2, 3):
        raise InvalidArgumentError(
            f"image must have shape (rows, cols) or (rows, cols, channels), got {image.shape}"
        )
    if image.size == 0:
        raise InvalidArgumentError(f"image must not be empty, got shape {image.shape}")
    if image.ndim == 3 and image.shape[2] > 4:
        raise InvalidArgumentError(f"image must have 1-4 channels, got {image.shape[2]}")
    return image


def _convert(image: np.ndarray, target: type[np.generic]) -> np.ndarray:
    """Convert checked pixels to the stored dtype ``target``."""
    if np.dtype(target).kind == "f":
        if image.dtype.kind == "u":
            image = image / float(np.iinfo(image.dtype).max)  # float64, exact enough
        with np.errstate(over="ignore"):  # e.g. 1e6 -> inf in half: stored unchanged
            return image.astype(target, copy=False)
    top = np.iinfo(cast("type[np.integer]", target)).max  # an integer type: floats returned above
    if image.dtype.kind == "f":
        if np.isnan(image).any():
            raise InvalidArgumentError("image contains NaN, which an integer format cannot store")
        scaled = image.astype(np.float64)  # float32 * 65535 is exact in float64
        np.clip(scaled, 0.0, 1.0, out=scaled)
        scaled *= top
        return np.rint(scaled, out=scaled).astype(target)
    if image.dtype.itemsize == np.dtype(target).itemsize:
        return image.astype(target, copy=False)  # copies only to fix a foreign byte order
    if target is np.uint16:  # 8 -> 16 bits
        widened: np.ndarray = image.astype(np.uint16) * np.uint16(257)  # operators give Any
        return widened
    rounded: np.ndarray = (image.astype(np.uint32) + 128) // 257  # NumPy's operators give Any
    return rounded.astype(np.uint8)  # 16 -> 8 bits


def _reserve_temp(path: Path) -> Path:
    """Create an empty, uniquely named hidden file next to ``path``."""
    for _ in range(100):
        tmp = path.with_name(f".{path.name}.{secrets.token_hex(4)}.tmp")
        try:
            # 0o666 & ~umask, like a plain open(); mkstemp would force 0o600.
            os.close(os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666))
        except FileExistsError:
            continue
        except OSError as err:  # named by the user's path, not the hidden temporary one
            raise FileError(err.errno, f"cannot write here: {err.strerror}", str(path)) from err
        return tmp
    raise FileError(errno.EEXIST, "no free temporary file name", str(path))


def _sync(path: Path) -> None:
    """Flush ``path`` (a file or a directory) to its storage; a full disk reports here."""
    fd = os.open(path, os.O_RDONLY)
    try:
        os.fsync(fd)
    except OSError as err:
        if path.is_dir() and err.errno in (errno.EINVAL, errno.EBADF):
            return  # some file systems cannot sync a directory; the rename is still atomic
        raise
    finally:
        os.close(fd)


def _verify(final: Path, tmp: Path, data: np.ndarray) -> None:
    """Read ``tmp`` back and compare it with ``data``, bit for bit.

    Some writers (OpenImageIO's PNG writer) report success on a full disk and leave a
    truncated file, so the only proof that the new file is whole is to read it.
    """
    config = oiio.ImageSpec()
    config.attribute(_UNASSOCIATED, 1)
    inp = oiio.ImageInput.open(str(tmp), config)
    if inp is None:
        message = oiio.geterror()
        raise FileError(
            f"the new {str(final)!r} could not be read back ({message or 'unknown error'}); "
            "the disk may be full. The existing file, if any, is unchanged"
        )
    try:
        back = inp.read_image(_OIIO_TYPE[data.dtype.type])
        message = inp.geterror()
    finally:
        inp.close()
    expected = data.reshape(data.shape[0], data.shape[1], -1)
    if back is None or back.shape != expected.shape or back.tobytes() != expected.tobytes():
        reason = message or "its pixels differ from those written"
        raise FileError(
            f"the new {str(final)!r} did not read back intact ({reason}); the disk may be "
            "full. The existing file, if any, is unchanged"
        )


def _colorspace_label(colorspace: object, stored: type[np.generic]) -> str | None:
    """The ``oiio:ColorSpace`` a file of ``stored`` values gets for ``colorspace``."""
    if colorspace is None:
        return None
    if colorspace not in ("linear", "srgb"):
        raise InvalidArgumentError(
            f"colorspace must be None, 'linear' or 'srgb', got {colorspace!r}"
        )
    if colorspace == "linear" and np.dtype(stored).kind == "f":
        return "linear"
    return "sRGB"


def encode_srgb(pixels: np.ndarray) -> np.ndarray:
    """Linear values (floats in [0, 1], or integers over their maximum) to the sRGB
    encoding, in float64; alpha (the 2nd of 2 or 4th of 4 channels) is kept."""
    values = pixels.astype(np.float64)
    if pixels.dtype.kind == "u":
        values /= float(np.iinfo(pixels.dtype).max)
    channels = 1 if values.ndim == 2 else values.shape[2]
    colour = values if channels in (1, 3) else values[..., :-1]
    clipped = np.clip(colour, 0.0, 1.0)
    encoded = np.where(clipped <= 0.0031308, 12.92 * clipped, 1.055 * clipped ** (1 / 2.4) - 0.055)
    encoded = np.where(np.isnan(colour), colour, encoded)  # NaN stays an error downstream
    if channels in (1, 3):
        return encoded
    return np.concatenate([encoded, values[..., -1:]], axis=-1)


def _write_oiio(final: Path, tmp: Path, data: np.ndarray, colorspace: str | None = None) -> None:
    """Write ``data`` to ``tmp`` in the file format that ``final``'s name selects."""
    rows, cols = data.shape[:2]
    channels = 1 if data.ndim == 2 else data.shape[2]
    # Always hand OIIO a 3-D array: it takes a 2-D one as (width, channels) of a single
    # scanline and then reads the wrong (even out-of-bounds) pixels.
    data = data.reshape(rows, cols, channels)
    spec = oiio.ImageSpec(cols, rows, channels, _OIIO_TYPE[data.dtype.type])
    spec.attribute(_UNASSOCIATED, 1)
    if colorspace is not None:
        spec.attribute("oiio:ColorSpace", colorspace)
    # The temporary name ends in ".tmp", so the writer is picked by the final name.
    out = oiio.ImageOutput.create(str(final))
    if out is None:
        raise FileError(f"OpenImageIO has no writer for {str(final)!r}: {oiio.geterror()}")
    if not out.open(str(tmp), spec):  # the user's name in the message, not the temporary
        message = out.geterror().replace(str(tmp), str(final))
        raise FileError(f"OpenImageIO could not write {str(final)!r}: {message}")
    ok = False
    try:
        ok = bool(out.write_image(data))
    finally:
        ok = bool(out.close()) and ok
        message = out.geterror()  # always fetched: OIIO complains about unread errors
    if not ok:
        raise FileError(f"OpenImageIO could not write {str(final)!r}: {message or 'unknown error'}")


def write_tiled(path: str | os.PathLike[str], source: Any, **options: Any) -> Path:
    """Write a field, Dask array or array as a tiled (optionally MIP-mapped) file, streamed
    in bands with bounded memory: :func:`texlib.tiles.writers.write_tiled` (its docstring
    lists the options; ``.exr``, ``.tif`` and ``.zarr``)."""
    from .tiles.writers import write_tiled as write

    return write(path, source, **options)
