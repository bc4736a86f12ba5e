"""Field graph -> one OpenCL program.

The graph's *structure* (which nodes, how connected, structural attributes such as
``tileable``) becomes source code; its *numbers* become two argument arrays, ``P`` (scales,
gains, constants, as ``coord_t``) and ``U`` (seeds, octave counts, as ``uint``), and its images
(texture lookups) buffer arguments ``B0, B1, ...``. So a new seed never rebuilds, and two
graphs of equal structure share one program.

Only the nodes the output depends on are visited (a DAG walk from the output, each node once,
shared nodes computed once). Each node emits a few lines through :class:`Emitter`; the values
it produces are typed:

- ``"num"``: a scalar ``coord_t`` (a constant or arithmetic on constants),
- ``"coord"``: a ``coordv`` vector carried in coordinate precision (double on fp64 devices):
  ``x``, ``y`` and exact arithmetic on them (``+ - * /``, ``abs``, ``floor``, ``fract``,
  ``minimum``, ``maximum``, ``clamp``), so a generator fed ``at=(x + 1e8, y)`` keeps every bit,
- ``"real"``: a ``realv`` vector of field values (float, or double for ``precision="float64"``):
  the output of generators and of transcendental functions (``sin``, ``exp``, ``**``, ...).

The device functions come from ``kernels/``; the generated part is only the glue
(:func:`generate`), and the entry points are ``kernels/field/entry.cl``.
"""

from __future__ import annotations

import threading
import weakref
from collections import OrderedDict
from dataclasses import dataclass

import numpy as np
import pyopencl as cl

from ._kernels import build_program, inline_includes

__all__ = ["PRECISIONS", "Emitter", "Generated", "Val", "generate", "kernels_for", "topo_order"]

PRECISIONS = ("float32", "fast", "float64")


@dataclass(frozen=True)
class Val:
    """A value in generated code: its type kind and one C expression per channel."""

    kind: str
    exprs: tuple

    @property
    def channels(self):
        """Number of channels."""
        return len(self.exprs)


_RANK = {"num": 0, "real": 1, "coord": 2}


class Emitter:
    """Collects the lines of ``tl_field`` and hands out fresh variable names."""

    def __init__(self):
        self.lines = []
        self._count = 0
        self.buffers = []  # the current node's buffer argument names (B0, B1, ...)
        self.row = 0  # which of tl_field's rows (xs[row], ys[row]) the node emits for

    def fresh(self, prefix="v"):
        """Return a new variable name."""
        self._count += 1
        return f"{prefix}{self._count}"

    def line(self, text):
        """Append one line (indented inside ``tl_field``)."""
        self.lines.append("    " + text)

    # -- conversions ---------------------------------------------------------------------------

    @staticmethod
    def as_real(kind, expr):
        """``expr`` of ``kind`` as a ``realv``."""
        if kind == "real":
            return expr
        if kind == "coord":
            return f"TL_REAL({expr})"
        return f"((realv)((real_t)({expr})))"

    @staticmethod
    def as_coord(kind, expr):
        """``expr`` of ``kind`` as a ``coordv``."""
        if kind == "coord":
            return expr
        if kind == "real":
            return f"TL_COORD({expr})"
        return f"((coordv)({expr}))"

    @staticmethod
    def as_vector(kind, target, expr):
        """``expr`` of ``kind`` converted to ``target`` (a vector unless ``target`` is num)."""
        if target == "num":
            return expr
        return Emitter.as_real(kind, expr) if target == "real" else Emitter.as_coord(kind, expr)

    @staticmethod
    def promote(*kinds):
        """The kind of an exact arithmetic result on operands of ``kinds``."""
        return max(kinds, key=_RANK.__getitem__)

    def declare(self, kind, expr):
        """Assign ``expr`` to a fresh variable of ``kind``'s type and return its name."""
        ctype = {"num": "coord_t", "coord": "coordv", "real": "realv"}[kind]
        name = self.fresh()
        self.line(f"const {ctype} {name} = {expr};")
        return name


