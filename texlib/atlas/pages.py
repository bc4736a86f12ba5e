"""Packing items into pages: slots with gutters, mip-safe alignment, rendering in place.

Every item gets a slot: its texels with a gutter of ``padding`` texels on each side (more in
mip-safe mode), filled from the item itself (:mod:`texlib.atlas.gutters`). With
``mip_levels=L`` every slot starts on a ``2**L`` grid and spans a whole number of grid cells
and its gutter is at least ``2**L`` texels: a texel of mip level ``l <= L`` averages a
``2**l`` square block of level 0, so it lies inside one slot and takes texels of one item
only, and sampling an item's rect at level ``l`` with a bilinear filter reads at most one
level-``l`` texel past its edge, which is its own gutter.
"""

from __future__ import annotations

import math
import os
from collections.abc import Callable, Iterable, Iterator, Mapping, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from .._runtime.validate import check_int
from ..errors import ArgumentTypeError, InvalidArgumentError
from .gutters import fill_gutters, slot_texels
from .items import Source, load_items
from .packing import Layout, Placement, pack_rects

if TYPE_CHECKING:
    from .bleed import BleedReport

__all__ = ["Atlas", "Entry", "pack"]

#: ``progress(stage, done, total)``: stage is "compile", "render" or "write"
Progress = Callable[[str, int, int], None]


@dataclass(frozen=True)
class Entry:
    """Where one item lies in the atlas (texels, x to the right, y down, from the page's
    top-left corner).

    ``x, y, width, height`` are the item's texels as stored on the page (a rotated item's
    ``width`` is its original height); ``slot`` is ``(x, y, width, height)`` of the item with
    its gutters. ``rotated`` items are stored turned 90 degrees clockwise. ``offset`` is the
    stored rect's ``(x, y)`` in the original image and ``source_size`` its ``(width,
    height)`` (they differ from ``(0, 0)`` and the size when the item was trimmed).
    """

    name: str
    page: int
    x: int
    y: int
    width: int
    height: int
    rotated: bool
    tileable: bool
    slot: tuple[int, int, int, int]
    offset: tuple[int, int]
    source_size: tuple[int, int]
    alias_of: str | None = None

    @property
    def trimmed(self) -> bool:
        """Whether transparent borders were cut off the original."""
        w, h = (self.height, self.width) if self.rotated else (self.width, self.height)
        return (w, h) != self.source_size

    def uv(self, page_size: tuple[int, int], *, inset: bool = False) -> tuple[float, ...]:
        """``(u0, v0, u1, v1)`` of the item on a page of ``page_size = (width, height)``
        texels, in [0, 1] with v down: the rect's edges, or with ``inset`` the centres of its
        outermost texels (half a texel in: a bilinear lookup there reads this item's texels
        only, at level 0, whatever the gutters hold)."""
        w, h = page_size
        half = 0.5 if inset else 0.0
        return (
            (self.x + half) / w,
            (self.y + half) / h,
            (self.x + self.width - half) / w,
            (self.y + self.height - half) / h,
        )


@dataclass
class Atlas:
    """Packed pages and where each item lies; made by :func:`pack`.

    Attributes
    ----------
    images : list of numpy.ndarray
        The pages, float32 ``(rows, cols)`` or ``(rows, cols, channels)``.
    entries : dict of str to Entry
        Every item by name (aliases included), sorted by name.
    layout : texlib.atlas.packing.Layout
        The packer's result (slots in texels; ``layout.method`` names the packer).
    padding, gutter : int
        The requested padding and the gutter each item got (texels per side).
    mip_levels : int or None
        The mip-safe level count asked for.
    """

    images: list[np.ndarray]
    entries: dict[str, Entry]
    layout: Layout
    padding: int
    gutter: int
    mip_levels: int | None
    _sources: dict[str, Source] = field(default_factory=dict, repr=False)
    _mips: dict[int, list[np.ndarray]] = field(default_factory=dict, repr=False)

    def __len__(self) -> int:
        return len(self.images)

    def __getitem__(self, page: int) -> np.ndarray:
        """Page ``page``'s image."""
        return self.images[page]

    def __iter__(self) -> Iterator[np.ndarray]:
        return iter(self.images)

    @property
    def sizes(self) -> list[tuple[int, int]]:
        """``(width, height)`` of each page in texels."""
        return [(int(p.shape[1]), int(p.shape[0])) for p in self.images]

    @property
    def channels(self) -> int:
        return 1 if self.images[0].ndim == 2 else int(self.images[0].shape[2])

    @property
    def occupancy(self) -> float:
        """The fraction of the pages' area covered by items' texels (gutters and alignment
        excluded; an aliased item's texels counted once)."""
        used = sum(e.width * e.height for e in self.entries.values() if e.alias_of is None)
        return used / sum(w * h for w, h in self.sizes)

    def mip_chain(self, page: int, levels: int | None = None) -> list[np.ndarray]:
        """Page ``page``'s mip levels 0 .. ``levels - 1`` (default ``mip_levels + 1``, or
        the whole chain), each the exact area average of the one above
        (:func:`texlib.mipmaps`)."""
        from ..image.resample import mipmaps

        image = self.images[page]
        full = 1 + int(math.log2(max(image.shape[:2])))
        default = full if self.mip_levels is None else min(self.mip_levels + 1, full)
        count = default if levels is None else check_int("levels", levels, low=1, high=full)
        have = self._mips.get(page, [])
        if len(have) < count:
            have = mipmaps(image, levels=count)
            self._mips[page] = have
        return have[:count]

    def check_bleed(self, levels: int | None = None) -> BleedReport:
        """Sample every item's rect at every mip level and count the texels that take
        anything from outside the item's own texels and gutters; see
        :func:`texlib.atlas.bleed.check_bleed`."""
        from .bleed import check_bleed

        return check_bleed(self, levels=levels)

    def save(
        self,
        prefix: str | os.PathLike[str],
        *,
        formats: tuple[str, ...] = ("texturepacker", "libgdx", "texlib"),
        image_format: str = "png",
        bits: int | None = None,
        colorspace: str | None = None,
        progress: Progress | None = None,
    ) -> list[str]:
        """Write the pages and their metadata; see :func:`texlib.atlas.output.save`."""
        from .output import save

        return save(
            self,
            prefix,
            formats=formats,
            image_format=image_format,
            bits=bits,
            colorspace=colorspace,
            progress=progress,
        )


