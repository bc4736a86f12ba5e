"""Ray-sphere (and ray-circle) intersection, the shadow test of the lecture notes, with
roots computed without cancellation.

The ray ``p(t) = p0 + (p1 - p0) t`` meets the sphere ``|p - c| = R`` where
``k1 t^2 + k2 t + k3 = 0``, ``k1 = D.D``, ``k2 = 2 (p0 - c).D``, ``k3 = |p0 - c|^2 - R^2``,
``D = p1 - p0``. Solved as in Haines et al., "Precision Improvements for Ray/Sphere
Intersection" (Ray Tracing Gems, ch. 7): the discriminant from the ray's distance to the
centre, ``k1 (R^2 - |f - (f.D / k1) D|^2)`` with ``f = p0 - c`` (no cancellation of
``k2^2 - 4 k1 k3`` for a small sphere far away), and the roots as ``q / k1`` and ``k3 / q``
with ``q = -(k2/2 + sign(k2) sqrt(disc))`` (no cancellation when ``k2^2 >> 4 k1 k3``).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np

from .._runtime.validate import check_real
from ..errors import InvalidArgumentError

__all__ = ["ray_sphere", "sphere_terms"]


def _point(name: str, value: object, dims: int | None) -> np.ndarray:
    p = np.asarray(value, dtype=np.float64)
    if p.ndim != 1 or p.shape[0] not in (2, 3) or (dims is not None and p.shape[0] != dims):
        want = f"{dims}" if dims is not None else "2 or 3"
        raise InvalidArgumentError(f"{name} must be a point of {want} coordinates, got {value!r}")
    if not np.isfinite(p).all():
        raise InvalidArgumentError(f"{name} must be finite, got {value!r}")
    return p


def _dot(a: Sequence[Any], b: Sequence[Any]) -> Any:
    total = a[0] * b[0]
    for x, y in zip(a[1:], b[1:], strict=True):
        total = total + x * y
    return total


def sphere_terms(
    offset: Sequence[Any], direction: Sequence[Any], radius: float
) -> tuple[Any, Any, Any, Any]:
    """``(k1, k2 / 2, disc, k3)`` of the ray ``c + offset + direction t`` against the sphere
    of ``radius`` about ``c``, ``disc = (k2^2 - 4 k1 k3) / 4`` from the ray's distance to the
    centre (no cancellation). Plain arithmetic, so the components may be numbers or fields
    (the previews cast rays through the same formula)."""
    k1 = _dot(direction, direction)
    half_k2 = _dot(offset, direction)
    closest = [f - (half_k2 / k1) * d for f, d in zip(offset, direction, strict=True)]
    disc = k1 * (radius * radius - _dot(closest, closest))
    k3 = _dot(offset, offset) - radius * radius
    return k1, half_k2, disc, k3


def ray_sphere(
    p0: Sequence[float], p1: Sequence[float], centre: Sequence[float], radius: float
) -> tuple[float, ...]:
    """The parameters ``t`` where the ray ``p0 + (p1 - p0) t`` meets the circle (2D points)
    or sphere (3D), sorted: none, one (a tangent ray) or two.

    Examples
    --------
    The notes' worked example: C(2, 2), R = 1, P0(0, 0), P1(4, 3) gives ``25 t^2 - 28 t + 7 =
    0``:

    >>> import texlib as tl
    >>> [round(t, 4) for t in tl.light.ray_sphere((0, 0), (4, 3), (2, 2), 1)]
    [0.3767, 0.7433]
    """
    a = _point("p0", p0, None)
    b = _point("p1", p1, a.shape[0])
    c = _point("centre", centre, a.shape[0])
    r = check_real("radius", radius, low=0)
    direction = (b - a).tolist()
    if _dot(direction, direction) == 0:  # also a direction too small to square
        raise InvalidArgumentError("p0 and p1 must differ: the ray has no direction")
    k1, half_k2, disc, k3 = sphere_terms((a - c).tolist(), direction, r)
    if disc < 0:
        return ()
    if disc == 0:
        return (-half_k2 / k1,)
    q = -(half_k2 + math.copysign(math.sqrt(disc), half_k2))
    roots = (q / k1, k3 / q) if q != 0 else (-math.sqrt(disc) / k1, math.sqrt(disc) / k1)
    return tuple(sorted(roots))
