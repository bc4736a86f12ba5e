"""Fields: lazy textures, and the node protocol every node of the field graph follows.

A :class:`Field` is a function of texture coordinates ``(x, y)`` (x to the right, y down, the
unit square by default). Operators and the functions of :mod:`texlib.graph.ops` build a
graph; nothing is computed until :meth:`Field.render` or :meth:`Field.sample`, which turn the
part of the graph the output depends on into one fused OpenCL kernel
(:mod:`texlib.graph.codegen`).

The node protocol
-----------------
Every node derives from :class:`Field` and declares, instead of being probed:

- ``inputs`` (the fields it reads), ``channels``, ``includes`` (the ``.cl`` files it calls);
- :meth:`Field.key`: its structure (what changes its code), no numbers;
- :meth:`Field.arity`: how many reals, uints and images it takes as kernel arguments, and
  :meth:`Field.pack`: their values. Codegen numbers every node's arguments, packs them and
  checks that what a node packs (and the argument names its code uses) match what it
  declared, so a wrong node fails loudly instead of shifting the arguments of the nodes
  after it;
- :meth:`Field.emit` (one row of pixels) or :meth:`Field.emit_rows` (several rows at once);
- ``row_fusion`` (:class:`RowFusion`) and ``has_loop``: what the kernel's row handling
  should do for graphs holding it;
- :meth:`Field.derivative`: its derivative along a coordinate axis, as nodes, given its
  inputs' (forward-mode differentiation: :mod:`texlib.graph.derivatives`).

>>> import texlib as tl
>>> x, y = tl.coords()
>>> bands = (1 + tl.sin(50 * x)) / 2
>>> bands.render((4, 4)).shape
(4, 4)
"""

from __future__ import annotations

import copy
import enum
from collections.abc import Iterator, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from ..errors import ArgumentTypeError

if TYPE_CHECKING:
    import dask.array

    from .._runtime.context import ContextArg
    from .codegen import Emitter, Val

__all__ = ["Arity", "Field", "Interval", "Packed", "Refs", "RowFusion"]

#: a proven ``(low, high)`` of one channel (:mod:`texlib.graph.bounds`)
Interval = tuple[float, float]


@dataclass(frozen=True)
class Arity:
    """How many kernel arguments of each kind a node takes."""

    reals: int = 0  #: numbers in coordinate precision (``P[...]``)
    uints: int = 0  #: 32-bit unsigned integers: seeds, counts (``U[...]``)
    buffers: int = 0  #: float32 images (``B0``, ``B1``, ...)


@dataclass(frozen=True)
class Packed:
    """A node's kernel argument values, in the order of its :class:`Arity`."""

    reals: tuple[float, ...] = ()
    uints: tuple[int, ...] = ()
    buffers: tuple[np.ndarray, ...] = ()


@dataclass(frozen=True)
class Refs:
    """The C expressions codegen hands a node for its own arguments."""

    reals: tuple[str, ...] = ()
    uints: tuple[str, ...] = ()
    buffers: tuple[str, ...] = ()


class RowFusion(enum.Enum):
    """Whether a graph holding the node evaluates several grid rows in one ``tl_field`` call.

    A fractal's octave loop is too big for the compiler to unroll the grid kernel's row loop,
    so it would run row after row; emitted once with every row's octave in its body, the rows
    share their x-only work and interleave. Voronoi's searches gain too little for a copy of
    each search per row in the program. Measurements: ``docs/performance.md``.
    """

    NEUTRAL = "neutral"  #: no preference
    PREFER = "prefer"  #: fuse rows, unless another node avoids it
    AVOID = "avoid"  #: never fuse rows