def pack(
    items: Mapping[str, object] | Sequence[tuple[object, object]],
    *,
    max_size: int = 4096,
    padding: int = 2,
    mip_levels: int | None = None,
    rotate: bool = False,
    trim: bool = False,
    alias: bool = True,
    power_of_two: bool = False,
    multiple_of: int = 1,
    square: bool = False,
    heuristic: str = "best",
    tileable: bool | Iterable[str] = False,
    progress: Progress | None = None,
    jobs: int | None = None,
) -> Atlas:
    """Pack ``items`` into as few and as small pages as the packers find, with gutters.

    Parameters
    ----------
    items : mapping of str to item, or list of (str, item)
        Name (a string, all different) to an array ``(rows, cols[, channels])`` (float in
        [0, 1], or uint8/uint16), an image file path, a pair ``(field, (rows, cols))``
        rendered straight into its rect of the page, or :func:`texlib.atlas.item` (to mark
        a tileable item). 1, 3 or 4 channels; the pages get the most any item has (grey
        spreads to RGB, alpha is 1 where an item has none; texels outside every slot are
        0).
    max_size : int
        Largest page side in texels, in [1, 65536]; items that do not fit one page go on
        further pages.
    padding : int
        Gutter texels on each side of every item, in [0, 4096]: items are ``2 * padding``
        apart. Filled from the item's own edge (or, for tileable items, its opposite edge).
    mip_levels : int, optional
        Mip-safe mode for levels 0 .. ``mip_levels``, in [0, 12]: slots start on a
        ``2**mip_levels`` grid, are sized to it, and gutters are at least that many texels,
        so every texel of those levels comes from one item only.
    rotate : bool
        Let the packer turn items 90 degrees (clockwise) where that packs tighter.
    trim : bool
        Cut fully transparent (alpha 0) borders off images with 4 channels; the entry keeps
        the offset and the original size.
    alias : bool
        Identical images (same texels, size and edge rule) share one rect.
    power_of_two, multiple_of, square : bool, int, bool
        Page side constraints: powers of two, multiples of ``multiple_of`` (in [1, 4096];
        e.g. 4 for block compression), square pages.
    tileable : bool or iterable of str
        Items whose gutters wrap (tileable textures): all (True), none (False, default),
        or those named; :func:`texlib.atlas.item` marks one item too.
    heuristic : str
        A packer of :data:`texlib.atlas.packing.HEURISTICS`; ``"best"`` tries them all with
        several sort orders and keeps the smallest pages (ties broken by name: the same
        items always give the same layout and bytes).
    progress : callable, optional
        ``progress(stage, done, total)`` for the "compile" and "render" stages.
    jobs : int, optional
        Processes that build the fields' kernels (:func:`texlib.precompile`).

    Returns
    -------
    Atlas

    Raises
    ------
    TypeError, ValueError
        For bad items (empty, NaN, wrong channels, a field without a size, duplicate or
        non-string names), an item larger than ``max_size`` (with its gutters), or bad
        keywords; each message names the item or parameter.

    Examples
    --------
    >>> import numpy as np, texlib as tl
    >>> atlas = tl.atlas.pack({"a": np.ones((30, 50)), "b": np.zeros((20, 20))}, padding=1)
    >>> atlas.entries["a"].width, atlas.check_bleed().contaminated
    (50, 0)
    """
    padding = check_int("padding", padding, low=0, high=4096)
    levels = None if mip_levels is None else check_int("mip_levels", mip_levels, low=0, high=12)
    max_size = check_int("max_size", max_size, low=1, high=65536)
    multiple_of = check_int("multiple_of", multiple_of, low=1, high=4096)
    for name, flag in (
        ("rotate", rotate),
        ("trim", trim),
        ("alias", alias),
        ("power_of_two", power_of_two),
        ("square", square),
    ):
        if not isinstance(flag, bool):
            raise ArgumentTypeError(f"{name} must be True or False, got {flag!r}")
    sources = load_items(items, trim=trim, alias=alias, tileable=tileable)
    grid = 1 << levels if levels else 1
    gutter = max(padding, grid) if levels else padding
    unique = [s for s in sources if s.alias_of is None]
    slots = {s.name: _slot_size(s, gutter, grid) for s in unique}
    for s in unique:  # named here, with the gutter that made it too large
        w, h = (slots[s.name][0] * grid, slots[s.name][1] * grid)
        if min(w, h) > max_size or (max(w, h) > max_size and not rotate):
            raise _too_large(s, w, h, gutter, max_size)
    layout = pack_rects(
        slots,
        max_size=max_size // grid,
        heuristic=heuristic,
        rotate=rotate,
        power_of_two=power_of_two,
        multiple_of=multiple_of // math.gcd(multiple_of, grid),
        square=square,
    )
    layout = _scaled(layout, grid)
    channels = max(s.channels for s in sources)
    images = [np.zeros((h, w, channels), np.float32) for w, h in layout.pages]
    _precompile([s for s in unique if s.field is not None], progress, jobs)
    for i, s in enumerate(unique, 1):
        _place(images[layout.placements[s.name].page], layout.placements[s.name], s, gutter)
        if progress:
            progress("render", i, len(unique))
    entries = {s.name: _entry(s, layout, gutter) for s in sources}
    pages = [p.reshape(p.shape[:2]) if channels == 1 else p for p in images]
    return Atlas(pages, entries, layout, padding, gutter, levels, {s.name: s for s in sources})


