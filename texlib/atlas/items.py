"""What goes into an atlas: arrays, image files and fields with a size, made uniform.

Each entry of ``items`` becomes a :class:`Source`: its size, its channels, its edge rule
(clamp or tileable) and either its pixels (arrays and images, float32 in [0, 1]) or a field
to render straight into the page. Trimming (transparent borders of images with alpha) and
aliasing (identical images share one rect) happen here, before packing.
"""

from __future__ import annotations

import hashlib
import os
from collections.abc import Iterable, Mapping
from dataclasses import dataclass

import numpy as np

from .._runtime.validate import check_shape
from ..errors import ArgumentTypeError, InvalidArgumentError
from ..graph.field import Field

__all__ = ["Item", "Source", "item", "load_items", "spread_channels"]

#: channel counts a page can hold: grey, RGB, RGBA
PAGE_CHANNELS = (1, 3, 4)


@dataclass(frozen=True)
class Item:
    """One atlas entry with its edge rule; plain arrays, paths and ``(field, shape)`` pairs
    are clamp items. Build with :func:`item`."""

    source: object
    shape: tuple[int, int] | None = None
    tileable: bool = False


def item(source: object, shape: tuple[int, int] | None = None, *, tileable: bool = False) -> Item:
    """An atlas entry: ``source`` an array ``(rows, cols[, channels])``, an image path or a
    :class:`~texlib.Field` (then ``shape=(rows, cols)`` is required).

    ``tileable=True`` says the item repeats (a tileable texture): its gutters continue it
    from the opposite edge, so bilinear and trilinear sampling across its border wrap
    around as the tiling does. Otherwise gutters repeat the item's own edge texels (clamp).

    Examples
    --------
    >>> import texlib as tl
    >>> tl.atlas.item(tl.perlin(scale=4, tileable=True), (64, 64), tileable=True).tileable
    True
    """
    if not isinstance(tileable, bool):
        raise ArgumentTypeError(f"tileable must be True or False, got {tileable!r}")
    return Item(source, shape, tileable)


@dataclass
class Source:
    """An item made uniform: ``pixels`` (float32 ``(rows, cols, channels)``) or a ``field``
    rendered at ``shape``; ``offset``/``source_size`` describe a trim (the kept rect's
    top-left in the original and the original's ``(rows, cols)``)."""

    name: str
    shape: tuple[int, int]
    channels: int
    tileable: bool
    pixels: np.ndarray | None = None
    field: Field | None = None
    offset: tuple[int, int] = (0, 0)
    source_size: tuple[int, int] = (0, 0)
    alias_of: str | None = None  #: the name whose rect this identical item shares

    @property
    def trimmed(self) -> bool:
        return self.shape != self.source_size

    def texels(self, channels: int) -> np.ndarray:
        """The item's texels as float32 ``(rows, cols, channels)``: its pixels, or its field
        rendered, spread to ``channels`` (:func:`spread_channels`)."""
        pixels = self.pixels
        if pixels is None:
            assert self.field is not None  # a source holds pixels or a field
            pixels = self.field.render(self.shape).reshape(*self.shape, -1)
        return spread_channels(pixels, channels)


def spread_channels(pixels: np.ndarray, channels: int) -> np.ndarray:
    """``(rows, cols, k)`` pixels as ``channels`` channels: grey repeated to RGB, alpha 1
    added where there is none."""
    have = pixels.shape[2]
    if have == channels:
        return pixels
    colour = np.repeat(pixels, 3, axis=2) if have == 1 else pixels[..., :3]
    if channels == 3:
        return colour
    alpha = pixels[..., 3:] if have == 4 else np.ones((*pixels.shape[:2], 1), np.float32)
    return np.concatenate([colour, alpha], axis=2)


def load_items(
    items: object, *, trim: bool, alias: bool, tileable: bool | Iterable[str] = False
) -> list[Source]:
    """``items`` (a mapping of name to entry, or a list of ``(name, entry)`` pairs) as
    sources sorted by name, trimmed and aliased as asked.

    Raises
    ------
    TypeError
        If ``items`` is not a mapping, a name is not a string, or an entry is of no
        accepted kind.
    ValueError
        If ``items`` is empty, a name is empty, an image is empty, has NaN or an
        unsupported channel count, or a field comes without a valid shape.
    """
    pairs = _named_pairs(items)
    wrapped = _tileable_names(tileable, [name for name, _ in pairs])
    for name, _ in pairs:
        if not isinstance(name, str):
            raise ArgumentTypeError(f"item names must be strings, got {name!r}")
        if not name or name != name.strip() or "\n" in name:
            raise InvalidArgumentError(
                f"item name {name!r} must be non-empty, one line, without edge spaces"
            )
    sources = [_source(name, entry) for name, entry in sorted(pairs, key=lambda p: p[0])]
    for source in sources:
        source.tileable = source.tileable or source.name in wrapped
    if trim:
        sources = [_trimmed(s) for s in sources]
    if alias:
        _mark_aliases(sources)
    return sources


def _tileable_names(tileable: object, names: list[object]) -> set[object]:
    """The names ``pack(tileable=...)`` marks: all, none or those listed (each an item)."""
    if isinstance(tileable, bool):
        return set(names) if tileable else set()
    if isinstance(tileable, str) or not isinstance(tileable, Iterable):
        raise ArgumentTypeError(
            f"tileable must be True, False or a collection of item names, got {tileable!r}"
        )
    marked = set(tileable)
    unknown = sorted(str(n) for n in marked - set(names))
    if unknown:
        raise InvalidArgumentError(f"tileable names items that do not exist: {unknown}")
    return marked


