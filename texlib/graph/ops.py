"""Element-wise nodes of the field graph and the functions that build them.

Coordinates, numbers and colours, arithmetic (``+ - * / **``, ``abs``), comparisons
(``< <= > >=``, giving 0/1 masks), the element-wise functions (``sin cos tan floor fract
sqrt exp log minimum maximum clamp mix smoothstep step select``), and ``stack``, channel
access (``rgb[0]``, ``rgb[1:3]``) and ``split`` for multi-channel fields. Each node keeps
the precision its operands allow: exact arithmetic on coordinates stays in coordinate
precision (double on fp64 devices), so a generator fed ``at=(x + 1e8, y)`` keeps every bit.
"""

from __future__ import annotations

import builtins
import numbers
from collections.abc import Callable, Sequence
from types import NotImplementedType
from typing import TypeGuard

from ..errors import ArgumentTypeError, InvalidArgumentError
from . import derivatives as dv
from .bounds import Interval, op_interval, powi_interval
from .codegen import Emitter, Val
from .field import Arity, Field, Packed, Refs

__all__ = [
    "Channels",
    "Const",
    "Coord",
    "Op",
    "PowInt",
    "Stack",
    "abs",
    "acos",
    "as_field",
    "asin",
    "atan",
    "atan2",
    "binary",
    "channel",
    "clamp",
    "colour_channels",
    "coords",
    "cos",
    "exp",
    "floor",
    "fract",
    "log",
    "maximum",
    "minimum",
    "mix",
    "select",
    "sin",
    "smoothstep",
    "split",
    "sqrt",
    "stack",
    "step",
    "tan",
    "where",
]


def _is_number(value: object) -> TypeGuard[numbers.Real]:
    return isinstance(value, numbers.Real) and not isinstance(value, bool)


def as_field(value: object, name: str = "value") -> Field:
    """Return ``value`` as a Field: numbers become constants, colours (a hex string or a
    tuple of 2-4 numbers) constant multi-channel fields; TypeError otherwise."""
    if isinstance(value, Field):
        return value
    if _is_number(value):
        return Const(float(value))
    channels = colour_channels(value, name)
    if channels is not None:
        return Stack([Const(c) for c in channels])
    raise ArgumentTypeError(
        f"{name} must be a Field or a real number (or a colour: '#rrggbb' or a tuple of 2-4 "
        f"numbers), got {type(value).__name__} {value!r}"
    )


def colour_channels(value: object, name: str = "colour") -> tuple[float, ...] | None:
    """The channels of a colour: ``"#rgb"``, ``"#rrggbb"`` or ``"#rrggbbaa"`` (each byte
    over 255, as written: no colour-space conversion), or a tuple or list of 2-4 numbers;
    None when ``value`` is neither."""
    if isinstance(value, str) and value.startswith("#"):
        digits = value[1:]
        if len(digits) == 3:  # "#rgb": each digit doubled
            digits = "".join(d * 2 for d in digits)
        if len(digits) not in (6, 8) or not set(digits) <= set("0123456789abcdefABCDEF"):
            raise InvalidArgumentError(
                f"{name}: a colour string must be '#rgb', '#rrggbb' or '#rrggbbaa', got {value!r}"
            )
        return tuple(int(digits[i : i + 2], 16) / 255.0 for i in range(0, len(digits), 2))
    if isinstance(value, (tuple, list)) and value and all(_is_number(v) for v in value):
        if not 2 <= len(value) <= 4:
            raise InvalidArgumentError(
                f"{name}: a colour tuple needs 2-4 channels, got {len(value)}"
            )
        return tuple(float(v) for v in value)
    return None