def topo_order(root):
    """Return the nodes ``root`` depends on, inputs before users, each node once."""
    order, seen, stack = [], set(), [(root, False)]
    while stack:
        node, expanded = stack.pop()
        if id(node) in seen:
            continue
        if expanded:
            seen.add(id(node))
            order.append(node)
            continue
        stack.append((node, True))
        for child in reversed(node.inputs):
            if id(child) not in seen:
                stack.append((child, False))
    return order


@dataclass(frozen=True)
class Generated:
    """A generated program: source, parameter counts, channels, build options."""

    source: str
    n_reals: int
    n_uints: int
    n_buffers: int
    channels: int
    options: tuple
    width: int
    rows: int  # vectors of points per tl_field call (TL_FIELD_ROWS)
    facts: object
    coord_dtype: np.dtype
    out_dtype: np.dtype


def _structure(order):
    index = {id(node): i for i, node in enumerate(order)}
    return tuple((node.key(), tuple(index[id(c)] for c in node.inputs)) for node in order)


def _fuses_rows(order):
    """Whether ``tl_field`` should evaluate ``grid_rows`` rows at once (TL_FIELD_ROWS).

    A fractal's octave loop is too big for the compiler to unroll the grid kernel's row loop,
    so it would run row after row; emitted once with every row's octave in its body, the rows
    share their x-only work (x split, cells, hash terms, fade) and interleave (fbm-8 2D
    +11-13%, 3D +40%). Fractals of lattice noises ask for it (``Fractal.row_fusion``).
    Voronoi's searches gained little (+7% for fbm-4) for a copy of each search per row in
    the program, so a graph with one keeps single rows.
    """
    kinds = [getattr(node, "row_fusion", None) for node in order]
    return "fuse" in kinds and "avoid" not in kinds


def _unrolls_rows(order):
    """Whether the grid kernel's row loop is unrolled (TL_UNROLL_GRID_ROWS): for graphs
    without loops (``has_loop``: fractals, Voronoi), whose rows then interleave (perlin 2D
    +8%, 3D +15%, value noise +12%); a loop would be copied per row (fbm-8 3D -5%)."""
    return not any(getattr(node, "has_loop", False) for node in order)


