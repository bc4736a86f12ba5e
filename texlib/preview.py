"""Lit previews: a material (or a colour field) on a sphere over a ground plane, or on the
plane alone, by ray casting each pixel through the field graph.

The lecture notes' ray casting: one primary ray per pixel from the camera, its first hit
(the sphere by :mod:`texlib.light.rays`' cancellation-free quadratic, the ground plane
``y = -1`` by one division), and the illumination model (:func:`texlib.shade`) there. The
sphere is mapped spherically (:func:`texlib.map.spherical`), the plane planarly; the
material's normal map perturbs the surface normal in the tangent frame of the mapping
(``T`` along increasing ``u``, ``B`` up the texture, ``N`` out of the surface). Shadows: the
ground asks, per pixel and light, whether the ray towards the light meets the sphere.

Shading from the material: diffuse ``Pd = base (1 - metallic)``; a normalised Blinn
highlight ``Ks = F0 (n + 8) / (8 pi)``, ``n = 2 / alpha^2 - 2``, ``alpha = roughness^2``,
``F0 = mix(0.04, base, metallic)``; ambient ``0.2 ao base``.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from ._runtime.context import ContextArg
from ._runtime.validate import check_choice, check_int
from .errors import ArgumentTypeError
from .graph import ops
from .graph.field import Field
from .graph.ops import Stack
from .graph.substitute import at_coordinates
from .light.model import dot, incidence
from .light.rays import sphere_terms
from .light.shading import FIELDS, shade
from .light.sources import Light, directional
from .mapping import cylindrical, planar, spherical
from .surface.material import Material, material

__all__ = ["CAMERAS", "SHAPES", "preview", "preview_field"]

SHAPES = ("sphere", "cube", "cylinder", "plane")
_EYE = (0.0, 1.2, 4.4)
_TARGET = (0.0, -0.2, 0.0)
_FOV = math.radians(34.0)
_GROUND = -1.0
_GROUND_EXTENT = 6.0


def _default_lights() -> list[Light]:
    return [
        directional((-0.6, 1.0, 0.8), intensity=2.6, color=(1.0, 0.96, 0.9)),
        directional((0.8, 0.3, -0.2), intensity=0.5, color=(0.7, 0.8, 1.0)),
    ]


def _cross(a: Sequence[float], b: Sequence[float]) -> tuple[float, float, float]:
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def _unit(v: Sequence[float]) -> tuple[float, float, float]:
    length = math.sqrt(sum(c * c for c in v))
    return (v[0] / length, v[1] / length, v[2] / length)


#: how much wider than the sphere's the view of each scene is (the cube's corners and the
#: cylinder's rim reach further out)
_ZOOM = {"sphere": 1.0, "plane": 1.0, "cube": 1.3, "cylinder": 1.2}


CAMERAS = ("perspective", "orthographic")


def _camera_ray(
    zoom: float = 1.0, camera: str = "perspective"
) -> tuple[list[Field | float], list[Field | float]]:
    """Each pixel's ray origin and direction over the unit square: from the eye through the
    pixel (perspective), or parallel to the view axis from the pixel's place on a plane
    through the eye (orthographic, as wide at the target as the perspective view)."""
    x, y = ops.coords()
    sx, sy = 2.0 * x - 1.0, 1.0 - 2.0 * y
    forward = _unit([t - e for t, e in zip(_TARGET, _EYE, strict=True)])
    right = _unit(_cross(forward, (0.0, 1.0, 0.0)))
    up = _cross(right, forward)
    k = math.tan(_FOV / 2) * zoom
    if camera == "orthographic":
        width = k * math.dist(_EYE, _TARGET)
        origin: list[Field | float] = [
            e + width * (sx * r + sy * u) for e, r, u in zip(_EYE, right, up, strict=True)
        ]
        return origin, list(forward)
    direction: list[Field | float] = [
        f + k * (sx * r + sy * u) for f, r, u in zip(forward, right, up, strict=True)
    ]
    return list(_EYE), direction


def _dot(a: Sequence[Field | float], b: Sequence[Field | float]) -> Field:
    return ops.as_field(dot(a, b))


def _sphere_hit(origin: Sequence[Field | float], d: Sequence[Field | float]) -> tuple[Field, Field]:
    """``(hit, t)`` of the ray against the unit sphere at the origin (nearest root; ``hit`` a
    0/1 mask), by the discriminant from the ray's distance to the centre."""
    a, half_b, disc, c = (ops.as_field(term) for term in sphere_terms(origin, d, 1.0))
    root = ops.sqrt(ops.maximum(disc, 0.0))
    q = -(half_b + ops.select(half_b < 0, -root, root))
    t = ops.minimum(q / a, c / ops.select(ops.abs(q) > 0, q, 1.0))
    return (disc >= 0) * (t > 0), t


