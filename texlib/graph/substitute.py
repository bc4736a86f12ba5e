"""Rewriting a graph's coordinates: the field evaluated somewhere else.

Every node reads position only through its inputs, which end at the coordinate nodes
``x`` and ``y``; replacing those (and nothing else) gives the same field at new coordinates:
``f(x + dx, y + dy)``. Nodes are copied only where something below them changed, so shared
subgraphs stay shared (and are computed once).
"""

from __future__ import annotations

from .field import Field
from .ops import Coord, as_field

__all__ = ["at_coordinates"]


def at_coordinates(field: Field, x: object, y: object) -> Field:
    """``field`` with its coordinates ``x`` and ``y`` replaced by the fields (or numbers)
    ``x`` and ``y``."""
    axes = (as_field(x, "x"), as_field(y, "y"))
    for name, axis in zip("xy", axes, strict=True):
        if axis.channels != 1:
            from ..errors import InvalidArgumentError

            raise InvalidArgumentError(f"{name} must have 1 channel, got {axis.channels}")
    memo: dict[int, Field] = {}

    def visit(node: Field) -> Field:
        if isinstance(node, Coord):
            return axes[node.axis]
        done = memo.get(id(node))
        if done is not None:
            return done
        result = node.with_inputs([visit(child) for child in node.inputs])
        memo[id(node)] = result
        return result

    return visit(field)
