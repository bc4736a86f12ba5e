"""Lattice generators: the node every noise and Voronoi texture is, and their argument checks.

Every generator evaluates at the lattice position ``scale * at`` (``at`` defaults to the
texture coordinates ``(x, y)``, so ``scale`` is the number of lattice cells across the unit
square: the lecture notes' ``noise(5x, 5y)`` is ``perlin(scale=5)``).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

from .._runtime.validate import check_int, check_real
from ..errors import ArgumentTypeError, InvalidArgumentError
from ..graph.codegen import Emitter, Val
from ..graph.derivatives import Jet, chain
from ..graph.field import Arity, Field, Interval, Packed, Refs
from ..graph.ops import as_field, coords

__all__ = [
    "MAX_SEED",
    "Generator",
    "LatticeJet",
    "check_at",
    "check_lattice",
    "check_seed",
]

MAX_SEED = 2**32 - 1
_MAX_PERIOD = 2**31


def check_seed(seed: object) -> int:
    """``seed`` as an int in [0, 2**32 - 1], else TypeError/ValueError."""
    return check_int("seed", seed, low=0, high=MAX_SEED)


def check_lattice(scale: object, seed: object, tileable: object) -> tuple[float, int]:
    """Check a generator's ``scale``, ``seed`` and ``tileable``; return ``(scale, seed)``."""
    scale = check_real("scale", scale, low=0, low_open=True)
    seed = check_seed(seed)
    if not isinstance(tileable, bool):
        raise ArgumentTypeError(f"tileable must be True or False, got {tileable!r}")
    if tileable and (not scale.is_integer() or scale > _MAX_PERIOD):
        raise InvalidArgumentError(
            f"scale must be an integer in [1, {_MAX_PERIOD}] when tileable=True (the tile "
            f"period is scale lattice cells), got {scale!r}"
        )
    return scale, seed


def check_at(at: object, *, dims: Sequence[int] = (2, 3)) -> tuple[Field, ...]:
    """``at`` (None, or a tuple of ``dims`` fields or numbers) as a tuple of 1-channel fields."""
    if at is None:
        return coords()
    shapes = " or ".join("(" + ", ".join(f"f{a}" for a in "xyz"[:d]) + ")" for d in dims)
    if isinstance(at, Field) or not isinstance(at, (tuple, list)):
        raise ArgumentTypeError(f"at must be a tuple {shapes} of fields or numbers, got {at!r}")
    if len(at) not in dims:
        listed = " or ".join(str(d) for d in dims)
        raise InvalidArgumentError(f"at must have {listed} components, got {len(at)}")
    fields = tuple(as_field(a, f"at[{i}]") for i, a in enumerate(at))
    for i, f in enumerate(fields):
        if f.channels != 1:
            raise InvalidArgumentError(
                f"at[{i}] must be a 1-channel field, got {f.channels} channels"
            )
    return fields


