"""Field graph -> one OpenCL program.

The graph's *structure* (which nodes, how connected, structural attributes such as
``tileable``) becomes source code; its *numbers* become kernel arguments: two arrays, ``P``
(scales, gains, constants, as ``coord_t``) and ``U`` (seeds, octave counts, as ``uint``), and
one buffer per image (texture lookups) ``B0, B1, ...``. So a new seed never rebuilds, and two
graphs of equal structure share one program.

Codegen owns the arguments: it numbers each node's reals, uints and images in graph order
(:func:`generate`), hands the node the C expressions of its own (:class:`~texlib.graph.field
.Refs`), checks that the code it emits names no other node's, and packs the values
(:func:`pack_arguments`), checking each node's :meth:`~texlib.graph.field.Field.pack` against
its :meth:`~texlib.graph.field.Field.arity`. The graph's part of the kernels' parameter list
is declared once, here (:func:`graph_params`), and written into the source as
``TL_GRAPH_PARAMS``; the kernels' other parameters are bound by name at launch.

Only the nodes the output depends on are visited (a DAG walk from the output, each node once,
shared nodes computed once). Each node emits a few lines through :class:`Emitter`; the values
it produces are typed:

- ``"num"``: a scalar ``coord_t`` (a constant or arithmetic on constants),
- ``"coord"``: a ``coordv`` vector carried in coordinate precision (double on fp64 devices):
  ``x``, ``y`` and exact arithmetic on them (``+ - * /``, ``abs``, ``floor``, ``fract``,
  ``minimum``, ``maximum``, ``clamp``),
- ``"real"``: a ``realv`` vector of field values (float, or double for ``precision="float64"``):
  the output of generators and of transcendental functions (``sin``, ``exp``, ``**``, ...).

The device functions come from ``kernels/``; the generated part is only the glue, and the
entry points are ``kernels/field/entry.cl``.
"""

from __future__ import annotations

import re
import threading
from collections import OrderedDict
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import pyopencl as cl

from .._runtime.context import Runtime, on_clear_caches, scalar_types
from .._runtime.device import DeviceFacts
from .._runtime.launch import Kernel, LaunchArgs
from .._runtime.programs import inline_includes
from .._runtime.warm import ProgramSpec
from ..errors import GraphError
from .field import Arity, Field, Packed, Refs, RowFusion

__all__ = [
    "PRECISIONS",
    "Emitter",
    "Generated",
    "Val",
    "generate",
    "graph_params",
    "kernel_for",
    "pack_arguments",
    "topo_order",
]

PRECISIONS = ("float32", "fast", "float64")
#: The entry points a program can hold (``kernels/field/entry.cl``): one per program, so a
#: render builds no points kernel and a sample no grid kernel.
ENTRIES = {"grid": "field_grid", "points": "field_points"}


@dataclass(frozen=True)
class Val:
    """A value in generated code: its type kind and one C expression per channel."""

    kind: str
    exprs: tuple[str, ...]

    @property
    def channels(self) -> int:
        """Number of channels."""
        return len(self.exprs)


_RANK = {"num": 0, "real": 1, "coord": 2}


class Emitter:
    """Collects the lines of ``tl_field`` and hands out fresh variable names."""

    def __init__(self) -> None:
        self.lines: list[str] = []
        self._count = 0
        self.row = 0  # which of tl_field's rows (xs[row], ys[row]) the node emits for

    def fresh(self, prefix: str = "v") -> str:
        """Return a new variable name."""
        self._count += 1
        return f"{prefix}{self._count}"

    def line(self, text: str) -> None:
        """Append one line (indented inside ``tl_field``)."""
        self.lines.append("    " + text)

    # -- conversions ---------------------------------------------------------------------------

    @staticmethod
    def as_real(kind: str, expr: str) -> str:
        """``expr`` of ``kind`` as a ``realv``."""
        if kind == "real":
            return expr
        if kind == "coord":
            return f"TL_REAL({expr})"
        return f"((realv)((real_t)({expr})))"

    @staticmethod
    def as_coord(kind: str, expr: str) -> str:
        """``expr`` of ``kind`` as a ``coordv``."""
        if kind == "coord":
            return expr
        if kind == "real":
            return f"TL_COORD({expr})"
        return f"((coordv)({expr}))"

    @staticmethod
    def as_vector(kind: str, target: str, expr: str) -> str:
        """``expr`` of ``kind`` converted to ``target`` (a vector unless ``target`` is num)."""
        if target == "num":
            return expr
        return Emitter.as_real(kind, expr) if target == "real" else Emitter.as_coord(kind, expr)

    @staticmethod
    def promote(*kinds: str) -> str:
        """The kind of an exact arithmetic result on operands of ``kinds``."""
        return max(kinds, key=_RANK.__getitem__)

    def declare(self, kind: str, expr: str) -> str:
        """Assign ``expr`` to a fresh variable of ``kind``'s type and return its name."""
        ctype = {"num": "coord_t", "coord": "coordv", "real": "realv"}[kind]
        name = self.fresh()
        self.line(f"const {ctype} {name} = {expr};")
        return name


