"""Voronoi (Worley) cell textures as field generators, exact at every jitter.

One jittered site per lattice cell; ``scale`` lattice cells across the unit square, like the
noises. The search behind every output provably finds the nearest sites (the argument is in
the header of ``kernels/voronoi/cells.cl``), so full jitter costs no artefacts.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from enum import IntEnum

from .._runtime.validate import check_choice, check_real
from ..errors import InvalidArgumentError
from ..graph.codegen import Emitter, Val
from ..graph.field import Field, Interval, Refs, RowFusion
from .lattice import Generator, check_at, check_lattice

__all__ = ["VoronoiMetric", "VoronoiOutput", "voronoi"]


class VoronoiMetric(IntEnum):
    """Mirrors the ``TL_VORONOI_<METRIC>`` defines of ``kernels/voronoi/cells.cl``."""

    EUCLIDEAN = 0
    MANHATTAN = 1
    CHEBYSHEV = 2
    MINKOWSKI = 3


class VoronoiOutput(IntEnum):
    """Mirrors the ``TL_VORONOI_<OUTPUT>`` defines of ``kernels/voronoi/cells.cl``."""

    F1 = 0
    F2 = 1
    F2_MINUS_F1 = 2
    EDGE = 3
    CELL_VALUE = 4
    CELL_ID = 5
    POSITION = 6
    SMOOTH_F1 = 7


_METRICS = {m.name.lower(): m for m in VoronoiMetric}
_OUTPUTS = {o.name.lower().replace("_minus_", "-"): o for o in VoronoiOutput}
# the minkowski edge search is verified up to here (kernels/voronoi/minkowski_edge.cl); beyond,
# the bisector's near-ties defeat float rounding, and chebyshev is within 2.2 %
_EDGE_MAX_EXPONENT = 32.0


class Voronoi(Generator):
    """A Voronoi generator node (2D)."""

    row_fusion = RowFusion.AVOID  # a copy of the search per row costs more than it gains
    has_loop = True  # its cell searches

    def __init__(
        self,
        at: tuple[Field, ...],
        scale: float,
        seed: int,
        tileable: bool,
        jitter: float,
        metric: VoronoiMetric,
        exponent: float,
        output: VoronoiOutput,
        smoothness: float,
    ) -> None:
        super().__init__(
            "voronoi",
            "tl_voronoi2",
            "voronoi/cells.cl",
            at,
            scale,
            seed,
            tileable,
            extra=(jitter, exponent, smoothness),
        )
        self.metric, self.output = metric, output
        self.channels = 2 if output == VoronoiOutput.POSITION else 1

    def key(self) -> tuple[object, ...]:
        return ("voronoi", self.tileable, int(self.metric), int(self.output))

    def derivative_rule(self) -> str:
        # cell values, ids and site positions are constant within each cell; F1, F2 and
        # F2 - F1 are distances to the sites the search found, differentiated in the kernel
        constant = (VoronoiOutput.CELL_VALUE, VoronoiOutput.CELL_ID, VoronoiOutput.POSITION)
        if self.output in constant:
            return "zero"
        exact = (VoronoiOutput.F1, VoronoiOutput.F2, VoronoiOutput.F2_MINUS_F1)
        return "exact" if self.output in exact else "numeric"

    def jet_exprs(
        self, em: Emitter, positions: Sequence[str], seed: str, period: str, extra: Sequence[str]
    ) -> tuple[str, list[str]]:
        if self.derivative_rule() != "exact":
            return super().jet_exprs(em, positions, seed, period, extra)
        jitter, exponent, smoothness = extra
        d = em.fresh()
        em.line(f"realv {d}[2];")
        value = em.declare(
            "real",
            f"tl_voronoi2_d({', '.join(positions)}, {seed}, {period}, (real_t){jitter}, "
            f"(real_t){exponent}, (real_t){smoothness}, {int(self.metric)}, "
            f"{int(self.output)}, {d})",
        )
        names = [em.declare("real", f"{d}[{a}]") for a in range(2)]
        return value, names

    def value_range(self) -> Interval:
        # a point's own cell holds a site within (1 + jitter) / 2 of it on each axis, which
        # bounds F1 (and smooth F1, a smooth minimum below it) under each metric
        jitter, exponent, _ = self.extra
        reach = (1.0 + jitter) / 2
        norms = {
            VoronoiMetric.EUCLIDEAN: math.sqrt(2.0),
            VoronoiMetric.MANHATTAN: 2.0,
            VoronoiMetric.CHEBYSHEV: 1.0,
            VoronoiMetric.MINKOWSKI: 2.0 ** (1.0 / exponent),
        }
        f1 = norms[self.metric] * reach
        return {
            VoronoiOutput.F1: (0.0, f1),
            VoronoiOutput.SMOOTH_F1: (-math.inf, f1),
            VoronoiOutput.CELL_VALUE: (0.0, 1.0),
            VoronoiOutput.CELL_ID: (0.0, float(2**24 - 1)),
            VoronoiOutput.POSITION: (0.0, 1.0) if self.tileable else (-math.inf, math.inf),
        }.get(self.output, (0.0, math.inf))

    def call(self, positions: Sequence[str], seed: str, period: str, extra: Sequence[str]) -> str:
        jitter, exponent, smoothness = extra
        return (
            f"tl_voronoi2({', '.join(positions)}, {seed}, {period}, (real_t){jitter}, "
            f"(real_t){exponent}, (real_t){smoothness}, {int(self.metric)}, "
            f"{int(self.output)})"
        )

    def emit(self, em: Emitter, inputs: Sequence[Val], refs: Refs) -> Val:
        if self.output != VoronoiOutput.POSITION:
            return super().emit(em, inputs, refs)
        scale, jitter, exponent, _ = refs.reals
        px, py = self.lattice_positions(em, inputs, scale)
        period = scale if self.tileable else "(coord_t)0"
        sx, sy = em.fresh(), em.fresh()
        em.line(f"coordv {sx}, {sy};")
        em.line(
            f"tl_voronoi2_position({px}, {py}, {refs.uints[0]}, {period}, (real_t){jitter}, "
            f"(real_t){exponent}, {int(self.metric)}, &{sx}, &{sy});"
        )
        names = []
        for s in (sx, sy):
            texture = f"({s} / {scale})"
            if self.tileable:  # sites wrap: positions are periodic in [0, 1)
                texture = f"({texture} - floor({texture}))"
            names.append(em.declare("coord", texture))
        return Val("coord", tuple(names))

    def describe(self) -> str:
        name = next(k for k, v in _OUTPUTS.items() if v == self.output)
        metric = next(k for k, v in _METRICS.items() if v == self.metric)
        extra = ", tileable=True" if self.tileable else ""
        return (
            f"voronoi(scale={self.scale:g}, seed={self.seed}, jitter={self.extra[0]:g}, "
            f"metric={metric!r}, output={name!r}{extra})"
        )


def voronoi(
    *,
    scale: float = 1.0,
    seed: int = 0,
    jitter: float = 1.0,
    metric: str = "euclidean",
    exponent: float = 3.0,
    output: str = "f1",
    smoothness: float = 0.0,
    tileable: bool = False,
    at: tuple[Field | float, ...] | None = None,
) -> Field:
    """Voronoi cell texture: distances to, and properties of, the nearest jittered sites.

    Parameters
    ----------
    scale : float
        Lattice cells per unit of ``at`` (> 0); one site per cell.
    seed : int
        In [0, 2**32 - 1].
    jitter : float
        In [0, 1]: 0 puts every site at its cell's centre (a regular grid), 1 lets a site be
        anywhere in its cell. Exact at every value.
    metric : {"euclidean", "manhattan", "chebyshev", "minkowski"}
        Distance, in lattice-cell units; ``minkowski`` uses ``exponent``.
    exponent : float
        Minkowski exponent, >= 0.25 (1 is manhattan, 2 euclidean, large values approach
        chebyshev; below 1 distances grow like 2**(1/exponent), and 0.25 keeps the exact
        search within 128 rings of cells).
    output : str
        ``"f1"`` (distance to the nearest site), ``"f2"`` (second nearest), ``"f2-f1"``,
        ``"edge"`` (distance under the metric to the border of the nearest site's cell, i.e.
        to the nearest point that another site is at least as near to: 0 on borders,
        1-Lipschitz under the metric, >= (F2 - F1) / 2; ``minkowski`` needs an exponent in
        [1, 32], and costs far more: 0.03 to 0.12 Msamples/s, against 50 for euclidean),
        ``"cell_value"`` (a hash of the nearest cell, uniform in [0, 1)), ``"cell_id"``
        (``(j mod 4096) * 4096 + (i mod 4096)`` for the nearest cell ``(i, j)``: an integer
        below 2**24, exact in float32), ``"position"``
        (2 channels: the nearest site in texture coordinates; in [0, 1) when tileable),
        ``"smooth_f1"`` (``-s log sum_k exp(-d_k / s)`` with ``s = smoothness``, over the
        sites with ``d_k < F1 + 12 s``; F1 when ``s = 0``).
    smoothness : float
        ``s`` of ``smooth_f1``, in [0, 4] lattice units.
    tileable : bool
        Sites wrap at the unit square (``scale`` must be an integer).
    at : tuple of 2 fields or numbers, optional
        Where to evaluate (texture coordinates); default ``(x, y)``.

    Returns
    -------
    Field
        1 channel (2 for ``output="position"``). Distances are in lattice-cell units, >= 0;
        ``f2 >= f1``; ``f1`` is 1-Lipschitz under its metric.

    Raises
    ------
    ValueError
        For jitter outside [0, 1], an exponent below 0.25 or not finite, a smoothness
        outside [0, 4], an unknown metric or output, ``edge`` with ``metric="minkowski"`` and an
        exponent outside [1, 32], or the
        errors of :func:`texlib.perlin` (scale, seed, tileable, at).

    Notes
    -----
    The search is exact (it widens its ring of cells until no site beyond can be nearer;
    docs/architecture.md points at the proof), and ties go to the smaller distance, then the
    smaller lattice row, then column. The lecture notes' Voronoi diagrams (docs/lectures.md),
    with one jittered site per lattice cell as in Worley 1996, "A Cellular Texture Basis
    Function". Against the brute-force float64 reference (``tests/test_voronoi.py``): max error
    2e-6 for euclidean, manhattan and chebyshev outputs at every jitter; minkowski distances are
    ill-conditioned near the axes for small exponents (relative error 2.5e-4 at exponent 0.25,
    1.8e-5 at 0.5, <= 8e-6 from 0.7 to 30; 6e-8 with precision="float64"). The minkowski
    ``edge`` is a one-dimensional minimisation along each bisector: max error 2e-6 at exponents
    1.02 to 32 and jitter 0 to 1 (25,500 random points); it samples the bisector, which is
    verified, not proven, to find the minimum. Usable as the base of :func:`texlib.fbm`,
    :func:`texlib.turbulence` and :func:`texlib.ridged` (1-channel outputs).

    Examples
    --------
    >>> import texlib as tl
    >>> cells = tl.voronoi(scale=8, seed=3, output="f1")
    >>> cells.render((32, 32)).shape
    (32, 32)
    """
    scale, seed = check_lattice(scale, seed, tileable)
    jitter = check_real("jitter", jitter, low=0, high=1)
    # the bounds keep the exact search finite (kernels/voronoi/cells.cl, _TL_VOR_MAX_RING)
    exponent = check_real("exponent", exponent, low=0.25)
    smoothness = check_real("smoothness", smoothness, low=0, high=4)
    check_choice("metric", metric, tuple(_METRICS))
    check_choice("output", output, tuple(_OUTPUTS))
    if output == "edge" and metric == "minkowski":
        if not 1 <= exponent <= _EDGE_MAX_EXPONENT:
            raise InvalidArgumentError(
                f"output='edge' with metric='minkowski' needs exponent in [1, "
                f"{_EDGE_MAX_EXPONENT}] (below 1 the distance breaks the triangle inequality "
                "that the edge's bounds rest on; above, use metric='chebyshev'); "
                f"got {exponent!r}"
            )
        # the same norms, measured by their exact closed forms
        metric = {1.0: "manhattan", 2.0: "euclidean"}.get(exponent, metric)
    at = check_at(at, dims=(2,))
    return Voronoi(
        at,
        scale,
        seed,
        tileable,
        jitter,
        _METRICS[metric],
        exponent,
        _OUTPUTS[output],
        smoothness,
    )
