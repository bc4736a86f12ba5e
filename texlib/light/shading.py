"""Shading: the illumination model (:mod:`texlib.light.model`) as graph nodes
(:func:`shade`) and for one set of vectors in float64 (:func:`shade_point`)."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from .._runtime.validate import check_choice, check_real
from ..errors import ArgumentTypeError, InvalidArgumentError
from ..graph import ops
from ..graph.field import Field
from .model import MODELS, Algebra, incidence, intensity, normalize
from .sources import Light

__all__ = ["FIELDS", "NUMBERS", "shade", "shade_point"]

#: the model's functions on fields (graph nodes)
FIELDS = Algebra(
    maximum=ops.maximum,
    sqrt=ops.sqrt,
    power=lambda x, n: x**n,
    select=ops.select,
    positive=lambda c: c > 0,
)
#: and on float64 numbers and arrays
NUMBERS = Algebra(
    maximum=np.maximum,
    sqrt=np.sqrt,
    power=np.power,
    select=np.where,
    positive=lambda c: np.greater(c, 0).astype(np.float64),
)


def _vector_field(name: str, value: object) -> list[Field]:
    field = ops.as_field(value, name)
    if field.channels != 3:
        raise InvalidArgumentError(f"{name} must have 3 channels (x, y, z), got {field.channels}")
    return list(ops.split(field))


def _colour_field(name: str, value: object) -> Field:
    field = ops.as_field(value, name)
    if field.channels not in (1, 3):
        raise InvalidArgumentError(f"{name} must have 1 or 3 channels, got {field.channels}")
    return field


def shade(
    normal: object,
    *,
    lights: Sequence[Light],
    position: object = None,
    view: object = (0.0, 0.0, 1.0),
    ambient: object = 0.0,
    ambient_reflectance: object = None,
    diffuse: object = 1.0,
    specular: object = 0.0,
    shininess: object = 32.0,
    model: str = "phong",
    encoded: bool = False,
) -> Field:
    """Light a surface: ``I = Ir Pr + sum_j Ip_j c_j / (d_j + K_j) (Pd cos(theta_j) + Ks
    cos^n(phi_j))`` per colour channel (:mod:`texlib.light.model`).

    Parameters
    ----------
    normal : Field
        3 channels: the surface normal (any length; normalised per pixel), or with
        ``encoded=True`` a normal map's ``0.5 + 0.5 n``.
    lights : sequence of Light
        :func:`texlib.light.directional` and :func:`texlib.light.point` lights.
    position : Field, optional
        3 channels: the surface point in scene units, needed by point lights.
    view : Field or (float, float, float)
        The direction towards the viewer (normalised here); default ``(0, 0, 1)``.
    ambient : Field, float or colour
        ``Ir``, the scattered light (>= 0).
    ambient_reflectance : Field, float or colour, optional
        ``Pr``; default ``diffuse``.
    diffuse : Field, float or colour
        ``Pd`` in [0, 1] (a base colour shades in colour).
    specular : Field or float
        ``Ks``.
    shininess : Field or float
        ``n`` (1 to 200 in the notes; an integer constant compiles to multiplications).
    model : {"phong", "blinn"}
        ``cos(phi) = R.V`` or ``N.H``.

    Returns
    -------
    Field
        3 channels, linear intensity.

    Examples
    --------
    >>> import texlib as tl
    >>> sun = tl.light.directional((0, 0, 1), intensity=2.0)
    >>> lit = tl.shade((0, 0, 1), lights=[sun], ambient=0.5, diffuse=0.25)
    >>> lit.render((1, 1))[0, 0].tolist()  # 0.5 * 0.25 + 2 * 0.25
    [0.625, 0.625, 0.625]
    """
    check_choice("model", model, MODELS)
    if not isinstance(encoded, bool):
        raise ArgumentTypeError(f"encoded must be True or False, got {encoded!r}")
    if isinstance(lights, Light) or not all(isinstance(light, Light) for light in lights):
        raise ArgumentTypeError("lights must be a sequence of texlib.light lights")
    n = _vector_field("normal", normal)
    if encoded:
        n = [2.0 * c - 1.0 for c in n]
    n = normalize(FIELDS, n)
    v = normalize(FIELDS, _vector_field("view", view))
    p = None if position is None else _vector_field("position", position)
    pd = _colour_field("diffuse", diffuse)
    pr = (
        pd
        if ambient_reflectance is None
        else _colour_field("ambient_reflectance", ambient_reflectance)
    )
    total: Field = _colour_field("ambient", ambient) * pr
    for j, light in enumerate(lights):
        if light.kind == "point" and p is None:
            raise InvalidArgumentError(f"lights[{j}] is a point light: shade needs position=")
        to_light, attenuation, _ = incidence(FIELDS, light, p)
        bracket = intensity(
            FIELDS,
            n,
            to_light,
            v,
            diffuse=pd,
            specular=ops.as_field(specular, "specular"),
            shininess=shininess
            if isinstance(shininess, (int, float))
            else ops.as_field(shininess, "shininess"),
            model=model,
        )
        total = total + bracket * attenuation * ops.as_field(light.color)
    if total.channels == 1:
        total = ops.stack(total, total, total)
    return total


def _unit(name: str, value: object) -> np.ndarray:
    v = np.asarray(value, dtype=np.float64)
    if v.shape != (3,) or not np.isfinite(v).all():
        raise InvalidArgumentError(f"{name} must be three finite numbers, got {value!r}")
    length = float(np.sqrt(v @ v))
    if length == 0:
        raise InvalidArgumentError(f"{name} must not be the zero vector")
    return v / length


def shade_point(
    normal: Sequence[float],
    light_dir: Sequence[float],
    view_dir: Sequence[float],
    *,
    Ir: float,  # noqa: N803 (the notes' names)
    Pr: float,  # noqa: N803
    Ip: float,  # noqa: N803
    Pd: float,  # noqa: N803
    Ks: float,  # noqa: N803
    n: float,
    d: float = 0.0,
    K: float = 1.0,  # noqa: N803
    model: str = "phong",
) -> float:
    """The model's intensity for one normal, light and view direction, in float64:
    ``Ir Pr + Ip / (d + K) (Pd cos(theta) + Ks cos^n(phi))`` (the same expression as
    :func:`shade`).

    The vectors need not be unit (they are normalised). The notes' worked example:

    >>> import texlib as tl
    >>> round(tl.light.shade_point((0, 1, 0), (-1, 2, -1), (1, 1.5, 0.5),
    ...                            Ir=1, Pr=0.15, Ip=10, Pd=0.15, Ks=0.8, n=5), 2)
    8.68
    """
    check_choice("model", model, MODELS)
    for name, value in (("Ir", Ir), ("Pr", Pr), ("Ip", Ip), ("Pd", Pd), ("Ks", Ks), ("n", n)):
        check_real(name, value, low=0)
    d = check_real("d", d, low=0)
    K = check_real("K", K, low=0, low_open=True)  # noqa: N806
    bracket = intensity(
        NUMBERS,
        list(_unit("normal", normal)),
        list(_unit("light_dir", light_dir)),
        list(_unit("view_dir", view_dir)),
        diffuse=float(Pd),
        specular=float(Ks),
        shininess=float(n),
        model=model,
    )
    return float(Ir * Pr + Ip / (d + K) * bracket)
