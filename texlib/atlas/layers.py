"""Texture arrays: items of one size as the layers of one array, the alternative to packing.

A texture array needs no gutters (each layer is sampled on its own, with its own wrap mode
and mip chain), so nothing bleeds and nothing is wasted; the price is that every item has
the same size.
"""

from __future__ import annotations

import json
import os
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import InvalidArgumentError
from .items import load_items

__all__ = ["TextureArray", "texture_array"]


@dataclass(frozen=True)
class TextureArray:
    """``layers[i]`` is the item ``names[i]`` (names sorted), float32 ``(layers, rows,
    cols[, channels])``."""

    names: tuple[str, ...]
    layers: np.ndarray

    def layer(self, name: str) -> int:
        """The layer index of ``name``."""
        if name not in self.names:
            raise InvalidArgumentError(f"no layer named {name!r}; layers: {list(self.names)}")
        return self.names.index(name)

    def save(self, prefix: str | os.PathLike[str], *, bits: int | None = None) -> list[str]:
        """Write the layers top to bottom as one PNG strip ``prefix.png`` (rows x layers
        tall: the layout engines import as a texture array or flipbook) and
        ``prefix.texlib.json`` naming each layer; atomically, metadata last."""
        from ..io import write_image

        base = Path(prefix)
        base.parent.mkdir(parents=True, exist_ok=True)
        n, rows = self.layers.shape[:2]
        strip = self.layers.reshape(n * rows, *self.layers.shape[2:])
        image = write_image(base.with_name(base.name + ".png"), strip, bits=bits)
        meta = {
            "format": "texlib-texture-array",
            "version": 1,
            "image": image.name,
            "layer_size": [int(self.layers.shape[2]), int(rows)],
            "layers": list(self.names),
        }
        path = base.with_name(base.name + ".texlib.json")
        tmp = path.with_name(f".{path.name}.tmp")
        tmp.write_text(json.dumps(meta, indent=2) + "\n", encoding="utf-8")
        os.replace(tmp, path)
        return [str(image), str(path)]


def texture_array(items: Mapping[str, object]) -> TextureArray:
    """Stack ``items`` (as :func:`texlib.atlas.pack` takes them, all the same size) as the
    layers of one array; fields render straight into their layer.

    Raises
    ------
    ValueError
        If the items differ in size (naming two that do), or as :func:`pack` for bad
        items.

    Examples
    --------
    >>> import numpy as np, texlib as tl
    >>> arr = tl.atlas.texture_array({"b": np.zeros((4, 4)), "a": np.ones((4, 4, 3))})
    >>> arr.names, arr.layers.shape
    (('a', 'b'), (2, 4, 4, 3))
    """
    sources = load_items(items, trim=False, alias=False)
    first = sources[0]
    for s in sources[1:]:
        if s.shape != first.shape:
            raise InvalidArgumentError(
                f"texture array layers must share one size: items[{first.name!r}] is "
                f"{first.shape}, items[{s.name!r}] is {s.shape}"
            )
    channels = max(s.channels for s in sources)
    layers = np.zeros((len(sources), *first.shape, channels), np.float32)
    for layer, s in zip(layers, sources, strict=True):
        if s.field is not None and s.channels == channels:
            s.field.render(s.shape, out=layer[..., 0] if channels == 1 else layer)
        else:
            layer[...] = s.texels(channels)
    if channels == 1:
        layers = layers[..., 0]
    return TextureArray(tuple(s.name for s in sources), np.ascontiguousarray(layers))
