"""Lattice noises and their fractal sums, as field generators.

Every generator evaluates at the lattice position ``scale * at`` (``at`` defaults to the
texture coordinates ``(x, y)``, so ``scale`` is the number of lattice cells across the unit
square: the digest's ``noise(5x, 5y)`` is ``perlin(scale=5)``). Hashing, interpolation and
octave rules are defined exactly in ``docs/noise_spec.md``; ``tests/reference/noise.py`` is a
float64 NumPy implementation of that page and the tests hold the kernels to it.
"""

from __future__ import annotations

from . import codegen
from ._validate import check_choice, check_int, check_real
from .field import Field, as_field, coords

__all__ = ["fbm", "perlin", "ridged", "turbulence", "value_noise", "white_noise"]

_MAX_SEED = 2**32 - 1
_MAX_PERIOD = 2**31


def _check_common(scale, seed, tileable):
    scale = check_real("scale", scale, low=0, low_open=True)
    seed = check_int("seed", seed, low=0, high=_MAX_SEED)
    if not isinstance(tileable, bool):
        raise TypeError(f"tileable must be True or False, got {tileable!r}")
    if tileable and (not scale.is_integer() or scale > _MAX_PERIOD):
        raise ValueError(
            f"scale must be an integer in [1, {_MAX_PERIOD}] when tileable=True (the tile "
            f"period is scale lattice cells), got {scale!r}"
        )
    return scale, seed


def _check_at(at):
    if at is None:
        return coords()
    if isinstance(at, Field) or not isinstance(at, (tuple, list)):
        raise TypeError(
            f"at must be a tuple (fx, fy) or (fx, fy, fz) of fields or numbers, got {at!r}"
        )
    if len(at) not in (2, 3):
        raise ValueError(f"at must have 2 or 3 components (2D or 3D noise), got {len(at)}")
    fields = tuple(as_field(a, f"at[{i}]") for i, a in enumerate(at))
    for i, f in enumerate(fields):
        if f.channels != 1:
            raise ValueError(f"at[{i}] must be a 1-channel field, got {f.channels} channels")
    return fields


class Generator(Field):
    """A lattice noise node: ``kind`` is perlin, value, white or voronoi.

    Its numbers are ``scale`` then ``extra`` (generator-specific reals, e.g. Voronoi's
    jitter), and ``seed``. :meth:`call` writes the device-function call at given lattice
    positions, which :class:`Fractal` reuses inside its octave loop.
    """

    n_uints = 1  # seed

    def __init__(self, kind, function, source, at, scale, seed, tileable, extra=()):
        self.kind = kind
        self.inputs = at
        self.dims = len(at)
        self.function = function.format(d=self.dims)
        self.includes = (source,)
        self.scale, self.seed, self.tileable = scale, seed, tileable
        self.extra = tuple(extra)
        self.n_reals = 1 + len(self.extra)

    def key(self):
        return ("generator", self.function, self.tileable)

    def params(self):
        return (self.scale, *self.extra), (self.seed,)

    def lattice_positions(self, em, args, scale):
        """Emit ``scale * at`` per axis in coordinate precision; return the variable names."""
        return [em.declare("coord", f"{em.as_coord(a.kind, a.exprs[0])} * {scale}") for a in args]

    def call(self, positions, seed, period, extra):
        """The C expression evaluating this noise at lattice ``positions`` (a realv)."""
        return f"{self.function}({', '.join(positions)}, {seed}, {period})"

    def emit(self, em, args, reals, uints):
        pos = self.lattice_positions(em, args, reals[0])
        period = reals[0] if self.tileable else "(coord_t)0"
        return codegen.Val(
            "real", (em.declare("real", self.call(pos, uints[0], period, reals[1:])),)
        )

    def describe(self):
        extra = ", tileable=True" if self.tileable else ""
        return f"{self.kind}(scale={self.scale:g}, seed={self.seed}{extra})"


