"""Gradient maps: a value mapped to a colour by a list of stops.

A ramp of stops ``(p_0, c_0), ..., (p_n, c_n)`` (positions increasing) gives ``c_0`` at and
below ``p_0``, ``c_n`` at and above ``p_n``, and between ``p_i`` and ``p_i+1``

- ``"linear"``:   ``mix(c_i, c_i+1, s)`` with ``s = (t - p_i) / (p_i+1 - p_i)``,
- ``"ease"``:     the same with ``s`` through smoothstep (``3s^2 - 2s^3``: flat at the stops),
- ``"constant"``: ``c_i`` (bands, each stop's colour up to the next stop),
- ``"bspline"``:  the uniform cubic B-spline of the colours ``c_i-1 .. c_i+2`` at ``s`` (the
  end colours repeated past the ends): C2 smooth through the whole ramp, approximating (it
  passes near, not through, the inner stops' colours; Blender's "B-Spline" ramp).

With ``space="oklab"`` the colours (linear sRGB) are blended in Oklab and converted back,
so a ramp between complementary colours passes through perceptually even steps instead of
a grey middle.

Positions and colours are kernel arguments, so changing a colour or moving a stop never
rebuilds; the number of stops and the interpolation are the program's.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence

from .._runtime.validate import check_choice, check_real
from ..errors import ArgumentTypeError, InvalidArgumentError
from ..graph import ops
from ..graph.field import Field
from .oklab import from_oklab, oklab_of, to_oklab

__all__ = ["ramp"]

_INTERPOLATIONS = ("linear", "ease", "constant", "bspline")
_SPACES = ("linear", "oklab")


def _stops(stops: object) -> list[tuple[float, Field]]:
    try:
        items = list(stops)  # type: ignore[call-overload]
    except TypeError:
        raise ArgumentTypeError(
            f"stops must be a sequence of (position, colour) pairs, got {type(stops).__name__}"
        ) from None
    if not items:
        raise InvalidArgumentError("stops must hold at least one (position, colour) pair")
    pairs = []
    for i, item in enumerate(items):
        if not isinstance(item, Sequence) or isinstance(item, str) or len(item) != 2:
            raise ArgumentTypeError(f"stops[{i}] must be a (position, colour) pair, got {item!r}")
        position = check_real(f"stops[{i}] position", item[0])
        pairs.append((position, ops.as_field(item[1], f"stops[{i}] colour")))
    for i in range(1, len(pairs)):
        if not pairs[i][0] > pairs[i - 1][0]:
            raise InvalidArgumentError(
                f"stop positions must increase, got {pairs[i - 1][0]!r} then {pairs[i][0]!r}"
            )
    channels = {colour.channels for _, colour in pairs} - {1}
    if len(channels) > 1:
        raise InvalidArgumentError(f"stop colours must have one channel count, got {channels}")
    return pairs


def ramp(t: object, stops: object, *, interp: str = "linear", space: str = "linear") -> Field:
    """Map ``t`` to colours by ``stops``: a gradient map (colour ramp).

    Parameters
    ----------
    t : Field or float
        The value looked up (1 channel), e.g. a noise scaled to [0, 1].
    stops : sequence of (float, colour)
        ``(position, colour)`` pairs with increasing finite positions; a colour is a
        field, a number, ``"#rrggbb"`` or a tuple of 2-4 numbers (all with one channel
        count). Any number of stops.
    interp : {"linear", "ease", "constant", "bspline"}
        Between stops: linear, smoothstep-eased, the lower stop's colour, or a cubic
        B-spline of the neighbouring stops (module docstring).
    space : {"linear", "oklab"}
        Where colours blend: as given, or in Oklab (3-channel linear sRGB stops).

    Returns
    -------
    Field
        The colours' channel count.

    Raises
    ------
    texlib.InvalidArgumentError, texlib.ArgumentTypeError
        For no stops, positions that do not increase or are not finite, a malformed
        colour or mixed channel counts, an unknown ``interp``.

    Examples
    --------
    >>> import texlib as tl
    >>> x, _ = tl.coords()
    >>> wood = tl.ramp(x, [(0.25, "#000000"), (0.75, (1.0, 0.5, 0.0))])
    >>> wood.render((1, 4))[0].tolist()
    [[0.0, 0.0, 0.0], [0.25, 0.125, 0.0], [0.75, 0.375, 0.0], [1.0, 0.5, 0.0]]
    """
    check_choice("interp", interp, _INTERPOLATIONS)
    check_choice("space", space, _SPACES)
    value = ops.as_field(t, "t")
    if value.channels != 1:
        raise InvalidArgumentError(f"t must have 1 channel, got {value.channels}")
    pairs = _stops(stops)
    if space == "oklab":
        if any(colour.channels != 3 for _, colour in pairs):
            raise InvalidArgumentError("space='oklab' needs 3-channel (linear sRGB) stop colours")
        pairs = [(p, _in_oklab(c)) for p, c in pairs]
        return from_oklab(_blend(value, pairs, interp))
    return _blend(value, pairs, interp)


def _in_oklab(colour: Field) -> Field:
    constant = _constant_colour(colour)
    return ops.as_field(oklab_of(constant)) if constant is not None else to_oklab(colour)


def _constant_colour(colour: Field) -> tuple[float, ...] | None:
    if isinstance(colour, ops.Stack) and all(isinstance(c, ops.Const) for c in colour.inputs):
        return tuple(c.value for c in colour.inputs if isinstance(c, ops.Const))
    return None


def _bspline(value: Field, pairs: Sequence[tuple[float, Field]]) -> Field:
    """The uniform cubic B-spline of the colours, segment by segment."""
    colours = [pairs[0][1], *(c for _, c in pairs), pairs[-1][1]]  # ends repeated
    result = pairs[0][1] if len(pairs) == 1 else None
    for i, ((p0, _), (p1, _)) in enumerate(itertools.pairwise(pairs)):
        width = p1 - p0
        if not math.isfinite(width):
            raise InvalidArgumentError(f"stops at {p0!r} and {p1!r} are too far apart")
        s = ops.clamp((value - p0) / width, 0.0, 1.0)
        s2 = s * s
        s3 = s2 * s
        u = 1.0 - s
        b0 = u * u * u * (1 / 6)
        b1 = (3.0 * s3 - 6.0 * s2 + 4.0) * (1 / 6)
        b2 = (-3.0 * s3 + 3.0 * s2 + 3.0 * s + 1.0) * (1 / 6)
        b3 = s3 * (1 / 6)
        c = colours[i : i + 4]
        segment = c[0] * b0 + c[1] * b1 + c[2] * b2 + c[3] * b3
        result = segment if result is None else ops.select(value > p0, segment, result)
    assert result is not None
    return result


def _blend(value: Field, pairs: Sequence[tuple[float, Field]], interp: str) -> Field:
    if interp == "bspline":
        return _bspline(value, pairs)
    result = pairs[0][1]
    for (p0, c0), (p1, c1) in itertools.pairwise(pairs):
        if interp == "constant":
            segment = c1
            result = ops.select(value >= p1, segment, result)
            continue
        width = p1 - p0
        if not math.isfinite(width):
            raise InvalidArgumentError(f"stops at {p0!r} and {p1!r} are too far apart")
        s = ops.clamp((value - p0) / width, 0.0, 1.0)
        if interp == "ease":
            s = s * s * (3 - 2 * s)
        result = ops.select(value > p0, ops.mix(c0, c1, s), result)
    return result
