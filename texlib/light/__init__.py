"""Lights and shading: the lecture notes' illumination model (ambient, Lambert, Phong or
Blinn specular, attenuation), as graph nodes and in float64, and their shadow test."""

from .mesh import MESH_MODES, shade_mesh, vertex_normals
from .model import MODELS
from .rays import ray_sphere
from .shading import shade, shade_point
from .sources import Light, directional, point

__all__ = [
    "MESH_MODES",
    "MODELS",
    "Light",
    "directional",
    "point",
    "ray_sphere",
    "shade",
    "shade_mesh",
    "shade_point",
    "vertex_normals",
]