def _named_pairs(items: object) -> list[tuple[str, object]]:
    """``items`` as ``(name, entry)`` pairs: a mapping, or a sequence of pairs (whose names
    must differ)."""
    if isinstance(items, Mapping):
        pairs = list(items.items())
    elif isinstance(items, list | tuple) and all(
        isinstance(p, tuple) and len(p) == 2 for p in items
    ):
        pairs = list(items)
        seen: set[object] = set()
        for name, _ in pairs:
            if name in seen:
                raise InvalidArgumentError(f"items has the name {name!r} twice; names differ")
            seen.add(name)
    else:
        raise ArgumentTypeError(
            "items must map names to arrays, image paths or (field, (rows, cols)) pairs "
            f"(a dict, or a list of (name, entry) pairs), got {type(items).__name__}"
        )
    if not pairs:
        raise InvalidArgumentError("items is empty: give at least one name -> image entry")
    return pairs


def _source(name: str, entry: object) -> Source:
    tileable, shape = False, None
    if isinstance(entry, Item):
        shape, tileable, entry = entry.shape, entry.tileable, entry.source
    elif isinstance(entry, tuple) and len(entry) == 2 and isinstance(entry[0], Field):
        entry, shape = entry
    if isinstance(entry, Field):
        if shape is None:
            raise InvalidArgumentError(
                f"items[{name!r}] is a Field: give its size as (field, (rows, cols))"
            )
        size = check_shape(f"items[{name!r}] shape", shape)
        channels = entry.channels
        if channels not in PAGE_CHANNELS:
            raise InvalidArgumentError(
                f"items[{name!r}] has {channels} channels; an atlas holds 1, 3 or 4"
            )
        return Source(name, size, channels, tileable, field=entry, source_size=size)
    if isinstance(entry, str | os.PathLike):
        from ..io import read_image

        entry = read_image(entry, dtype=np.float32)
    if not isinstance(entry, np.ndarray):
        raise ArgumentTypeError(
            f"items[{name!r}] must be an array, an image path, a (field, (rows, cols)) pair "
            f"or tl.atlas.item(...), got {type(entry).__name__}"
        )
    pixels = _as_pixels(name, entry)
    size = (int(pixels.shape[0]), int(pixels.shape[1]))
    return Source(name, size, pixels.shape[2], tileable, pixels=pixels, source_size=size)


def _as_pixels(name: str, image: np.ndarray) -> np.ndarray:
    """``image`` as float32 ``(rows, cols, channels)`` in the file convention: unsigned
    integers scaled to [0, 1], floats as they are."""
    if image.ndim not in (2, 3) or 0 in image.shape:
        raise InvalidArgumentError(
            f"items[{name!r}] must be a non-empty (rows, cols) or (rows, cols, channels) "
            f"array, got shape {image.shape}"
        )
    if image.dtype.kind == "u":
        pixels = image.astype(np.float32) / np.float32(np.iinfo(image.dtype).max)
    elif image.dtype.kind == "f":
        pixels = image.astype(np.float32)
        if not np.isfinite(pixels).all():
            raise InvalidArgumentError(f"items[{name!r}] holds NaN or infinite values")
    else:
        raise ArgumentTypeError(
            f"items[{name!r}] must be a float or unsigned integer array, got {image.dtype}"
        )
    pixels = np.asarray(pixels).reshape(*pixels.shape[:2], -1)
    if pixels.shape[2] not in PAGE_CHANNELS:
        raise InvalidArgumentError(
            f"items[{name!r}] has {pixels.shape[2]} channels; an atlas holds 1, 3 or 4"
        )
    return pixels


def _trimmed(source: Source) -> Source:
    """``source`` cropped to the bounding box of its texels with alpha > 0 (images with an
    alpha channel; fully transparent images keep one texel)."""
    if source.pixels is None or source.channels != 4:
        return source
    alpha = source.pixels[..., 3] > 0
    rows, cols = np.flatnonzero(alpha.any(axis=1)), np.flatnonzero(alpha.any(axis=0))
    if rows.size == 0:
        rows, cols = np.zeros(1, np.intp), np.zeros(1, np.intp)
    r0, r1, c0, c1 = int(rows[0]), int(rows[-1]) + 1, int(cols[0]), int(cols[-1]) + 1
    source.pixels = source.pixels[r0:r1, c0:c1]
    source.shape, source.offset = (r1 - r0, c1 - c0), (r0, c0)
    return source


def _mark_aliases(sources: list[Source]) -> None:
    """Point each image identical to an earlier one (same texels, size and edge rule) at it:
    it then shares that one's rect. Fields are never aliased (their pixels are unknown
    before rendering)."""
    first: dict[tuple[object, ...], str] = {}
    for source in sources:
        if source.pixels is None:
            continue
        digest = hashlib.sha256(np.ascontiguousarray(source.pixels).tobytes()).hexdigest()
        key = (digest, source.pixels.shape, source.tileable)
        if key in first:
            source.alias_of = first[key]
        else:
            first[key] = source.name