def perlin(*, scale=1.0, seed=0, tileable=False, at=None):
    """Improved Perlin gradient noise (quintic fade), 2D or 3D.

    Parameters
    ----------
    scale : float
        Lattice cells per unit of ``at`` (> 0); the lattice position is ``scale * at``.
    seed : int
        In [0, 2**32 - 1].
    tileable : bool
        Periodic with period 1 in each component of ``at`` (``scale`` must be an integer).
    at : tuple of 2 or 3 fields or numbers, optional
        Where to evaluate, in texture coordinates; default ``(x, y)``. Three components give
        3D noise (e.g. ``at=(x, y, 0.5)`` is a slice).

    Returns
    -------
    Field
        1 channel, signed, in [-1, 1]. 2D: the exact maximum is 1 (eight gradients of length
        sqrt(2), all four corners pointing at the cell centre), mean 0, standard deviation
        0.305. 3D: the raw sum's exact maximum, 1.0363538, is divided out, so |n| <= 1;
        standard deviation 0.261. 0 at every lattice point, C2 everywhere.

    Raises
    ------
    ValueError, TypeError
        For a non-finite or non-positive scale, a seed outside [0, 2**32 - 1], a non-integer
        scale with ``tileable=True``, or an ``at`` that is not 2 or 3 one-channel values.

    Notes
    -----
    Kernel ``kernels/noise/gradient.cl``; digest section 3 ("10x10 Gradient (Perlin)",
    ``noise(5x, 5y)``); definition ``docs/noise_spec.md`` section 4. Measured max error
    against the float64 reference with ``precision="float32"`` (``tests/reference/
    measure_errors.py``: 5 seeds, 5 scales, near the origin and at lattice positions near
    1e9): 3.0e-7 (2D), 2.1e-7 (3D). The fade's upper half is evaluated from its mirror
    image, which avoids the polynomial's cancellation near t = 1 (1.6e-6 otherwise).

    Examples
    --------
    >>> import texlib as tl
    >>> tl.perlin(scale=10, seed=1).render((64, 64)).shape
    (64, 64)
    """
    scale, seed = _check_common(scale, seed, tileable)
    return Generator(
        "perlin", "tl_perlin{d}", "noise/gradient.cl", _check_at(at), scale, seed, tileable
    )


def value_noise(*, scale=1.0, seed=0, interp="bilinear", tileable=False, at=None):
    """Value noise: hashed lattice values in [-1, 1) interpolated between cells.

    Parameters
    ----------
    scale, seed, tileable, at
        As in :func:`perlin`.
    interp : {"bilinear", "bicubic"}
        ``"bilinear"`` (trilinear in 3D): linear weights, C0, exactly linear along lattice
        lines, output in [-1, 1). ``"bicubic"`` (tricubic in 3D): Catmull-Rom (Keys, a = -0.5)
        convolution over the 4x4 (4x4x4) surrounding lattice values, C1 and interpolating;
        its overshoot bound is 1.25 per axis (sum of |weights| at t = 0.5), and the sum is
        divided by 1.25**2 (1.25**3) so the output lies in [-1, 1].

    Returns
    -------
    Field
        1 channel, signed, in [-1, 1].

    Notes
    -----
    Kernel ``kernels/noise/value.cl``; digest section 3 ("10x10 Bilinear", "10x10 Bicubic");
    ``docs/noise_spec.md`` section 5. Measured max error against the float64 reference
    (float32 mode, near the origin and near 1e9): 2.1e-7 (bilinear), 2.4e-7 (bicubic),
    1.8e-7 (trilinear), 2.1e-7 (tricubic).

    Examples
    --------
    >>> import texlib as tl
    >>> tl.value_noise(scale=10, interp="bicubic").render((8, 8)).dtype
    dtype('float32')
    """
    check_choice("interp", interp, ("bilinear", "bicubic"))
    scale, seed = _check_common(scale, seed, tileable)
    function = "tl_value{d}_linear" if interp == "bilinear" else "tl_value{d}_cubic"
    return Generator("value", function, "noise/value.cl", _check_at(at), scale, seed, tileable)


def white_noise(*, scale=1.0, seed=0, tileable=False, at=None):
    """White ("pure") noise: one uniform value in [0, 1) per lattice cell.

    ``scale`` equal to the render's side gives one independent value per pixel. The values
    are multiples of 2**-24, so float32 results equal the float64 reference exactly (max
    error 0, also near 1e9).

    Parameters
    ----------
    scale, seed, tileable, at
        As in :func:`perlin`.

    Returns
    -------
    Field
        1 channel in [0, 1), constant inside each lattice cell.

    Notes
    -----
    Kernel ``kernels/noise/white.cl``; digest section 3 ("Pure noise");
    ``docs/noise_spec.md`` section 6.

    Examples
    --------
    >>> import texlib as tl
    >>> img = tl.white_noise(scale=16).render((16, 16))
    >>> bool(img.min() >= 0 and img.max() < 1)
    True
    """
    scale, seed = _check_common(scale, seed, tileable)
    return Generator("white", "tl_white{d}", "noise/white.cl", _check_at(at), scale, seed, tileable)


