"""Two-stage texture mapping (``tl.map``): a point on an object goes to an intermediate
surface (plane, cylinder, sphere, box), and from there to texture coordinates ``(u, v)``.

Positions are 3-channel fields (scene units: x right, y up, z towards the viewer). Each
mapping returns ``(u, v)`` as fields, which :func:`apply` (or any generator's ``at=``)
uses to evaluate a texture there. ``v`` grows downwards, as in a texture: up on the object
is up in the image.

- planar: ``u = (p - o).U / size``, ``v = (p - o).V / size`` (the notes' planar mapping
  ``u = u_min + (r - r_min) / (r_max - r_min) (u_max - u_min)`` with the range in ``size``);
- cylindrical, about the y axis: ``u = 1/2 + atan2(x, z) / 2 pi`` (wraps once around),
  ``v = (y_top - y) / height``;
- spherical: ``u = 1/2 + atan2(d_x, d_z) / 2 pi``, ``v = 1/2 - asin(d_y) / pi`` for the unit
  direction ``d`` from the centre;
- box (:func:`box`): the planar mappings of the three axes, blended by the normal.

A tileable texture (period 1) stays seamless where the cylinder and the sphere close:
``u`` jumps from 1 to 0 there, a whole period.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

from ._runtime.validate import check_real, check_vector
from .errors import ArgumentTypeError, InvalidArgumentError
from .graph import ops
from .graph.field import Field
from .graph.substitute import at_coordinates

__all__ = ["apply", "box", "cylindrical", "planar", "spherical"]

UV = tuple[Field, Field]


def _position(value: object, name: str = "position") -> list[Field]:
    field = ops.as_field(value, name)
    if field.channels != 3:
        raise InvalidArgumentError(f"{name} must have 3 channels (x, y, z), got {field.channels}")
    return list(ops.split(field))


def planar(
    position: object,
    *,
    u_axis: Sequence[float] = (1.0, 0.0, 0.0),
    v_axis: Sequence[float] = (0.0, -1.0, 0.0),
    origin: Sequence[float] = (0.0, 0.0, 0.0),
    size: float = 1.0,
) -> UV:
    """Project onto the plane spanned by ``u_axis`` and ``v_axis``: ``u = (p - origin).u_axis
    / size`` and likewise ``v`` (``size``: scene units per texture tile, > 0)."""
    p = _position(position)
    u_vec, v_vec, o = (
        check_vector("u_axis", u_axis),
        check_vector("v_axis", v_axis),
        check_vector("origin", origin),
    )
    size = check_real("size", size, low=0, low_open=True)
    rel = [c - oc for c, oc in zip(p, o, strict=True)]
    u = sum((r * (a / size) for r, a in zip(rel, u_vec, strict=True)), ops.as_field(0.0))
    v = sum((r * (a / size) for r, a in zip(rel, v_vec, strict=True)), ops.as_field(0.0))
    return u, v


def cylindrical(
    position: object, *, height: float = 2.0, top: float = 1.0, centre: Sequence[float] = (0, 0, 0)
) -> UV:
    """Around the y axis through ``centre``: ``u`` once around (from the back, through the
    front at 1/2), ``v = (top - y) / height``."""
    x, y, z = _position(position)
    cx, _, cz = check_vector("centre", centre)
    height = check_real("height", height, low=0, low_open=True)
    top = check_real("top", top)
    u = 0.5 + ops.atan2(x - cx, z - cz) * (1.0 / (2.0 * math.pi))
    v = (top - y) * (1.0 / height)
    return u, v


def spherical(position: object, *, centre: Sequence[float] = (0.0, 0.0, 0.0)) -> UV:
    """By longitude and latitude about ``centre``: ``u = 1/2 + atan2(d_x, d_z) / 2 pi``,
    ``v = 1/2 - asin(d_y) / pi``."""
    p = _position(position)
    c = check_vector("centre", centre)
    d = [a - b for a, b in zip(p, c, strict=True)]
    inverse = 1.0 / ops.sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2])
    dy = ops.clamp(d[1] * inverse, -1.0, 1.0)
    u = 0.5 + ops.atan2(d[0], d[2]) * (1.0 / (2.0 * math.pi))
    v = 0.5 - ops.asin(dy) * (1.0 / math.pi)
    return u, v


def apply(texture: Field, uv: UV) -> Field:
    """``texture`` evaluated at the mapping's ``(u, v)``."""
    if not isinstance(texture, Field):
        raise ArgumentTypeError(f"texture must be a texlib Field, got {type(texture).__name__}")
    u, v = uv
    return at_coordinates(texture, u, v)


def box(
    texture: Field, position: object, normal: object, *, size: float = 1.0, blend: float = 0.2
) -> Field:
    """``texture`` projected along the three axes and blended by the normal (box or
    triplanar mapping): face ``i`` (x, y, z) weighs ``max(|n_i| - (max_j |n_j| - blend), 0)``,
    normalised, so ``blend = 0`` is a hard box (each point takes its dominant face) and
    larger values soften the seams over a band of that width in ``|n|``.

    The x faces map ``(z, -y)``, the y faces ``(x, z)``, the z faces ``(x, -y)``, each over
    ``size`` scene units per tile.
    """
    x, y, z = _position(position)
    n = [ops.abs(c) for c in _position(normal, "normal")]
    size = check_real("size", size, low=0, low_open=True)
    blend = check_real("blend", blend, low=0)
    s = 1.0 / size
    faces = [(z * s, -y * s), (x * s, z * s), (x * s, -y * s)]
    largest = ops.maximum(ops.maximum(n[0], n[1]), n[2])
    weights = [ops.maximum(c - (largest - blend), 0.0) if blend > 0 else c >= largest for c in n]
    total = weights[0] + weights[1] + weights[2]
    blended = sum(
        (apply(texture, face) * w for face, w in zip(faces, weights, strict=True)),
        ops.as_field(0.0),
    )
    return blended / total
