"""What a height field implies about its surface: normal maps, ambient occlusion, curvature.

The surface is ``z = strength * height(x, y)`` over texture coordinates, so every result is
per texture unit and does not change with the resolution it is rendered at. All three are
field graphs: they fuse into the kernel of the render that asks for them.
"""

from __future__ import annotations

import math

from .._runtime.validate import check_choice, check_int, check_real
from ..errors import ArgumentTypeError, InvalidArgumentError
from ..graph import ops
from ..graph.derivatives import gradient
from ..graph.field import Field
from ..graph.substitute import at_coordinates

__all__ = ["CONVENTIONS", "NORMAL_METHODS", "ambient_occlusion", "curvature", "normal_map"]

#: the green channel's direction: OpenGL (glTF, Blender, Unity) up the image, DirectX
#: (Unreal, 3ds Max) down it
CONVENTIONS = ("opengl", "directx")
NORMAL_METHODS = ("exact", "sobel", "central")


def _height(height: object) -> Field:
    if not isinstance(height, Field):
        raise ArgumentTypeError(f"height must be a texlib Field, got {type(height).__name__}")
    if height.channels != 1:
        raise InvalidArgumentError(f"height must have 1 channel, got {height.channels}")
    return height


def _offset(height: Field, dx: float, dy: float) -> Field:
    """``height`` at ``(x + dx, y + dy)``."""
    if dx == 0 and dy == 0:
        return height
    x, y = ops.coords()
    return at_coordinates(height, x + dx, y + dy)


def _pixel(pixel_size: object, method: str) -> float:
    if pixel_size is None:
        raise InvalidArgumentError(
            f"pixel_size is needed by method={method!r}: the finite difference's step in "
            f"texture units (1 / cols for a render of the unit square)"
        )
    return check_real("pixel_size", pixel_size, low=0, low_open=True)


def slopes(height: Field, method: str = "exact", pixel_size: object = None) -> tuple[Field, Field]:
    """``(dh/dx, dh/dy)`` per texture unit by ``method`` (see :func:`normal_map`)."""
    height = _height(height)
    check_choice("method", method, NORMAL_METHODS)
    if method == "exact":
        return gradient(height)
    p = _pixel(pixel_size, method)
    if method == "central":
        hx = (_offset(height, p, 0) - _offset(height, -p, 0)) * (0.5 / p)
        hy = (_offset(height, 0, p) - _offset(height, 0, -p)) * (0.5 / p)
        return hx, hy
    # Sobel: central differences smoothed 1-2-1 across, over 8 (scipy.ndimage.sobel's taps)
    tap = {(i, j): _offset(height, i * p, j * p) for i in (-1, 0, 1) for j in (-1, 0, 1)}
    hx = (
        (tap[1, -1] - tap[-1, -1]) + 2.0 * (tap[1, 0] - tap[-1, 0]) + (tap[1, 1] - tap[-1, 1])
    ) * (1.0 / (8.0 * p))
    hy = (
        (tap[-1, 1] - tap[-1, -1]) + 2.0 * (tap[0, 1] - tap[0, -1]) + (tap[1, 1] - tap[1, -1])
    ) * (1.0 / (8.0 * p))
    return hx, hy


def normal_map(
    height: Field,
    strength: float = 1.0,
    *,
    convention: str = "opengl",
    method: str = "exact",
    pixel_size: float | None = None,
    encoded: bool = True,
) -> Field:
    """The tangent-space normal of the surface ``z = strength * height(x, y)``.

    ``n = normalize(-strength dh/dx, +-strength dh/dy, 1)`` with ``x`` to the right and
    ``y`` down the image; the green channel points up the image for ``"opengl"`` (its sign
    ``+``, since up is ``-y``) and down it for ``"directx"``.

    Parameters
    ----------
    height : Field
        1 channel.
    strength : float
        Height units per texture unit of relief (>= 0): the surface's slope is ``strength``
        times the height's gradient per texture unit, so the map is the same at every
        resolution. 0 gives the flat normal (0, 0, 1).
    convention : {"opengl", "directx"}
        The green channel's direction (see :data:`CONVENTIONS`).
    method : {"exact", "sobel", "central"}
        ``"exact"``: the analytic gradient (:func:`texlib.gradient`, fused into the same
        kernel); ``"central"``: ``(h(x + p) - h(x - p)) / 2p`` per axis (4 more height
        evaluations); ``"sobel"``: Sobel's 3x3 taps over ``8 p`` (8 more), the smoothing
        ``scipy.ndimage.sobel`` applies.
    pixel_size : float, optional
        ``p``, the step of ``"sobel"`` and ``"central"`` in texture units (> 0; ``1 / cols``
        for a render of the unit square matches a filter of that render).
    encoded : bool
        True (default): ``0.5 + 0.5 n``, ready for an image file; False: ``n`` itself.

    Returns
    -------
    Field
        3 channels (red, green, blue = x, y, z); a tileable height gives a tileable map.

    Raises
    ------
    texlib.ArgumentTypeError, texlib.InvalidArgumentError
        For a height that is not a 1-channel field, a negative strength, an unknown
        convention or method, or ``pixel_size`` missing for sobel or central.

    Examples
    --------
    >>> import texlib as tl
    >>> x, _ = tl.coords()
    >>> [round(float(c), 4) for c in tl.normal_map(x).render((1, 1))[0, 0]]  # 45 degrees
    [0.1464, 0.5, 0.8536]
    """
    strength = check_real("strength", strength, low=0)
    check_choice("convention", convention, CONVENTIONS)
    if not isinstance(encoded, bool):
        raise ArgumentTypeError(f"encoded must be True or False, got {encoded!r}")
    hx, hy = slopes(height, method, pixel_size)
    sx = -strength * hx
    sy = (strength if convention == "opengl" else -strength) * hy
    inverse_length = 1.0 / ops.sqrt(sx * sx + sy * sy + 1.0)
    n = ops.stack(sx * inverse_length, sy * inverse_length, inverse_length)
    return 0.5 + 0.5 * n if encoded else n