def _slot_size(source: Source, gutter: int, grid: int) -> tuple[int, int]:
    """The slot's ``(width, height)`` in grid cells."""
    rows, cols = source.shape
    return (-(-(cols + 2 * gutter) // grid), -(-(rows + 2 * gutter) // grid))


def _too_large(source: Source, w: int, h: int, gutter: int, max_size: int) -> ValueError:
    return InvalidArgumentError(
        f"items[{source.name!r}] is {source.shape[1]}x{source.shape[0]} texels, "
        f"{w}x{h} with its {gutter}-texel gutters and alignment: larger than "
        f"max_size={max_size}"
    )


def _scaled(layout: Layout, grid: int) -> Layout:
    if grid == 1:
        return layout
    placements = {
        name: Placement(
            p.name, p.page, p.x * grid, p.y * grid, p.width * grid, p.height * grid, p.rotated
        )
        for name, p in layout.placements.items()
    }
    pages = tuple((w * grid, h * grid) for w, h in layout.pages)
    return Layout(pages, placements, layout.method)


def _precompile(sources: list[Source], progress: Progress | None, jobs: int | None) -> None:
    if not sources:
        return
    from ..graph.precompile import precompile

    def report(done: int, total: int) -> None:
        if progress is not None:
            progress("compile", done, total)

    precompile([s.field for s in sources if s.field is not None], jobs=jobs, progress=report)


def _place(page: np.ndarray, place: Placement, source: Source, gutter: int) -> None:
    """Write ``source`` and its gutters into its slot of ``page``."""
    rows, cols = source.shape
    slot = page[place.y : place.y + place.height, place.x : place.x + place.width]
    if place.rotated or source.pixels is not None:
        slot[...] = slot_texels(
            source.texels(page.shape[2]),
            gutter,
            (place.width, place.height),
            rotated=place.rotated,
            tileable=source.tileable,
        )
        return
    assert source.field is not None
    inner = slot[gutter : gutter + rows, gutter : gutter + cols]
    if source.channels == page.shape[2]:  # rendered straight into the page
        source.field.render((rows, cols), out=inner[..., 0] if source.channels == 1 else inner)
    else:
        inner[...] = source.texels(page.shape[2])
    fill_gutters(slot, (gutter, gutter), (rows, cols), tileable=source.tileable)


def _entry(source: Source, layout: Layout, gutter: int) -> Entry:
    place = layout.placements[source.alias_of or source.name]
    rows, cols = source.shape
    w, h = (rows, cols) if place.rotated else (cols, rows)
    # a clockwise turn moves the item's top-left gutter corner to the slot's top-right
    x = place.x + (place.width - gutter - w if place.rotated else gutter)
    return Entry(
        name=source.name,
        page=place.page,
        x=x,
        y=place.y + gutter,
        width=w,
        height=h,
        rotated=place.rotated,
        tileable=source.tileable,
        slot=(place.x, place.y, place.width, place.height),
        offset=(source.offset[1], source.offset[0]),
        source_size=(source.source_size[1], source.source_size[0]),
        alias_of=source.alias_of,
    )
