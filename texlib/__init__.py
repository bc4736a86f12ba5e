"""texlib: procedural textures and raster work as fused OpenCL kernels.

Fields (lazy textures) are composed from coordinates, numbers, generators and arithmetic;
rendering turns what an output depends on into one OpenCL kernel that runs on PoCL (the CPU
device installed from PyPI) or any other OpenCL device.

>>> import texlib as tl
>>> x, y = tl.coords()
>>> marble = (1 + tl.sin(50 * (x + tl.perlin(scale=5, seed=7)) / 2)) / 2
>>> marble.render((64, 64)).shape
(64, 64)
"""

from __future__ import annotations

from . import atlas, filters, io, light, mapping, materials, raster, resample
from ._runtime.context import clear_caches
from .colour import (
    blend,
    curve,
    hsv_adjust,
    hsv_to_rgb,
    levels,
    linear_to_srgb,
    normalize,
    ramp,
    remap,
    rgb_to_hsv,
    srgb_to_linear,
)
from .errors import (
    AllocationError,
    ArgumentTypeError,
    DeviceError,
    FileError,
    GraphError,
    InvalidArgumentError,
    KernelBuildError,
    MissingFileError,
    TexlibError,
)
from .generators import (
    bands,
    bricks,
    directional_warp,
    fbm,
    marble,
    perlin,
    ridged,
    texture,
    turbulence,
    value_noise,
    voronoi,
    warp,
    white_noise,
)
from .graph import (
    Field,
    abs,  # noqa: F401 (tl.abs, kept out of __all__: a star import must not shadow abs)
    acos,
    asin,
    atan,
    atan2,
    clamp,
    coords,
    cos,
    exp,
    floor,
    fract,
    log,
    maximum,
    minimum,
    mix,
    precompile,
    select,
    show_source,
    sin,
    smoothstep,
    split,
    sqrt,
    stack,
    step,
    tan,
    where,
)
from .graph.bounds import bounds
from .graph.derivatives import gradient
from .image import (
    Border,
    box,
    gaussian,
    laplacian,
    median,
    mipmaps,
    planar_uv,
    resize_bilinear,
    sample_bilinear,
    sharpen,
    sobel,
)
from .light import shade, shade_mesh
from .preview import preview
from .raster import fill_polygon, fill_triangles, seed_fill
from .surface import ambient_occlusion, curvature, normal_map
from .surface.material import Material, material

# tl.map.spherical, ...; kept out of __all__: a star import must not shadow map
map = mapping

__version__ = "0.1.0"

__all__ = [
    "AllocationError",
    "ArgumentTypeError",
    "Border",
    "DeviceError",
    "Field",
    "FileError",
    "GraphError",
    "InvalidArgumentError",
    "KernelBuildError",
    "Material",
    "MissingFileError",
    "TexlibError",
    "acos",
    "ambient_occlusion",
    "asin",
    "atan",
    "atan2",
    "atlas",
    "bands",
    "blend",
    "bounds",
    "box",
    "bricks",
    "clamp",
    "clear_caches",
    "coords",
    "cos",
    "curvature",
    "curve",
    "directional_warp",
    "exp",
    "fbm",
    "fill_polygon",
    "fill_triangles",
    "filters",
    "floor",
    "fract",
    "gaussian",
    "gradient",
    "hsv_adjust",
    "hsv_to_rgb",
    "io",
    "laplacian",
    "levels",
    "light",
    "linear_to_srgb",
    "log",
    "mapping",
    "marble",
    "material",
    "materials",
    "maximum",
    "median",
    "minimum",
    "mipmaps",
    "mix",
    "normal_map",
    "normalize",
    "perlin",
    "planar_uv",
    "precompile",
    "preview",
    "ramp",
    "raster",
    "remap",
    "resample",
    "resize_bilinear",
    "rgb_to_hsv",
    "ridged",
    "sample_bilinear",
    "seed_fill",
    "select",
    "shade",
    "shade_mesh",
    "sharpen",
    "show_source",
    "sin",
    "smoothstep",
    "sobel",
    "split",
    "sqrt",
    "srgb_to_linear",
    "stack",
    "step",
    "tan",
    "texture",
    "turbulence",
    "value_noise",
    "voronoi",
    "warp",
    "where",
    "white_noise",
]