def generate(root, facts, precision, out_dtype, *, order=None):
    """Return the :class:`Generated` program for ``root`` on a device with ``facts``.

    Parameters
    ----------
    root : Field
        The output.
    facts : texlib._device.DeviceFacts
        The device's capabilities (vector width, fp64).
    precision : {"float32", "fast", "float64"}
        Arithmetic mode (see ``Field.render``).
    out_dtype : numpy.dtype
        float32 or float64 (the latter only on fp64 devices).
    order : list of Field, optional
        ``topo_order(root)`` if the caller already has it.
    """
    order = topo_order(root) if order is None else order
    key = (_structure(order), facts, precision, np.dtype(out_dtype).str)
    with _lock:
        hit = _generated.get(key)
        if hit is not None:
            _generated.move_to_end(key)
            return hit
    real_double = precision == "float64"
    coord_double = facts.fp64
    width = facts.vector_width_double if real_double else facts.vector_width
    rows = facts.grid_rows if _fuses_rows(order) else 1
    em = Emitter()
    values = [{} for _ in range(rows)]  # per row: id(node) -> Val
    includes = []
    n_reals = n_uints = n_buffers = 0
    for node in order:
        for name in node.includes:
            if name not in includes:
                includes.append(name)
        reals = [f"P[{n_reals + i}]" for i in range(node.n_reals)]
        uints = [f"U[{n_uints + i}]" for i in range(node.n_uints)]
        n_reals += node.n_reals
        n_uints += node.n_uints
        em.buffers = [f"B{n_buffers + i}" for i in range(node.n_buffers)]
        n_buffers += node.n_buffers
        args = [[row[id(c)] for c in node.inputs] for row in values]
        if hasattr(node, "emit_rows"):
            results = node.emit_rows(em, args, reals, uints)
        else:
            results = []
            for r in range(rows):
                em.row = r
                results.append(node.emit(em, args[r], reals, uints))
        for row, result in zip(values, results, strict=True):
            row[id(node)] = result
    channels = values[0][id(root)].channels
    for r, row in enumerate(values):
        result = row[id(root)]
        for k, expr in enumerate(result.exprs):
            em.line(f"out[{r * channels + k}] = {em.as_real(result.kind, expr)};")
    out_ctype = "double" if np.dtype(out_dtype) == np.float64 else "float"
    head = [
        "// Generated by texlib/codegen.py: one fused kernel for this field graph.",
        f"#define TL_W {width}",
        f"#define TL_REAL_DOUBLE {int(real_double)}",
        f"#define TL_COORD_DOUBLE {int(coord_double)}",
        f"#define TL_FAST {int(precision == 'fast')}",
        f"#define TL_CHANNELS {channels}",
        f"#define TL_GRID_ROWS {facts.grid_rows}",
        f"#define TL_FIELD_ROWS {rows}",
        # F(0) F(1) ... F(rows - 1): lets field/entry.cl write the rows out, not loop
        "#define TL_FOR_FIELD_ROWS(F) " + " ".join(f"F({i})" for i in range(rows)),
        f"#define TL_UNROLL_GRID_ROWS {int(_unrolls_rows(order))}",
        "#pragma OPENCL FP_CONTRACT OFF",
        # relaxed math ignores the pragma above; these keep each operation's rounding even
        # in "fast" mode, where a noise's one-cell and per-lane paths (common/lattice.cl)
        # must still agree bit for bit (exact regions)
        "#ifdef __clang__",
        "#pragma clang fp contract(off) reassociate(off)",
        "#endif",
        '#include "common/types.cl"',
        "#define TL_EXTRA_PARAMS "
        + "".join(f", __global const float *B{i}" for i in range(n_buffers)),
        "#define TL_EXTRA_ARGS " + "".join(f", B{i}" for i in range(n_buffers)),
        f"#define TL_OUT_T {out_ctype}",
        "typedef TL_OUT_T tl_out_t;",
        *(f'#include "{name}"' for name in includes),
        "",
        "inline __attribute__((always_inline)) void tl_field(const coordv *xs, const coordv *ys,",
        "                     __global const coord_t *P,",
        "                     __global const uint *U, realv *out TL_EXTRA_PARAMS)",
        "{",
        *em.lines,
        "}",
        "",
        '#include "field/entry.cl"',
        "",
    ]
    if precision == "fast":
        options = ("-cl-fast-relaxed-math",)
    elif facts.correctly_rounded_divide_sqrt and not real_double:
        options = ("-cl-fp32-correctly-rounded-divide-sqrt",)
    else:
        options = ()
    generated = Generated(
        source=inline_includes("\n".join(head), "<generated field>"),
        n_reals=n_reals,
        n_uints=n_uints,
        n_buffers=n_buffers,
        channels=channels,
        options=options,
        width=width,
        rows=rows,
        facts=facts,
        coord_dtype=np.dtype(np.float64 if coord_double else np.float32),
        out_dtype=np.dtype(out_dtype),
    )
    with _lock:
        _generated[key] = generated
        while len(_generated) > 256:
            _generated.popitem(last=False)
    return generated


_lock = threading.Lock()
_generated: OrderedDict = OrderedDict()


@dataclass(frozen=True)
class FieldKernels:
    """The two entry points of a built field program (see ``kernels/field/entry.cl``)."""

    grid: object
    points: object


_kernels: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()


def kernels_for(context, generated):
    """Return the :class:`FieldKernels` of ``generated``, built once per context.

    Kernel objects are cached too: pyopencl creates a new one on every attribute access.
    """
    key = (generated.source, generated.options)
    with _lock:
        hit = _kernels.setdefault(context, {}).get(key)
    if hit is not None:
        return hit
    program = build_program(
        context, generated.source, generated.options, origin="<generated field kernel>"
    )
    kernels = FieldKernels(cl.Kernel(program, "field_grid"), cl.Kernel(program, "field_points"))
    with _lock:
        _kernels[context][key] = kernels
    return kernels