def topo_order(root: Field) -> list[Field]:
    """Return the nodes ``root`` depends on, inputs before users, each node once."""
    order: list[Field] = []
    seen: set[int] = set()
    stack: list[tuple[Field, bool]] = [(root, False)]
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


def graph_params(n_buffers: int) -> tuple[tuple[str, str], ...]:
    """The graph's kernel parameters, ``(name, C declaration)``, in kernel order: declared
    once, for the generated source and for :func:`pack_arguments`."""
    return (
        ("P", "__global const coord_t *P"),
        ("U", "__global const uint *U"),
        *((f"B{i}", f"__global const float *B{i}") for i in range(n_buffers)),
    )


@dataclass(frozen=True)
class Generated:
    """A generated program: its source, build options, layout and argument plan."""

    source: str
    options: tuple[str, ...]
    entry: str  # "grid" or "points": the kernel the program holds (ENTRIES)
    arities: tuple[Arity, ...]  # per node of the graph, in topo_order
    channels: int
    width: int
    rows: int  # vectors of points per tl_field call (TL_FIELD_ROWS)
    facts: DeviceFacts
    coord_dtype: np.dtype
    real_double: bool
    out_dtype: np.dtype

    @property
    def n_reals(self) -> int:
        """Reals of the whole graph (the length of ``P``)."""
        return sum(a.reals for a in self.arities)

    @property
    def n_uints(self) -> int:
        """Uints of the whole graph (the length of ``U``)."""
        return sum(a.uints for a in self.arities)

    @property
    def n_buffers(self) -> int:
        """Images of the whole graph (``B0 ...``)."""
        return sum(a.buffers for a in self.arities)


def _structure(order: Sequence[Field]) -> tuple[tuple[object, ...], ...]:
    index = {id(node): i for i, node in enumerate(order)}
    return tuple(
        (node.key(), node.arity(), tuple(index[id(c)] for c in node.inputs)) for node in order
    )


def _fuses_rows(order: Sequence[Field]) -> bool:
    """Whether ``tl_field`` evaluates ``grid_rows`` rows at once (TL_FIELD_ROWS): some node
    prefers it and none avoids it (:class:`~texlib.graph.field.RowFusion`)."""
    wishes = {node.row_fusion for node in order}
    return RowFusion.PREFER in wishes and RowFusion.AVOID not in wishes


def _unrolls_rows(order: Sequence[Field]) -> bool:
    """Whether the grid kernel's row loop is unrolled (TL_UNROLL_GRID_ROWS): for graphs
    without loops, whose rows then interleave; a loop would be copied per row."""
    return not any(node.has_loop for node in order)


def field_block(facts: DeviceFacts) -> tuple[int, int]:
    """Cells (TL_W pixels of ``grid_rows`` rows) per work-item of ``field_grid``, across and
    down: on CPU devices the grid work-group's shape, run by one work-item (see
    ``kernels/field/entry.cl``); elsewhere one."""
    return facts.grid_local_size or (1, 1)


def points_block(facts: DeviceFacts) -> int:
    """Cells per work-item of ``field_points`` (as :func:`field_block`)."""
    return facts.points_local_size[0] if facts.points_local_size else 1


def _node_name(node: Field, i: int) -> str:
    return f"node {i} ({type(node).__name__}: {node.describe()})"


_REFERENCE = re.compile(r"\b(P|U)\[(\d+)\]|\bB(\d+)\b")


def _check_references(
    node: Field, i: int, lines: Sequence[str], refs: Refs, inputs: Sequence[Sequence[Val]]
) -> None:
    """The node's code names only its own arguments (and whatever its inputs' expressions,
    which it may inline, name)."""
    own = {*refs.reals, *refs.uints, *refs.buffers}
    passed = {
        m.group(0) for row in inputs for v in row for e in v.exprs for m in _REFERENCE.finditer(e)
    }
    for line in lines:
        for match in _REFERENCE.finditer(line):
            text = match.group(0)
            if text not in own and text not in passed:
                raise GraphError(
                    f"{_node_name(node, i)} emitted code that uses {text}, which is not one "
                    f"of its own arguments ({', '.join(sorted(own)) or 'none'})"
                )


