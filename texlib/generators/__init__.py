"""Field generators: lattice noises and their fractal sums, Voronoi cells, sin patterns and
image lookups, bricks."""

from .bricks import bricks
from .fractal import fbm, ridged, turbulence
from .noise import perlin, value_noise, white_noise
from .patterns import bands, marble
from .texture import texture
from .voronoi import VoronoiMetric, VoronoiOutput, voronoi
from .warp import directional_warp, warp

__all__ = [
    "VoronoiMetric",
    "VoronoiOutput",
    "bands",
    "bricks",
    "directional_warp",
    "fbm",
    "marble",
    "perlin",
    "ridged",
    "texture",
    "turbulence",
    "value_noise",
    "voronoi",
    "warp",
    "white_noise",
]