def ambient_occlusion(
    height: Field,
    strength: float = 1.0,
    *,
    radius: float = 0.05,
    directions: int = 8,
    steps: int = 4,
) -> Field:
    """Ambient occlusion of the surface ``z = strength * height`` by horizon sampling.

    The horizon-based method of Bavoil and Sainz ("Image-Space Horizon-Based Ambient
    Occlusion", 2008) on a height field: along each of ``directions`` evenly spaced
    directions, the horizon's elevation is the largest slope ``(z(p + r d) - z(p)) / r`` at
    ``r = radius * j / steps`` (``j = 1 .. steps``), and the sky visible over it is
    ``1 - sin(max(elevation angle, 0))``; the result is the mean over the directions.

    Parameters
    ----------
    height : Field
        1 channel.
    strength : float
        As in :func:`normal_map` (>= 0; 0 gives 1 everywhere).
    radius : float
        How far the horizon is searched, in texture units (> 0).
    directions : int
        In [1, 32].
    steps : int
        Samples per direction, in [1, 32]. The height is evaluated ``directions * steps``
        more times per pixel.

    Returns
    -------
    Field
        1 channel in [0, 1]: 1 in the open (flat ground, peaks), lower in creases and pits.

    Examples
    --------
    >>> import texlib as tl
    >>> x, y = tl.coords()
    >>> pit = (x - 0.5) ** 2 + (y - 0.5) ** 2
    >>> ao = tl.ambient_occlusion(pit, strength=4.0, radius=0.2).render((5, 5))
    >>> bool(ao[2, 2] < ao[0, 0] <= 1.0)  # the pit's bottom sees less sky than its rim
    True
    """
    height = _height(height)
    strength = check_real("strength", strength, low=0)
    radius = check_real("radius", radius, low=0, low_open=True)
    directions = check_int("directions", directions, low=1, high=32)
    steps = check_int("steps", steps, low=1, high=32)
    total: Field | None = None
    for k in range(directions):
        angle = 2.0 * math.pi * k / directions
        cx, cy = math.cos(angle), math.sin(angle)
        slope: Field | None = None
        for j in range(1, steps + 1):
            r = radius * j / steps
            rise = (_offset(height, r * cx, r * cy) - height) * (strength / r)
            slope = rise if slope is None else ops.maximum(slope, rise)
        assert slope is not None
        up = ops.maximum(slope, 0.0)
        visible = 1.0 - up / ops.sqrt(1.0 + up * up)  # 1 - sin(atan(up))
        total = visible if total is None else total + visible
    assert total is not None
    return total * (1.0 / directions)


def curvature(height: Field, strength: float = 1.0, *, radius: float = 1.0 / 512) -> Field:
    """Mean curvature of the surface ``z = strength * height``, positive on ridges and peaks.

    ``-((1 + zy^2) zxx - 2 zx zy zxy + (1 + zx^2) zyy) / (2 (1 + zx^2 + zy^2)^(3/2))`` (the
    mean curvature of a graph, with the sign flipped so convex is positive), ``zx, zy`` the
    exact slopes and the second derivatives by central differences of them at ``radius``.

    Parameters
    ----------
    height : Field
        1 channel.
    strength : float
        As in :func:`normal_map` (>= 0).
    radius : float
        The second differences' step in texture units (> 0): about a pixel for detail,
        larger for broad shapes.

    Returns
    -------
    Field
        1 channel, per texture unit (a sphere of radius R has ``1/R``); signed.

    Examples
    --------
    >>> import texlib as tl
    >>> x, y = tl.coords()
    >>> dome = -4.0 * ((x - 0.5) ** 2 + (y - 0.5) ** 2)  # z'' = -8 on both axes
    >>> round(float(tl.curvature(dome).render((1, 1))[0, 0]), 3)
    8.0
    """
    height = _height(height)
    strength = check_real("strength", strength, low=0)
    r = check_real("radius", radius, low=0, low_open=True)
    zx, zy = (strength * s for s in gradient(height))

    def second(slope: Field, dx: float, dy: float) -> Field:
        return (_offset(slope, dx, dy) - _offset(slope, -dx, -dy)) * (0.5 / r)

    zxx, zyy = second(zx, r, 0.0), second(zy, 0.0, r)
    zxy = 0.5 * (second(zx, 0.0, r) + second(zy, r, 0.0))
    top = (1.0 + zy * zy) * zxx - 2.0 * zx * zy * zxy + (1.0 + zx * zx) * zyy
    w = 1.0 + zx * zx + zy * zy
    return -top / (2.0 * w * ops.sqrt(w))
