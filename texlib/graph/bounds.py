"""Bounds of fields by interval arithmetic over the graph.

``bounds(f)`` walks the graph from the coordinates up; every node's
:meth:`Field.interval <texlib.graph.field.Field.interval>` turns its inputs' intervals
into its own, one ``(low, high)`` pair per channel. The result is a proof, not a
measurement: every value ``f`` can take at any coordinates lies inside it (NaN aside).
Coordinates are unbounded, so a field that passes them through unchanged is too; noises
carry their documented ranges; fractal sums are weighted means of their octaves and keep
their base's range (the fBm of Perlin noise is within [-1, 1], although its values seldom
leave [-0.6, 0.6]).
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable, Sequence

from ..errors import ArgumentTypeError
from .field import Field, Interval

__all__ = ["Interval", "bounds", "hull", "op_interval", "powi_interval"]
INF = math.inf
ANY: Interval = (-INF, INF)


def bounds(field: object) -> list[Interval]:
    """The proven ``(low, high)`` of each channel of ``field`` (see the module docstring)."""
    if not isinstance(field, Field):
        raise ArgumentTypeError(f"field must be a texlib Field, got {type(field).__name__}")
    from .codegen import topo_order

    done: dict[int, list[Interval]] = {}
    for node in topo_order(field):
        inputs = [done[id(child)] for child in node.inputs]
        got = list(node.interval(inputs))
        if len(got) == 1 and node.channels > 1:
            got = got * node.channels
        done[id(node)] = [_clean(i) for i in got]
    return done[id(field)]


def _clean(i: Interval) -> Interval:
    lo, hi = i
    lo = -INF if math.isnan(lo) else lo
    hi = INF if math.isnan(hi) else hi
    return (lo, hi)


def hull(*intervals: Interval) -> Interval:
    """The smallest interval holding all of ``intervals``."""
    return (min(i[0] for i in intervals), max(i[1] for i in intervals))


def _mul(a: Interval, b: Interval) -> Interval:
    products = [_times(x, y) for x in a for y in b]
    return (min(products), max(products))


def _times(x: float, y: float) -> float:
    return 0.0 if x == 0 or y == 0 else x * y  # 0 * inf: the zero factor wins


def _div(a: Interval, b: Interval) -> Interval:
    if b[0] <= 0 <= b[1]:
        return ANY
    return _mul(a, (1 / b[1], 1 / b[0]))


def _monotone(f: Callable[[float], float], a: Interval, *, rising: bool = True) -> Interval:
    lo, hi = f(a[0]), f(a[1])
    return (lo, hi) if rising else (hi, lo)


def _safe(f: Callable[[float], float], x: float, fallback: float) -> float:
    try:
        return f(x)
    except (OverflowError, ValueError):
        return fallback


def _abs(a: Interval) -> Interval:
    lo, hi = a
    if lo >= 0:
        return a
    if hi <= 0:
        return (-hi, -lo)
    return (0.0, max(-lo, hi))


def _pow(a: Interval, b: Interval) -> Interval:
    if a[0] > 0:  # monotone in each argument: the corners
        corners = [_safe(functools.partial(math.pow, x), y, INF) for x in a for y in b]
        return (min(corners), max(corners))
    return ANY


def _powi(a: Interval, n: int) -> Interval:
    if n == 0:
        return (1.0, 1.0)
    if n < 0:
        return _div((1.0, 1.0), _powi(a, -n))
    if n % 2:
        return (_safe(lambda x: x**n, a[0], -INF), _safe(lambda x: x**n, a[1], INF))
    m = _abs(a)
    return (_safe(lambda x: x**n, m[0], INF), _safe(lambda x: x**n, m[1], INF))


def _periodic(a: Interval, lo: float, hi: float, f: Callable[[float], float]) -> Interval:
    """sin and cos: their full range unless ``a`` is narrower than a period (then sampled
    at its ends and at the extrema inside)."""
    if not (math.isfinite(a[0]) and math.isfinite(a[1])) or a[1] - a[0] >= 2 * math.pi:
        return (lo, hi)
    values = [f(a[0]), f(a[1])]
    k = math.ceil(a[0] / (math.pi / 2))
    while k * math.pi / 2 <= a[1]:
        values.append(f(k * math.pi / 2))
        k += 1
    return (max(min(values), lo), min(max(values), hi))


def _unit_mask(op: str, ins: Sequence[Interval]) -> Interval:
    return (0.0, 1.0)


def _floor(x: float) -> float:
    return float(math.floor(x)) if math.isfinite(x) else x


def op_interval(op: str, ins: Sequence[Interval]) -> Interval:
    """The interval of element-wise operation ``op`` on operands in ``ins``."""
    if op == "add":
        return (ins[0][0] + ins[1][0], ins[0][1] + ins[1][1])
    if op == "sub":
        return (ins[0][0] - ins[1][1], ins[0][1] - ins[1][0])
    if op == "neg":
        return (-ins[0][1], -ins[0][0])
    if op == "mul":
        return _mul(ins[0], ins[1])
    if op == "div":
        return _div(ins[0], ins[1])
    if op == "abs":
        return _abs(ins[0])
    if op == "floor":
        return (_floor(ins[0][0]), _floor(ins[0][1]))
    if op == "fract":
        return (0.0, 1.0)
    if op == "minimum":
        return (min(ins[0][0], ins[1][0]), min(ins[0][1], ins[1][1]))
    if op == "maximum":
        return (max(ins[0][0], ins[1][0]), max(ins[0][1], ins[1][1]))
    if op == "clamp":
        a, low, high = ins
        return (min(max(a[0], low[0]), high[0]), min(max(a[1], low[1]), high[1]))
    if op == "pow":
        return _pow(ins[0], ins[1])
    if op == "sin":
        return _periodic(ins[0], -1.0, 1.0, math.sin)
    if op == "cos":
        return _periodic(ins[0], -1.0, 1.0, math.cos)
    if op == "sqrt":
        lo, hi = ins[0]
        return (math.sqrt(max(lo, 0.0)), math.sqrt(hi) if hi >= 0 else 0.0)
    if op == "exp":
        return _monotone(lambda x: _safe(math.exp, x, INF), ins[0])
    if op == "log":
        lo, hi = ins[0]
        if hi <= 0:
            return ANY
        return (math.log(lo) if lo > 0 else -INF, _safe(math.log, hi, INF))
    if op == "asin":
        lo, hi = ins[0]
        return (math.asin(max(lo, -1.0)), math.asin(min(hi, 1.0))) if lo <= 1 and hi >= -1 else ANY
    if op == "acos":
        lo, hi = ins[0]
        return (math.acos(min(hi, 1.0)), math.acos(max(lo, -1.0))) if lo <= 1 and hi >= -1 else ANY
    if op == "atan":
        return (math.atan(ins[0][0]), math.atan(ins[0][1]))
    if op == "atan2":
        return (-math.pi, math.pi)
    if op == "mix":  # a + (b - a) t: between a and b while t is in [0, 1]
        a, b, t = ins
        if t[0] >= 0 and t[1] <= 1:
            return hull(a, b)
        return op_interval("add", [a, _mul(op_interval("sub", [b, a]), t)])
    if op in ("smoothstep", "lt", "le", "gt", "ge", "step"):
        return _unit_mask(op, ins)
    if op == "select":
        return hull(ins[1], ins[2])
    return ANY  # tan and anything without a rule


def powi_interval(a: Interval, n: int) -> Interval:
    """The interval of ``a ** n`` for an integer ``n``."""
    return _powi(a, n)