class Field:
    """A lazy texture: a node of the field graph (see the module docstring's protocol)."""

    inputs: tuple[Field, ...] = ()
    channels: int = 1
    includes: tuple[str, ...] = ()
    row_fusion: RowFusion = RowFusion.NEUTRAL
    has_loop: bool = False  #: a loop in its code: the grid kernel then does not unroll rows
    #: the step, in its inputs' units, of the central difference that differentiates a node
    #: without an analytic rule (:meth:`derivative`)
    derivative_step: float = 2.0**-12

    def key(self) -> tuple[Any, ...]:
        """The node's structure: everything that changes its code, no numbers."""
        return (type(self).__name__,)

    def arity(self) -> Arity:
        """How many reals, uints and images the node takes as kernel arguments."""
        return Arity()

    def pack(self) -> Packed:
        """The node's kernel argument values (as many of each kind as :meth:`arity` says)."""
        return Packed()

    def emit(self, em: Emitter, inputs: Sequence[Val], refs: Refs) -> Val:
        """Write the node's code for one row through ``em``; return its value.

        ``inputs`` are the values of :attr:`inputs` (for the row ``em.row``), ``refs`` the
        C expressions of the node's own arguments.
        """
        raise NotImplementedError(f"{type(self).__name__} does not implement emit()")

    def emit_rows(self, em: Emitter, rows: Sequence[Sequence[Val]], refs: Refs) -> list[Val]:
        """Write the node's code for several rows at once (``rows``: each row's inputs).

        The default emits each row on its own; a node whose rows share work (a fractal's
        octave loop) overrides it.
        """
        values = []
        for r, inputs in enumerate(rows):
            em.row = r
            values.append(self.emit(em, inputs, refs))
        return values

    def derivative(self, d: Sequence[Field | None], axis: int) -> Field | None:
        """This node's derivative along coordinate ``axis`` (0: x, 1: y), as a field.

        ``d`` holds the derivatives of :attr:`inputs` along that axis (``None``: exactly
        zero); return ``None`` for a zero derivative. The default differentiates the node
        numerically with respect to each input (a central difference of step
        :attr:`derivative_step`); nodes with an analytic rule override it.
        """
        from .derivatives import numeric

        return numeric(self, d, self.derivative_step)

    def with_inputs(self, inputs: Sequence[Field]) -> Field:
        """This node reading ``inputs`` instead of its own: itself when they are the same
        nodes, else a shallow copy (graph rewrites keep unchanged subgraphs shared)."""
        inputs = tuple(inputs)
        if len(inputs) == len(self.inputs) and all(
            a is b for a, b in zip(inputs, self.inputs, strict=True)
        ):
            return self
        twin = copy.copy(self)
        twin.inputs = inputs
        return twin

    def interval(self, inputs: Sequence[Sequence[Interval]]) -> list[Interval]:
        """The ``(low, high)`` of each channel, given the inputs' (interval arithmetic:
        :mod:`texlib.graph.bounds`); the default proves nothing (infinite bounds)."""
        return [(-float("inf"), float("inf"))] * self.channels

    def bounds(self) -> list[tuple[float, float]]:
        """The proven ``(low, high)`` of each channel (see :func:`texlib.bounds`)."""
        from .bounds import bounds

        return bounds(self)

    def gradient(self) -> tuple[Field, Field]:
        """``(df/dx, df/dy)`` in texture units (see :func:`texlib.gradient`)."""
        from .derivatives import gradient

        return gradient(self)

    # -- arithmetic ----------------------------------------------------------------------------

    def __add__(self, other: object) -> Field:
        return ops.binary("add", self, other)

    def __radd__(self, other: object) -> Field:
        return ops.binary("add", other, self)

    def __sub__(self, other: object) -> Field:
        return ops.binary("sub", self, other)

    def __rsub__(self, other: object) -> Field:
        return ops.binary("sub", other, self)

    def __mul__(self, other: object) -> Field:
        return ops.binary("mul", self, other)

    def __rmul__(self, other: object) -> Field:
        return ops.binary("mul", other, self)

    def __truediv__(self, other: object) -> Field:
        return ops.binary("div", self, other)

    def __rtruediv__(self, other: object) -> Field:
        return ops.binary("div", other, self)

    def __pow__(self, other: object) -> Field:
        return ops.binary("pow", self, other)

    def __rpow__(self, other: object) -> Field:
        return ops.binary("pow", other, self)

    # comparisons give 0/1 masks (fields, not booleans: a Field has no truth value)
    def __lt__(self, other: object) -> Field:
        return ops.binary("lt", self, other)

    def __le__(self, other: object) -> Field:
        return ops.binary("le", self, other)

    def __gt__(self, other: object) -> Field:
        return ops.binary("gt", self, other)

    def __ge__(self, other: object) -> Field:
        return ops.binary("ge", self, other)

    def __getitem__(self, index: int | slice) -> Field:
        """One channel (``rgb[0]``, ``rgb[-1]``) or several (``rgba[:3]``)."""
        return ops.channel(self, index)

    def __iter__(self) -> Iterator[Field]:
        """The channels, one by one (``r, g, b = rgb``)."""
        return iter(ops.split(self))

    def __neg__(self) -> Field:
        return ops.Op("neg", (self,))

    def __pos__(self) -> Field:
        return self

    def __abs__(self) -> Field:
        return ops.Op("abs", (self,))

    def __bool__(self) -> bool:
        raise ArgumentTypeError(
            "a Field has no truth value (it is a lazy texture); use texlib.minimum/maximum/"
            "clamp instead of Python's min/max/if"
        )

    __array_ufunc__ = None  # numpy scalars defer to Field's operators instead of broadcasting

    # -- evaluation ----------------------------------------------------------------------------

    def render(
        self,
        shape: tuple[int, int],
        *,
        region: tuple[float, float, float, float] | None = None,
        halo: int = 0,
        dtype: np.typing.DTypeLike = np.float32,
        ctx: ContextArg = None,
        precision: str = "float32",
        out: np.ndarray | None = None,
    ) -> np.ndarray:
        """Evaluate the field on a pixel grid.

        Parameters
        ----------
        shape : (int, int)
            ``(rows, cols)``, each in [1, 65536].
        region : (float, float, float, float), optional
            ``(x0, y0, x1, y1)`` in texture coordinates, ``x1 > x0`` and ``y1 > y0``; default
            the unit square. Pixel ``(r, c)`` samples ``x = x0 + (c + 0.5) (x1 - x0) / cols``,
            ``y = y0 + (r + 0.5) (y1 - y0) / rows``. A region rendered alone equals the same
            pixels of a larger render on the same pixel grid, bit for bit, when that grid is
            exact on both axes: its pitch ``(x1 - x0) / cols`` is a fraction ``p/q`` with
            ``q <= 2**24`` (any decimal bounds and pixel counts are) and its pixel edges
            fall on multiples of the pitch, or a simple phase ``a/b`` pixel off them with
            ``b <= 32`` (``x0 = 10000.123`` at 300 pixels per unit), to within what float64
            carries at that magnitude (1000 pixels per unit stay exact beyond 1e8). Other
            grids (a pitch of ``pi / 1000``) are rendered as accurately, without that promise.
        halo : int
            Pixels added on every side, in [0, 65536]: the result is
            ``(rows + 2 halo, cols + 2 halo)``, the region grown by ``halo`` pixels on the
            same pixel grid (pixel ``(halo, halo)`` is pixel ``(0, 0)`` of the plain render,
            with the same bits). For neighbourhood operations (filters, normals, tiles).
        dtype : {numpy.float32, numpy.float64, numpy.uint8, numpy.uint16}
            Output type (float64 needs a device with fp64). uint8 and uint16 take values in
            [0, 1]: scaled by 255 or 65535, rounded half to even and clamped (NaN gives 0),
            ready for an 8- or 16-bit image file.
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
            An array of the result's shape and ``dtype`` to write into (and return)
            instead of a new one: repeated renders then skip allocating and first-touching
            fresh memory. It is C-contiguous or rows of a C-contiguous array (a view such as
            ``page[r0:r1, c0:c1]``): a field then renders straight into its rect of a larger
            image, and the pixels around the rect are left as they were.

        Returns
        -------
        numpy.ndarray
            ``(rows, cols)`` for a 1-channel field, ``(rows, cols, channels)`` otherwise
            (each side grown by ``2 halo``).

        Raises
        ------
        texlib.ArgumentTypeError, texlib.InvalidArgumentError
            (``TypeError``, ``ValueError``) For a bad shape, region, halo, dtype, precision
            or ``out``; a float64 request on a device without fp64.
        texlib.AllocationError
            (a ``MemoryError``) If the output is larger than the device can allocate at once
            or than the host has free; render it in parts with ``region=`` then.
        texlib.DeviceError
            If the OpenCL device fails (the message names the operation).
        """
        from .render import render

        return render(
            self,
            shape,
            region=region,
            halo=halo,
            dtype=dtype,
            ctx=ctx,
            precision=precision,
            out=out,
        )

    def sample(
        self,
        x: np.typing.ArrayLike,
        y: np.typing.ArrayLike,
        *,
        ctx: ContextArg = None,
        precision: str = "float32",
    ) -> np.ndarray:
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
        from .render import sample

        return sample(self, x, y, ctx=ctx, precision=precision)

    def to_dask(
        self,
        shape: tuple[int, int],
        *,
        chunks: int | tuple[int, int] = 2048,
        region: tuple[float, float, float, float] | None = None,
        dtype: np.typing.DTypeLike = np.float32,
        precision: str = "float32",
    ) -> dask.array.Array:
        """The render of this field as a lazy ``dask.array.Array`` of exact blocks.

        Parameters
        ----------
        shape : (int, int)
            ``(rows, cols)`` of the whole render, each in [1, 2**40]: only blocks are ever
            allocated, so the whole may be far larger than memory.
        chunks : int or (int, int)
            Block rows and columns, each in [1, 65536] (default 2048: 16 MiB of float32).
            Larger blocks cost fewer launches; smaller ones less memory per worker.
        region, dtype, precision
            As in :meth:`render`.

        Returns
        -------
        dask.array.Array
            ``(rows, cols)`` or ``(rows, cols, channels)``. Every block equals those pixels
            of one whole :meth:`render` of ``shape`` over ``region``, bit for bit, on any
            pixel grid (blocks are offsets on the whole render's grid). The task graph
            holds the pickled field graph only; each worker builds its own OpenCL context
            and kernels on first use.

        Raises
        ------
        texlib.ArgumentTypeError, texlib.InvalidArgumentError
            For a bad shape, chunks, region, dtype or precision.
        ImportError
            If Dask is not installed (``pip install 'texlib[tiles]'``).

        Examples
        --------
        >>> import texlib as tl
        >>> big = tl.fbm(tl.perlin(scale=64, seed=1), octaves=6).to_dask((8192, 8192))
        >>> big.chunksize, big.dtype.name
        ((2048, 2048), 'float32')
        """
        from ..tiles.arrays import field_to_dask

        return field_to_dask(
            self, shape, chunks=chunks, region=region, dtype=dtype, precision=precision
        )

    def __repr__(self) -> str:
        return f"<texlib.Field {self.describe()}>"

    def describe(self) -> str:
        """A readable expression of the graph (for reprs and the gallery)."""
        args = ", ".join(c.describe() for c in self.inputs)
        return f"{type(self).__name__.lower()}({args})"


from . import ops  # noqa: E402  (ops derives its nodes from Field)
