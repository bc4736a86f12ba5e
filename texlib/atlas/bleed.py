"""The bleed check: does sampling an item at any mip level read another item's texels?

At each level the check knows, for every texel, which slots its value came from: level 0
texels belong to their slot (or to none: the page's empty space), and a texel of the next
level belongs to a slot only when every level-0 texel of its area average does
(:func:`texlib.mipmaps`'s footprints). A bilinear lookup anywhere in an item's rect at level
``l`` reads the texels from ``floor(a - 0.5)`` to ``floor(b - 0.5) + 1`` along each axis, where
``[a, b]`` is the rect's edge span in level-``l`` texels; each such texel that belongs to
anything but the item's own slot is contaminated. At level 0 the check also compares those
texels with the item's own texels and gutters computed afresh (arrays padded, fields
rendered again), so a gutter filled wrongly counts too.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from .gutters import slot_texels

if TYPE_CHECKING:
    from .pages import Atlas, Entry

__all__ = ["BleedReport", "check_bleed"]

_MIXED = -2  # a texel averaged from more than one slot (or a slot and empty space)


@dataclass(frozen=True)
class BleedReport:
    """The result of :func:`check_bleed`: falsy when nothing bleeds.

    Attributes
    ----------
    contaminated : int
        Texels, over every item and level, that a lookup inside an item's rect reads and
        that hold anything but the item's own texels and gutters.
    levels : int
        Mip levels checked (0 .. levels - 1).
    by_item : dict of str to list of int
        Contaminated texels per item, per level.
    """

    contaminated: int
    levels: int
    by_item: dict[str, list[int]] = field(default_factory=dict)

    def __bool__(self) -> bool:
        return self.contaminated > 0

    def worst(self, count: int = 5) -> list[tuple[str, int]]:
        """The ``count`` items with the most contaminated texels."""
        totals = sorted(((-sum(v), k) for k, v in self.by_item.items() if sum(v)))
        return [(k, -t) for t, k in totals[:count]]


def check_bleed(atlas: Atlas, *, levels: int | None = None) -> BleedReport:
    """Count the texels that sampling each item's rect at levels 0 .. ``levels - 1`` takes
    from outside the item (default: ``mip_levels + 1`` levels for a mip-safe atlas, else
    level 0 only; at most the page's full chain)."""
    from .._runtime.validate import check_int

    if levels is None:
        levels = 1 if atlas.mip_levels is None else atlas.mip_levels + 1
    full = min(1 + int(np.log2(max(p.shape[:2]))) for p in atlas.images)
    levels = check_int("levels", levels, low=1, high=full)
    by_item = {name: [0] * levels for name in atlas.entries}
    for page in range(len(atlas.images)):
        entries = [e for e in atlas.entries.values() if e.page == page]
        slot_ids = {slot: i for i, slot in enumerate(sorted({e.slot for e in entries}))}
        owners = _owners(atlas.images[page].shape[:2], slot_ids)
        for level in range(levels):
            for e in entries:
                r, c = _footprint(e, atlas.images[page].shape[:2], owners.shape)
                mine = owners[r][:, c] == slot_ids[e.slot]
                if level == 0:
                    mine &= _values_match(atlas, e, r, c)
                by_item[e.name][level] += int(mine.size - np.count_nonzero(mine))
            owners = _next_level(owners)
    total = sum(sum(v) for v in by_item.values())
    return BleedReport(total, levels, by_item)


def _owners(shape: tuple[int, ...], slot_ids: dict[tuple[int, int, int, int], int]) -> np.ndarray:
    """Level 0: the slot index of every texel, -1 where no slot is (an alias shares its
    target's slot)."""
    owners = np.full(shape, -1, np.int32)
    for (x, y, w, h), i in slot_ids.items():
        region = owners[y : y + h, x : x + w]
        region[region >= 0] = _MIXED  # overlapping slots: both wrong
        region[region == -1] = i
    return owners


def _footprint(
    entry: Entry, page_shape: tuple[int, ...], level_shape: tuple[int, ...]
) -> tuple[np.ndarray, np.ndarray]:
    """Rows and columns of the level's texels that bilinear lookups inside ``entry``'s rect
    read."""

    def axis(start: int, size: int, n0: int, n: int) -> np.ndarray:
        a, b = start * n / n0, (start + size) * n / n0
        first, last = int(np.floor(a - 0.5)), int(np.floor(b - 0.5)) + 1
        return np.arange(max(first, 0), min(last, n - 1) + 1)

    rows = axis(entry.y, entry.height, page_shape[0], level_shape[0])
    cols = axis(entry.x, entry.width, page_shape[1], level_shape[1])
    return rows, cols


def _next_level(owners: np.ndarray) -> np.ndarray:
    """Ownership at the next mip level: a texel keeps an owner only when every texel its
    area average covers has that owner (footprints of :func:`texlib.mipmaps`: sides halve,
    rounding down; odd sides give fractional footprints, up to three texels wide)."""
    for axis in (0, 1):
        n = owners.shape[axis]
        m = max(n // 2, 1)
        i = np.arange(m)
        first = (i * n) // m
        last = -(-((i + 1) * n) // m) - 1
        picks = [np.take(owners, np.minimum(first + k, last), axis=axis) for k in range(3)]
        same = (picks[0] == picks[1]) & (picks[1] == picks[2])
        owners = np.where(same, picks[0], _MIXED).astype(np.int32)
    return owners


def _values_match(atlas: Atlas, entry: Entry, rows: np.ndarray, cols: np.ndarray) -> np.ndarray:
    """Whether the page's level-0 texels at ``rows x cols`` equal the item's own texels and
    gutters computed afresh (texels outside the slot compare False)."""
    source = atlas._sources[entry.alias_of or entry.name]
    x, y, w, h = entry.slot
    page = atlas.images[entry.page].reshape(*atlas.images[entry.page].shape[:2], -1)
    own = slot_texels(
        source.texels(page.shape[2]),
        atlas.gutter,
        (w, h),
        rotated=entry.rotated,
        tileable=source.tileable,
    )
    inside_r = (rows >= y) & (rows < y + h)
    inside_c = (cols >= x) & (cols < x + w)
    match = np.zeros((rows.size, cols.size), bool)
    rr, cc = rows[inside_r], cols[inside_c]
    same = (page[rr][:, cc] == own[rr - y][:, cc - x]).all(axis=-1)
    match[np.ix_(inside_r, inside_c)] = same
    return match
