"""The field graph: :class:`Field` and its node protocol, element-wise nodes, codegen, and
rendering (pixel grids with halos, points)."""

from .field import Arity, Field, Packed, Refs, RowFusion
from .ops import (
    abs,
    clamp,
    coords,
    cos,
    exp,
    floor,
    fract,
    log,
    maximum,
    minimum,
    mix,
    select,
    sin,
    smoothstep,
    split,
    sqrt,
    stack,
    step,
    tan,
    where,
)
from .precompile import precompile
from .render import show_source

__all__ = [
    "Arity",
    "Field",
    "Packed",
    "Refs",
    "RowFusion",
    "abs",
    "clamp",
    "coords",
    "cos",
    "exp",
    "floor",
    "fract",
    "log",
    "maximum",
    "minimum",
    "mix",
    "precompile",
    "select",
    "show_source",
    "sin",
    "smoothstep",
    "split",
    "sqrt",
    "stack",
    "step",
    "tan",
    "where",
]