class Coord(Field):
    """The texture coordinate ``x`` (axis 0) or ``y`` (axis 1), in coordinate precision."""

    def __init__(self, axis: int) -> None:
        self.axis = axis

    def key(self) -> tuple[object, ...]:
        return ("coord", self.axis)

    def emit(self, em: Emitter, inputs: Sequence[Val], refs: Refs) -> Val:
        return Val("coord", (f"{'xy'[self.axis]}s[{em.row}]",))

    def derivative(self, d: Sequence[Field | None], axis: int) -> Field | None:
        return _ONE if axis == self.axis else None

    def describe(self) -> str:
        return "xy"[self.axis]


class Const(Field):
    """A number (a kernel argument, so changing it does not rebuild)."""

    def __init__(self, value: float) -> None:
        self.value = float(value)

    def arity(self) -> Arity:
        return Arity(reals=1)

    def pack(self) -> Packed:
        return Packed(reals=(self.value,))

    def emit(self, em: Emitter, inputs: Sequence[Val], refs: Refs) -> Val:
        return Val("num", (refs.reals[0],))

    def derivative(self, d: Sequence[Field | None], axis: int) -> Field | None:
        return None

    def interval(self, inputs: Sequence[Sequence[Interval]]) -> list[Interval]:
        return [(self.value, self.value)]

    def describe(self) -> str:
        return repr(self.value)


_ONE = Const(1.0)


# name: (C template, result kind: "exact" keeps coordinate precision, "real" does not)
_OPS = {
    "add": ("({0} + {1})", "exact"),
    "sub": ("({0} - {1})", "exact"),
    "mul": ("({0} * {1})", "exact"),
    "div": ("({0} / {1})", "exact"),
    "neg": ("(-{0})", "exact"),
    "abs": ("fabs({0})", "exact"),
    "floor": ("floor({0})", "exact"),
    "fract": ("({0} - floor({0}))", "exact"),
    "minimum": ("fmin({0}, {1})", "exact"),
    "maximum": ("fmax({0}, {1})", "exact"),
    "clamp": ("fmin(fmax({0}, {1}), {2})", "exact"),
    "pow": ("pow({0}, {1})", "real"),
    "sin": ("TL_SIN({0})", "real"),
    "cos": ("TL_COS({0})", "real"),
    "tan": ("TL_TAN({0})", "real"),
    "sqrt": ("TL_SQRT({0})", "real"),
    "exp": ("TL_EXP({0})", "real"),
    "log": ("TL_LOG({0})", "real"),
    "asin": ("asin({0})", "real"),
    "acos": ("acos({0})", "real"),
    "atan": ("atan({0})", "real"),
    "atan2": ("atan2({0}, {1})", "real"),
    "mix": ("({0} + ({1} - {0}) * {2})", "real"),
    "smoothstep": ("tl_smoothstep({0}, {1}, {2})", "real"),
    # masks: 1 where the comparison holds, else 0 (NaN compares false); {T} is the result type
    "lt": ("TL_SELECT(({T})0, ({T})1, {0} < {1})", "exact"),
    "le": ("TL_SELECT(({T})0, ({T})1, {0} <= {1})", "exact"),
    "gt": ("TL_SELECT(({T})0, ({T})1, {0} > {1})", "exact"),
    "ge": ("TL_SELECT(({T})0, ({T})1, {0} >= {1})", "exact"),
    "step": ("TL_SELECT(({T})0, ({T})1, {1} >= {0})", "exact"),
    "select": ("TL_SELECT({2}, {1}, {0} != ({T})0)", "exact"),
}
_SYMBOLS = {
    "add": "+",
    "sub": "-",
    "mul": "*",
    "div": "/",
    "pow": "**",
    "lt": "<",
    "le": "<=",
    "gt": ">",
    "ge": ">=",
}
_CTYPES = {"num": "coord_t", "coord": "coordv", "real": "realv"}


def _broadcast_channels(op: str, fields: Sequence[Field], names: Sequence[str]) -> int:
    channels = {f.channels for f in fields} - {1}
    if len(channels) > 1:
        listed = ", ".join(f"{n} has {f.channels}" for n, f in zip(names, fields, strict=True))
        raise InvalidArgumentError(
            f"{op}: fields of mismatched channels ({listed}); channel counts must be equal or 1"
        )
    return channels.pop() if channels else 1