def _maps(subject: Material | Field) -> Material:
    if isinstance(subject, Material):
        return subject
    if isinstance(subject, Field):
        return material(base_color=subject, height=0.0, roughness=0.5)
    raise ArgumentTypeError(
        f"subject must be a texlib Material or Field, got {type(subject).__name__}"
    )


def _surface(
    mat: Material,
    u: Field,
    v: Field,
    n: Sequence[Field | float],
    t: Sequence[float | Field],
    lights: Sequence[Light],
    position: Sequence[Field | float],
    view: Sequence[Field | float],
) -> Field:
    """The material at ``(u, v)`` on a surface with normal ``n`` and tangent ``t``, lit."""
    together = Stack([mat.base_color, mat.normal, mat.roughness, mat.metallic, mat.ao])
    sampled = at_coordinates(together, u, v)  # one copy: the maps share their work
    base, encoded = sampled[0:3], sampled[3:6]
    roughness, metallic, ao = sampled[6], sampled[7], sampled[8]
    bitangent = [  # n x t: up the texture
        n[1] * t[2] - n[2] * t[1],
        n[2] * t[0] - n[0] * t[2],
        n[0] * t[1] - n[1] * t[0],
    ]
    tx, ty, tz = (2.0 * c - 1.0 for c in ops.split(encoded))
    perturbed = ops.stack(
        *(tx * a + ty * b + tz * c for a, b, c in zip(t, bitangent, n, strict=True))
    )
    alpha = ops.maximum(roughness * roughness, 0.03)
    shininess = 2.0 / (alpha * alpha) - 2.0
    f0 = ops.mix(0.04, base, metallic)
    return shade(
        perturbed,
        lights=lights,
        position=ops.stack(*position),
        view=ops.stack(*view),
        ambient=0.2 * ao,
        ambient_reflectance=base,
        diffuse=base * (1.0 - metallic),
        specular=f0 * ((shininess + 8.0) * (1.0 / (8.0 * math.pi))),
        shininess=shininess,
        model="blinn",
    )


Vec = Sequence[Field | float]
#: the cube's turn about the vertical axis, so that three faces show
_CUBE_YAW = math.radians(35.0)


def _turn(v: Vec, angle: float) -> list[Field | float]:
    """``v`` turned by ``angle`` about the y axis."""
    c, s = math.cos(angle), math.sin(angle)
    return [c * v[0] + s * v[2], v[1], -s * v[0] + c * v[2]]


def _safe(d: Field | float) -> Field:
    """``d`` away from 0 (a ray parallel to a slab never crosses it)."""
    f = ops.as_field(d)
    return ops.select(ops.abs(f) < 1e-12, 1e-12, f)


def _box_hit(origin: Vec, d: Vec) -> tuple[Field, Field]:
    """``(hit, t)`` of the ray against the cube [-1, 1]^3 turned by _CUBE_YAW (slabs)."""
    o, v = _turn(origin, -_CUBE_YAW), _turn(d, -_CUBE_YAW)
    near: Field | None = None
    far: Field | None = None
    for k in range(3):
        inverse = 1.0 / _safe(v[k])
        t1, t2 = (-1.0 - o[k]) * inverse, (1.0 - o[k]) * inverse
        lo, hi = ops.minimum(t1, t2), ops.maximum(t1, t2)
        near = lo if near is None else ops.maximum(near, lo)
        far = hi if far is None else ops.minimum(far, hi)
    assert near is not None
    assert far is not None
    return (far >= ops.maximum(near, 0.0)) * (far > 0), ops.maximum(near, 0.0)