def _checked_pack(node: Field, i: int, arity: Arity) -> Packed:
    """``node.pack()``, checked against ``arity`` (what the program was generated for)."""
    declared = node.arity()
    if declared != arity:
        raise GraphError(
            f"{_node_name(node, i)} declares {declared}, but its program was generated for "
            f"{arity}: a node's arity must follow from its key()"
        )
    packed = node.pack()
    for kind in ("reals", "uints", "buffers"):
        got, want = len(getattr(packed, kind)), getattr(arity, kind)
        if got != want:
            raise GraphError(
                f"{_node_name(node, i)} packed {got} {kind} but declared {want} in arity()"
            )
    return packed


def generate(
    root: Field,
    facts: DeviceFacts,
    precision: str,
    out_dtype: np.typing.DTypeLike,
    *,
    entry: str = "grid",
    order: Sequence[Field] | None = None,
) -> Generated:
    """Return the :class:`Generated` program for ``root`` on a device with ``facts``.

    Parameters
    ----------
    root : Field
        The output.
    facts : texlib._runtime.device.DeviceFacts
        The device's capabilities (vector width, fp64).
    precision : {"float32", "fast", "float64"}
        Arithmetic mode (see ``Field.render``).
    out_dtype : numpy.dtype
        float32 or float64 (the latter only on fp64 devices).
    entry : {"grid", "points"}
        The kernel the program holds: ``field_grid`` (renders) or ``field_points``
        (samples).
    order : list of Field, optional
        ``topo_order(root)`` if the caller already has it.

    Raises
    ------
    GraphError
        If a node breaks the node protocol (packs other than it declares, or emits code that
        uses another node's arguments).
    """
    order = topo_order(root) if order is None else list(order)
    key = (_structure(order), facts, precision, np.dtype(out_dtype).str, entry)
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
    values: list[dict[int, Val]] = [{} for _ in range(rows)]  # per row: id(node) -> Val
    includes: list[str] = []
    arities = []
    n_reals = n_uints = n_buffers = 0
    for i, node in enumerate(order):
        arity = node.arity()
        _checked_pack(node, i, arity)
        arities.append(arity)
        for name in node.includes:
            if name not in includes:
                includes.append(name)
        refs = Refs(
            reals=tuple(f"P[{n_reals + k}]" for k in range(arity.reals)),
            uints=tuple(f"U[{n_uints + k}]" for k in range(arity.uints)),
            buffers=tuple(f"B{n_buffers + k}" for k in range(arity.buffers)),
        )
        n_reals += arity.reals
        n_uints += arity.uints
        n_buffers += arity.buffers
        first_line = len(em.lines)
        inputs = [[row[id(c)] for c in node.inputs] for row in values]
        results = node.emit_rows(em, inputs, refs)
        _check_references(node, i, em.lines[first_line:], refs, inputs)
        if len(results) != rows:
            raise GraphError(f"{_node_name(node, i)} emitted {len(results)} rows, not {rows}")
        for row, result in zip(values, results, strict=True):
            row[id(node)] = result
    channels = values[0][id(root)].channels
    for r, row in enumerate(values):
        result = row[id(root)]
        for k, expr in enumerate(result.exprs):
            em.line(f"out[{r * channels + k}] = {em.as_real(result.kind, expr)};")
    params = graph_params(n_buffers)
    block_x, block_y = field_block(facts)
    block_points = points_block(facts)
    out_ctype = "double" if np.dtype(out_dtype) == np.float64 else "float"
    head = [
        "// Generated by texlib/graph/codegen.py: one fused kernel for this field graph.",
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
        f"#define TL_BLOCK_X {block_x}",
        f"#define TL_BLOCK_Y {block_y}",
        f"#define TL_BLOCK_POINTS {block_points}",
        f"#define TL_ENTRY_POINTS {int(entry == 'points')}",
        *(
            [f"#define TL_SCALAR_INT64_DOUBLE {int(facts.int64_double_detour)}"]
            if facts.int64_double_detour is not None
            else []
        ),
        "#pragma OPENCL FP_CONTRACT OFF",
        # relaxed math ignores the pragma above; these keep each operation's rounding even
        # in "fast" mode, where a noise's one-cell and per-lane paths (common/lattice.cl)
        # must still agree bit for bit (exact regions)
        "#ifdef __clang__",
        "#pragma clang fp contract(off) reassociate(off)",
        "#endif",
        '#include "common/types.cl"',
        "#define TL_GRAPH_PARAMS " + ", ".join(decl for _, decl in params),
        "#define TL_GRAPH_ARGS " + ", ".join(name for name, _ in params),
        f"#define TL_OUT_T {out_ctype}",
        "typedef TL_OUT_T tl_out_t;",
        *(f'#include "{name}"' for name in includes),
        "",
        "TL_INLINE void tl_field(const coordv *xs, const coordv *ys, const coord_t pixel,",
        "                        realv *out,",
        "                        TL_GRAPH_PARAMS)",
        "{",
        *em.lines,
        "}",
        "",
        '#include "field/entry.cl"',
        "",
    ]
    if precision == "fast":
        options: tuple[str, ...] = ("-cl-fast-relaxed-math",)
    elif facts.correctly_rounded_divide_sqrt and not real_double:
        options = ("-cl-fp32-correctly-rounded-divide-sqrt",)
    else:
        options = ()
    generated = Generated(
        source=inline_includes("\n".join(head), "<generated field>"),
        options=options,
        entry=entry,
        arities=tuple(arities),
        channels=channels,
        width=width,
        rows=rows,
        facts=facts,
        coord_dtype=np.dtype(np.float64 if coord_double else np.float32),
        real_double=real_double,
        out_dtype=np.dtype(out_dtype),
    )
    with _lock:
        _generated[key] = generated
        while len(_generated) > 256:
            _generated.popitem(last=False)
    return generated


