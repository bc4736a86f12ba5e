"""Fractal sums of a lattice generator: fbm, turbulence and ridged noise.

The octave loop runs inside the kernel (``kernels/noise/fractal.cl`` holds its state and each
sum's step; this node only glues them around the base generator's call), so the octave
count, lacunarity and gain are kernel arguments and never rebuild.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

from .._runtime.validate import check_int, check_real
from ..errors import ArgumentTypeError, InvalidArgumentError
from ..graph.codegen import Emitter, Val
from ..graph.derivatives import Footprinted, Jet, chain
from ..graph.field import Arity, Field, Interval, Packed, Refs, RowFusion
from ..graph.ops import Const, clamp, coords
from .lattice import Generator, jet_of

__all__ = ["fbm", "ridged", "turbulence"]

#: the point sums' steps (kernels/noise/fractal.cl; the band-limited ones: _Octave)
_STEPS = {
    "fbm": "tl_fbm_step(&{acc}, {n}, o.amp);",
    "turbulence": "tl_turbulence_step(&{acc}, {n}, o.amp);",
    "ridged": "tl_ridged_step(&{acc}, &{prev}, {n}, o.amp, o.k);",
}

#: E|n| of each base a band-limited sum fades its nonlinear octaves to (measured over
#: 4096^2 samples at incommensurate scales: tests/test_antialias.py checks them)
MEAN_ABS = {
    "tl_perlin2": 0.2489,
    "tl_perlin3": 0.2119,  # over slices at every z: a slice's own mean is 0.199 to 0.222
    "tl_value2_linear": 0.3184,
    "tl_value2_cubic": 0.2510,
}
#: E|grad n|^2 of each base, per its cells (measured as MEAN_ABS; 3D: over its three axes,
#: 0.943 of it along x and y), the ramp a band-limited octave with a weight outside
#: AA_OWN_GRADIENT takes in place of its own gradient (tests/test_antialias.py checks them)
MEAN_GRAD2 = {
    "tl_perlin2": 1.559,
    "tl_perlin3": 1.385,
    "tl_value2_linear": 0.888,
    "tl_value2_cubic": 0.519,
}
#: the weights of the band-limited nonlinear octaves that take their own gradient: octaves
#: kept more (a footprint under about 1/8 of a cell) have a small spread, octaves kept less
#: are mostly the detail's variance; both take the base's mean ramp, MEAN_GRAD2, instead
#: (the same errors, measured; the analytic gradient costs a third of a noise)
AA_OWN_GRADIENT = (0.25, 0.99)
#: the weight below which an octave is not evaluated: fBm's term is then 0 (at 0.1 that
#: changed its errors by 0.3%), the nonlinear sums' the model's mean over the pixels (at
#: 0.25, the bottom of AA_OWN_GRADIENT, it changed no error)
AA_CUTOFF = {"fbm": 0.1, "turbulence": AA_OWN_GRADIENT[0], "ridged": AA_OWN_GRADIENT[0]}
#: c of the octave weight exp(-c f^2) (f: the pixel's footprint in cells) per sum, and
#: alpha, the scale of the nonlinear sums' ramp variance (kernels/noise/fractal.cl), fitted
#: to the 9x9 supersampling measurements of docs/texturing.md over seeds 11, 1 and 5 at 2 to
#: 16 pixels per cell and gains 0.5 and 0.7 (checked on seeds 7 and 42)
AA_SHARPNESS = {"fbm": 0.73, "turbulence": 0.62, "ridged": 0.57}
AA_RAMP = {"fbm": 0.0, "turbulence": 1.15, "ridged": 1.15}


class Fractal(Footprinted):
    """A sum of octaves of a base generator, looped inside the kernel; band-limited with
    ``antialias`` (its last input is then the lattice's stretch, :class:`Footprinted`)."""

    has_loop = True  # the octaves

    def __init__(
        self,
        kind: str,
        base: Generator,
        octaves: int,
        lacunarity: float,
        gain: float,
        antialias: bool = False,
    ) -> None:
        self.kind, self.base = kind, base
        self.antialias = antialias
        self.inputs = (*base.inputs, Const(1.0)) if antialias else base.inputs
        self.dims = base.dims
        self.includes = (*base.includes, "noise/fractal.cl")
        self.octaves, self.lacunarity, self.gain = octaves, lacunarity, gain
        # every lattice base gains from fused rows (the rows share the x axis's cells and
        # take uniform axes at compile time), for a copy of the noise per fused row in the
        # program; Voronoi bases avoid them
        avoid = base.row_fusion is RowFusion.AVOID
        self.row_fusion = RowFusion.AVOID if avoid else RowFusion.PREFER

    def key(self) -> tuple[object, ...]:
        return ("fractal", self.kind, self.base.key(), self.antialias)

    def arity(self) -> Arity:
        # scale, lacunarity, gain, the first octave's amplitude, the base's own
        return Arity(reals=4 + len(self.base.extra), uints=2)

    def pack(self) -> Packed:
        amp0 = first_amplitude(self.gain, self.octaves)
        reals = (self.base.scale, self.lacunarity, self.gain, amp0, *self.base.extra)
        return Packed(reals=reals, uints=(self.base.seed, self.octaves))

    def emit(self, em: Emitter, inputs: Sequence[Val], refs: Refs) -> Val:
        return self.emit_rows(em, [inputs], refs)[0]

    def emit_rows(self, em: Emitter, rows: Sequence[Sequence[Val]], refs: Refs) -> list[Val]:
        """Emit the octave loop once for every row of ``tl_field`` (``rows``: each row's
        inputs); each octave's seed and offset are shared, and each row's noise is added to
        its own sum in the same order as alone, so a row's value is the same bits either way.
        """
        return emit_octave_loop(self, em, rows, refs, derivatives=False)

    def interval(
        self, inputs: Sequence[Sequence[tuple[float, float]]]
    ) -> list[tuple[float, float]]:
        return [fractal_range(self.kind, self.base.value_range())]

    def derivative(self, d: Sequence[Field | None], axis: int) -> Field | None:
        d = d[: self.dims]  # not the stretch: its weights are taken as locally constant
        if self.base.derivative_rule() == "zero" or all(di is None for di in d):
            return None
        jet = jet_of(self, FractalJet)
        return chain([jet[1 + a] for a in range(self.dims)], d)

    def describe(self) -> str:
        aa = ", antialias=True" if self.antialias else ""
        return (
            f"{self.kind}({self.base.describe()}, octaves={self.octaves}, "
            f"lacunarity={self.lacunarity:g}, gain={self.gain:g}{aa})"
        )


class FractalJet(Jet):
    """A fractal sum (channel 0, the bits of the :class:`Fractal` alone) and its partial
    derivatives with respect to each component of its base's ``at`` (channels 1 ..), summed
    in one octave loop."""

    has_loop = True

    def __init__(self, fractal: Fractal) -> None:
        self.source = self.fractal = fractal
        self.inputs = fractal.inputs
        self.includes = fractal.includes
        self.channels = 1 + fractal.dims
        self.row_fusion = fractal.row_fusion

    def key(self) -> tuple[object, ...]:
        return ("fractal-jet", self.fractal.key())

    def arity(self) -> Arity:
        return self.fractal.arity()

    def pack(self) -> Packed:
        return self.fractal.pack()

    def emit(self, em: Emitter, inputs: Sequence[Val], refs: Refs) -> Val:
        return self.emit_rows(em, [inputs], refs)[0]

    def emit_rows(self, em: Emitter, rows: Sequence[Sequence[Val]], refs: Refs) -> list[Val]:
        """The octave loop of :meth:`Fractal.emit_rows`, accumulating each octave's value by
        the sum's step and its partials (times its frequency, and its band-limiting weight)
        by the sum's derivative step (``kernels/noise/fractal.cl``)."""
        return emit_octave_loop(self.fractal, em, rows, refs, derivatives=True)

    def describe(self) -> str:
        return f"jet({self.fractal.describe()})"

    def interval(
        self, inputs: Sequence[Sequence[tuple[float, float]]]
    ) -> list[tuple[float, float]]:
        value = fractal_range(self.fractal.kind, self.fractal.base.value_range())
        return [value] + [(-math.inf, math.inf)] * self.fractal.dims


def emit_octave_loop(
    fractal: Fractal,
    em: Emitter,
    rows: Sequence[Sequence[Val]],
    refs: Refs,
    *,
    derivatives: bool,
) -> list[Val]:
    """The octave loop of ``fractal`` for every row: its value, and with ``derivatives``
    its partials after it (a jet's channels).

    Band-limited (``antialias``), a stretch the same in every pixel (a number: no warp,
    :func:`~texlib.graph.derivatives.resolve_footprints`) makes every octave's footprint and
    weight a scalar: the loop runs over the octaves a pixel can show (``tl_aa_octaves``), each
    kept whole, filtered or skipped by one test of its weight, and a second loop adds the rest
    of the amplitudes (and their means). Otherwise each lane has its own footprint and weight.
    """
    base, kind, dims = fractal.base, fractal.kind, fractal.dims
    scale, lacunarity, gain, amp0 = refs.reals[:4]
    seed, octaves = refs.uints
    extra = refs.reals[4:]
    positions: list[list[str]] = []
    stretches: list[Val] = []
    for r, inputs in enumerate(rows):
        em.row = r
        positions.append(base.lattice_positions(em, inputs[:dims], scale))
        if fractal.antialias:
            stretches.append(inputs[dims])
    uniform = fractal.antialias and all(v.kind == "num" for v in stretches)
    footprints: list[str] = []  # cells per pixel of octave 0, per lane
    if fractal.antialias and not uniform:
        footprints = [
            em.declare("real", f"(real_t)(pixel * {scale}) * {em.as_real(v.kind, v.exprs[0])}")
            for v in stretches
        ]
    width = 1 + dims if derivatives else 1
    outs = [[em.fresh() for _ in range(width)] for _ in rows]
    em.line(f"realv {', '.join(n for row in outs for n in row)};")
    em.line("{")
    period = scale if base.tileable else "(coord_t)0"
    em.line(f"    tl_octave_t o = tl_octave_first({seed}, {period}, (real_t){amp0});")
    zeros = ", ".join("(realv)((real_t)0)" for _ in range(dims))
    nonlinear = fractal.antialias and kind != "fbm"
    for r in range(len(rows)):
        if nonlinear and kind == "ridged":  # the mean weighting of the next octave
            em.line(f"    realv acc{r} = (realv)((real_t)0), weight{r} = (realv)((real_t)1);")
        else:
            em.line(f"    realv acc{r} = (realv)((real_t)0), prev{r} = (realv)((real_t)1);")
        if derivatives:
            em.line(f"    realv dacc{r}[{dims}] = {{{zeros}}}, dprev{r}[{dims}] = {{{zeros}}};")
            em.line(f"    realv rprev{r} = (realv)((real_t)1);")
    tiled = int(base.tileable)
    bound = f"(int){octaves}"
    c = AA_SHARPNESS[kind]
    if uniform:
        stretch = stretches[0].exprs[0]
        em.line(
            f"    const real_t f0 = (real_t)(pixel * {scale} * {stretch});  // octave 0's footprint"
        )
        cutoff = f"(real_t){AA_CUTOFF[kind]!r}"
        shown = f"tl_aa_octaves(f0, {lacunarity}, (real_t){c!r}, {bound}, {cutoff})"
        em.line(f"    const int shown = {shown};  // the octaves a pixel shows")
        bound = "shown"
    em.line(
        f"    for (; o.k < {bound}; "
        f"tl_octave_next(&o, {seed}, (real_t){gain}, {lacunarity}, {tiled})) {{"
    )
    moved = [
        [
            em.declare("coord", f"{p} * o.freq + o.{o}")
            for p, o in zip(pos, ("ox", "oy", "oz"), strict=False)
        ]
        for pos in positions
    ]
    octave = _Octave(fractal, em, moved, extra, derivatives)
    if not fractal.antialias:
        octave.point()
    elif uniform:
        octave.uniform()
    else:
        octave.per_lane(footprints)
    em.line("    }")
    if uniform:  # the octaves no pixel shows: their amplitudes, and means
        em.line(
            f"    for (; o.k < (int){octaves}; tl_octave_skip(&o, (real_t){gain}, {lacunarity})) {{"
        )
        if nonlinear:
            octave.tail()
        em.line("    }")
    for r, (value, *partials) in enumerate(outs):
        em.line(f"    {value} = acc{r} / o.norm;")
        for axis, out in enumerate(partials):
            em.line(f"    {out} = dacc{r}[{axis}] / o.norm * (real_t){scale};")
    em.line("}")
    return [Val("real", tuple(row)) for row in outs]


class _Octave:
    """The body of the octave loop (``emit_octave_loop``): each row's noise, its band-limiting
    and its step (``kernels/noise/fractal.cl``)."""

    def __init__(
        self,
        fractal: Fractal,
        em: Emitter,
        moved: Sequence[Sequence[str]],
        extra: Sequence[str],
        derivatives: bool,
    ) -> None:
        self.fractal, self.em, self.moved, self.extra = fractal, em, moved, extra
        self.kind, self.base, self.derivatives = fractal.kind, fractal.base, derivatives
        self.dims, self.rows = fractal.dims, range(len(moved))
        mean = MEAN_ABS.get(self.base.function, 0.0)
        var = math.pi / 2 * mean**2  # the Gaussian whose E|X| is the base's E|n|
        self.c = AA_SHARPNESS[self.kind]
        self.model = f"(real_t){AA_RAMP[self.kind]!r}, (real_t){var!r}"
        self.grad2 = f"(real_t){MEAN_GRAD2.get(self.base.function, 0.0)!r}"
        self.low, self.high = (f"(real_t){v!r}" for v in AA_OWN_GRADIENT)
        self.cutoff = f"(real_t){AA_CUTOFF[self.kind]!r}"

    def line(self, text: str, indent: int = 2) -> None:
        self.em.line("    " * indent + text)

    def noise(self, r: int, *, gradient: bool, indent: int) -> str | None:
        """Assign row ``r``'s noise to n{r}, its partials (dn{r}, per octave 0's lattice)
        with ``derivatives``; return |grad n|^2 in the octave's cells if ``gradient``."""
        pad = "    " * indent
        if not (gradient or self.derivatives):
            call = self.base.call(self.moved[r], "o.seed", "o.period", self.extra)
            self.em.line(pad + f"n{r} = {call};")
            return None
        value, partials = self.base.jet_exprs(
            self.em, self.moved[r], "o.seed", "o.period", self.extra
        )
        self.em.line(pad + f"n{r} = {value};")
        if self.derivatives:
            for k, p in enumerate(partials):
                self.em.line(pad + f"dn{r}[{k}] = {p} * (real_t)o.freq;")
        return " + ".join(f"{p} * {p}" for p in partials)

    def declare(self) -> None:
        zeros = ", ".join("(realv)((real_t)0)" for _ in range(self.dims))
        for r in self.rows:
            self.line(f"realv n{r} = (realv)((real_t)0);")
            if self.derivatives:
                self.line(f"realv dn{r}[{self.dims}] = {{{zeros}}};")

    def steps(self, r: int, w: str, a: str | None, spread: str = "", indent: int = 2) -> None:
        """Row ``r``'s steps: with ``a`` None the point sum's (the octave kept whole: the same
        bits), else the band-limited one with the mean of |n| ``a`` and its ``spread``."""
        if self.derivatives:
            term = f"TL_FABS(n{r})" if a is None else a
            step = _DERIVATIVE_STEPS[self.kind].format(r=r, n=f"n{r}", dims=self.dims, w=w, a=term)
            self.line(step, indent)
        ridged = self.kind == "ridged" and self.fractal.antialias
        if a is None and ridged:
            self.line(f"tl_ridged_step_kept(&acc{r}, &weight{r}, n{r}, o.amp);", indent)
        elif a is None:
            self.line(_STEPS[self.kind].format(acc=f"acc{r}", prev=f"prev{r}", n=f"n{r}"), indent)
        elif self.kind == "turbulence":
            self.line(f"tl_turbulence_step_aa(&acc{r}, {a}, o.amp);", indent)
        else:
            self.line(f"tl_ridged_step_aa(&acc{r}, &weight{r}, {a}, {spread}, o.amp);", indent)

    def point(self) -> None:
        """No band-limiting: the point sum."""
        self.declare()
        for r in self.rows:
            self.noise(r, gradient=False, indent=2)
            self.steps(r, "(realv)((real_t)1)", None)

    def uniform(self) -> None:
        """A footprint the same in every pixel: scalar weights, one test per octave."""
        self.line("const real_t fp = f0 * (real_t)o.freq;  // the footprint in the octave's cells")
        self.line(f"const real_t w = tl_aa_weight1(fp, (real_t){self.c!r});")
        self.declare()
        if self.kind == "fbm":
            for r in self.rows:
                self.noise(r, gradient=False, indent=2)
                if self.derivatives:
                    self.line(_DERIVATIVE_STEPS["fbm"].format(r=r, dims=self.dims, w="(realv)(w)"))
                self.line(f"tl_fbm_step_aa1(&acc{r}, n{r}, o.amp, w);")
            return
        self.line("if (w >= TL_AA_KEEP) {  // the pixel keeps the whole octave")
        for r in self.rows:
            self.noise(r, gradient=False, indent=3)
            self.steps(r, "(realv)((real_t)1)", None, indent=3)
        self.line(f"}} else if (w >= {self.high}) {{  // nearly whole: the base's mean ramp")
        self.line(f"const real_t spread = tl_aa_spread2_1(w, fp, {self.grad2}, {self.model});", 3)
        for r in self.rows:
            self.noise(r, gradient=False, indent=3)
        for r in self.rows:
            self.line(f"realv s{r}, a{r} = tl_aa_abs1((realv)(w) * n{r}, spread, &s{r});", 3)
        for r in self.rows:
            if self.kind == "turbulence":
                self.steps(r, "(realv)(w)", f"a{r}", f"s{r}", indent=3)
                continue
            if self.derivatives:  # the weighting of r itself (its spread is too small)
                step = _DERIVATIVE_STEPS["ridged"].format(
                    r=r, n=f"n{r}", dims=self.dims, w="(realv)(w)", a=f"a{r}"
                )
                self.line(step, 3)
            self.line(f"tl_ridged_step_sharp(&acc{r}, &weight{r}, a{r}, o.amp);", 3)
        self.line(f"}} else if (w >= {self.low}) {{  // with its own ramp")
        # every row's noise, then every row's model and step: the model's long dependency
        # chains in one block, where the compiler interleaves the rows
        grad2 = [self.noise(r, gradient=True, indent=3) for r in self.rows]
        for r in self.rows:
            spread = f"tl_aa_spread2((realv)(w), (realv)(fp), {grad2[r]}, {self.model})"
            self.line(f"realv s{r}, a{r} = tl_aa_abs((realv)(w) * n{r}, {spread}, &s{r});", 3)
        for r in self.rows:
            self.steps(r, "(realv)(w)", f"a{r}", f"s{r}", indent=3)
        self.line("} else {  // filtered away (a lacunarity below 1): the mean")
        self.faded(indent=3)
        self.line("}")

    def faded(self, indent: int) -> None:
        """The octave filtered away in every pixel (a footprint the same in every pixel): the
        model's mean, a scalar."""
        self.line("real_t spread;", indent)
        weight = f"tl_aa_weight1(fp, (real_t){self.c!r})"
        self.line(
            f"const real_t a = tl_aa_faded1({weight}, fp, {self.grad2}, {self.model}, &spread);",
            indent,
        )
        for r in self.rows:
            if self.derivatives:
                step = _DERIVATIVE_STEPS[self.kind].format(
                    r=r, n=f"n{r}", dims=self.dims, w="(realv)((real_t)0)", a="(realv)(a)"
                )
                self.line(step, indent)
            if self.kind == "turbulence":
                self.line(f"tl_turbulence_step_aa(&acc{r}, (realv)(a), o.amp);", indent)
            else:
                self.line(f"tl_ridged_step_faded(&acc{r}, &weight{r}, a, spread, o.amp);", indent)

    def tail(self) -> None:
        """The octaves past the last one a pixel can show (a footprint the same in every
        pixel): their means."""
        self.line("const real_t fp = f0 * (real_t)o.freq;")
        if self.derivatives:
            self.declare()
        self.faded(indent=2)

    def per_lane(self, footprints: Sequence[str]) -> None:
        """Each lane its own footprint (a warp): per-lane weights, each row's octave
        evaluated where some lane needs it."""
        self.declare()
        for r in self.rows:
            self.line(f"const realv fp{r} = {footprints[r]} * (real_t)o.freq;")
            self.line(f"realv w{r} = tl_aa_weight(fp{r}, (real_t){self.c!r});")
            if self.kind == "fbm":
                self.line(f"if (tl_aa_needed(w{r}, {self.cutoff})) {{")
                self.noise(r, gradient=False, indent=3)
                self.line("} else {")
                self.line(f"w{r} = (realv)((real_t)0);", 3)
                self.line("}")
                if self.derivatives:
                    self.line(_DERIVATIVE_STEPS["fbm"].format(r=r, dims=self.dims, w=f"w{r}"))
                self.line(f"tl_fbm_step_aa(&acc{r}, n{r}, o.amp, w{r});")
                continue
            self.line(f"realv a{r}, s{r};")
            self.line(f"if (!tl_aa_partial(w{r})) {{  // every lane keeps the whole octave")
            self.noise(r, gradient=False, indent=3)
            self.steps(r, "(realv)((real_t)1)", None, indent=3)
            self.line(f"}} else if (tl_aa_needed(w{r}, {self.cutoff})) {{")
            grad2 = self.noise(r, gradient=True, indent=3)
            outside = f"(w{r} < {self.low}) | (w{r} >= {self.high})"
            ramp = f"TL_SELECT({grad2}, (realv)({self.grad2}), TL_RMASK({outside}))"
            spread = f"tl_aa_spread2(w{r}, fp{r}, {ramp}, {self.model})"
            self.line(f"a{r} = tl_aa_abs(w{r} * n{r}, {spread}, &s{r});", 3)
            if self.kind == "ridged":  # lanes kept nearly whole: the plain weighting
                kept = f"TL_RMASK(w{r} >= {self.high})"
                self.line(f"s{r} = TL_SELECT(s{r}, (realv)((real_t)0), {kept});", 3)
            self.steps(r, f"w{r}", f"a{r}", f"s{r}", indent=3)
            self.line("} else {  // filtered away in every lane: the mean")
            faded = f"tl_aa_faded(w{r}, fp{r}, {self.grad2}, {self.model}, &s{r})"
            self.line(f"a{r} = {faded};", 3)
            if self.derivatives:
                step = _DERIVATIVE_STEPS[self.kind].format(
                    r=r, n=f"n{r}", dims=self.dims, w="(realv)((real_t)0)", a=f"a{r}"
                )
                self.line(step, 3)
            if self.kind == "ridged":
                self.line(f"tl_ridged_step_faded_lanes(&acc{r}, &weight{r}, a{r}, s{r}, o.amp);", 3)
            else:
                self.line(f"tl_turbulence_step_aa(&acc{r}, a{r}, o.amp);", 3)
            self.line("}")


#: derivative steps, after the octave's value n and partials dn (kernels/noise/fractal.cl)
_DERIVATIVE_STEPS = {
    "fbm": "tl_fbm_step_d(dacc{r}, dn{r}, {dims}, o.amp, {w});",
    "turbulence": "tl_turbulence_step_d(dacc{r}, {n}, dn{r}, {dims}, o.amp, {w});",
    "ridged": (
        "tl_ridged_step_d(&rprev{r}, dprev{r}, dacc{r}, {n}, dn{r}, {dims}, o.amp, o.k, {w}, {a});"
    ),
}


def fractal_range(kind: str, base: Interval) -> Interval:
    """The range of a fractal sum of octaves in ``base``: a weighted mean (positive weights
    summing to 1) of the octaves' terms, so within their range: the base's for fbm, |base|'s
    for turbulence, ``[min(0, s_lo), s_hi]`` for ridged (``s = 1 - |n|`` times weights in
    [0, 1])."""
    lo, hi = base
    magnitude = (0.0 if lo <= 0 <= hi else min(abs(lo), abs(hi)), max(abs(lo), abs(hi)))
    if kind == "fbm":
        return base
    if kind == "turbulence":
        return magnitude
    ridge = (1.0 - magnitude[1], 1.0 - magnitude[0])
    return (min(0.0, ridge[0]), ridge[1])


# the smallest normal float32, and the largest gain**(octaves - 1) whose amplitudes, scaled
# to start there, still sum (32 octaves) below float32's largest value
_SMALLEST_NORMAL = 2.0**-126
_LARGEST_SPAN_LOG2 = 249


def first_amplitude(gain: float, octaves: int) -> float:
    """The first octave's amplitude: 1, or for ``gain > 1`` ``gain**-(octaves - 1)`` (at
    least the smallest normal float32), so the last octave weighs about 1 and no float32
    sum overflows. The fractal sums divide by the sum of the amplitudes, so a common scale
    changes nothing but the range of the numbers."""
    if gain <= 1.0:
        return 1.0
    amplitude: float = 2.0 ** (-(octaves - 1) * math.log2(gain))  # float ** float: Any
    return max(amplitude, _SMALLEST_NORMAL)


# Octave offsets of a fractal over any field, in texture units: the fractional parts of
# multiples of the golden ratio and of sqrt(2), scaled, so no two octaves line up
_OFFSET_STEPS = ((math.sqrt(5) - 1) / 2 * 7.0, (math.sqrt(2) - 1) * 5.0)


def _unrolled(kind: str, base: Field, octaves: int, lacunarity: float, gain: float) -> Field:
    """The fractal sum over any field: octave k is ``base`` at ``p lacunarity**k + o_k``,
    unrolled into the graph (so the octave count is part of the program here)."""
    from ..graph.substitute import at_coordinates

    x, y = coords()
    amplitudes = [gain**k for k in range(octaves)]
    if gain > 1:  # the largest weight near 1, as the generator path does
        amplitudes = [a / amplitudes[-1] for a in amplitudes]
    total: Field | None = None
    previous: Field | None = None
    for k, amp in enumerate(amplitudes):
        freq = lacunarity**k
        ox, oy = (k * step % 1.0 * 16.0 for step in _OFFSET_STEPS)
        n = at_coordinates(base, x * freq + ox, y * freq + oy) if k else base
        if kind == "turbulence":
            term = abs(n)
        elif kind == "ridged":
            ridge = 1 - abs(n)
            term = ridge if previous is None else ridge * clamp(2 * previous, 0.0, 1.0)
            previous = term
        else:
            term = n
        total = term * amp if total is None else total + term * amp
    assert total is not None
    return total * (1.0 / sum(amplitudes))


def _fractal(
    kind: str,
    noise: object,
    octaves: object,
    lacunarity: object,
    gain: object,
    antialias: object = False,
) -> Field:
    if not isinstance(noise, Field):
        raise ArgumentTypeError(f"noise must be a texlib Field, got {type(noise).__name__}")
    if kind == "ridged" and noise.channels != 1:
        raise InvalidArgumentError(f"ridged needs a 1-channel field, got {noise.channels}")
    generator = isinstance(noise, Generator) and noise.channels == 1
    octaves = check_int("octaves", octaves, low=1, high=32)
    lacunarity = check_real("lacunarity", lacunarity, low=0, low_open=True)
    gain = check_real("gain", gain, low=0, low_open=True)
    if (octaves - 1) * math.log2(gain) > _LARGEST_SPAN_LOG2:
        raise InvalidArgumentError(
            f"gain**(octaves - 1) must be at most 2**{_LARGEST_SPAN_LOG2} (about 1e75): the "
            f"octave weights would overflow float32; got gain={gain!r}, octaves={octaves}"
        )
    if not isinstance(antialias, bool):
        raise ArgumentTypeError(f"antialias must be True or False, got {antialias!r}")
    if antialias and not (isinstance(noise, Generator) and noise.function in MEAN_ABS):
        raise InvalidArgumentError(
            "antialias=True needs a Perlin or 2D value noise base (its cell size sets each "
            f"octave's footprint, its mean |n| what nonlinear octaves fade to); got "
            f"{noise.describe()}"
        )
    if not generator or not isinstance(noise, Generator):
        return _unrolled(kind, noise, octaves, lacunarity, gain)
    if noise.tileable and not lacunarity.is_integer():
        raise InvalidArgumentError(
            f"lacunarity must be an integer when the noise is tileable (each octave's period "
            f"is scale * lacunarity**k), got {lacunarity!r}"
        )
    return Fractal(kind, noise, octaves, lacunarity, gain, antialias)


def fbm(
    noise: Field,
    *,
    octaves: int = 8,
    lacunarity: float = 2.0,
    gain: float = 0.5,
    antialias: bool = False,
) -> Field:
    """Fractional Brownian motion: a normalised sum of octaves of ``noise``.

    ``fbm = sum_k gain**k n_k / sum_k gain**k`` where octave ``k`` evaluates the base at
    ``lacunarity**k`` times its lattice position, plus a per-octave lattice offset, with a
    per-octave seed (octave 0 is the base itself: ``octaves=1`` equals ``noise``).

    Parameters
    ----------
    noise : Field
        The base. A 1-channel generator (:func:`perlin`, :func:`value_noise`,
        :func:`white_noise`, :func:`voronoi`) sums in a loop inside the kernel, each octave
        reseeded. Any other field (``marble(...)``, ``n + 1``, a warped or coloured field)
        is evaluated at ``p lacunarity**k + o_k`` for fixed octave offsets ``o_k``, the
        octaves unrolled into the program; a tileable field with an integer lacunarity stays
        tileable.
    octaves : int
        In [1, 32]; for generator bases a kernel argument (changing it does not rebuild).
    lacunarity : float
        Frequency ratio between octaves (> 0; an integer when ``noise`` is tileable, which
        keeps the sum tileable).
    gain : float
        Amplitude ratio between octaves (> 0, with ``gain**(octaves - 1)`` at most about
        1e75 so the weights fit float32; gains above 1 weigh the fine octaves most).
    antialias : bool
        Band-limit the sum (Perlin or 2D value noise bases): octave ``k`` is weighted by
        ``exp(-c f_k^2)`` (``c`` 0.73; 0.62 for turbulence, 0.57 for ridged), ``f_k`` a
        pixel's footprint in its cells (the render's pixel size through the coordinates'
        derivatives, so warps and scales count); turbulence and ridged octaves take the
        mean of ``|n|`` over the pixel. Octaves weighted below 0.1 in every pixel (a
        footprint over about 2 cells; 0.25 for turbulence and ridged) are not evaluated:
        with 8 octaves an antialiased render measured 1.0 to 2.7 times the speed of a
        point-sampled one from 2 to 16 pixels per cell. Samples at points
        (:meth:`~texlib.Field.sample`) have no footprint and stay point-sampled.
        ``docs/texturing.md`` ("Band-limited fractals") has the model and the error and
        speed measurements.

    Returns
    -------
    Field
        1 channel. A weighted mean of the octaves (the sum of amplitudes divides), so it is
        bounded by the base's range ([-1, 1] for perlin and value noise: ``f.bounds()``)
        whatever the octave count, but it spans far less, as the octaves seldom align:
        8 octaves of 2D Perlin measured in [-0.50, 0.59] over a 1024^2 render, standard
        deviation 0.17 (against the base's 0.305). Map it to [0, 1] by its proven bounds
        with :func:`texlib.normalize` (about [0.25, 0.8]) or by levels you choose with
        :func:`texlib.remap`.

    Notes
    -----
    Octave rules: ``docs/noise_spec.md`` section 7;
    the lecture notes' "Multi-octave Perlin" panel (docs/lectures.md, Noise). Measured max
    error against the float64 reference, 8 octaves of 2D Perlin: 1.9e-7 (near the origin
    and near 1e9).

    Examples
    --------
    >>> import texlib as tl
    >>> tl.fbm(tl.perlin(scale=4), octaves=6).render((32, 32)).shape
    (32, 32)
    """
    return _fractal("fbm", noise, octaves, lacunarity, gain, antialias)


def turbulence(
    noise: Field,
    *,
    octaves: int = 8,
    lacunarity: float = 2.0,
    gain: float = 0.5,
    antialias: bool = False,
) -> Field:
    """Turbulence, the lecture notes' "inflected" noise: ``sum_k gain**k |n_k| / sum_k gain**k``.

    Same octaves (and ``antialias``, whose faded octaves tend to the mean of ``|n|``) as
    :func:`fbm`; ``octaves=1`` is ``|noise|``. Returns a 1-channel field
    bounded by [0, 1] for signed bases in [-1, 1] (a weighted mean of ``|n_k|``; its values
    stay well below 1). The lecture notes' "Inflected Perlin" panels
    (docs/lectures.md, Noise).

    Examples
    --------
    >>> import texlib as tl
    >>> float(tl.turbulence(tl.perlin(scale=4)).render((16, 16)).min()) >= 0
    True
    """
    return _fractal("turbulence", noise, octaves, lacunarity, gain, antialias)


def ridged(
    noise: Field,
    *,
    octaves: int = 8,
    lacunarity: float = 2.0,
    gain: float = 0.5,
    antialias: bool = False,
) -> Field:
    """Ridged noise: ``1 - |n|`` for one octave, a ridged multifractal for several.

    ``s_k = 1 - |n_k|``; ``r_0 = s_0``; ``r_k = s_k * clamp(2 r_{k-1}, 0, 1)`` (Musgrave's
    weighting: fine ridges only where coarser ones are high); the result is
    ``sum_k gain**k r_k / sum_k gain**k``, a 1-channel field bounded by [0, 1] for signed
    bases in [-1, 1] (``f.bounds()``). Same octaves and ``antialias`` as :func:`fbm`
    (faded octaves tend to the mean of ``1 - |n|``). The lecture notes' "Ridged Perlin" panels
    (docs/lectures.md, Noise); Musgrave's ridged multifractal ("Texturing and Modeling: A
    Procedural Approach").

    Examples
    --------
    >>> import texlib as tl
    >>> float(tl.ridged(tl.perlin(scale=4), octaves=1).render((16, 16)).max()) <= 1
    True
    """
    return _fractal("ridged", noise, octaves, lacunarity, gain, antialias)
