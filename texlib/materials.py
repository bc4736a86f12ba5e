"""A library of tileable, parameterised PBR materials, each a function returning a
:class:`~texlib.surface.material.Material`.

>>> import texlib as tl
>>> sorted(tl.materials.LIBRARY)
['brick_wall', 'clouds', 'cobblestone', 'granite', 'marble', 'rock', 'rust', 'wood']
>>> maps = tl.materials.marble(seed=3).render((32, 32))
>>> maps["base_color"].shape, maps["normal"].shape
((32, 32, 3), (32, 32, 3))

Every material tiles over the unit square (its generators are tileable with integer scales
and lacunarities), keeps its height in [0, 1] and derives its normal from the height by
exact derivatives. Colours are given as sRGB hex strings, the way designers pick them, and
converted to the linear values a material holds. ``scale`` is how many times the pattern's
largest feature repeats across the tile (an integer, so the tile stays seamless).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence

from ._runtime.validate import check_int, check_real
from .colour import ramp
from .errors import InvalidArgumentError
from .generators import bricks, fbm, perlin, ridged, turbulence, voronoi, warp
from .generators.lattice import check_seed
from .graph import ops
from .graph.field import Field
from .surface.material import Material, material

__all__ = [
    "LIBRARY",
    "brick_wall",
    "clouds",
    "cobblestone",
    "granite",
    "marble",
    "rock",
    "rust",
    "wood",
]

Stops = Sequence[tuple[float, str]]


def linear_colour(hex_colour: str) -> tuple[float, float, float]:
    """An sRGB ``"#rrggbb"`` (or ``"#rgb"``) as linear RGB (IEC 61966-2-1 decoding)."""
    channels = ops.colour_channels(hex_colour) if isinstance(hex_colour, str) else None
    if channels is None or len(channels) != 3:
        raise InvalidArgumentError(f"a colour must be '#rrggbb', got {hex_colour!r}")
    r, g, b = (c / 12.92 if c <= 0.04045 else ((c + 0.055) / 1.055) ** 2.4 for c in channels)
    return r, g, b


def _offset_seed(seed: int, k: int) -> int:
    """Another seed for a material's k-th noise (modulo 2**32, like every seed)."""
    return (seed + k) % 2**32


def _gradient_map(t: Field, stops: Stops, interp: str = "linear") -> Field:
    return ramp(t, [(p, linear_colour(c)) for p, c in stops], interp=interp)


def _scale(value: object) -> int:
    return check_int("scale", value, low=1, high=4096)


def _unit(t: Field) -> Field:
    """A signed noise in [-1, 1] as [0, 1]."""
    return t * 0.5 + 0.5


def _noise(scale: int, seed: int, octaves: int, *, at: tuple[Field, Field] | None = None) -> Field:
    """Tileable Perlin fBm, signed, in [-1, 1]."""
    return fbm(perlin(scale=scale, seed=seed, tileable=True, at=at), octaves=octaves)


def marble(
    *,
    seed: int = 0,
    scale: int = 2,
    veins: int = 3,
    turbulence_amount: float = 0.6,
    colours: Stops = ((0.0, "#f4f1ea"), (0.55, "#d9d4cb"), (0.85, "#8c8a86"), (1.0, "#3b3a3a")),
    roughness: float = 0.15,
) -> Material:
    """Polished marble: sine veins bent by turbulence (the lecture notes' marbling).

    ``veins``: vein bands across the tile (an integer >= 1); ``turbulence_amount``: how
    far the veins wander, in bands (>= 0); ``colours``: a gradient from the stone (0) to
    the darkest vein (1); ``roughness`` in [0, 1].
    """
    seed, scale = check_seed(seed), _scale(scale)
    veins = check_int("veins", veins, low=1, high=4096)
    amount = check_real("turbulence_amount", turbulence_amount, low=0)
    x, y = ops.coords()
    bend = turbulence(perlin(scale=scale, seed=seed, tileable=True), octaves=6)
    phase = 2 * math.pi * (veins * (x + y) + amount * veins * bend)
    vein = (1 - ops.abs(ops.sin(phase))) ** 6  # thin dark veins where the sine crosses 0
    height = 1 - 0.15 * vein
    return material(
        base_color=_gradient_map(vein, colours),
        height=height,
        roughness=check_real("roughness", roughness, low=0, high=1) + 0.1 * vein,
        normal_strength=0.02,
    )


