"""PBR materials: the maps of a metallic-roughness material as fields, rendered together
and saved with the channel packing each engine expects."""

from __future__ import annotations

import os
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .._runtime.context import ContextArg
from .._runtime.validate import check_choice, check_real
from ..errors import ArgumentTypeError, FileError, InvalidArgumentError
from ..graph import ops
from ..graph.field import Field
from ..graph.ops import Stack
from .relief import normal_map

__all__ = ["MAPS", "PRESETS", "Material", "material"]

#: the maps of a material, in the order of :meth:`Material.render`'s dict
MAPS = ("base_color", "normal", "roughness", "metallic", "ao", "height")


def _map(name: str, value: object, channels: int) -> Field:
    field = ops.as_field(value, name)
    if field.channels == 1 and channels == 3:
        field = Stack([field] * 3)  # grey
    if field.channels != channels:
        raise InvalidArgumentError(
            f"{name} must have {channels} channel{'s' if channels > 1 else ''}, "
            f"got {field.channels}"
        )
    return field


@dataclass(frozen=True)
class Material:
    """A metallic-roughness PBR material: each map a field (build with :func:`material`).

    ``base_color`` is linear RGB in [0, 1]; ``normal`` the encoded OpenGL tangent-space
    normal (``0.5 + 0.5 n``, green up the image); ``roughness``, ``metallic`` and ``ao``
    (ambient occlusion, 1 = unoccluded) in [0, 1]; ``height`` in the units the normal was
    derived with (texlib's materials keep it in [0, 1]).
    """

    base_color: Field
    normal: Field
    roughness: Field
    metallic: Field
    ao: Field
    height: Field

    def maps(self) -> dict[str, Field]:
        """The maps as fields, keyed by :data:`MAPS`."""
        return {name: getattr(self, name) for name in MAPS}

    def _split(self) -> tuple[dict[str, Field], dict[str, Field]]:
        """The maps that vary over the texture, and the constant ones."""
        maps = self.maps()
        constant = {k: f for k, f in maps.items() if _constant(f)}
        return {k: f for k, f in maps.items() if k not in constant}, constant

    def render_field(self) -> Field | None:
        """The one field :meth:`render` renders: the maps that vary, their channels side by
        side (None when every map is constant). For :func:`texlib.precompile`."""
        return _side_by_side(self._split()[0])

    def render(
        self,
        shape: tuple[int, int],
        *,
        region: tuple[float, float, float, float] | None = None,
        ctx: ContextArg = None,
    ) -> dict[str, np.ndarray]:
        """Render every map on one pixel grid, in one fused kernel (the maps share their
        work: the height, its gradient, the colour's inputs).

        Parameters
        ----------
        shape, region, ctx
            As in :meth:`texlib.Field.render`.

        Returns
        -------
        dict of str to numpy.ndarray
            float32 arrays keyed by :data:`MAPS`: ``(rows, cols, 3)`` for ``base_color``
            and ``normal``, ``(rows, cols)`` for the others. They are views into one
            interleaved render (copying them out would cost more than the render; use
            ``numpy.ascontiguousarray`` where a contiguous map is needed); maps that do
            not vary are read-only broadcasts of their value.
        """
        varying, constant = self._split()
        out: dict[str, np.ndarray] = {}
        together = _side_by_side(varying)
        if together is not None:
            pixels = together.render(shape, region=region, ctx=ctx)
            out.update(_channels_of(varying, pixels.reshape(*pixels.shape[:2], -1)))
        values = _side_by_side(constant)
        if values is not None:  # the constants: one sample of them all, broadcast
            sampled = values.sample([0.5], [0.5], ctx=ctx).reshape(1, 1, -1)
            full = np.broadcast_to(sampled, (*shape, sampled.shape[-1]))
            out.update(_channels_of(constant, full))
        return {name: out[name] for name in MAPS}

    def save(
        self,
        folder: str | os.PathLike[str],
        shape: tuple[int, int],
        *,
        preset: str = "gltf",
        name: str = "material",
        region: tuple[float, float, float, float] | None = None,
        ctx: ContextArg = None,
    ) -> dict[str, Path]:
        """Render the maps and write them as PNG files with ``preset``'s packing.

        Parameters
        ----------
        folder : str or os.PathLike
            The directory to write into (created, with its parents, if missing).
        shape, region, ctx
            As in :meth:`render`.
        preset : {"gltf", "unreal", "unity", "separate"}
            The packing (see :data:`PRESETS`): glTF 2.0's metallic-roughness maps with AO,
            roughness and metallic in one image (ORM: R, G, B) and OpenGL normals; Unreal's
            the same ORM with DirectX normals; Unity HDRP's mask map (R metallic, G AO, B
            detail mask = 1, A smoothness = 1 - roughness) and OpenGL normals; ``separate``
            one file per map. Colour maps are stored sRGB-encoded (8 bits, labelled
            ``sRGB``), data maps linear (8 bits; the height 16 bits).
        name : str
            The files' stem (letters, digits, ``-``, ``_``).

        Returns
        -------
        dict of str to pathlib.Path
            The files written, keyed by their role (``base_color``, ``normal``, ``orm``,
            ``mask``, ``roughness``, ...).

        Raises
        ------
        texlib.InvalidArgumentError
            For an unknown preset or a name with other characters.
        texlib.FileError
            If ``folder`` exists and is not a directory.
        """
        from .. import io

        check_choice("preset", preset, PRESETS)
        if not isinstance(name, str) or not name or not all(c.isalnum() or c in "-_" for c in name):
            raise InvalidArgumentError(
                f"name must be letters, digits, '-' and '_' (a file stem), got {name!r}"
            )
        target = Path(folder)
        if target.exists() and not target.is_dir():
            raise FileError(f"folder {str(target)!r} exists and is not a directory")
        target.mkdir(parents=True, exist_ok=True)
        maps = self.render(shape, region=region, ctx=ctx)
        files = _pack(maps, preset)
        written = {}
        for role, (suffix, pixels, bits, colorspace) in files.items():
            path = target / _filename(preset, name, suffix)
            written[role] = io.write_image(path, pixels, bits=bits, colorspace=colorspace)
        return written