class Op(Field):
    """An element-wise operation; multi-channel operands broadcast against 1-channel ones."""

    def __init__(
        self, op: str, inputs: Sequence[Field], names: Sequence[str] | None = None
    ) -> None:
        self.op = op
        self.inputs = tuple(inputs)
        names = names or [f"argument {i + 1}" for i in range(len(self.inputs))]
        self.channels = _broadcast_channels(op, self.inputs, names)
        self.includes = ("common/interp.cl",) if op == "smoothstep" else ()

    def key(self) -> tuple[object, ...]:
        return ("op", self.op)

    def emit(self, em: Emitter, inputs: Sequence[Val], refs: Refs) -> Val:
        template, mode = _OPS[self.op]
        kind = em.promote(*(a.kind for a in inputs)) if mode == "exact" else "real"
        exprs = []
        for k in range(self.channels):
            operands = [em.as_vector(a.kind, kind, a.exprs[k % a.channels]) for a in inputs]
            exprs.append(em.declare(kind, template.format(*operands, T=_CTYPES[kind])))
        return Val(kind, tuple(exprs))

    def derivative(self, d: Sequence[Field | None], axis: int) -> Field | None:
        return _op_derivative(self, d)

    def interval(self, inputs: Sequence[Sequence[Interval]]) -> list[Interval]:
        return [op_interval(self.op, [i[k % len(i)] for i in inputs]) for k in range(self.channels)]

    def describe(self) -> str:
        parts = [c.describe() for c in self.inputs]
        if self.op in _SYMBOLS:
            return f"({parts[0]} {_SYMBOLS[self.op]} {parts[1]})"
        if self.op == "neg":
            return f"(-{parts[0]})"
        return f"{self.op}({', '.join(parts)})"


class Stack(Field):
    """Channels of several fields side by side (2-4 channels in all)."""

    def __init__(self, fields: Sequence[Field]) -> None:
        self.inputs = tuple(fields)
        self.channels = sum(f.channels for f in self.inputs)

    def emit(self, em: Emitter, inputs: Sequence[Val], refs: Refs) -> Val:
        kind = em.promote(*(a.kind for a in inputs))
        exprs = [em.as_vector(a.kind, kind, e) for a in inputs for e in a.exprs]
        return Val(kind, tuple(exprs))

    def derivative(self, d: Sequence[Field | None], axis: int) -> Field | None:
        if all(di is None for di in d):
            return None
        pairs = zip(self.inputs, d, strict=True)
        return Stack([dv.zero_like(f) if di is None else di for f, di in pairs])

    def interval(self, inputs: Sequence[Sequence[Interval]]) -> list[Interval]:
        return [i for channels in inputs for i in channels]

    def describe(self) -> str:
        return f"stack({', '.join(c.describe() for c in self.inputs)})"


class Channels(Field):
    """Some channels of a field, in a given order (``rgb[0]``, ``rgb[1:3]``, ``split``)."""

    def __init__(self, field: Field, indices: Sequence[int]) -> None:
        self.inputs = (field,)
        self.indices = tuple(indices)
        self.channels = len(self.indices)

    def key(self) -> tuple[object, ...]:
        return ("channels", self.indices)

    def emit(self, em: Emitter, inputs: Sequence[Val], refs: Refs) -> Val:
        (value,) = inputs
        return Val(value.kind, tuple(value.exprs[i] for i in self.indices))

    def derivative(self, d: Sequence[Field | None], axis: int) -> Field | None:
        (di,) = d
        return None if di is None else Channels(di, self.indices)

    def interval(self, inputs: Sequence[Sequence[Interval]]) -> list[Interval]:
        return [inputs[0][i] for i in self.indices]

    def describe(self) -> str:
        picked = self.indices[0] if len(self.indices) == 1 else list(self.indices)
        return f"{self.inputs[0].describe()}[{picked}]"


