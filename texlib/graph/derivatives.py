"""Derivatives of fields: forward-mode differentiation as a rewrite of the graph.

``gradient(f)`` walks ``f``'s graph from the coordinates up and asks every node, through the
node protocol's :meth:`Field.derivative <texlib.graph.field.Field.derivative>`, for its
derivative along ``x`` (then ``y``) given its inputs' derivatives along it: the chain rule,
node by node, as in forward-mode automatic differentiation with dual numbers. The derivative
nodes join the value's nodes in one graph, so a render of ``f`` and its gradient is one
fused kernel in which the two share every common subexpression (each shared node is emitted
once). Only the nodes an output depends on are differentiated; ``None`` stands for an exact
zero, so constants and piecewise-constant branches cost nothing.

The rules (``docs/texturing.md``, "Derivative rules"): arithmetic and the element-wise
functions by their calculus; ``floor``, ``step``, comparisons, white noise and Voronoi
cell values, ids and positions are piecewise constant, with derivative 0 (their jumps are
not seen); ``fract`` has the derivative of its argument; ``minimum``/``maximum``/``clamp``/
``select`` take the derivative of the branch they pick; Perlin noise (and its fractal
sums) differentiate analytically in the kernel; other lattice generators and image lookups
by a central difference of the node alone (``Field.derivative_step``).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

from ..errors import ArgumentTypeError, InvalidArgumentError
from .field import Field

__all__ = [
    "Footprinted",
    "Jet",
    "add",
    "chain",
    "gradient",
    "mul",
    "neg",
    "resolve_footprints",
    "scale",
    "share_jets",
    "sub",
    "zero_like",
]

Derivative = Field | None  # None: exactly zero


def gradient(field: object) -> tuple[Field, Field]:
    """The partial derivatives ``(df/dx, df/dy)`` of ``field`` in texture units.

    Parameters
    ----------
    field : Field
        Any field (multi-channel fields give multi-channel derivatives).

    Returns
    -------
    (Field, Field)
        ``df/dx`` and ``df/dy``, each with ``field``'s channels: per unit of texture
        coordinate (a render over the unit square at any resolution gives the same
        values), evaluated exactly where the graph's nodes allow (rules in the module
        docstring).

    Raises
    ------
    texlib.ArgumentTypeError
        If ``field`` is not a Field.

    Examples
    --------
    >>> import texlib as tl
    >>> x, y = tl.coords()
    >>> dx, dy = (x * x * y).gradient()
    >>> tl.stack(dx, dy).sample([0.5], [2.0]).tolist()  # (2 x y, x^2)
    [[2.0, 0.25]]
    """
    if not isinstance(field, Field):
        raise ArgumentTypeError(f"field must be a texlib Field, got {type(field).__name__}")
    return (
        _materialise(field, _along(field, 0)),
        _materialise(field, _along(field, 1)),
    )


def _along(root: Field, axis: int) -> Derivative:
    """``root``'s derivative along coordinate ``axis``, node by node (inputs first)."""
    from .codegen import topo_order

    done: dict[int, Derivative] = {}
    for node in topo_order(root):
        inputs = [done[id(child)] for child in node.inputs]
        d = node.derivative(inputs, axis)
        if d is not None and d.channels != node.channels:
            d = _broadcast(d, node.channels)
        done[id(node)] = d
    return done[id(root)]


def _broadcast(d: Field, channels: int) -> Field:
    from .ops import Stack

    if d.channels != 1:
        raise InvalidArgumentError(
            f"a derivative has {d.channels} channels where its node has {channels}"
        )
    return Stack([d] * channels)


def _materialise(field: Field, d: Derivative) -> Field:
    return zero_like(field) if d is None else d


def zero_like(field: Field) -> Field:
    """A constant 0 with ``field``'s channels."""
    from .ops import Const, Stack

    return Const(0.0) if field.channels == 1 else Stack([Const(0.0)] * field.channels)


# -- arithmetic on derivatives, with None as an exact zero --------------------------------------


def _is_one(f: Derivative) -> bool:
    from .ops import Const

    return isinstance(f, Const) and f.value == 1.0


def add(a: Derivative, b: Derivative) -> Derivative:
    """``a + b``."""
    if a is None:
        return b
    if b is None:
        return a
    return a + b


def sub(a: Derivative, b: Derivative) -> Derivative:
    """``a - b``."""
    if b is None:
        return a
    return -b if a is None else a - b


def neg(a: Derivative) -> Derivative:
    """``-a``."""
    return None if a is None else -a


def mul(a: Derivative, b: Derivative) -> Derivative:
    """``a * b`` (either may be a value, not a derivative)."""
    if a is None or b is None:
        return None
    if _is_one(a):
        return b
    if _is_one(b):
        return a
    return a * b


