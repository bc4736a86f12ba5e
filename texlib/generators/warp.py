"""Domain warps: a field evaluated at coordinates moved by another field.

``warp(f, by, amount)(x, y) = f(x + amount bx(x, y), y + amount by(x, y))`` with ``(bx, by)``
the two channels of ``by``; ``directional_warp(f, by, angle, amount)`` moves along one
direction by a 1-channel field. Tileable inputs give tileable results (a periodic field of
periodic coordinates), and the warp fuses into the one kernel of a render.
"""

from __future__ import annotations

import math

from .._runtime.validate import check_real
from ..errors import InvalidArgumentError
from ..graph import ops
from ..graph.field import Field
from ..graph.substitute import at_coordinates

__all__ = ["directional_warp", "warp"]


def warp(f: object, by: object, amount: object = 0.1) -> Field:
    """``f`` at coordinates displaced by the 2-channel field ``by`` times ``amount``.

    Parameters
    ----------
    f : Field
        The field to warp (any channels).
    by : Field or (Field, Field)
        The displacement ``(dx, dy)`` in texture units per unit of ``amount``: a 2-channel
        field (e.g. ``tl.stack(n1, n2)``) or a pair of 1-channel fields.
    amount : Field or float
        Strength (default 0.1: a tenth of the unit square per unit of ``by``).

    Returns
    -------
    Field

    Examples
    --------
    >>> import texlib as tl
    >>> x, y = tl.coords()
    >>> moved = tl.warp(x, tl.stack(0.25, 0.0), amount=1.0)  # x + 0.25
    >>> moved.render((1, 4)).tolist()
    [[0.375, 0.625, 0.875, 1.125]]
    """
    field = ops.as_field(f, "f")
    if isinstance(by, (tuple, list)) and len(by) == 2 and all(isinstance(b, Field) for b in by):
        dx, dy = ops.as_field(by[0], "by[0]"), ops.as_field(by[1], "by[1]")
    else:
        displacement = ops.as_field(by, "by")
        if displacement.channels != 2:
            raise InvalidArgumentError(
                f"by must have 2 channels (dx, dy), got {displacement.channels}"
            )
        dx, dy = displacement[0], displacement[1]
    strength = ops.as_field(amount, "amount")
    x, y = ops.coords()
    return at_coordinates(field, x + strength * dx, y + strength * dy)


def directional_warp(f: object, by: object, angle: float = 0.0, amount: object = 0.1) -> Field:
    """``f`` at coordinates moved along one direction by the 1-channel field ``by``.

    Parameters
    ----------
    f : Field
        The field to warp.
    by : Field
        1 channel: how far to move, per unit of ``amount``.
    angle : float
        Direction in degrees: 0 moves along +x, 90 along +y (down, texture coordinates).
    amount : Field or float
        Strength in texture units per unit of ``by``.

    Returns
    -------
    Field

    Examples
    --------
    >>> import texlib as tl
    >>> x, y = tl.coords()
    >>> tl.directional_warp(y, 0.5, angle=90, amount=1.0).render((2, 1)).ravel().tolist()
    [0.75, 1.25]
    """
    field = ops.as_field(f, "f")
    step = ops.as_field(by, "by")
    if step.channels != 1:
        raise InvalidArgumentError(f"by must have 1 channel, got {step.channels}")
    theta = math.radians(check_real("angle", angle))
    strength = ops.as_field(amount, "amount")
    x, y = ops.coords()
    move = strength * step
    return at_coordinates(field, x + math.cos(theta) * move, y + math.sin(theta) * move)