def wood(
    *,
    seed: int = 0,
    rings: int = 12,
    grain: float = 0.35,
    colours: Stops = ((0.0, "#8a5a2b"), (0.6, "#6b3f1d"), (1.0, "#3e220f")),
) -> Material:
    """Planks of wood: growth rings along the grain (x), wobbled by noise, with fine fibres.

    ``rings``: rings across the tile (an integer >= 1); ``grain``: the fibres' strength in
    [0, 1]; ``colours``: early wood (0) to late wood (1).
    """
    seed = check_seed(seed)
    rings = check_int("rings", rings, low=1, high=4096)
    grain = check_real("grain", grain, low=0, high=1)
    x, y = ops.coords()
    wobble = _noise(2, seed, 4)
    ring = ops.fract(rings * y + 1.5 * wobble)
    late = ops.smoothstep(0.55, 0.95, ring)
    # fibres: noise stretched 16 times along the grain (x); 16y keeps the period
    fibres = _unit(perlin(scale=4, seed=_offset_seed(seed, 1), tileable=True, at=(x, 16 * y)))
    t = ops.clamp(late + grain * (fibres - 0.5), 0.0, 1.0)
    return material(
        base_color=_gradient_map(t, colours),
        height=1 - 0.5 * late - 0.2 * grain * fibres,
        roughness=0.55 + 0.2 * late,
        normal_strength=0.01,
    )


def granite(
    *,
    seed: int = 0,
    scale: int = 48,
    colours: Stops = (
        (0.0, "#2b2b2e"),
        (0.45, "#6f6a66"),
        (0.7, "#b9b1a8"),
        (0.9, "#e6e0d8"),
        (1.0, "#1a1716"),
    ),
) -> Material:
    """Granite: crystals (Voronoi cells of random shade) over a mottled ground, polished flat
    (each crystal a step of relief).

    ``scale``: crystals across the tile (an integer >= 1); ``colours``: shades picked per
    crystal, constant within each.
    """
    seed, scale = check_seed(seed), _scale(scale)
    crystal = voronoi(scale=scale, seed=seed, tileable=True, output="cell_value")
    mottle = _unit(_noise(8, _offset_seed(seed, 1), 5))
    t = ops.clamp(0.7 * crystal + 0.5 * (mottle - 0.5) + 0.15, 0.0, 0.999)
    height = 0.6 + 0.3 * mottle + 0.1 * crystal  # crystals stand a little proud
    return material(
        base_color=_gradient_map(t, colours, interp="constant"),
        height=height,
        roughness=0.35 + 0.3 * mottle,
        normal_strength=0.01,
    )


def brick_wall(
    *,
    seed: int = 0,
    rows: int = 8,
    cols: int = 4,
    mortar: float = 0.012,
    brick_colours: Stops = ((0.0, "#7a2e1d"), (0.5, "#9c3f27"), (1.0, "#b5613e")),
    mortar_colour: str = "#bdb5a6",
) -> Material:
    """A running-bond brick wall: bevelled bricks of varied shade, grimy, in sunken mortar.

    ``rows``, ``cols``: bricks across the tile (``rows`` even keeps the bond tileable);
    ``mortar``: joint width in texture units (>= 0).
    """
    seed = check_seed(seed)
    mortar = check_real("mortar", mortar, low=0)
    mask = bricks(rows, cols, mortar=mortar, bevel=mortar, seed=seed, output="mask")
    shade = bricks(rows, cols, mortar=mortar, seed=seed, output="tile_value")
    grime = _unit(_noise(8, _offset_seed(seed, 1), 5))
    t = ops.clamp(0.7 * shade + 0.6 * (grime - 0.5) + 0.15, 0.0, 1.0)
    brick = _gradient_map(t, brick_colours)
    colour = ops.mix(ops.as_field(linear_colour(mortar_colour)), brick, mask)
    height = 0.55 * mask + 0.1 * mask * grime + 0.05 * grime
    return material(
        base_color=colour,
        height=height,
        roughness=ops.mix(0.95, 0.75, mask),
        normal_strength=0.01,
    )