def _box_frame(point: Vec) -> tuple[list[Field | float], list[Field | float], Field, Field]:
    """Normal, tangent and ``(u, v)`` on the turned cube: each face mapped planarly, upright,
    with a right-handed frame (``N x T`` up the texture)."""
    p = _turn(point, -_CUBE_YAW)
    a = [ops.abs(c) for c in p]
    mx = (a[0] >= a[1]) * (a[0] >= a[2])
    my = (1.0 - mx) * (a[1] >= a[2])
    mz = (1.0 - mx) * (1.0 - my)
    sx, sy, sz = (ops.select(c > 0, 1.0, -1.0) for c in p)
    normal: list[Field | float] = [mx * sx, my * sy, mz * sz]
    tangent: list[Field | float] = [my + mz * sz, 0.0, -(mx * sx)]
    u = mx * (-sx * p[2]) + my * p[0] + mz * (sz * p[0])
    v = mx * (-p[1]) + my * (sy * p[2]) + mz * (-p[1])
    return _turn(normal, _CUBE_YAW), _turn(tangent, _CUBE_YAW), 0.5 * u + 0.5, 0.5 * v + 0.5


def _cylinder_hit(origin: Vec, d: Vec) -> tuple[Field, Field]:
    """``(hit, t)`` of the ray against the capped cylinder x^2 + z^2 <= 1, |y| <= 1."""
    a = ops.as_field(d[0] * d[0] + d[2] * d[2])
    half_b = ops.as_field(origin[0] * d[0] + origin[2] * d[2])
    c = ops.as_field(origin[0] * origin[0] + origin[2] * origin[2] - 1.0)
    disc = half_b * half_b - a * c
    t_side = (-half_b - ops.sqrt(ops.maximum(disc, 0.0))) / _safe(a)
    y_side = origin[1] + t_side * d[1]
    side = (disc >= 0) * (t_side > 0) * (ops.abs(y_side) <= 1.0)
    best = ops.select(side, t_side, 1e30)
    for cap in (1.0, -1.0):
        t_cap = (cap - origin[1]) / _safe(d[1])
        x, z = origin[0] + t_cap * d[0], origin[2] + t_cap * d[2]
        ok = (t_cap > 0) * (x * x + z * z <= 1.0) * (t_cap < best)
        best = ops.select(ok, t_cap, best)
    return best < 1e29, best


def _cylinder_frame(point: Vec) -> tuple[list[Field | float], list[Field | float], Field, Field]:
    """Normal, tangent and ``(u, v)``: the side mapped cylindrically (once around, the height
    once), the caps planarly."""
    x, y, z = point
    on_cap = ops.abs(ops.as_field(y)) >= 0.9999
    radial = ops.sqrt(ops.maximum(x * x + z * z, 1e-12))
    cap_sign = ops.select(ops.as_field(y) > 0, 1.0, -1.0)
    normal: list[Field | float] = [
        ops.select(on_cap, 0.0, x / radial),
        ops.select(on_cap, cap_sign, 0.0),
        ops.select(on_cap, 0.0, z / radial),
    ]
    tangent: list[Field | float] = [
        ops.select(on_cap, 1.0, z / radial),
        0.0,
        ops.select(on_cap, 0.0, -x / radial),
    ]
    side_u, side_v = cylindrical(ops.stack(x, y, z), height=2.0, top=1.0)
    u = ops.select(on_cap, 0.5 * x + 0.5, side_u)
    v = ops.select(on_cap, 0.5 - 0.5 * cap_sign * z, side_v)
    return normal, tangent, u, v


def _sphere_frame(point: Vec) -> tuple[list[Field | float], list[Field | float], Field, Field]:
    """Normal (the point itself), tangent along increasing ``u`` and the spherical ``(u, v)``."""
    u, v = spherical(ops.stack(*point))
    radial = ops.maximum(ops.sqrt(point[2] * point[2] + point[0] * point[0]), 1e-6)
    return list(point), [point[2] / radial, 0.0, -point[0] / radial], u, v


_OBJECTS = {
    "sphere": (_sphere_hit, _sphere_frame),
    "cube": (_box_hit, _box_frame),
    "cylinder": (_cylinder_hit, _cylinder_frame),
}