PRESETS = ("gltf", "unreal", "unity", "separate")

_File = tuple[str, np.ndarray, int, str | None]


def _pack(maps: Mapping[str, np.ndarray], preset: str) -> dict[str, _File]:
    """The files of ``preset``: role -> (suffix, pixels, bits, colorspace)."""
    normal = maps["normal"]
    if preset == "unreal":  # DirectX: green down the image
        normal = normal.copy()
        normal[..., 1] = 1.0 - normal[..., 1]
    files: dict[str, _File] = {
        "base_color": ("base_color", maps["base_color"], 8, "linear"),
        "normal": ("normal", normal, 8, None),
        "height": ("height", maps["height"], 16, None),
    }
    if preset in ("gltf", "unreal"):
        orm = np.stack([maps["ao"], maps["roughness"], maps["metallic"]], axis=-1)
        files["orm"] = ("orm", orm, 8, None)
    elif preset == "unity":
        ones = np.ones_like(maps["ao"])
        mask = np.stack([maps["metallic"], maps["ao"], ones, 1.0 - maps["roughness"]], axis=-1)
        files["mask"] = ("mask", mask, 8, None)
    else:
        for role in ("roughness", "metallic", "ao"):
            files[role] = (role, maps[role], 8, None)
    return files


_NAMES = {
    "gltf": "{name}_{suffix}.png",
    "unreal": "T_{name}_{code}.png",
    "unity": "{name}_{code}.png",
    "separate": "{name}_{suffix}.png",
}
_CODES = {
    "unreal": {"base_color": "BC", "normal": "N", "orm": "ORM", "height": "H"},
    "unity": {"base_color": "BaseMap", "normal": "Normal", "mask": "MaskMap", "height": "Height"},
}


def _filename(preset: str, name: str, suffix: str) -> str:
    code = _CODES.get(preset, {}).get(suffix, suffix)
    return _NAMES[preset].format(name=name, suffix=suffix, code=code)


def _side_by_side(maps: Mapping[str, Field]) -> Field | None:
    """The maps' channels side by side in one field (None for no maps)."""
    return Stack(list(maps.values())) if maps else None


def _channels_of(maps: Mapping[str, Field], pixels: np.ndarray) -> dict[str, np.ndarray]:
    """Each map's channels of ``(rows, cols, channels)`` pixels laid out as
    :func:`_side_by_side` stacks them (views; 1-channel maps as ``(rows, cols)``)."""
    out, first = {}, 0
    for name, field in maps.items():
        part = pixels[..., first : first + field.channels]
        out[name] = part[..., 0] if field.channels == 1 else part
        first += field.channels
    return out


def _constant(field: Field) -> bool:
    """Whether ``field`` reads no coordinate (a constant, rendered by one sample)."""
    from ..graph.codegen import topo_order
    from ..graph.ops import Coord

    return not any(isinstance(node, Coord) for node in topo_order(field))


def material(
    *,
    base_color: object,
    height: object,
    roughness: object = 0.5,
    metallic: object = 0.0,
    normal: object = None,
    ao: object = None,
    normal_strength: float = 1.0,
) -> Material:
    """A metallic-roughness PBR material from fields, numbers or colours.

    Parameters
    ----------
    base_color : Field, colour or float
        Linear RGB albedo in [0, 1] (a 1-channel field is grey).
    height : Field or float
        1 channel: the relief, in [0, 1] by convention.
    roughness, metallic : Field or float
        1 channel each, in [0, 1] (defaults 0.5 and 0).
    normal : Field, optional
        An encoded OpenGL normal map (3 channels); default
        ``normal_map(height, normal_strength)`` by exact derivatives.
    ao : Field or float, optional
        Ambient occlusion in [0, 1]; default 1 (none).
    normal_strength : float
        The relief's height per texture unit for the derived normal (>= 0).

    Returns
    -------
    Material

    Raises
    ------
    texlib.ArgumentTypeError, texlib.InvalidArgumentError
        For a map with the wrong channel count or type, or a negative strength.

    Examples
    --------
    >>> import texlib as tl
    >>> h = tl.fbm(tl.perlin(scale=4, seed=1, tileable=True), octaves=4) * 0.5 + 0.5
    >>> mat = tl.material(base_color=tl.ramp(h, [(0, "#3a2a1a"), (1, "#c8b08a")]), height=h)
    >>> maps = mat.render((64, 64))
    >>> sorted(maps), maps["normal"].shape
    (['ao', 'base_color', 'height', 'metallic', 'normal', 'roughness'], (64, 64, 3))
    """
    strength = check_real("normal_strength", normal_strength, low=0)
    height_field = _map("height", height, 1)
    if normal is None:
        normal_field = normal_map(height_field, strength)
    elif isinstance(normal, Field):
        normal_field = _map("normal", normal, 3)
    else:
        raise ArgumentTypeError(f"normal must be a Field or None, got {type(normal).__name__}")
    return Material(
        base_color=_map("base_color", base_color, 3),
        normal=normal_field,
        roughness=_map("roughness", roughness, 1),
        metallic=_map("metallic", metallic, 1),
        ao=_map("ao", 1.0 if ao is None else ao, 1),
        height=height_field,
    )
