"""The illumination model of the lecture notes, written once for numbers and for fields.

    I = Ir Pr + sum_j Ip_j / (d_j + K_j) (Pd cos(theta_j) + Ks cos^n(phi_j))

``cos(theta) = N.L`` (unit normal and unit vector towards the light), ``cos(phi) = R.V`` with
``R = 2 (N.L) N - L`` the reflected light (Phong) or ``N.H`` with ``H`` the unit half vector of
``L`` and ``V`` (Blinn); negative cosines clamp to 0, and a light below the surface
(``N.L <= 0``) adds nothing. ``d`` is the distance from a point light to the surface point
(0 for directional lights) and ``K > 0`` keeps the attenuation finite. The formula is written
against an :class:`Algebra` (NumPy for :func:`texlib.light.shade_point`, the field graph for
:func:`texlib.shade`), so both evaluate the same expression.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

from ..errors import InvalidArgumentError
from .sources import Light

__all__ = ["MODELS", "Algebra", "dot", "incidence", "intensity", "normalize"]

MODELS = ("phong", "blinn")

Vector = Sequence[Any]  # three components, each a number, an array or a field


@dataclass(frozen=True)
class Algebra:
    """The element-wise functions the model needs, for one kind of value."""

    maximum: Callable[[Any, Any], Any]
    sqrt: Callable[[Any], Any]
    power: Callable[[Any, Any], Any]
    select: Callable[[Any, Any, Any], Any]  # select(condition, where true, where false)
    positive: Callable[[Any], Any]  # 1 where > 0, else 0


def dot(a: Vector, b: Vector) -> Any:
    """``a . b``."""
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def normalize(alg: Algebra, v: Vector) -> list[Any]:
    """``v / |v|``."""
    inverse = 1.0 / alg.sqrt(dot(v, v))
    return [c * inverse for c in v]


def incidence(alg: Algebra, light: Light, position: Vector | None) -> tuple[list[Any], Any, Any]:
    """Where ``light`` comes from at ``position``: the unit vector towards it, its
    attenuated intensity ``Ip / (d + K)`` and the distance ``d`` (None for a directional
    light, whose ``d`` is 0 and which needs no position)."""
    if light.kind == "directional":
        return list(light.vector), light.intensity / light.K, None
    if position is None:
        raise InvalidArgumentError("a point light needs the lit surface's position")
    offset = [c - q for c, q in zip(light.vector, position, strict=True)]
    distance = alg.sqrt(dot(offset, offset))
    return [c / distance for c in offset], light.intensity / (distance + light.K), distance


def intensity(
    alg: Algebra,
    normal: Vector,
    to_light: Vector,
    to_view: Vector,
    *,
    diffuse: Any,
    specular: Any,
    shininess: Any,
    model: str,
) -> Any:
    """``Pd cos(theta) + Ks cos^n(phi)`` for unit ``normal``, ``to_light`` and ``to_view``
    (the bracket of the model; the caller weighs it by ``Ip / (d + K)`` and adds ambient)."""
    cos_theta = dot(normal, to_light)
    lit = alg.positive(cos_theta)
    if model == "phong":
        reflected = [
            2.0 * cos_theta * n - towards for n, towards in zip(normal, to_light, strict=True)
        ]
        cos_phi = dot(reflected, to_view)
    else:
        half = normalize(alg, [a + b for a, b in zip(to_light, to_view, strict=True)])
        cos_phi = dot(normal, half)
    highlight = alg.power(alg.maximum(cos_phi, 0.0), shininess)
    return lit * (diffuse * alg.maximum(cos_theta, 0.0) + specular * highlight)
