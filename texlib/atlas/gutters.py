"""Gutters: the texels around an item in its slot, filled from the item itself.

A slot is the item's texels with a margin: ``left``/``top`` texels before it and the rest of
the slot after it. Clamp items repeat their edge texels into the margin; tileable items
continue from the opposite edge (the margin holds the tiling's neighbouring copies), so a
filter that reads past the item's border reads what it would read in the tiled texture.
"""

from __future__ import annotations

import numpy as np

__all__ = ["fill_gutters", "gutter_indices", "padded", "slot_texels"]


def gutter_indices(size: int, before: int, total: int, *, tileable: bool) -> np.ndarray:
    """For each of ``total`` slot positions along one axis, the item position (0-based, in
    ``[0, size)``) it copies, where the item starts ``before`` positions into the slot."""
    offsets = np.arange(total) - before
    if tileable:
        return np.mod(offsets, size)
    return np.clip(offsets, 0, size - 1)


def fill_gutters(
    slot: np.ndarray, before: tuple[int, int], size: tuple[int, int], *, tileable: bool
) -> None:
    """Fill the margin of ``slot`` (``(rows, cols, channels)``, a view of a page) in place
    from the item at ``slot[top:top + rows, left:left + cols]`` (``before = (top, left)``,
    ``size = (rows, cols)``); the item's own texels are not touched."""
    (top, left), (rows, cols) = before, size
    total_rows, total_cols = slot.shape[:2]
    r = top + gutter_indices(rows, top, total_rows, tileable=tileable)
    c = left + gutter_indices(cols, left, total_cols, tileable=tileable)
    inner = slice(left, left + cols)
    # rows above and below the item, over the item's columns; then whole columns either side
    for band in (slice(0, top), slice(top + rows, total_rows)):
        slot[band, inner] = slot[r[band], inner]
    for band in (slice(0, left), slice(left + cols, total_cols)):
        slot[:, band] = slot[:, c[band]]


def padded(
    pixels: np.ndarray, before: tuple[int, int], slot: tuple[int, int], *, tileable: bool
) -> np.ndarray:
    """A new ``slot``-sized array holding ``pixels`` at ``before`` with its gutters filled
    (the reference the bleed check compares a page with)."""
    rows, cols = pixels.shape[:2]
    r = gutter_indices(rows, before[0], slot[0], tileable=tileable)
    c = gutter_indices(cols, before[1], slot[1], tileable=tileable)
    out: np.ndarray = pixels[r][:, c]
    return out


def slot_texels(
    texels: np.ndarray, gutter: int, size: tuple[int, int], *, rotated: bool, tileable: bool
) -> np.ndarray:
    """The slot of an item as its page stores it: ``texels`` (``(rows, cols, channels)``)
    with ``gutter`` texels before them on each axis and the rest of the slot filled, turned
    90 degrees clockwise when ``rotated``; ``size`` is the slot's ``(width, height)`` as
    placed on the page."""
    width, height = size
    before = (height, width) if not rotated else (width, height)  # rows, cols before a turn
    filled = padded(texels, (gutter, gutter), before, tileable=tileable)
    return np.rot90(filled, k=-1) if rotated else filled