class PowInt(Field):
    """``a ** n`` for a small integer ``n``, as multiplications (repeated squaring): exact
    where the products are, and far cheaper than ``pow``. ``n`` is part of the program."""

    LIMIT = 16

    def __init__(self, base: Field, exponent: int) -> None:
        self.inputs = (base,)
        self.exponent = int(exponent)
        self.channels = base.channels

    def key(self) -> tuple[object, ...]:
        return ("powi", self.exponent)

    def emit(self, em: Emitter, inputs: Sequence[Val], refs: Refs) -> Val:
        (value,) = inputs
        kind = value.kind
        exprs = []
        for expr in value.exprs:
            result, square, n = "", expr, builtins.abs(self.exponent)
            while n:
                if n & 1:
                    result = square if not result else em.declare(kind, f"({result} * {square})")
                n >>= 1
                if n:
                    square = em.declare(kind, f"({square} * {square})")
            if not result:  # n = 0: one
                result = em.declare(kind, f"(({_CTYPES[kind]})1)")
            if self.exponent < 0:
                result = em.declare(kind, f"((({_CTYPES[kind]})1) / {result})")
            exprs.append(result)
        return Val(kind, tuple(exprs))

    def derivative(self, d: Sequence[Field | None], axis: int) -> Field | None:
        n = self.exponent
        if n == 0:
            return None
        lower = self.inputs[0] if n == 1 else PowInt(self.inputs[0], n - 1)
        return dv.mul(lower * float(n), d[0])

    def interval(self, inputs: Sequence[Sequence[Interval]]) -> list[Interval]:
        return [powi_interval(i, self.exponent) for i in inputs[0]]

    def describe(self) -> str:
        return f"({self.inputs[0].describe()} ** {self.exponent})"


def _zero_if_none(d: Field | None) -> Field:
    return Const(0.0) if d is None else d


def _op_derivative(node: Op, d: Sequence[Field | None]) -> Field | None:
    """The calculus of each element-wise operation (piecewise-constant ones: zero; the
    branch-picking ones: the derivative of the branch picked)."""
    op, a = node.op, node.inputs
    if all(di is None for di in d) or op in _PIECEWISE_CONSTANT:
        return None
    if op == "add":
        return dv.add(d[0], d[1])
    if op == "sub":
        return dv.sub(d[0], d[1])
    if op == "neg":
        return dv.neg(d[0])
    if op == "mul":
        return dv.add(dv.mul(d[0], a[1]), dv.mul(a[0], d[1]))
    if op == "div":  # (a' - (a / b) b') / b
        return dv.mul(dv.sub(d[0], dv.mul(node, d[1])), 1 / a[1])
    if op == "fract":
        return d[0]
    if op == "abs":
        return None if d[0] is None else select(a[0] < 0, -d[0], d[0])
    if op in ("minimum", "maximum"):
        picks_a = a[0] <= a[1] if op == "minimum" else a[0] >= a[1]
        return select(picks_a, _zero_if_none(d[0]), _zero_if_none(d[1]))
    if op == "clamp":
        inner = select(a[0] > a[2], _zero_if_none(d[2]), _zero_if_none(d[0]))
        return select(a[0] < a[1], _zero_if_none(d[1]), inner)
    if op == "select":
        return select(a[0], _zero_if_none(d[1]), _zero_if_none(d[2]))
    if op == "mix":  # a' + (b' - a') t + (b - a) t'
        da, db, dt = d
        return dv.add(dv.add(da, dv.mul(dv.sub(db, da), a[2])), dv.mul(a[1] - a[0], dt))
    if op == "smoothstep":  # 6 t (1 - t) t', t the clamped (x - e0) / (e1 - e0)
        e0, e1, x = a
        de0, de1, dx = d
        width = e1 - e0
        t = clamp((x - e0) / width, 0.0, 1.0)
        raw = dv.sub(dv.sub(dx, de0), dv.mul((x - e0) / width, dv.sub(de1, de0)))
        return dv.mul(6.0 * t * (1.0 - t) / width, raw)
    if op == "atan2":  # (x y' - y x') / (x^2 + y^2)
        dy, dx = d
        return dv.mul(dv.sub(dv.mul(a[1], dy), dv.mul(a[0], dx)), 1.0 / (a[0] * a[0] + a[1] * a[1]))
    if op == "pow":  # a^b (b' ln a + b a' / a)
        da, db = d
        term_a = dv.mul(a[1] * Op("pow", (a[0], a[1] - 1.0)), da)
        term_b = dv.mul(node * log(a[0]), db)
        return dv.add(term_a, term_b)
    rule = _UNARY[op]
    return dv.mul(rule(a[0], node), d[0])


