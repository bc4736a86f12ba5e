"""Shading triangle meshes through the scanline kernels: flat, Gouraud and Phong, with a
z-buffer.

The lecture notes' three methods (docs/lighting.md, "Mesh shading"):

- flat: one normal per triangle (``n = P0P1 x P0P2``), one intensity per triangle;
- Gouraud: vertex normals (given, or the average of the adjacent faces' unit normals),
  intensities lit at the vertices and interpolated along edges and spans
  (:func:`texlib.fill_triangles`);
- Phong: the normals themselves interpolated along edges and spans, renormalised at each
  pixel (``n_W = ((1 - t) n_U + t n_V) / |(1 - t) n_U + t n_V|``) and lit there.

The camera is orthographic, looking down -z: scene ``(x, y)`` in
``[-extent, extent]^2`` fills the canvas (y up), and depth is ``-z``. Triangles resolve by
depth (the raster kernel's z-buffer), and pixels share edges by the fill's top-left rule.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from .._runtime.context import ContextArg
from .._runtime.validate import check_choice, check_real, check_shape
from ..errors import ArgumentTypeError, InvalidArgumentError
from ..raster.triangles import check_triangles, fill_triangles
from .model import MODELS, incidence, intensity
from .shading import NUMBERS
from .sources import Light

__all__ = ["MESH_MODES", "Surface", "light_at", "shade_mesh", "vertex_normals"]

MESH_MODES = ("flat", "gouraud", "phong")


def _unit_rows(v: np.ndarray) -> np.ndarray:
    length = np.linalg.norm(v, axis=-1, keepdims=True)
    unit: np.ndarray = v / np.where(length > 0, length, 1.0)
    return unit


def vertex_normals(vertices: np.ndarray, triangles: np.ndarray) -> np.ndarray:
    """Unit vertex normals: the average of the adjacent faces' unit normals
    (``P0P1 x P0P2``, so counter-clockwise triangles face the viewer)."""
    p = vertices[triangles]
    faces = _unit_rows(np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]))
    total = np.zeros_like(vertices)
    for k in range(3):
        np.add.at(total, triangles[:, k], faces)
    return _unit_rows(total)


@dataclass(frozen=True)
class Surface:
    """The mesh's uniform material for the illumination model."""

    ambient: float  #: Ir (times diffuse: Pr = Pd)
    diffuse: np.ndarray  #: Pd, RGB
    specular: float  #: Ks
    shininess: float  #: n
    model: str  #: "phong" or "blinn"


def light_at(
    normals: np.ndarray, positions: np.ndarray, lights: Sequence[Light], surface: Surface
) -> np.ndarray:
    """The model at each row's unit normal and position, viewed from +z: (N, 3) RGB."""
    ambient, diffuse = surface.ambient, surface.diffuse
    n = [normals[:, k] for k in range(3)]
    view = [np.zeros(len(normals)), np.zeros(len(normals)), np.ones(len(normals))]
    total = np.broadcast_to(ambient * diffuse, normals.shape).astype(np.float64)
    p = [positions[:, k] for k in range(3)]
    for light in lights:
        towards, attenuation, _ = incidence(NUMBERS, light, p)
        per = [
            intensity(
                NUMBERS,
                n,
                towards,
                view,
                diffuse=diffuse[c],
                specular=surface.specular,
                shininess=surface.shininess,
                model=surface.model,
            )
            for c in range(3)
        ]
        total = total + np.stack(per, axis=-1) * (
            np.asarray(attenuation)[..., None] * np.asarray(light.color)
        )
    return total


