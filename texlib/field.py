"""Fields: lazy textures composed from coordinates, numbers, generators and arithmetic.

A :class:`Field` is a function of texture coordinates ``(x, y)`` (x to the right, y down, the
unit square by default). Operators and the functions here build a graph; nothing is computed
until :meth:`Field.render` or :meth:`Field.sample`, which turn the part of the graph the output
depends on into one fused OpenCL kernel (``texlib/codegen.py``).

>>> import texlib as tl
>>> x, y = tl.coords()
>>> bands = (1 + tl.sin(50 * x)) / 2
>>> bands.render((4, 4)).shape
(4, 4)
"""

from __future__ import annotations

import numbers

import numpy as np
import pyopencl as cl

from . import codegen
from ._buffers import OutputBuffer, aligned_empty
from ._device import context_facts, get_queue
from ._grid import axis_grid, check_region
from ._kernels import launch
from ._validate import check_choice, check_shape

__all__ = [
    "Field",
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
    "show_source",
    "sin",
    "smoothstep",
    "sqrt",
    "stack",
    "tan",
]

_builtin_abs = abs
_MAX_SIDE = 1 << 16


def _is_number(value):
    return isinstance(value, numbers.Real) and not isinstance(value, bool)


def as_field(value, name="value"):
    """Return ``value`` as a Field (numbers become constants); TypeError otherwise."""
    if isinstance(value, Field):
        return value
    if _is_number(value):
        return Const(float(value))
    raise TypeError(f"{name} must be a Field or a real number, got {type(value).__name__}")