# d/da of f(a), given a and f(a)
_UNARY: dict[str, Callable[[Field, Field], Field]] = {
    "sin": lambda a, f: cos(a),
    "cos": lambda a, f: -sin(a),
    "tan": lambda a, f: 1.0 + f * f,
    "sqrt": lambda a, f: 0.5 / f,
    "exp": lambda a, f: f,
    "log": lambda a, f: 1.0 / a,
    "asin": lambda a, f: 1.0 / sqrt(1.0 - a * a),
    "acos": lambda a, f: -1.0 / sqrt(1.0 - a * a),
    "atan": lambda a, f: 1.0 / (1.0 + a * a),
}
_PIECEWISE_CONSTANT = frozenset({"floor", "lt", "le", "gt", "ge", "step"})


def _field_like(value: object) -> bool:
    return isinstance(value, (Field, str, tuple, list)) or _is_number(value)


def binary(op: str, a: object, b: object) -> Field | NotImplementedType:
    """``a op b`` for Field operators (``NotImplemented`` when an operand is not a field, a
    number or a colour, so Python tries the other operand). ``** n`` with a small integer
    ``n`` becomes multiplications; other exponents stay kernel arguments."""
    if not _field_like(a) or not _field_like(b):
        # mypy types NotImplemented as Any outside the operator methods themselves
        return NotImplemented  # type: ignore[no-any-return]
    left, right = as_field(a, "left operand"), as_field(b, "right operand")
    if (
        op == "pow"
        and _is_number(b)
        and float(b).is_integer()
        and builtins.abs(float(b)) <= PowInt.LIMIT
    ):
        return PowInt(left, int(float(b)))
    return Op(op, (left, right), names=("left operand", "right operand"))


def channel(field: Field, index: object) -> Field:
    """``field[index]``: one channel (an int, negative from the end) or several (a slice)."""
    count = field.channels
    if isinstance(index, slice):
        picked = list(range(count))[index]
        if not picked:
            raise InvalidArgumentError(f"the slice {index!r} selects none of {count} channels")
        return field if picked == list(range(count)) else Channels(field, picked)
    if isinstance(index, bool) or not isinstance(index, (int, numbers.Integral)):
        raise ArgumentTypeError(
            f"a channel index must be an int or a slice, got {type(index).__name__}"
        )
    if not -count <= int(index) < count:
        raise IndexError(f"channel {index} of a {count}-channel field")
    return field if count == 1 else Channels(field, [int(index) % count])


def split(field: Field) -> tuple[Field, ...]:
    """The channels of ``field`` as 1-channel fields (``r, g, b = tl.split(rgb)``).

    Examples
    --------
    >>> import texlib as tl
    >>> x, y = tl.coords()
    >>> r, g = tl.split(tl.stack(x, 1 - x))
    >>> (r + g).render((1, 4)).tolist()
    [[1.0, 1.0, 1.0, 1.0]]
    """
    field = as_field(field, "field")
    return tuple(channel(field, i) for i in range(field.channels))


