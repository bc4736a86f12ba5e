"""Texture atlases that never bleed: packing, mip-safe gutters, a bleed check, metadata.

>>> import numpy as np, texlib as tl
>>> atlas = tl.atlas.pack({"grass": np.full((60, 60, 3), 0.4), "sky": np.ones((30, 90, 3))},
...                       mip_levels=3)
>>> atlas.check_bleed().contaminated
0

:func:`pack` places the items (arrays, image files, fields with a size) with
:func:`~texlib.atlas.packing.pack_rects`, fills each item's gutters from the item itself
and renders fields straight into their rect; :meth:`Atlas.check_bleed` checks every item at
every mip level; :meth:`Atlas.save` writes the pages with TexturePacker, libGDX and texlib
metadata; :func:`texture_array` stacks same-size items as layers instead.
"""

from .bleed import BleedReport, check_bleed
from .items import Item, item
from .layers import TextureArray, texture_array
from .packing import HEURISTICS, Layout, Placement, pack_rects
from .pages import Atlas, Entry, pack

__all__ = [
    "HEURISTICS",
    "Atlas",
    "BleedReport",
    "Entry",
    "Item",
    "Layout",
    "Placement",
    "TextureArray",
    "check_bleed",
    "item",
    "pack",
    "pack_rects",
    "texture_array",
]