class Field:
    """A lazy texture: a node of the field graph.

    Subclasses define ``inputs`` (the fields it reads), ``channels``, ``key()`` (its structure
    without numbers), ``n_reals``/``n_uints`` and ``params()`` (its numbers), ``includes`` (the
    ``.cl`` files it calls) and ``emit()`` (its generated code).
    """

    inputs: tuple = ()
    channels: int = 1
    includes: tuple = ()
    n_reals = 0
    n_uints = 0
    n_buffers = 0  # image arguments (see buffers())

    def key(self):
        """The node's structure: everything that changes its code, no numbers."""
        return (type(self).__name__,)

    def params(self):
        """The node's numbers: ``(reals, uints)``, ``n_reals`` and ``n_uints`` long."""
        return (), ()

    def buffers(self):
        """The node's images: ``n_buffers`` C-contiguous float32 arrays (kernel arguments)."""
        return ()

    def emit(self, em, args, reals, uints):  # pragma: no cover - every node overrides it
        """Write the node's code through ``em``; return its :class:`~texlib.codegen.Val`."""
        raise NotImplementedError

    # -- arithmetic ----------------------------------------------------------------------------

    def __add__(self, other):
        return _binary("add", self, other)

    def __radd__(self, other):
        return _binary("add", other, self)

    def __sub__(self, other):
        return _binary("sub", self, other)

    def __rsub__(self, other):
        return _binary("sub", other, self)

    def __mul__(self, other):
        return _binary("mul", self, other)

    def __rmul__(self, other):
        return _binary("mul", other, self)

    def __truediv__(self, other):
        return _binary("div", self, other)

    def __rtruediv__(self, other):
        return _binary("div", other, self)

    def __pow__(self, other):
        return _binary("pow", self, other)

    def __rpow__(self, other):
        return _binary("pow", other, self)

    def __neg__(self):
        return Op("neg", (self,))

    def __pos__(self):
        return self

    def __abs__(self):
        return Op("abs", (self,))

    def __bool__(self):
        raise TypeError(
            "a Field has no truth value (it is a lazy texture); use texlib.minimum/maximum/"
            "clamp instead of Python's min/max/if"
        )

    __array_ufunc__ = None  # numpy scalars defer to Field's operators instead of broadcasting

    # -- evaluation ----------------------------------------------------------------------------

    def render(
        self, shape, *, region=None, dtype=np.float32, ctx=None, precision="float32", out=None
    ):
        """Evaluate the field on a pixel grid.

        Parameters
        ----------
        shape : (int, int)
            ``(rows, cols)``, each in [1, 65536].
        region : (float, float, float, float), optional
            ``(x0, y0, x1, y1)`` in texture coordinates, ``x1 > x0`` and ``y1 > y0``; default
            the unit square. Pixel ``(r, c)`` samples ``x = x0 + (c + 0.5) (x1 - x0) / cols``,
            ``y = y0 + (r + 0.5) (y1 - y0) / rows``. A region rendered alone equals the same
            pixels of a larger render on the same pixel grid, bit for bit.
        dtype : {numpy.float32, numpy.float64}
            Output type (float64 needs a device with fp64).
        ctx : pyopencl.Context or pyopencl.CommandQueue, optional
            Device to run on; default texlib's default device (PoCL).
        precision : {"float32", "fast", "float64"}
            ``"float32"``: float arithmetic without relaxed math or contraction, coordinates
            and lattice positions in double where the device has fp64 (results do not depend
            on the compiler's whim); ``"fast"``: ``-cl-fast-relaxed-math`` and native
            transcendental functions (errors of order 1e-6 through sin/exp, coordinates still
            in double, so huge coordinates stay exact); ``"float64"``: everything in double
            (devices with fp64).
        out : numpy.ndarray, optional
            A C-contiguous array of the result's shape and ``dtype`` to write into (and
            return) instead of a new one: repeated renders then skip allocating and
            first-touching fresh memory.

        Returns
        -------
        numpy.ndarray
            ``(rows, cols)`` for a 1-channel field, ``(rows, cols, channels)`` otherwise.
        """
        rows, cols = check_shape("shape", shape, max_side=_MAX_SIDE)
        x0, y0, x1, y1 = check_region(region)
        queue, gen, order = self._compile(ctx, precision, dtype)
        gx, gy = axis_grid(x0, x1, cols), axis_grid(y0, y1, rows)
        out_shape = (rows, cols) if gen.channels == 1 else (rows, cols, gen.channels)
        if out is None:
            out = aligned_empty(out_shape, gen.out_dtype)
        elif not (
            isinstance(out, np.ndarray)
            and out.shape == out_shape
            and out.dtype == gen.out_dtype
            and out.flags.c_contiguous
            and out.flags.writeable
        ):
            raise ValueError(
                f"out must be a writeable C-contiguous {gen.out_dtype} array of shape "
                f"{out_shape}, got {getattr(out, 'dtype', type(out).__name__)} "
                f"{getattr(out, 'shape', '')}"
            )
        coord = gen.coord_dtype.type
        kernels = codegen.kernels_for(queue.context, gen)
        with OutputBuffer(queue, out) as buf:
            launch(
                queue,
                kernels.grid,
                (-(-cols // gen.width), -(-rows // gen.facts.grid_rows)),
                buf.buffer,
                np.int32(rows),
                np.int32(cols),
                np.int64(gx.offset),
                np.int64(gy.offset),
                coord(gx.origin),
                coord(gy.origin),
                coord(gx.pitch),
                coord(gy.pitch),
                *_graph_arguments(queue.context, gen, order),
                local_size=gen.facts.grid_local_size,
            )
        return out

    def sample(self, x, y, *, ctx=None, precision="float32"):
        """Evaluate the field at arbitrary points.

        Parameters
        ----------
        x, y : array_like of float
            Texture coordinates (float64; broadcast against each other).
        ctx, precision
            As in :meth:`render`.

        Returns
        -------
        numpy.ndarray of float32
            The broadcast shape of ``x`` and ``y`` (plus a trailing channel axis for
            multi-channel fields). NaN coordinates give NaN wherever a value depends on the
            position within a lattice cell (the noises' interpolation, Voronoi distances);
            cell hashes (white noise, Voronoi cell_value and cell_id) take cell 0. Infinite
            ones clamp like any lattice position beyond 2**51 - 1
            (``docs/noise_spec.md`` section 3).
        """
        xs, ys = np.broadcast_arrays(np.asarray(x, np.float64), np.asarray(y, np.float64))
        shape = xs.shape
        queue, gen, order = self._compile(ctx, precision, np.float32)
        n = xs.size
        per_item = gen.width * gen.rows  # points per work-item
        padded = max(-(-n // per_item) * per_item, per_item)
        if padded >= 2**31:
            raise ValueError(f"x, y: at most {2**31 - 1 - per_item} points per call, got {n}")
        coords = []
        for values in (xs, ys):
            flat = np.zeros(padded, gen.coord_dtype)
            flat[:n] = values.reshape(-1)
            coords.append(flat)
        out = aligned_empty((padded, gen.channels), np.float32)
        kernels = codegen.kernels_for(queue.context, gen)
        mf = cl.mem_flags
        with OutputBuffer(queue, out) as buf:
            xb, yb = (
                cl.Buffer(queue.context, mf.READ_ONLY | mf.COPY_HOST_PTR, hostbuf=c) for c in coords
            )
            launch(
                queue,
                kernels.points,
                (padded // per_item,),
                buf.buffer,
                np.int32(padded),
                xb,
                yb,
                *_graph_arguments(queue.context, gen, order),
                local_size=gen.facts.points_local_size,
            )
        result = out[:n].reshape(shape + ((gen.channels,) if gen.channels > 1 else ()))
        return result.copy() if n < padded else result

    def _compile(self, ctx, precision, dtype):
        check_choice("precision", precision, codegen.PRECISIONS)
        try:
            dtype = np.dtype(dtype)
        except TypeError:
            raise TypeError(
                f"dtype must be numpy.float32 or numpy.float64, got {dtype!r}"
            ) from None
        if dtype not in (np.float32, np.float64):
            raise TypeError(f"dtype must be numpy.float32 or numpy.float64, got {dtype}")
        queue = get_queue(ctx)
        facts = context_facts(queue.context)
        if not facts.fp64 and (precision == "float64" or dtype == np.float64):
            raise ValueError(
                f"precision='float64' and dtype=float64 need a device with fp64; "
                f"{facts.name!r} has none (use precision='float32', dtype=float32)"
            )
        order = codegen.topo_order(self)
        return queue, codegen.generate(self, facts, precision, dtype, order=order), order

    def __repr__(self):
        return f"<texlib.Field {self.describe()}>"

    def describe(self):
        """A readable expression of the graph (for reprs and the gallery)."""
        args = ", ".join(c.describe() for c in self.inputs)
        return f"{type(self).__name__.lower()}({args})"


def _graph_arguments(context, gen, order):
    """The kernel arguments carrying the graph's numbers (P, U) and images (B0, ...), in the
    order codegen numbers them (``order`` is ``codegen.topo_order`` of the output)."""
    reals, uints = [], []
    for node in order:
        r, u = node.params()
        reals.extend(r)
        uints.extend(u)
    mf = cl.mem_flags
    r = np.zeros(max(len(reals), 1), gen.coord_dtype)
    r[: len(reals)] = reals
    u = np.zeros(max(len(uints), 1), np.uint32)
    u[: len(uints)] = uints
    images = [image for node in order for image in node.buffers()]
    return [
        cl.Buffer(context, mf.READ_ONLY | mf.COPY_HOST_PTR, hostbuf=array)
        for array in (r, u, *images)
    ]


def show_source(field, *, precision="float32", ctx=None):
    """Return the OpenCL C that :meth:`Field.render` builds for ``field`` (includes inlined).

    The numbers of the graph do not appear: they are the arrays ``P`` and ``U``.
    """
    if not isinstance(field, Field):
        raise TypeError(f"field must be a texlib Field, got {type(field).__name__}")
    return field._compile(ctx, precision, np.float32)[1].source


# ---- nodes ------------------------------------------------------------------------------------


class Coord(Field):
    """The texture coordinate ``x`` (axis 0) or ``y`` (axis 1), in coordinate precision."""

    def __init__(self, axis):
        self.axis = axis

    def key(self):
        return ("coord", self.axis)

    def emit(self, em, args, reals, uints):
        return codegen.Val("coord", (f"{'xy'[self.axis]}s[{em.row}]",))

    def describe(self):
        return "xy"[self.axis]


class Const(Field):
    """A number (a kernel argument, so changing it does not rebuild)."""

    n_reals = 1

    def __init__(self, value):
        self.value = float(value)

    def params(self):
        return (self.value,), ()

    def emit(self, em, args, reals, uints):
        return codegen.Val("num", (reals[0],))

    def describe(self):
        return repr(self.value)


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
    "mix": ("({0} + ({1} - {0}) * {2})", "real"),
    "smoothstep": ("tl_smoothstep({0}, {1}, {2})", "real"),
}
_SYMBOLS = {"add": "+", "sub": "-", "mul": "*", "div": "/", "pow": "**"}


def _broadcast_channels(op, fields, names):
    channels = {f.channels for f in fields} - {1}
    if len(channels) > 1:
        listed = ", ".join(f"{n} has {f.channels}" for n, f in zip(names, fields, strict=True))
        raise ValueError(
            f"{op}: fields of mismatched channels ({listed}); channel counts must be equal or 1"
        )
    return channels.pop() if channels else 1


class Op(Field):
    """An element-wise operation; multi-channel operands broadcast against 1-channel ones."""

    def __init__(self, op, inputs, names=None):
        self.op = op
        self.inputs = tuple(inputs)
        names = names or [f"argument {i + 1}" for i in range(len(self.inputs))]
        self.channels = _broadcast_channels(op, self.inputs, names)
        self.includes = ("common/interp.cl",) if op == "smoothstep" else ()

    def key(self):
        return ("op", self.op)

    def emit(self, em, args, reals, uints):
        template, mode = _OPS[self.op]
        kind = em.promote(*(a.kind for a in args)) if mode == "exact" else "real"
        exprs = []
        for k in range(self.channels):
            operands = [em.as_vector(a.kind, kind, a.exprs[k % a.channels]) for a in args]
            exprs.append(em.declare(kind, template.format(*operands)))
        return codegen.Val(kind, tuple(exprs))

    def describe(self):
        parts = [c.describe() for c in self.inputs]
        if self.op in _SYMBOLS:
            return f"({parts[0]} {_SYMBOLS[self.op]} {parts[1]})"
        if self.op == "neg":
            return f"(-{parts[0]})"
        return f"{self.op}({', '.join(parts)})"


class Stack(Field):
    """Channels of several fields side by side (2-4 channels in all)."""

    def __init__(self, fields):
        self.inputs = tuple(fields)
        self.channels = sum(f.channels for f in self.inputs)

    def emit(self, em, args, reals, uints):
        kind = em.promote(*(a.kind for a in args))
        exprs = [em.as_vector(a.kind, kind, e) for a in args for e in a.exprs]
        return codegen.Val(kind, tuple(exprs))

    def describe(self):
        return f"stack({', '.join(c.describe() for c in self.inputs)})"


def _binary(op, a, b):
    if not (isinstance(a, Field) or _is_number(a)) or not (isinstance(b, Field) or _is_number(b)):
        return NotImplemented
    return Op(op, (as_field(a), as_field(b)), names=("left operand", "right operand"))


def _function(op, *args, names):
    fields = [as_field(a, n) for a, n in zip(args, names, strict=True)]
    return Op(op, fields, names=names)


# ---- public functions ------------------------------------------------------------------------

_X, _Y = Coord(0), Coord(1)


def coords():
    """Return the texture coordinates ``(x, y)`` as fields (x right, y down)."""
    return _X, _Y


def sin(a):
    """Sine of ``a`` (radians), element-wise."""
    return _function("sin", a, names=("a",))


def cos(a):
    """Cosine of ``a`` (radians), element-wise."""
    return _function("cos", a, names=("a",))


def tan(a):
    """Tangent of ``a`` (radians), element-wise."""
    return _function("tan", a, names=("a",))


def abs(a):
    """Absolute value of ``a``, element-wise (keeps coordinate precision)."""
    return _function("abs", a, names=("a",))


def floor(a):
    """Largest integer not above ``a``, element-wise (keeps coordinate precision)."""
    return _function("floor", a, names=("a",))


def fract(a):
    """``a - floor(a)``, in [0, 1) (keeps coordinate precision)."""
    return _function("fract", a, names=("a",))


def sqrt(a):
    """Square root of ``a`` (NaN below 0)."""
    return _function("sqrt", a, names=("a",))


def exp(a):
    """``e ** a``."""
    return _function("exp", a, names=("a",))


def log(a):
    """Natural logarithm of ``a`` (NaN below 0, -inf at 0)."""
    return _function("log", a, names=("a",))


def minimum(a, b):
    """Element-wise minimum (OpenCL ``fmin``: a NaN operand yields the other one)."""
    return _function("minimum", a, b, names=("a", "b"))


def maximum(a, b):
    """Element-wise maximum (OpenCL ``fmax``: a NaN operand yields the other one)."""
    return _function("maximum", a, b, names=("a", "b"))


def clamp(a, lo, hi):
    """``minimum(maximum(a, lo), hi)``."""
    return _function("clamp", a, lo, hi, names=("a", "lo", "hi"))


def mix(a, b, t):
    """Linear blend ``a + (b - a) * t`` (``t`` = 0 gives ``a``, 1 gives ``b``)."""
    return _function("mix", a, b, t, names=("a", "b", "t"))


def smoothstep(edge0, edge1, a):
    """Hermite step: 0 below ``edge0``, 1 above ``edge1``, ``3t^2 - 2t^3`` between."""
    return _function("smoothstep", edge0, edge1, a, names=("edge0", "edge1", "a"))


def stack(*fields):
    """Combine 2-4 channels (fields or numbers) into one multi-channel field.

    Raises
    ------
    ValueError
        If the total channel count is not in [2, 4].
    """
    items = [as_field(f, f"fields[{i}]") for i, f in enumerate(fields)]
    total = sum(f.channels for f in items)
    if not 2 <= total <= 4:
        raise ValueError(f"fields: stack needs 2-4 channels in all, got {total}")
    return Stack(items)
