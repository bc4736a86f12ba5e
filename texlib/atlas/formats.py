"""Atlas metadata in three formats: TexturePacker's JSON hash, libGDX's ``.atlas`` and
texlib's own JSON.

- TexturePacker JSON (hash form): ``frames`` maps each name to ``frame`` (the stored rect
  ``x, y, w, h`` with ``w, h`` the item's size before rotation, as TexturePacker writes
  it), ``rotated`` (stored turned 90 degrees clockwise), ``trimmed``, ``spriteSourceSize``
  (the kept rect within the original) and ``sourceSize``; ``meta`` names the page image and
  its size. One file per page; with several pages each ``meta`` lists the others'
  files under ``related_multi_packs``.
- libGDX ``.atlas`` (the format with ``bounds``/``offsets`` lines that libGDX 1.9.12+ and the
  Spine runtimes read): a page block per page (image, size, format, filter, repeat), then
  one region per item with ``bounds: x, y, w, h`` (size before rotation), ``offsets: left,
  bottom, original width, original height`` when trimmed (libGDX measures the offset from
  the original's bottom edge) and ``rotate``. libGDX's rotation is counter-clockwise, so an
  item stored turned clockwise says ``rotate: 270``.
- texlib JSON: every item's page, rect, slot, UV rectangle (edges and texel centres),
  rotation, edge rule and trim, and the gutter and mip-safe level count the pages were made
  with.
"""

from __future__ import annotations

import json
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from .pages import Atlas, Entry

__all__ = ["FORMATS", "libgdx_atlas", "texlib_json", "texturepacker_json"]

#: the metadata formats :meth:`Atlas.save` writes, with their file suffix
FORMATS = {"texturepacker": ".json", "libgdx": ".atlas", "texlib": ".texlib.json"}

_PIXEL_FORMAT = {1: "Intensity", 3: "RGB888", 4: "RGBA8888"}


def _unrotated_size(entry: Entry) -> tuple[int, int]:
    return (entry.height, entry.width) if entry.rotated else (entry.width, entry.height)


def texturepacker_json(atlas: Atlas, images: list[str], page: int, version: str) -> str:
    """TexturePacker's JSON hash for page ``page`` (``images``: every page's file name)."""
    frames = {}
    for e in atlas.entries.values():
        if e.page != page:
            continue
        w, h = _unrotated_size(e)
        frames[e.name] = {
            "frame": {"x": e.x, "y": e.y, "w": w, "h": h},
            "rotated": e.rotated,
            "trimmed": e.trimmed,
            "spriteSourceSize": {"x": e.offset[0], "y": e.offset[1], "w": w, "h": h},
            "sourceSize": {"w": e.source_size[0], "h": e.source_size[1]},
            "pivot": {"x": 0.5, "y": 0.5},
        }
    width, height = atlas.sizes[page]
    meta: dict[str, object] = {
        "app": "texlib",
        "version": version,
        "image": images[page],
        "format": _PIXEL_FORMAT[atlas.channels],
        "size": {"w": width, "h": height},
        "scale": "1",
    }
    if len(images) > 1:
        meta["related_multi_packs"] = [
            _json_name(name) for i, name in enumerate(images) if i != page
        ]
    return json.dumps({"frames": frames, "meta": meta}, indent=2) + "\n"


def _json_name(image: str) -> str:
    return image.rsplit(".", 1)[0] + ".json"


def libgdx_atlas(atlas: Atlas, images: list[str]) -> str:
    """The libGDX ``.atlas`` text for every page."""
    repeat = "xy" if all(e.tileable for e in atlas.entries.values()) else "none"
    filters = "MipMapLinearLinear, Linear" if atlas.mip_levels else "Linear, Linear"
    blocks = []
    for page, image in enumerate(images):
        width, height = atlas.sizes[page]
        lines = [
            image,
            f"size: {width}, {height}",
            f"format: {_PIXEL_FORMAT[atlas.channels]}",
            f"filter: {filters}",
            f"repeat: {repeat}",
        ]
        for e in atlas.entries.values():
            if e.page != page:
                continue
            w, h = _unrotated_size(e)
            lines += [e.name, f"  bounds: {e.x}, {e.y}, {w}, {h}"]
            if e.trimmed:
                bottom = e.source_size[1] - e.offset[1] - h
                lines.append(
                    f"  offsets: {e.offset[0]}, {bottom}, {e.source_size[0]}, {e.source_size[1]}"
                )
            if e.rotated:
                lines.append("  rotate: 270")
        blocks.append("\n".join(lines))
    return "\n\n".join(blocks) + "\n"


def texlib_json(atlas: Atlas, images: list[str], version: str) -> str:
    """texlib's own description of the atlas: UV rectangles with and without the half-texel
    inset, slots, gutters and mip-safety."""
    items = {}
    for e in atlas.entries.values():
        size = atlas.sizes[e.page]
        items[e.name] = {
            "page": e.page,
            "rect": [e.x, e.y, e.width, e.height],
            "slot": list(e.slot),
            "uv": [round(v, 9) for v in e.uv(size)],
            "uv_texel_centres": [round(v, 9) for v in e.uv(size, inset=True)],
            "rotated": e.rotated,
            "tileable": e.tileable,
            "trimmed": e.trimmed,
            "offset": list(e.offset),
            "source_size": list(e.source_size),
            "alias_of": e.alias_of,
        }
    document = {
        "format": "texlib-atlas",
        "version": 1,
        "texlib": version,
        "pages": [{"image": image, "size": list(atlas.sizes[i])} for i, image in enumerate(images)],
        "channels": atlas.channels,
        "padding": atlas.padding,
        "gutter": atlas.gutter,
        "mip_levels": atlas.mip_levels,
        "method": atlas.layout.method,
        "occupancy": round(atlas.occupancy, 6),
        "conventions": {
            "origin": "top-left, x right, y down, in texels",
            "rect": "x, y, width, height of the item's texels as stored",
            "uv": "u0, v0, u1, v1 in [0, 1], v down; uv_texel_centres is half a texel in",
            "rotated": "stored turned 90 degrees clockwise",
        },
        "items": items,
    }
    return json.dumps(document, indent=2) + "\n"