class Generator(Field):
    """A lattice generator node: ``kind`` is perlin, value, white or voronoi.

    Its kernel arguments are the reals ``scale`` then ``extra`` (generator-specific, e.g.
    Voronoi's jitter) and the uint ``seed``. :meth:`call` writes the device-function call at
    given lattice positions, which fractal sums reuse inside their octave loop.
    """

    def __init__(
        self,
        kind: str,
        function: str,
        source: str,
        at: tuple[Field, ...],
        scale: float,
        seed: int,
        tileable: bool,
        extra: Sequence[float] = (),
    ) -> None:
        self.kind = kind
        self.inputs = at
        self.dims = len(at)
        self.function = function.format(d=self.dims)
        self.includes = (source,)
        self.scale, self.seed, self.tileable = scale, seed, tileable
        self.extra = tuple(extra)

    def key(self) -> tuple[object, ...]:
        return ("generator", self.function, self.tileable)

    def arity(self) -> Arity:
        return Arity(reals=1 + len(self.extra), uints=1)

    def pack(self) -> Packed:
        return Packed(reals=(self.scale, *self.extra), uints=(self.seed,))

    def lattice_positions(self, em: Emitter, inputs: Sequence[Val], scale: str) -> list[str]:
        """Emit ``scale * at`` per axis in coordinate precision; return the variable names."""
        return [em.declare("coord", f"{em.as_coord(a.kind, a.exprs[0])} * {scale}") for a in inputs]

    def call(self, positions: Sequence[str], seed: str, period: str, extra: Sequence[str]) -> str:
        """The C expression evaluating this noise at lattice ``positions`` (a realv)."""
        return f"{self.function}({', '.join(positions)}, {seed}, {period})"

    def emit(self, em: Emitter, inputs: Sequence[Val], refs: Refs) -> Val:
        scale = refs.reals[0]
        pos = self.lattice_positions(em, inputs, scale)
        period = scale if self.tileable else "(coord_t)0"
        value = self.call(pos, refs.uints[0], period, refs.reals[1:])
        return Val("real", (em.declare("real", value),))

    # -- derivatives --------------------------------------------------------------------------

    #: lattice cells: the step of the central difference that differentiates a generator
    #: without an analytic derivative (value noise, Voronoi distances); small against a
    #: cell, large against float32's resolution of the fraction (2**-24)
    LATTICE_STEP = 2.0**-10

    def derivative_rule(self) -> str:
        """How the generator differentiates: ``"exact"`` (analytic, in the kernel),
        ``"zero"`` (piecewise constant) or ``"numeric"`` (a central difference in the
        lattice of :attr:`LATTICE_STEP` cells)."""
        return {"perlin": "exact", "white": "zero"}.get(self.kind, "numeric")

    def jet_exprs(
        self, em: Emitter, positions: Sequence[str], seed: str, period: str, extra: Sequence[str]
    ) -> tuple[str, list[str]]:
        """Emit the noise and its partial derivatives with respect to each lattice position
        component at ``positions``; return their variable names (realv). The value has the
        bits of :meth:`call`."""
        if self.derivative_rule() == "exact":
            names = [em.fresh() for _ in positions]
            d = em.fresh()
            em.line(f"realv {d}[{len(positions)}];")
            value = em.declare(
                "real", f"{self.function}_d({', '.join(positions)}, {seed}, {period}, {d})"
            )
            for a, name in enumerate(names):
                em.line(f"const realv {name} = {d}[{a}];")
            return value, names
        value = em.declare("real", self.call(positions, seed, period, extra))
        h = f"(coord_t){self.LATTICE_STEP!r}"
        names = []
        for a in range(len(positions)):
            ahead = [f"({p} + {h})" if i == a else p for i, p in enumerate(positions)]
            behind = [f"({p} - {h})" if i == a else p for i, p in enumerate(positions)]
            forward = self.call(ahead, seed, period, extra)
            backward = self.call(behind, seed, period, extra)
            half_inverse = f"(real_t){0.5 / self.LATTICE_STEP!r}"
            names.append(em.declare("real", f"({forward} - {backward}) * {half_inverse}"))
        return value, names

    def derivative(self, d: Sequence[Field | None], axis: int) -> Field | None:
        if self.derivative_rule() == "zero" or all(di is None for di in d):
            return None
        jet = jet_of(self, LatticeJet)
        return chain([jet[1 + a] for a in range(self.dims)], d)

    def value_range(self) -> Interval:
        """The documented range of the generator's values."""
        return (0.0, 1.0) if self.kind == "white" else (-1.0, 1.0)

    def interval(
        self, inputs: Sequence[Sequence[tuple[float, float]]]
    ) -> list[tuple[float, float]]:
        return [self.value_range()] * self.channels

    def describe(self) -> str:
        extra = ", tileable=True" if self.tileable else ""
        return f"{self.kind}(scale={self.scale:g}, seed={self.seed}{extra})"


def jet_of(node: Field, kind: type[Field]) -> Field:
    """The node's jet (built once per node, so x and y share it)."""
    partials = node.__dict__.get("_jet")
    # a copy of the node with new inputs (texlib.graph.substitute) must not reuse the original's
    stale = partials is not None and any(
        a is not b for a, b in zip(partials.inputs, node.inputs, strict=True)
    )
    if partials is None or stale:
        partials = kind(node)  # type: ignore[call-arg]
        node.__dict__["_jet"] = partials
    return partials


class LatticeJet(Jet):
    """A 1-channel generator's value (channel 0) and its partial derivatives with respect to
    each component of its ``at`` (channels 1 ..): the lattice derivatives times ``scale``."""

    def __init__(self, generator: Generator) -> None:
        self.source = self.generator = generator
        self.inputs = generator.inputs
        self.includes = generator.includes
        self.channels = 1 + generator.dims
        self.row_fusion = generator.row_fusion
        self.has_loop = generator.has_loop

    def key(self) -> tuple[object, ...]:
        return ("lattice-jet", self.generator.key())

    def arity(self) -> Arity:
        return self.generator.arity()

    def pack(self) -> Packed:
        return self.generator.pack()

    def emit(self, em: Emitter, inputs: Sequence[Val], refs: Refs) -> Val:
        gen = self.generator
        scale = refs.reals[0]
        pos = gen.lattice_positions(em, inputs, scale)
        period = scale if gen.tileable else "(coord_t)0"
        value, names = gen.jet_exprs(em, pos, refs.uints[0], period, refs.reals[1:])
        partials = (em.declare("real", f"{n} * (real_t){scale}") for n in names)
        return Val("real", (value, *partials))

    def interval(
        self, inputs: Sequence[Sequence[tuple[float, float]]]
    ) -> list[tuple[float, float]]:
        return [self.generator.value_range()] + [(-math.inf, math.inf)] * self.generator.dims

    def describe(self) -> str:
        return f"jet({self.generator.describe()})"
