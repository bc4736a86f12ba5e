"""Writing an atlas: page images and metadata, all or nothing.

Every file is first written under a hidden temporary name in the target folder (each image
itself atomically, read back in full by :func:`texlib.io.write_image`); only when all are
complete are they renamed into place, metadata last. A failure removes the temporaries, so
no partial page is left and no metadata file names a page that is not there.
"""

from __future__ import annotations

import os
import secrets
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from .._runtime.validate import check_choice
from ..errors import ArgumentTypeError, InvalidArgumentError
from .formats import FORMATS, libgdx_atlas, texlib_json, texturepacker_json

if TYPE_CHECKING:
    from .pages import Atlas, Progress

__all__ = ["IMAGE_FORMATS", "save"]

#: page image formats: file suffix. "exr-mip" and "tiff-mip" are tiled, MIP-mapped textures
#: (the TIFF as OpenImageIO's make_texture writes one) holding the chain of Atlas.mip_chain,
#: not a resampler's own.
IMAGE_FORMATS = {
    "png": ".png",
    "exr": ".exr",
    "tif": ".tif",
    "tiff": ".tiff",
    "exr-mip": ".exr",
    "tiff-mip": ".tif",
}


def save(
    atlas: Atlas,
    prefix: str | os.PathLike[str],
    *,
    formats: tuple[str, ...] = ("texturepacker", "libgdx", "texlib"),
    image_format: str = "png",
    bits: int | None = None,
    colorspace: str | None = None,
    progress: Progress | None = None,
) -> list[str]:
    """Write ``atlas``'s pages as ``prefix.png`` (or ``prefix-0.png``, ``prefix-1.png``, ...
    for several pages) and its metadata beside them.

    Parameters
    ----------
    prefix : str or os.PathLike
        Path without suffix; its folder is created if missing.
    formats : tuple of str
        Metadata to write, any of "texturepacker" (``prefix.json``, or ``prefix-N.json``
        per page), "libgdx" (``prefix.atlas``) and "texlib" (``prefix.texlib.json``).
    image_format : {"png", "exr", "tif", "tiff", "exr-mip", "tiff-mip"}
        Page files; "exr-mip" and "tiff-mip" write tiled, MIP-mapped OpenEXR and TIFF
        textures (the TIFF as OpenImageIO's ``make_texture`` writes one), holding every level of
        :meth:`Atlas.mip_chain` (bleed-free down to ``mip_levels``) rather than a
        resampler's own chain, which would mix neighbouring items.
    bits, colorspace
        As in :func:`texlib.io.write_image` (PNG 8 or 16 bits; ``colorspace="linear"``
        stores sRGB-encoded colour in 8/16-bit files and labels it).
    progress : callable, optional
        ``progress("write", done, total)`` after each file.

    Returns
    -------
    list of str
        The files written, pages first.

    Raises
    ------
    ValueError, TypeError
        For an unknown format or image format.
    texlib.FileError
        If a file cannot be written; nothing of this call is left behind.
    """
    if isinstance(formats, str) or not isinstance(formats, tuple | list):
        raise ArgumentTypeError(f"formats must be a tuple of names, got {formats!r}")
    for name in formats:
        check_choice("formats item", name, tuple(FORMATS))
    check_choice("image_format", image_format, tuple(IMAGE_FORMATS))
    base = Path(prefix)
    if not base.name:
        raise InvalidArgumentError(f"prefix must name a file, got {str(prefix)!r}")
    base.parent.mkdir(parents=True, exist_ok=True)
    stem = base.name
    suffix = IMAGE_FORMATS[image_format]
    several = len(atlas) > 1
    images = [f"{stem}-{i}{suffix}" if several else f"{stem}{suffix}" for i in range(len(atlas))]
    texts = _metadata(atlas, images, formats, stem)
    total = len(images) + len(texts)
    staged: list[tuple[Path, Path]] = []  # (temporary, final)
    try:
        for i, name in enumerate(images):
            final = base.parent / name
            tmp = _temporary(final)
            staged.append((tmp, final))
            _write_page(atlas, i, tmp, image_format, bits, colorspace)
            if progress:
                progress("write", i + 1, total)
        for k, (name, text) in enumerate(texts.items(), len(images) + 1):
            final = base.parent / name
            tmp = _temporary(final)
            staged.append((tmp, final))
            tmp.write_text(text, encoding="utf-8")
            if progress:
                progress("write", k, total)
        for tmp, final in staged:  # pages first, metadata last
            os.replace(tmp, final)
    finally:
        for tmp, _ in staged:
            tmp.unlink(missing_ok=True)
    return [str(final) for _, final in staged]


def _metadata(
    atlas: Atlas, images: list[str], formats: tuple[str, ...], stem: str
) -> dict[str, str]:
    from .. import __version__

    texts: dict[str, str] = {}
    if "texturepacker" in formats:
        for page in range(len(images)):
            name = f"{stem}-{page}.json" if len(images) > 1 else f"{stem}.json"
            texts[name] = texturepacker_json(atlas, images, page, __version__)
    if "libgdx" in formats:
        texts[f"{stem}.atlas"] = libgdx_atlas(atlas, images)
    if "texlib" in formats:
        texts[f"{stem}.texlib.json"] = texlib_json(atlas, images, __version__)
    return texts


def _temporary(final: Path) -> Path:
    """A hidden name beside ``final`` that keeps its suffix (writers go by the suffix)."""
    return final.with_name(f".{final.stem}.{secrets.token_hex(4)}.partial{final.suffix}")


def _write_page(
    atlas: Atlas,
    page: int,
    path: Path,
    image_format: str,
    bits: int | None,
    colorspace: str | None,
) -> None:
    from ..io import write_image

    image = atlas.images[page]
    if not image_format.endswith("-mip"):
        write_image(path, image, bits=bits, colorspace=colorspace)
        return
    from ..tiles.writers import write_tiled

    allowed = (
        {16: np.float16, 32: np.float32}
        if image_format == "exr-mip"
        else {8: np.uint8, 16: np.uint16, 32: np.float32}
    )
    dtype = allowed.get(32 if bits is None else bits)
    if dtype is None:
        raise InvalidArgumentError(
            f"bits must be one of {sorted(allowed)} for {image_format}, got {bits!r}"
        )
    write_tiled(
        path, np.ascontiguousarray(image), tile=64, pyramid=True, dtype=dtype, progress=False
    )
