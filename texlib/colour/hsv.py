"""Hue, saturation and value adjustments of RGB fields (the hexcone model, Smith 1978).

v = max(r, g, b),  c = v - min(r, g, b),  s = c / v (0 where v = 0)
h = ((g - b) / c mod 6, (b - r) / c + 2, (r - g) / c + 4) / 6   where v is r, g, b
back: channel n (5, 3, 1 for r, g, b) = v - v s clamp(min(k, 4 - k), 0, 1),
      k = (n + 6 h) mod 6
"""

from __future__ import annotations

from .._runtime.validate import check_real
from ..errors import InvalidArgumentError
from ..graph import ops
from ..graph.field import Field

__all__ = ["hsv_adjust", "hsv_to_rgb", "rgb_to_hsv"]


def _rgb(rgb: object) -> Field:
    field = ops.as_field(rgb, "rgb")
    if field.channels != 3:
        raise InvalidArgumentError(f"rgb must have 3 channels, got {field.channels}")
    return field


def rgb_to_hsv(rgb: object) -> Field:
    """RGB (3 channels, in [0, 1]) to ``(h, s, v)``: hue in turns [0, 1), saturation and
    value in [0, 1] (hue 0 where the colour is grey)."""
    r, g, b = ops.split(_rgb(rgb))
    v = ops.maximum(ops.maximum(r, g), b)
    c = v - ops.minimum(ops.minimum(r, g), b)
    grey = c <= 0
    safe_c = ops.select(grey, 1.0, c)
    sixths = ops.select(
        r >= v,  # v is the maximum: r >= v where r is it
        6.0 * ops.fract((g - b) / safe_c * (1.0 / 6.0)),
        ops.select(g >= v, (b - r) / safe_c + 2.0, (r - g) / safe_c + 4.0),
    )
    h = ops.select(grey, 0.0, ops.fract(sixths * (1.0 / 6.0)))
    s = ops.select(v <= 0, 0.0, c / ops.select(v <= 0, 1.0, v))
    return ops.stack(h, s, v)


def hsv_to_rgb(hsv: object) -> Field:
    """``(h, s, v)`` (hue in turns, any real; s, v in [0, 1]) to RGB."""
    field = ops.as_field(hsv, "hsv")
    if field.channels != 3:
        raise InvalidArgumentError(f"hsv must have 3 channels, got {field.channels}")
    h, s, v = ops.split(field)
    channels = []
    for n in (5.0, 3.0, 1.0):
        k = 6.0 * ops.fract((n + 6.0 * h) * (1.0 / 6.0))
        channels.append(v - v * s * ops.clamp(ops.minimum(k, 4.0 - k), 0.0, 1.0))
    return ops.stack(*channels)


def hsv_adjust(
    rgb: object, *, hue: float = 0.0, saturation: float = 1.0, value: float = 1.0
) -> Field:
    """Shift the hue and scale the saturation and value of an RGB field.

    Parameters
    ----------
    rgb : Field or colour
        3 channels in [0, 1].
    hue : float
        Hue shift in turns (0.5: the complementary hue; any real).
    saturation, value : float
        Factors (>= 0) on saturation and value; saturation is clamped to [0, 1] after.

    Returns
    -------
    Field
        3 channels (value may exceed 1 for ``value > 1``).

    Examples
    --------
    >>> import texlib as tl
    >>> tl.hsv_adjust("#ff0000", hue=1 / 3).render((1, 1))[0, 0].round(6).tolist()
    [0.0, 1.0, 0.0]
    """
    hue = check_real("hue", hue)
    saturation = check_real("saturation", saturation, low=0)
    value = check_real("value", value, low=0)
    h, s, v = ops.split(rgb_to_hsv(rgb))
    adjusted = ops.stack(h + hue, ops.clamp(s * saturation, 0.0, 1.0), v * value)
    return hsv_to_rgb(adjusted)