def step(edge: Field | float, a: Field | float) -> Field:
    """1 where ``a >= edge``, else 0 (NaN gives 0), element-wise.

    Examples
    --------
    >>> import texlib as tl
    >>> x, _ = tl.coords()
    >>> tl.step(0.5, x).render((1, 4)).tolist()
    [[0.0, 0.0, 1.0, 1.0]]
    """
    return _function("step", edge, a, names=("edge", "a"))


def select(mask: Field | float, a: object, b: object) -> Field:
    """``a`` where ``mask`` is non-zero (NaN counts as non-zero, as in ``numpy.where``),
    else ``b``, element-wise; ``a`` and ``b`` may be fields, numbers or colours.

    Examples
    --------
    >>> import texlib as tl
    >>> x, _ = tl.coords()
    >>> tl.select(x < 0.5, "#ff0000", (0, 0, 1)).render((1, 2)).tolist()
    [[[1.0, 0.0, 0.0], [0.0, 0.0, 1.0]]]
    """
    return _function("select", mask, a, b, names=("mask", "a", "b"))


where = select


def _function(op: str, *args: object, names: Sequence[str]) -> Field:
    """An element-wise node of ``args`` (fields, numbers or colours)."""
    fields = [as_field(a, n) for a, n in zip(args, names, strict=True)]
    return Op(op, fields, names=names)


_X, _Y = Coord(0), Coord(1)


def coords() -> tuple[Field, Field]:
    """Return the texture coordinates ``(x, y)`` as fields.

    ``x`` grows to the right and ``y`` down; a render covers the unit square ``[0, 1)^2``
    unless given a ``region``, and pixel ``(r, c)`` samples its centre.

    Returns
    -------
    (Field, Field)
        ``x`` and ``y``, each a 1-channel field.

    Examples
    --------
    >>> import texlib as tl
    >>> x, y = tl.coords()
    >>> x.render((2, 4)).tolist()  # pixel centres across the unit square
    [[0.125, 0.375, 0.625, 0.875], [0.125, 0.375, 0.625, 0.875]]
    >>> y.render((2, 4))[:, 0].tolist()
    [0.25, 0.75]
    """
    return _X, _Y


def sin(a: Field | float) -> Field:
    """Sine of ``a`` (radians), element-wise."""
    return _function("sin", a, names=("a",))


def cos(a: Field | float) -> Field:
    """Cosine of ``a`` (radians), element-wise."""
    return _function("cos", a, names=("a",))


def tan(a: Field | float) -> Field:
    """Tangent of ``a`` (radians), element-wise."""
    return _function("tan", a, names=("a",))


def abs(a: Field | float) -> Field:
    """Absolute value of ``a``, element-wise (keeps coordinate precision)."""
    return _function("abs", a, names=("a",))


def floor(a: Field | float) -> Field:
    """Largest integer not above ``a``, element-wise (keeps coordinate precision)."""
    return _function("floor", a, names=("a",))


def fract(a: Field | float) -> Field:
    """``a - floor(a)``, in [0, 1) (keeps coordinate precision)."""
    return _function("fract", a, names=("a",))


def sqrt(a: Field | float) -> Field:
    """Square root of ``a`` (NaN below 0)."""
    return _function("sqrt", a, names=("a",))


def exp(a: Field | float) -> Field:
    """``e ** a``."""
    return _function("exp", a, names=("a",))


def log(a: Field | float) -> Field:
    """Natural logarithm of ``a`` (NaN below 0, -inf at 0)."""
    return _function("log", a, names=("a",))


def asin(a: Field | float) -> Field:
    """Arc sine of ``a`` in [-pi/2, pi/2] (NaN outside [-1, 1])."""
    return _function("asin", a, names=("a",))


def acos(a: Field | float) -> Field:
    """Arc cosine of ``a`` in [0, pi] (NaN outside [-1, 1])."""
    return _function("acos", a, names=("a",))


def atan(a: Field | float) -> Field:
    """Arc tangent of ``a`` in (-pi/2, pi/2)."""
    return _function("atan", a, names=("a",))