def cobblestone(
    *,
    seed: int = 0,
    scale: int = 6,
    colours: Stops = ((0.0, "#4a4744"), (0.5, "#6e6a64"), (1.0, "#8f8a80")),
    gap_colour: str = "#2a241d",
) -> Material:
    """Cobblestones: rounded Voronoi stones of random shade, dark earth in the gaps.

    ``scale``: stones across the tile (an integer >= 1).
    """
    seed, scale = check_seed(seed), _scale(scale)
    # F2 - F1: 0 on the borders between stones, rising towards their middles
    edge = voronoi(scale=scale, seed=seed, tileable=True, output="f2-f1")
    shade = voronoi(scale=scale, seed=seed, tileable=True, output="cell_value")
    dome = ops.smoothstep(0.0, 0.6, edge)  # 0 in the gaps, 1 in the middle of a stone
    grain = _unit(_noise(scale * 8, _offset_seed(seed, 1), 4))
    stone = _gradient_map(ops.clamp(0.6 * shade + 0.5 * (grain - 0.5) + 0.2, 0.0, 1.0), colours)
    gap = ops.as_field(linear_colour(gap_colour))
    colour = ops.mix(gap, stone, ops.smoothstep(0.0, 0.12, edge))
    return material(
        base_color=colour,
        height=ops.sqrt(dome) * (0.9 + 0.1 * grain),
        roughness=0.6 + 0.3 * (1 - dome),
        normal_strength=0.012,
    )


def clouds(
    *,
    seed: int = 0,
    scale: int = 3,
    cover: float = 0.5,
    sky: str = "#3f7fd0",
    cloud: str = "#ffffff",
) -> Material:
    """A cloudy sky: fBm cloud cover over blue.

    ``cover`` in [0, 1]: the share of the sky the clouds hide, about.
    """
    seed, scale = check_seed(seed), _scale(scale)
    cover = check_real("cover", cover, low=0, high=1)
    density = _unit(_noise(scale, seed, 8))
    amount = ops.smoothstep(1.0 - cover - 0.15, 1.0 - cover + 0.25, density)
    colour = ops.mix(ops.as_field(linear_colour(sky)), ops.as_field(linear_colour(cloud)), amount)
    return material(base_color=colour, height=amount, roughness=1.0, normal_strength=0.005)


def rock(
    *,
    seed: int = 0,
    scale: int = 3,
    colours: Stops = (
        (0.0, "#3b332b"),
        (0.35, "#5e564c"),
        (0.7, "#8d8478"),
        (1.0, "#c9c2b6"),
    ),
) -> Material:
    """Rock, or terrain from above: warped ridged noise, lighter on the heights.

    ``scale``: ridges across the tile (an integer >= 1).
    """
    seed, scale = check_seed(seed), _scale(scale)
    flow = ops.stack(_noise(2, _offset_seed(seed, 1), 3), _noise(2, _offset_seed(seed, 2), 3))
    ridges = ridged(perlin(scale=scale, seed=seed, tileable=True), octaves=7)
    height = warp(ridges, flow, 0.08)
    detail = _unit(_noise(scale * 8, _offset_seed(seed, 3), 3))
    return material(
        base_color=_gradient_map(ops.clamp(height + 0.2 * (detail - 0.5), 0.0, 1.0), colours),
        height=height,
        roughness=0.85 - 0.2 * height,
        normal_strength=0.02,
    )


def rust(
    *,
    seed: int = 0,
    scale: int = 4,
    amount: float = 0.5,
    metal: str = "#a8abb0",
    colours: Stops = ((0.0, "#8a3b12"), (0.5, "#6b2a0c"), (1.0, "#b0581f")),
) -> Material:
    """Rusted steel: bare metal (metallic, smooth) eaten by rust patches (rough, raised).

    ``amount`` in [0, 1]: the share of the surface rusted, about.
    """
    seed, scale = check_seed(seed), _scale(scale)
    amount = check_real("amount", amount, low=0, high=1)
    patches = _unit(_noise(scale, seed, 7))
    rusted = ops.smoothstep(1.0 - amount - 0.05, 1.0 - amount + 0.05, patches)
    flakes = _unit(_noise(scale * 16, _offset_seed(seed, 1), 3))
    colour = ops.mix(ops.as_field(linear_colour(metal)), _gradient_map(flakes, colours), rusted)
    return material(
        base_color=colour,
        height=0.3 + 0.4 * rusted + 0.1 * rusted * flakes,
        roughness=ops.mix(0.25, 0.9, rusted),
        metallic=1.0 - rusted,
        normal_strength=0.01,
    )


#: every material of the library by name
LIBRARY: dict[str, Callable[..., Material]] = {
    "brick_wall": brick_wall,
    "clouds": clouds,
    "cobblestone": cobblestone,
    "granite": granite,
    "marble": marble,
    "rock": rock,
    "rust": rust,
    "wood": wood,
}
