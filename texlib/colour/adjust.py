"""Tone adjustments: remap a range, image-editor levels, and curves through points."""

from __future__ import annotations

import math
from collections.abc import Sequence

from .._runtime.validate import check_real
from ..errors import ArgumentTypeError, InvalidArgumentError
from ..graph import ops
from ..graph.bounds import bounds
from ..graph.field import Field
from .ramp import ramp

__all__ = ["curve", "levels", "normalize", "remap"]


def _pair(name: str, value: object) -> tuple[float, float]:
    if not isinstance(value, Sequence) or isinstance(value, str) or len(value) != 2:
        raise ArgumentTypeError(f"{name} must be a pair (low, high), got {value!r}")
    lo, hi = (check_real(f"{name}[{i}]", v) for i, v in enumerate(value))
    return lo, hi


def remap(f: object, source: object, target: object = (0.0, 1.0)) -> Field:
    """Map the range ``source = (lo, hi)`` of ``f`` linearly onto ``target = (a, b)``:
    ``a + (f - lo) (b - a) / (hi - lo)`` (not clamped; ``a > b`` flips the values).

    Examples
    --------
    >>> import texlib as tl
    >>> x, _ = tl.coords()
    >>> tl.remap(x, (0.125, 0.875), (-1, 1)).render((1, 4)).tolist()
    [[-1.0, -0.3333333432674408, 0.3333333432674408, 1.0]]
    """
    lo, hi = _pair("source", source)
    a, b = _pair("target", target)
    if lo == hi:
        raise InvalidArgumentError(f"source must be a range with low != high, got {source!r}")
    return (ops.as_field(f, "f") - lo) * ((b - a) / (hi - lo)) + a


def normalize(f: object) -> Field:
    """``f`` mapped onto [0, 1] by the bounds its graph proves (:func:`texlib.bounds`), per
    channel: ``(f - low) / (high - low)``.

    The bounds are a proof, not the extremes a render happens to reach: the fBm of Perlin
    noise is proven within [-1, 1] (a weighted mean of octaves in [-1, 1]) but its values
    seldom leave [-0.6, 0.6], so ``normalize`` maps it to about [0.2, 0.8] and never
    outside [0, 1]. For a render's own extremes, remap by its min and max instead.

    Raises
    ------
    texlib.InvalidArgumentError
        If a channel has no finite bounds (it passes coordinates through, say) or a
        constant one.

    Examples
    --------
    >>> import texlib as tl
    >>> n = tl.perlin(scale=4, seed=1)
    >>> tl.bounds(n), tl.bounds(tl.normalize(3 * n + 1))
    ([(-1.0, 1.0)], [(0.0, 1.0)])
    """
    field = ops.as_field(f, "f")
    channels = []
    for k, (lo, hi) in enumerate(bounds(field)):
        if not (math.isfinite(lo) and math.isfinite(hi)) or lo == hi:
            raise InvalidArgumentError(
                f"f: channel {k} has no finite, non-constant bounds to normalize by "
                f"(proven: [{lo}, {hi}]); use remap(f, (low, high)) with bounds you know"
            )
        channel = field if field.channels == 1 else field[k]
        channels.append((channel - lo) * (1.0 / (hi - lo)))
    return channels[0] if len(channels) == 1 else ops.stack(*channels)


def levels(
    f: object,
    in_lo: float = 0.0,
    in_hi: float = 1.0,
    gamma: float = 1.0,
    out_lo: float = 0.0,
    out_hi: float = 1.0,
) -> Field:
    """Image-editor levels: ``out_lo + (out_hi - out_lo) s ** (1 / gamma)`` with
    ``s = clamp((f - in_lo) / (in_hi - in_lo), 0, 1)``.

    Parameters
    ----------
    f : Field or float
        The values (any channels; the same levels on each).
    in_lo, in_hi : float
        The input black and white points, ``in_lo < in_hi``.
    gamma : float
        Midtone gamma, > 0: above 1 brightens the midtones, below 1 darkens them.
    out_lo, out_hi : float
        The output black and white points.

    Examples
    --------
    >>> import texlib as tl
    >>> x, _ = tl.coords()
    >>> tl.levels(x, 0.25, 0.75).render((1, 4)).tolist()
    [[0.0, 0.25, 0.75, 1.0]]
    """
    in_lo, in_hi = check_real("in_lo", in_lo), check_real("in_hi", in_hi)
    if not in_lo < in_hi:
        raise InvalidArgumentError(f"in_lo must be below in_hi, got {in_lo!r} and {in_hi!r}")
    gamma = check_real("gamma", gamma, low=0.0, low_open=True)
    out_lo, out_hi = check_real("out_lo", out_lo), check_real("out_hi", out_hi)
    s = ops.clamp((ops.as_field(f, "f") - in_lo) / (in_hi - in_lo), 0.0, 1.0)
    if gamma != 1.0:
        s = s ** (1.0 / gamma)
    return s * (out_hi - out_lo) + out_lo


def curve(f: object, points: object, *, interp: str = "linear") -> Field:
    """A tone curve through ``points = [(x0, y0), (x1, y1), ...]`` (increasing x): linear
    between the points (smoothstep-eased with ``interp="ease"``), flat beyond the first
    and the last.

    Examples
    --------
    >>> import texlib as tl
    >>> x, _ = tl.coords()
    >>> tl.curve(x, [(0.0, 0.0), (0.5, 0.8), (1.0, 1.0)]).render((1, 4)).tolist()
    [[0.20000000298023224, 0.6000000238418579, 0.8500000238418579, 0.949999988079071]]
    """
    try:
        pairs = list(points)  # type: ignore[call-overload]
    except TypeError:
        raise ArgumentTypeError(
            f"points must be a sequence of (x, y) pairs, got {type(points).__name__}"
        ) from None
    for i, p in enumerate(pairs):
        if not isinstance(p, Sequence) or isinstance(p, str) or len(p) != 2:
            raise ArgumentTypeError(f"points[{i}] must be an (x, y) pair, got {p!r}")
        check_real(f"points[{i}] y", p[1])
    return ramp(f, [(p[0], float(p[1])) for p in pairs], interp=interp)
