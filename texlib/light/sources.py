"""Light sources: directional (one light vector for the whole scene) and point lights
(attenuated by ``1 / (d + K)``)."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

from .._runtime.validate import check_real, check_vector
from ..errors import InvalidArgumentError

__all__ = ["Light", "directional", "point"]


@dataclass(frozen=True)
class Light:
    """A light: build with :func:`directional` or :func:`point`."""

    kind: str  #: "directional" or "point"
    vector: tuple[float, float, float]  #: unit direction towards the light, or its position
    intensity: float  #: Ip, >= 0
    color: tuple[float, float, float]  #: linear RGB multiplier of Ip
    K: float = 0.0  #: attenuation constant of point lights (> 0)


def _color(value: object) -> tuple[float, float, float]:
    if isinstance(value, (int, float)) and not isinstance(value, bool):
        c = check_real("color", value, low=0)
        return c, c, c
    r, g, b = check_vector("color", value)
    if min(r, g, b) < 0:
        raise InvalidArgumentError(f"color must be non-negative, got {value!r}")
    return r, g, b


def directional(
    direction: Sequence[float] = (0.5, 1.0, 1.0),
    intensity: float = 1.0,
    color: Sequence[float] | float = (1.0, 1.0, 1.0),
) -> Light:
    """A light at infinity: ``direction`` points from the scene towards it (the notes' L;
    x right, y up, z towards the viewer), normalised here; no attenuation (``d = 0``,
    ``K = 1``)."""
    x, y, z = check_vector("direction", direction)
    length = math.sqrt(x * x + y * y + z * z)
    if length == 0:
        raise InvalidArgumentError("direction must not be the zero vector")
    intensity = check_real("intensity", intensity, low=0)
    return Light("directional", (x / length, y / length, z / length), intensity, _color(color), 1.0)


def point(
    position: Sequence[float],
    intensity: float = 1.0,
    color: Sequence[float] | float = (1.0, 1.0, 1.0),
    K: float = 1.0,  # noqa: N803 (the notes' name)
) -> Light:
    """A light at ``position`` (scene units) shining equally in all directions, attenuated
    by ``1 / (d + K)`` with ``d`` its distance to the lit point and ``K > 0``."""
    intensity = check_real("intensity", intensity, low=0)
    k = check_real("K", K, low=0, low_open=True)
    return Light("point", check_vector("position", position), intensity, _color(color), k)