class Fractal(Field):
    """A sum of octaves of a base generator, looped inside the kernel."""

    n_uints = 2  # seed, octaves
    has_loop = True  # the octaves (codegen._unrolls_rows)

    def __init__(self, kind, base, octaves, lacunarity, gain):
        self.kind, self.base = kind, base
        self.inputs = base.inputs
        self.includes = (*base.includes, "noise/fractal.cl")
        self.octaves, self.lacunarity, self.gain = octaves, lacunarity, gain
        # fused rows (codegen._fuses_rows): since the noises share the x axis's cells and
        # take uniform axes at compile time, every lattice base gains (2048^2 A/B: fbm-8 3D
        # perlin +40%, ridged 3D +35%, fbm of 3D value noise +29%, tiled 3D +17%, bicubic
        # 2D +12%), for a copy of the noise per fused row in the program (a longer cold
        # build); Voronoi bases keep single rows (their row_fusion)
        self.row_fusion = getattr(base, "row_fusion", None) or "fuse"
        self.n_reals = 3 + len(base.extra)  # scale, lacunarity, gain, the base's extras

    def key(self):
        return ("fractal", self.kind, self.base.key())

    def params(self):
        reals = (self.base.scale, self.lacunarity, self.gain, *self.base.extra)
        return reals, (self.base.seed, self.octaves)

    def emit(self, em, args, reals, uints):
        return self.emit_rows(em, [args], reals, uints)[0]

    def emit_rows(self, em, rows, reals, uints):
        """Emit the octave loop once for every row of ``tl_field`` (``rows``: each row's
        inputs); each octave's seed and offset are shared, and each row's noise is added to
        its own sum in the same order as alone, so a row's value is the same bits either way.
        """
        scale, lacunarity, gain = reals[:3]
        seed, octaves = uints
        positions = []
        for r, args in enumerate(rows):
            em.row = r
            positions.append(self.base.lattice_positions(em, args, scale))
        offsets = ("ox", "oy", "oz")
        outs = [em.fresh() for _ in rows]
        em.line(f"realv {', '.join(outs)};")
        em.line("{")
        em.line(
            f"    coord_t freq = (coord_t)1, period = "
            f"{scale if self.base.tileable else '(coord_t)0'};"
        )
        em.line("    real_t amp = (real_t)1, norm = (real_t)0;")
        for r in range(len(rows)):
            em.line(f"    realv acc{r} = (realv)((real_t)0), prev{r} = (realv)((real_t)1);")
        em.line(f"    for (int k = 0; k < (int){octaves}; ++k) {{")
        em.line(f"        const uint sk = tl_octave_seed({seed}, k);")
        em.line("        coord_t ox, oy, oz;")
        em.line("        tl_octave_offset(sk, k, &ox, &oy, &oz);")
        for r, pos in enumerate(positions):
            moved = [f"{p} * freq + {o}" for p, o in zip(pos, offsets, strict=False)]
            n, acc, prev = f"n{r}", f"acc{r}", f"prev{r}"
            call = self.base.call(moved, "sk", "period", reals[3:])
            em.line(f"        const realv {n} = {call};")
            if self.kind == "fbm":
                em.line(f"        {acc} += amp * {n};")
            elif self.kind == "turbulence":
                em.line(f"        {acc} += amp * TL_FABS({n});")
            else:  # ridged: each octave damped where the previous one is low
                em.line(f"        realv s{r} = (real_t)1 - TL_FABS({n});")
                em.line("        if (k > 0)")
                em.line(f"            s{r} *= TL_FMIN(TL_FMAX((real_t)2 * {prev}, (realv)0),")
                em.line("                          (realv)((real_t)1));")
                em.line(f"        {prev} = s{r};")
                em.line(f"        {acc} += amp * s{r};")
        em.line("        norm += amp;")
        em.line(f"        amp *= (real_t){gain};")
        em.line(f"        freq *= {lacunarity};")
        if self.base.tileable:
            # untiled, period stays the literal 0 and the noise's tiled branches fold away
            em.line(f"        period *= {lacunarity};")
        em.line("    }")
        for r, out in enumerate(outs):
            em.line(f"    {out} = acc{r} / norm;")
        em.line("}")
        return [codegen.Val("real", (out,)) for out in outs]

    def describe(self):
        return (
            f"{self.kind}({self.base.describe()}, octaves={self.octaves}, "
            f"lacunarity={self.lacunarity:g}, gain={self.gain:g})"
        )