def atan2(y: Field | float, x: Field | float) -> Field:
    """The angle of the point ``(x, y)`` in [-pi, pi] (OpenCL and NumPy's ``atan2(y, x)``)."""
    return _function("atan2", y, x, names=("y", "x"))


def minimum(a: Field | float, b: Field | float) -> Field:
    """Element-wise minimum (OpenCL ``fmin``: a NaN operand yields the other one)."""
    return _function("minimum", a, b, names=("a", "b"))


def maximum(a: Field | float, b: Field | float) -> Field:
    """Element-wise maximum (OpenCL ``fmax``: a NaN operand yields the other one)."""
    return _function("maximum", a, b, names=("a", "b"))


def clamp(a: Field | float, lo: Field | float, hi: Field | float) -> Field:
    """Clamp ``a`` to ``[lo, hi]``: ``minimum(maximum(a, lo), hi)``, element-wise.

    Parameters
    ----------
    a, lo, hi : Field or float
        The values and the bounds (fields or numbers; ``lo <= hi`` is the caller's).

    Returns
    -------
    Field
        A field with the channels of its inputs (numbers broadcast).

    Examples
    --------
    >>> import texlib as tl
    >>> x, _ = tl.coords()
    >>> tl.clamp(4 * x - 1, 0, 1).render((1, 4)).tolist()
    [[0.0, 0.5, 1.0, 1.0]]
    """
    return _function("clamp", a, lo, hi, names=("a", "lo", "hi"))


def mix(a: Field | float, b: Field | float, t: Field | float) -> Field:
    """Linear blend ``a + (b - a) * t``: ``t = 0`` gives ``a``, ``t = 1`` gives ``b``.

    Parameters
    ----------
    a, b : Field or float
        The two ends (fields, numbers, or multi-channel fields such as colours).
    t : Field or float
        The blend weight; not clamped, so values outside [0, 1] extrapolate.

    Returns
    -------
    Field
        A field with the channels of its inputs (numbers broadcast).

    Examples
    --------
    >>> import texlib as tl
    >>> x, _ = tl.coords()
    >>> tl.mix(10, 20, x).render((1, 4)).tolist()
    [[11.25, 13.75, 16.25, 18.75]]
    >>> tl.mix(tl.stack(1, 0, 0), tl.stack(0, 0, 1), 0.25).render((1, 1))[0, 0].tolist()
    [0.75, 0.0, 0.25]
    """
    return _function("mix", a, b, t, names=("a", "b", "t"))


def smoothstep(edge0: Field | float, edge1: Field | float, a: Field | float) -> Field:
    """Hermite step: 0 below ``edge0``, 1 above ``edge1``, ``3t^2 - 2t^3`` between."""
    return _function("smoothstep", edge0, edge1, a, names=("edge0", "edge1", "a"))


def stack(*fields: Field | float) -> Field:
    """Combine 2-4 channels (fields or numbers) into one multi-channel field.

    Parameters
    ----------
    *fields : Field or float
        The channels in order (a multi-channel field adds all of its channels).

    Returns
    -------
    Field
        A field whose renders are ``(rows, cols, channels)``.

    Raises
    ------
    texlib.InvalidArgumentError
        (a ``ValueError``) If the total channel count is not in [2, 4].

    Examples
    --------
    >>> import texlib as tl
    >>> x, y = tl.coords()
    >>> rgb = tl.stack(x, y, 0.5)
    >>> rgb.render((2, 2)).shape
    (2, 2, 3)
    >>> rgb.render((2, 2))[0, 1].tolist()
    [0.75, 0.25, 0.5]
    """
    items = [as_field(f, f"fields[{i}]") for i, f in enumerate(fields)]
    total = sum(f.channels for f in items)
    if not 2 <= total <= 4:
        raise InvalidArgumentError(f"fields: stack needs 2-4 channels in all, got {total}")
    return Stack(items)