def scale(factor: Field | float, d: Derivative) -> Derivative:
    """``factor * d``."""
    if d is None:
        return None
    if isinstance(factor, (int, float)):
        if factor == 0:
            return None
        if factor == 1:
            return d
    return mul(factor if isinstance(factor, Field) else _const(factor), d)


def _const(value: float) -> Field:
    from .ops import Const

    return Const(value)


def chain(partials: Sequence[Field], d: Sequence[Derivative]) -> Derivative:
    """``sum_i partials[i] * d[i]``: the chain rule through a node's inputs."""
    total: Derivative = None
    for p, di in zip(partials, d, strict=True):
        total = add(total, mul(p, di))
    return total


class Jet(Field):
    """A node's value (channel 0) and its partial derivatives (channels 1 ..), computed
    together: what a node with an analytic rule hands its derivatives through. ``source``
    is the node whose value channel 0 carries, bit for bit; :func:`share_jets` reads it from
    the jet wherever both are in one graph, so the work is done once."""

    source: Field


class Footprinted(Field):
    """A node that reads how far a pixel's footprint stretches in its lattice: its inputs
    are its ``dims`` coordinates ``at`` and, last, the stretch ``max_i |grad at_i|`` (texture
    units of ``at_i`` per texture unit of the render), which :func:`resolve_footprints`
    derives from the graph as rendered, so warps and scales applied around the node
    count; where it is the same in every pixel (scales and rotations, no warp) it is one
    constant, a number (kind ``num``) in the generated code. With ``antialias`` off a node
    takes no stretch input."""

    dims: int = 2
    antialias: bool = False


def _stretch(at: Sequence[Field]) -> Field:
    from .ops import Const, maximum, sqrt

    stretch: Field | None = None
    for component in at:
        gx, gy = _along(component, 0), _along(component, 1)
        if gx is None and gy is None:
            continue
        squared = add(mul(gx, gx), mul(gy, gy))
        assert squared is not None
        length = sqrt(squared)
        stretch = length if stretch is None else maximum(stretch, length)
    return Const(0.0) if stretch is None else _folded(stretch)


def _folded(stretch: Field) -> Field:
    """``stretch`` as one :class:`~texlib.graph.ops.Const` where it is a function of
    constants alone (no warp: scales, rotations), its value by interval arithmetic (exact
    there); such a stretch is the same in every pixel, and a node reading it as a number
    (kind ``num``) can take its footprint as a scalar."""
    from .bounds import bounds
    from .codegen import topo_order
    from .ops import Const

    if any(not node.inputs and not isinstance(node, Const) for node in topo_order(stretch)):
        return stretch
    ((low, high),) = bounds(stretch)
    return Const(low) if low == high and math.isfinite(low) else stretch


def resolve_footprints(root: Field) -> Field:
    """``root`` with the stretch input of every band-limited :class:`Footprinted` node
    derived from its coordinates' derivatives in this graph."""
    from .codegen import topo_order

    order = topo_order(root)
    if not any(isinstance(n, Footprinted) and n.antialias for n in order):
        return root
    new: dict[int, Field] = {}
    for node in order:
        inputs = tuple(new[id(child)] for child in node.inputs)
        if isinstance(node, Footprinted) and node.antialias:
            inputs = (*inputs[: node.dims], _stretch(inputs[: node.dims]))
        new[id(node)] = node.with_inputs(inputs)
    return new[id(root)]


def share_jets(root: Field) -> Field:
    """``root`` with every node that has its :class:`Jet` in the graph replaced by the jet's
    channel 0 (the same bits, without evaluating the node twice)."""
    from .codegen import topo_order
    from .ops import Channels

    order = topo_order(root)
    jets = {id(node.source): node for node in order if isinstance(node, Jet)}
    if not jets:
        return root
    new: dict[int, Field] = {}

    def rebuilt(node: Field) -> Field:
        return node.with_inputs([new[id(child)] for child in node.inputs])

    for node in order:
        if id(node) in new:  # a jet, rebuilt with its source
            continue
        jet = jets.get(id(node))
        if jet is None:
            new[id(node)] = rebuilt(node)
            continue
        shared = rebuilt(jet)  # the same inputs as its source, already rebuilt
        new[id(jet)] = shared
        new[id(node)] = Channels(shared, [0])
    return new[id(root)]


def numeric(node: Field, d: Sequence[Derivative], step: float) -> Derivative:
    """The chain rule with each partial derivative taken by a central difference of ``node``
    alone: ``(node(a_i + h) - node(a_i - h)) / 2h`` for ``h = step`` in the input's units."""

    partials: list[Field] = []
    used: list[Derivative] = []
    for i, di in enumerate(d):
        if di is None:
            continue
        shifted = []
        for sign in (1.0, -1.0):
            inputs = list(node.inputs)
            inputs[i] = inputs[i] + sign * step
            shifted.append(node.with_inputs(inputs))
        partials.append((shifted[0] - shifted[1]) * (0.5 / step))
        used.append(di)
    return chain(partials, used)