def _fractal(kind, noise, octaves, lacunarity, gain):
    if not isinstance(noise, Generator) or noise.channels != 1:
        raise TypeError(
            f"noise must be a 1-channel field made by a texlib generator (perlin, "
            f"value_noise, white_noise, voronoi), got {noise!r}"
        )
    octaves = check_int("octaves", octaves, low=1, high=32)
    lacunarity = check_real("lacunarity", lacunarity, low=0, low_open=True)
    gain = check_real("gain", gain, low=0, low_open=True)
    if noise.tileable and not lacunarity.is_integer():
        raise ValueError(
            f"lacunarity must be an integer when the noise is tileable (each octave's period "
            f"is scale * lacunarity**k), got {lacunarity!r}"
        )
    return Fractal(kind, noise, octaves, lacunarity, gain)


def fbm(noise, *, octaves=8, lacunarity=2.0, gain=0.5):
    """Fractional Brownian motion: a normalised sum of octaves of ``noise``.

    ``fbm = sum_k gain**k n_k / sum_k gain**k`` where octave ``k`` evaluates the base at
    ``lacunarity**k`` times its lattice position, plus a per-octave lattice offset, with a
    per-octave seed (octave 0 is the base itself: ``octaves=1`` equals ``noise``).

    Parameters
    ----------
    noise : Field
        A field made by :func:`perlin`, :func:`value_noise` or :func:`white_noise`.
    octaves : int
        In [1, 32]; a kernel argument (changing it does not rebuild).
    lacunarity : float
        Frequency ratio between octaves (> 0; an integer when ``noise`` is tileable, which
        keeps the sum tileable).
    gain : float
        Amplitude ratio between octaves (> 0).

    Returns
    -------
    Field
        1 channel, in the base's range ([-1, 1] for perlin and value noise); the sum of
        amplitudes divides, so the range does not grow with the octave count.

    Notes
    -----
    Octave rules in ``kernels/noise/fractal.cl`` and ``docs/noise_spec.md`` section 7;
    digest section 3 ("Multi-octave Perlin"). Measured max error against the float64
    reference, 8 octaves of 2D Perlin: 1.9e-7 (near the origin and near 1e9).

    Examples
    --------
    >>> import texlib as tl
    >>> tl.fbm(tl.perlin(scale=4), octaves=6).render((32, 32)).shape
    (32, 32)
    """
    return _fractal("fbm", noise, octaves, lacunarity, gain)


def turbulence(noise, *, octaves=8, lacunarity=2.0, gain=0.5):
    """Turbulence, the digest's "inflected" noise: ``sum_k gain**k |n_k| / sum_k gain**k``.

    Same octaves as :func:`fbm`; ``octaves=1`` is ``|noise|``. Returns a 1-channel field in
    [0, 1] (for signed bases in [-1, 1]). Digest section 3 ("Inflected Perlin").

    Examples
    --------
    >>> import texlib as tl
    >>> float(tl.turbulence(tl.perlin(scale=4)).render((16, 16)).min()) >= 0
    True
    """
    return _fractal("turbulence", noise, octaves, lacunarity, gain)


def ridged(noise, *, octaves=8, lacunarity=2.0, gain=0.5):
    """Ridged noise: ``1 - |n|`` for one octave, a ridged multifractal for several.

    ``s_k = 1 - |n_k|``; ``r_0 = s_0``; ``r_k = s_k * clamp(2 r_{k-1}, 0, 1)`` (Musgrave's
    weighting: fine ridges only where coarser ones are high); the result is
    ``sum_k gain**k r_k / sum_k gain**k``, a 1-channel field in [0, 1] (for signed bases in
    [-1, 1]). Same octaves as :func:`fbm`. Digest section 3 ("Ridged Perlin").

    Examples
    --------
    >>> import texlib as tl
    >>> float(tl.ridged(tl.perlin(scale=4), octaves=1).render((16, 16)).max()) <= 1
    True
    """
    return _fractal("ridged", noise, octaves, lacunarity, gain)
