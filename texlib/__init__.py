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

from . import io
from .errors import DeviceError, KernelBuildError, TexlibError
from .field import (
    Field,
    abs,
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
    show_source,
    sin,
    smoothstep,
    sqrt,
    stack,
    tan,
)
from .noise import fbm, perlin, ridged, turbulence, value_noise, white_noise
from .patterns import bands, marble
from .texture import texture
from .voronoi import voronoi

__version__ = "0.1.0"

__all__ = [
    "DeviceError",
    "Field",
    "KernelBuildError",
    "TexlibError",
    "abs",
    "bands",
    "clamp",
    "coords",
    "cos",
    "exp",
    "fbm",
    "floor",
    "fract",
    "io",
    "log",
    "marble",
    "maximum",
    "minimum",
    "mix",
    "perlin",
    "ridged",
    "show_source",
    "sin",
    "smoothstep",
    "sqrt",
    "stack",
    "tan",
    "texture",
    "turbulence",
    "value_noise",
    "voronoi",
    "white_noise",
]