_lock = threading.Lock()
_generated: OrderedDict[tuple[object, ...], Generated] = OrderedDict()


@on_clear_caches
def _clear_generated() -> None:
    with _lock:
        _generated.clear()


def pack_arguments(rt: Runtime, gen: Generated, order: Sequence[Field]) -> LaunchArgs:
    """The graph's kernel arguments (``P``, ``U``, ``B0``, ...) for the nodes ``order`` (the
    graph's :func:`topo_order`), as buffers of ``rt``'s context, by parameter name.

    Raises
    ------
    GraphError
        If a node packs other than it declares.
    """
    if len(order) != len(gen.arities):
        raise GraphError(
            f"the graph has {len(order)} nodes but its program was generated for {len(gen.arities)}"
        )
    reals: list[float] = []
    uints: list[int] = []
    images: list[np.ndarray] = []
    for i, (node, arity) in enumerate(zip(order, gen.arities, strict=True)):
        packed = _checked_pack(node, i, arity)
        reals.extend(packed.reals)
        uints.extend(packed.uints)
        images.extend(packed.buffers)
    p = np.zeros(max(len(reals), 1), gen.coord_dtype)
    p[: len(reals)] = reals
    u = np.zeros(max(len(uints), 1), np.uint32)
    u[: len(uints)] = uints
    mf = cl.mem_flags
    context = rt.context
    arrays = (p, u, *images)
    names = [name for name, _ in graph_params(len(images))]
    return {
        name: cl.Buffer(context, mf.READ_ONLY | mf.COPY_HOST_PTR, hostbuf=array)
        for name, array in zip(names, arrays, strict=True)
    }


def grid_local_size(facts: DeviceFacts) -> tuple[int, int] | None:
    """The work-group shape ``field_grid`` is launched with (one block: :func:`field_block`)."""
    return (1, 1) if facts.grid_local_size is not None else None


def points_local_size(facts: DeviceFacts) -> tuple[int] | None:
    """The work-group shape ``field_points`` is launched with."""
    return (1,) if facts.points_local_size is not None else None


def program_spec(gen: Generated) -> ProgramSpec:
    """``gen`` as a program to build, with its kernel's first launch (what a render or a
    sample compiles)."""
    local = grid_local_size(gen.facts) if gen.entry == "grid" else points_local_size(gen.facts)
    return ProgramSpec(
        source=gen.source,
        options=gen.options,
        origin=_ORIGIN,
        scalar_types=scalar_types(
            real_double=gen.real_double, coord_double=gen.coord_dtype == np.float64
        ),
        launches=((ENTRIES[gen.entry], local),),
    )


_ORIGIN = "<generated field kernel>"


def kernel_for(rt: Runtime, gen: Generated) -> Kernel:
    """The kernel of ``gen`` (``field_grid`` or ``field_points``), built once per context."""
    spec = program_spec(gen)
    kernels = rt.program(
        spec.source, spec.options, origin=spec.origin, scalar_types=spec.scalar_types
    )
    return kernels[ENTRIES[gen.entry]]
