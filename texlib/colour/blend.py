"""Layer blending with the blend modes of image editors.

``blend(base, layer, mode, opacity, mask) = mix(base, f(base, layer), opacity * mask)``, with
``f`` per mode, element-wise on every channel (values in [0, 1] for the modes that assume it):

==============  ====================================================================
mode            f(a, b) for base a and layer b
==============  ====================================================================
normal          b
add             a + b (not clamped)
subtract        a - b (not clamped)
multiply        a b
screen          1 - (1 - a)(1 - b)
overlay         2 a b where a < 1/2, else 1 - 2 (1 - a)(1 - b) (multiply or screen by
                the base, as Photoshop defines it)
soft light      the W3C compositing formula: a - (1 - 2b) a (1 - a) where b <= 1/2,
                else a + (2b - 1)(D(a) - a), D(a) = ((16a - 12) a + 4) a for a <= 1/4
                and sqrt(a) above
max             max(a, b) (lighten)
min             min(a, b) (darken)
divide          a / b (b = 0 gives inf or NaN, as the division does)
difference      |a - b|
==============  ====================================================================
"""

from __future__ import annotations

from collections.abc import Callable

from .._runtime.validate import check_choice
from ..graph import ops
from ..graph.field import Field

__all__ = ["BLEND_MODES", "blend"]


def _soft_light(a: Field, b: Field) -> Field:
    darker = a - (1 - 2 * b) * a * (1 - a)
    d = ops.select(a <= 0.25, ((16 * a - 12) * a + 4) * a, ops.sqrt(ops.maximum(a, 0.0)))
    lighter = a + (2 * b - 1) * (d - a)
    return ops.select(b <= 0.5, darker, lighter)


_MODES: dict[str, Callable[[Field, Field], Field]] = {
    "normal": lambda a, b: b,
    "add": lambda a, b: a + b,
    "subtract": lambda a, b: a - b,
    "multiply": lambda a, b: a * b,
    "screen": lambda a, b: 1 - (1 - a) * (1 - b),
    "overlay": lambda a, b: ops.select(a < 0.5, 2 * a * b, 1 - 2 * (1 - a) * (1 - b)),
    "soft light": _soft_light,
    "max": lambda a, b: ops.maximum(a, b),
    "min": lambda a, b: ops.minimum(a, b),
    "divide": lambda a, b: a / b,
    "difference": lambda a, b: abs(a - b),
}
BLEND_MODES = tuple(_MODES)


def blend(
    base: object,
    layer: object,
    mode: str = "normal",
    opacity: object = 1.0,
    mask: object = None,
) -> Field:
    """Blend ``layer`` over ``base``: ``mix(base, f(base, layer), opacity * mask)``.

    Parameters
    ----------
    base, layer : Field, float or colour
        The two layers (fields, numbers, ``"#rrggbb"`` or tuples); channels broadcast as in
        arithmetic (a 1-channel layer over an RGB base applies to every channel).
    mode : str
        One of ``BLEND_MODES``: ``"normal"``, ``"add"``, ``"subtract"``, ``"multiply"``,
        ``"screen"``, ``"overlay"``, ``"soft light"``, ``"max"``, ``"min"``, ``"divide"``,
        ``"difference"`` (formulas in the module docstring).
    opacity : Field or float
        How much of the blended result replaces the base, 0 to 1 (default 1; a field
        varies it per pixel).
    mask : Field or float, optional
        Multiplies ``opacity`` (e.g. a 0/1 mask from a comparison).

    Returns
    -------
    Field

    Raises
    ------
    texlib.InvalidArgumentError
        (a ``ValueError``) For an unknown mode or a malformed colour.

    Examples
    --------
    >>> import texlib as tl
    >>> x, _ = tl.coords()
    >>> tl.blend(0.5, x, "multiply").render((1, 4)).tolist()
    [[0.0625, 0.1875, 0.3125, 0.4375]]
    >>> red = tl.blend((0.5, 0.5, 0.5), (1.0, 0.0, 0.0), "screen", opacity=0.5)
    >>> red.render((1, 1))[0, 0].tolist()
    [0.75, 0.5, 0.5]
    """
    check_choice("mode", mode, BLEND_MODES)
    a, b = ops.as_field(base, "base"), ops.as_field(layer, "layer")
    weight = ops.as_field(opacity, "opacity")
    if mask is not None:
        weight = weight * ops.as_field(mask, "mask")
    return ops.mix(a, _MODES[mode](a, b), weight)