def shade_mesh(
    shape: tuple[int, int],
    vertices: np.typing.ArrayLike,
    triangles: np.typing.ArrayLike,
    normals: np.typing.ArrayLike | None = None,
    *,
    lights: Sequence[Light],
    mode: str = "phong",
    extent: float = 1.0,
    ambient: float = 0.1,
    diffuse: Sequence[float] | float = 0.8,
    specular: float = 0.3,
    shininess: float = 20.0,
    model: str = "phong",
    background: Sequence[float] | float = 0.0,
    ctx: ContextArg = None,
) -> np.ndarray:
    """Render a lit triangle mesh by flat, Gouraud or Phong shading.

    Parameters
    ----------
    shape : (int, int)
        ``(rows, cols)`` of the image.
    vertices : array_like, shape (V, 3)
        Scene positions (x right, y up, z towards the viewer).
    triangles : array_like of int, shape (T, 3)
        Vertex indices; ``P0P1 x P0P2`` is a face's outward normal.
    normals : array_like, shape (V, 3), optional
        Vertex normals for Gouraud and Phong; default :func:`vertex_normals`.
    lights : sequence of Light
    mode : {"flat", "gouraud", "phong"}
    extent : float
        Half the side of the square of scene ``(x, y)`` the canvas shows (> 0).
    ambient, diffuse, specular, shininess, model
        The illumination model's ``Ir Pr`` (ambient times ``diffuse``), ``Pd`` (a number
        or an RGB colour), ``Ks``, ``n`` and ``"phong"`` or ``"blinn"``.
    background : float or RGB
        Where no triangle is.

    Returns
    -------
    numpy.ndarray
        ``(rows, cols, 3)`` float32 linear intensity.
    """
    rows, cols = check_shape("shape", shape)
    check_choice("mode", mode, MESH_MODES)
    check_choice("model", model, MODELS)
    extent = check_real("extent", extent, low=0, low_open=True)
    for name, value in (("ambient", ambient), ("specular", specular), ("shininess", shininess)):
        check_real(name, value, low=0)
    if isinstance(lights, Light) or not all(isinstance(light, Light) for light in lights):
        raise ArgumentTypeError("lights must be a sequence of texlib.light lights")
    v = np.asarray(vertices, dtype=np.float64)
    if v.ndim != 2 or v.shape[1] != 3 or not np.isfinite(v).all():
        raise InvalidArgumentError(f"vertices must be a finite (V, 3) array, got shape {v.shape}")
    t = check_triangles(triangles, len(v))
    pd = np.broadcast_to(np.asarray(diffuse, dtype=np.float64), (3,))
    n = vertex_normals(v, t) if normals is None else _unit_rows(np.asarray(normals, float))
    if n.shape != v.shape:
        raise InvalidArgumentError(f"normals must have the vertices' shape {v.shape}")
    lit = Surface(float(ambient), pd, float(specular), float(shininess), model)
    # the canvas: pixel centres (c + 0.5, r + 0.5) show scene (x, y) in [-extent, extent]^2
    xy = np.stack(
        [(v[:, 0] / extent + 1) * 0.5 * cols, (1 - v[:, 1] / extent) * 0.5 * rows], axis=1
    )
    depth = -v[:, 2]
    zbuffer = np.full((rows, cols), np.inf, np.float32)
    if mode == "flat":
        p = v[t]
        faces = _unit_rows(np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]))
        colour = light_at(faces, p.mean(axis=1), lights, lit)
        corners = t.reshape(-1)
        image = fill_triangles(
            (rows, cols),
            xy[corners],
            np.arange(len(corners)).reshape(-1, 3),
            np.repeat(colour, 3, axis=0),
            depth=depth[corners],
            zbuffer=zbuffer,
            ctx=ctx,
        )
    elif mode == "gouraud":
        colour = light_at(n, v, lights, lit)
        image = fill_triangles((rows, cols), xy, t, colour, depth=depth, zbuffer=zbuffer, ctx=ctx)
    else:
        # normals and positions interpolated over the same ownership and depths, then lit
        normal_image = fill_triangles((rows, cols), xy, t, n, depth=depth, zbuffer=zbuffer, ctx=ctx)
        position_image = fill_triangles(
            (rows, cols), xy, t, v, depth=depth, zbuffer=np.full_like(zbuffer, np.inf), ctx=ctx
        )
        covered = np.isfinite(zbuffer)
        pixels = light_at(
            _unit_rows(normal_image[covered].astype(np.float64)),
            position_image[covered].astype(np.float64),
            lights,
            lit,
        )
        image = np.zeros((rows, cols, 3), np.float32)
        image[covered] = pixels
    out = np.empty((rows, cols, 3), np.float32)
    out[...] = np.broadcast_to(np.asarray(background, np.float32), (3,))
    covered = np.isfinite(zbuffer)
    out[covered] = image[covered]
    return out