def preview_field(
    subject: Material | Field,
    shape: str = "sphere",
    *,
    lights: Sequence[Light] | None = None,
    background: object = (0.02, 0.022, 0.026),
    scale: float = 2.0,
    camera: str = "perspective",
) -> Field:
    """The preview as a field over the unit square (3 channels, linear RGB): what
    :func:`preview` renders."""
    check_choice("shape", shape, SHAPES)
    mat = _maps(subject)
    lights = _default_lights() if lights is None else list(lights)
    check_choice("camera", camera, CAMERAS)
    eye, d = _camera_ray(_ZOOM[shape], camera)
    inverse = 1.0 / ops.sqrt(_dot(d, d))
    d = [c * inverse for c in d]
    view = [-c for c in d]
    sky = ops.as_field(background, "background")
    # the ground: y = -1, in front of the eye, out to a disc of the extent
    t_ground = (_GROUND - eye[1]) / ops.select(d[1] < 0, d[1], -1.0)
    ground_point = [e + t_ground * c for e, c in zip(eye, d, strict=True)]
    on_ground = (d[1] < 0) * (
        ground_point[0] * ground_point[0] + ground_point[2] * ground_point[2] < _GROUND_EXTENT**2
    )
    fade = ops.clamp(2.0 - t_ground * (2.0 / (_GROUND_EXTENT + 3.0)), 0.0, 1.0)
    up = (ops.as_field(0.0), ops.as_field(1.0), ops.as_field(0.0))
    if shape == "plane":
        u, v = planar(ops.stack(*ground_point), u_axis=(1, 0, 0), v_axis=(0, 0, 1), size=scale)
        lit = _surface(mat, u, v, up, (1.0, 0.0, 0.0), lights, ground_point, view)
        return ops.mix(sky, lit, on_ground * fade)
    hit_test, frame = _OBJECTS[shape]
    hit, t = hit_test(eye, d)
    point = [e + t * c for e, c in zip(eye, d, strict=True)]
    normal, tangent, u, v = frame(point)
    lit_object = _surface(mat, u, v, normal, tangent, lights, point, view)
    # the ground in grey, darkened where the object shadows each light
    ground_albedo = 0.35
    ground = 0.2 * ground_albedo * (1 + 0 * sky)
    for light in lights:
        towards, attenuation, distance = incidence(FIELDS, light, ground_point)
        crossing, t_block = hit_test(ground_point, towards)
        # a point light is shadowed only by what lies between the ground and the light
        blocked = crossing if distance is None else crossing * (t_block < distance)
        cos_theta = ops.maximum(towards[1], 0.0)
        colour = ops.as_field(light.color)
        ground = ground + (1.0 - blocked) * cos_theta * (ground_albedo * attenuation) * colour
    backdrop = ops.mix(sky, ground, on_ground * fade)
    return ops.select(hit, lit_object, backdrop)


def preview(
    subject: Material | Field,
    shape: str = "sphere",
    *,
    size: int = 512,
    lights: Sequence[Light] | None = None,
    background: object = (0.02, 0.022, 0.026),
    scale: float = 2.0,
    camera: str = "perspective",
    ctx: ContextArg = None,
) -> np.ndarray:
    """Render ``subject`` lit, as Material Maker and Substance preview materials.

    Parameters
    ----------
    subject : Material or Field
        A material (its base colour, normal map, roughness, metallic and AO are used) or a
        colour field (taken as the base colour of a flat, half-rough material).
    shape : {"sphere", "cube", "cylinder", "plane"}
        A unit sphere, a cube of side 2 (turned 35 degrees about the vertical, each face
        mapped planarly) or a capped cylinder of radius 1 and height 2 (the side mapped
        cylindrically, the caps planarly) resting on a grey ground plane that its shadows
        fall on; or the material tiled over the ground (``scale`` scene units per tile).
    size : int
        Pixels per side, in [1, 8192].
    lights : sequence of Light, optional
        Default: a warm key light above left and a cool fill (directional).
    background : colour
        Where rays meet nothing (linear RGB).
    camera : {"perspective", "orthographic"}
        Rays from the eye through each pixel, or parallel rays (as wide at the object as
        the perspective view).

    Returns
    -------
    numpy.ndarray
        ``(size, size, 3)`` float32 linear RGB (encode with ``colorspace="linear"`` when
        writing 8-bit files).

    Examples
    --------
    >>> import texlib as tl
    >>> img = tl.preview(tl.materials.marble(seed=1), size=64)
    >>> img.shape, img.dtype.name
    ((64, 64, 3), 'float32')
    """
    size = check_int("size", size, low=1, high=8192)
    field = preview_field(
        subject, shape, lights=lights, background=background, scale=scale, camera=camera
    )
    return field.render((size, size), ctx=ctx)
