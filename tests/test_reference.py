"""Tests of the float64 NumPy reference (``tests/reference/noise.py``) itself.

These check properties of docs/noise_spec.md that a wrong reference would break, so that the
kernel-vs-reference comparisons elsewhere compare against something trustworthy.
"""

import functools
import math

import numpy as np
import pytest
from reference import noise as ref

M32 = 2**32


def _mix_py(h: int) -> int:
    """lowbias32 in plain Python integers, as an independent check of the NumPy masking."""
    h %= M32
    h ^= h >> 16
    h = (h * 0x7FEB352D) % M32
    h ^= h >> 15
    h = (h * 0x846CA68B) % M32
    h ^= h >> 16
    return h


def _val_py(h: int) -> float:
    return (h >> 8) * 2.0**-23 - 1.0


def _rng(seed: int = 0) -> np.random.Generator:
    return np.random.default_rng(seed)


# --------------------------------------------------------------------------------------------
# hash
# --------------------------------------------------------------------------------------------


def test_mix_zero_is_zero():
    assert int(ref.mix(0)) == 0
    assert int(ref.mix(np.zeros(3, dtype=np.uint32))[1]) == 0


@pytest.mark.parametrize("start", [0, 0x7FFF8000, M32 - 2**16])
def test_mix_is_injective_on_consecutive_inputs(start):
    h = ref.mix(np.arange(start, start + 2**16, dtype=np.uint64))
    assert h.dtype == np.uint32
    assert np.unique(h).size == 2**16


def test_mix_matches_python_integers_and_accepts_scalars():
    values = [0, 1, 2, 0x7FEB352D, 0xDEADBEEF, M32 - 1, 12345678901]
    arr = ref.mix(np.array(values, dtype=np.uint64))
    assert [int(v) for v in arr] == [_mix_py(v) for v in values]
    # Python ints, negative ints, NumPy scalars and 0-d arrays all reduce modulo 2^32.
    assert int(ref.mix(-1)) == _mix_py(M32 - 1)
    assert int(ref.mix(np.uint32(0xDEADBEEF))) == _mix_py(0xDEADBEEF)
    assert int(ref.mix(np.int64(-5))) == _mix_py(M32 - 5)
    assert ref.mix(np.array(7)).shape == ()
    assert int(ref.mix(np.array(7))) == _mix_py(7)


def test_hash_matches_python_integers_and_wraps_negative_cells():
    rng = _rng(1)
    i = rng.integers(-(2**40), 2**40, size=64)
    j = rng.integers(-(2**40), 2**40, size=64)
    k = rng.integers(-(2**40), 2**40, size=64)
    seed = 0x1234ABCD
    sw = _mix_py(seed)
    h2 = ref.hash2(i, j, seed)
    h3 = ref.hash3(i, j, k, seed)
    for n in range(64):
        a, b, c = int(i[n]) % M32, int(j[n]) % M32, int(k[n]) % M32
        assert int(h2[n]) == _mix_py(((a * ref.PX) ^ (b * ref.PY) ^ sw) % M32)
        assert int(h3[n]) == _mix_py(((a * ref.PX) ^ (b * ref.PY) ^ (c * ref.PZ) ^ sw) % M32)
    assert int(ref.hash2(-1, 3, 7)) == int(ref.hash2(M32 - 1, 3, 7))
    assert int(ref.hash3(5, -2, M32 + 9, 7)) == int(ref.hash3(5, M32 - 2, 9, 7))


# --------------------------------------------------------------------------------------------
# lattice split and pixel centres
# --------------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "p", [0.0, 2.5, -1.5, 1e9 + 0.25, -1e9 - 0.25, 3.0e15 + 0.5, -(2.0**60), 1e19, -3e30]
)
def test_lattice_matches_exact_floor_modulo_2_32(p):
    cell, nxt, f = ref.lattice(np.array([p]))
    assert cell.dtype == np.int64
    # the spec clamps untiled positions to +-(2^51 - 1) before the floor
    limit = 2**51 - 1
    q = min(max(p, -limit), limit)
    exact = math.floor(q)
    assert int(cell[0]) == exact
    assert int(nxt[0]) == exact + 1
    assert f[0] == q - float(exact)


@pytest.mark.parametrize("p", [0.0, 2.5, -1.5, -0.25, 7.75, 1e9 + 0.25, -1e9 - 0.25, -3e30])
def test_lattice_tileable_cells_are_reduced_modulo_period(p):
    period = 6
    cell, nxt, f = ref.lattice(np.array([p]), period)
    exact = math.floor(p)
    assert int(cell[0]) == exact % period
    assert int(nxt[0]) == (exact % period + 1) % period
    assert f[0] == p - float(math.floor(p))


def test_pixel_centres_formula():
    x, y = ref.pixel_centres((3, 4), (-1.0, 2.0, 3.0, 5.0))
    assert x.shape == y.shape == (3, 4)
    assert x.dtype == y.dtype == np.float64
    for r in range(3):
        for c in range(4):
            assert x[r, c] == -1.0 + (c + 0.5) * ((3.0 - -1.0) / 4)
            assert y[r, c] == 2.0 + (r + 0.5) * ((5.0 - 2.0) / 3)
    x, y = ref.pixel_centres((2, 2))
    np.testing.assert_array_equal(x, [[0.25, 0.75], [0.25, 0.75]])
    np.testing.assert_array_equal(y, [[0.25, 0.25], [0.75, 0.75]])


# --------------------------------------------------------------------------------------------
# gradient noise
# --------------------------------------------------------------------------------------------


def test_gradient_tables():
    # 2D: the eight gradients have length sqrt(2): four diagonals and four axis vectors.
    g2 = set()
    for g in range(8):
        h = np.uint32(g << 29)
        gx, gy = float(ref.grad2(h, 1.0, 0.0)), float(ref.grad2(h, 0.0, 1.0))
        assert gx * gx + gy * gy == pytest.approx(2.0, abs=1e-15)
        g2.add((round(gx, 6), round(gy, 6)))
    assert len(g2) == 8
    # 3D: the sixteen gradients are the twelve cube-edge vectors (four of them twice).
    g3 = []
    for g in range(16):
        h = np.uint32(g << 28)
        g3.append(tuple(int(ref.grad3(h, *np.eye(3)[a])) for a in range(3)))
    edges = {v for v in g3}
    assert len(edges) == 12
    assert all(sorted(abs(c) for c in v) == [0, 1, 1] for v in edges)


def test_gradient_tables_follow_the_spec_order():
    r = math.sqrt(2.0)
    want2 = [(1, 1), (-1, 1), (1, -1), (-1, -1), (r, 0), (-r, 0), (0, r), (0, -r)]
    for g, (wx, wy) in enumerate(want2):
        h = np.uint32(g << 29 | 0x1FFFFFFF)  # low bits must not matter
        assert float(ref.grad2(h, 1.0, 0.0)) == wx
        assert float(ref.grad2(h, 0.0, 1.0)) == wy
    # Perlin 2002: u = x (g < 8) else y; v = y (g < 4), x (g in 12, 14), else z.
    want3 = [
        (1, 1, 0), (-1, 1, 0), (1, -1, 0), (-1, -1, 0),
        (1, 0, 1), (-1, 0, 1), (1, 0, -1), (-1, 0, -1),
        (0, 1, 1), (0, -1, 1), (0, 1, -1), (0, -1, -1),
        (1, 1, 0), (0, -1, 1), (-1, 1, 0), (0, -1, -1),
    ]  # fmt: skip
    for g, want in enumerate(want3):
        h = np.uint32(g << 28 | 0x0FFFFFFF)
        got = tuple(float(ref.grad3(h, *np.eye(3)[a])) for a in range(3))
        assert got == want


def test_perlin_is_zero_at_lattice_points():
    rng = _rng(2)
    ints = np.concatenate(
        [rng.integers(-1000, 1000, 200), rng.integers(-(2**40), 2**40, 56)]
    ).astype(np.float64)
    jx, jy, jz = (rng.permutation(ints) for _ in range(3))
    for seed in (0, 1, 0xFFFFFFFF):
        assert np.all(ref.perlin2(jx, jy, seed) == 0.0)
        assert np.all(ref.perlin3(jx, jy, jz, seed) == 0.0)
        assert np.all(ref.perlin2(jx, jy, seed, 7) == 0.0)


def test_perlin_is_continuous_across_cell_faces():
    rng = _rng(3)
    n = 500
    edge = rng.integers(-50, 50, n).astype(np.float64)
    t = rng.uniform(-50, 50, n)
    eps = 1e-9
    a = ref.perlin2(edge - eps, t, 5)
    b = ref.perlin2(edge + eps, t, 5)
    np.testing.assert_allclose(a, b, atol=1e-8)
    a = ref.perlin3(t, edge - eps, t[::-1], 5)
    b = ref.perlin3(t, edge + eps, t[::-1], 5)
    np.testing.assert_allclose(a, b, atol=1e-8)


def test_perlin_bounded_and_seed_dependent():
    rng = _rng(4)
    p = rng.uniform(-100, 100, (3, 20000))
    n2 = ref.perlin2(p[0], p[1], 9)
    n3 = ref.perlin3(p[0], p[1], p[2], 9)
    assert np.abs(n2).max() <= 1.0
    assert np.abs(n3).max() <= 1.1
    assert not np.allclose(n2, ref.perlin2(p[0], p[1], 10))


def test_huge_positions_wrap_modulo_2_32():
    # Cells are hashed modulo 2^32, so shifting by 2^32 lattice units (exact in float64 for
    # these dyadic fractions) leaves every generator unchanged.
    rng = _rng(5)
    x = rng.integers(-4096, 4096, 300) / 16.0
    y = rng.integers(-4096, 4096, 300) / 16.0
    z = rng.integers(-4096, 4096, 300) / 16.0
    gens2 = [
        ref.perlin2,
        ref.white2,
        functools.partial(ref.value2, interp="bilinear"),
        functools.partial(ref.value2, interp="bicubic"),
    ]
    for shift in (float(M32), -float(M32), 3.0 * M32):
        for gen in gens2:
            np.testing.assert_array_equal(gen(x + shift, y - shift, 11), gen(x, y, 11))
        np.testing.assert_array_equal(ref.perlin3(x, y + shift, z, 11), ref.perlin3(x, y, z, 11))
        np.testing.assert_array_equal(
            ref.value3(x, y, z - shift, 11, "bicubic"), ref.value3(x, y, z, 11, "bicubic")
        )
    # Untiled positions clamp to +-(2^51 - 1) (spec section 3): +2^70 is cell 2^51 - 1, that
    # is 0xFFFFFFFF = -1 modulo 2^32, and -2^70 is cell 1 - 2^51 = 1 modulo 2^32.
    np.testing.assert_array_equal(
        ref.value2(np.array([2.0**70, -(2.0**70)]), np.array([3.0, 3.0]), 2),
        ref.value2(np.array([-1.0, 1.0]), np.array([3.0, 3.0]), 2),
    )
    # 1e9 and beyond, negative: the reference follows floor/int64/mod 2^32 literally.
    p = np.array([1e9 + 0.5, -1e9 - 0.5, 1e12 + 0.25, -1e15 + 0.75])
    cell = np.floor(p)
    expect = [_val_py(_mix_py(((int(c) % M32) * ref.PX) ^ (3 * ref.PY) ^ _mix_py(4))) for c in cell]
    np.testing.assert_array_equal(ref.value2(cell, np.full(4, 3.0), 4), expect)


# --------------------------------------------------------------------------------------------
# tiling
# --------------------------------------------------------------------------------------------

_TILED = [
    ("perlin2", ref.perlin2, 2),
    ("perlin3", ref.perlin3, 3),
    ("value2-bilinear", functools.partial(ref.value2, interp="bilinear"), 2),
    ("value2-bicubic", functools.partial(ref.value2, interp="bicubic"), 2),
    ("value3-bilinear", functools.partial(ref.value3, interp="bilinear"), 3),
    ("value3-bicubic", functools.partial(ref.value3, interp="bicubic"), 3),
    ("white2", ref.white2, 2),
    ("white3", ref.white3, 3),
]


@pytest.mark.parametrize(("name", "gen", "dim"), _TILED, ids=[t[0] for t in _TILED])
def test_tileable_is_periodic(name, gen, dim):
    period = 5
    rng = _rng(6)
    # Dyadic positions make p + k P exact, so white noise sees exactly the same cells.
    pos = [rng.integers(-640, 640, 2000) / 64.0 for _ in range(dim)]
    base = gen(*pos, 21, period=period)
    for axis in range(dim):
        for k in (1, -2, 7):
            shifted = [p + k * period if a == axis else p for a, p in enumerate(pos)]
            np.testing.assert_array_equal(gen(*shifted, 21, period=period), base)
    # Untiled, the same shift changes the noise.
    assert not np.array_equal(gen(pos[0] + period, *pos[1:], 21), gen(*pos, 21))


# --------------------------------------------------------------------------------------------
# value noise
# --------------------------------------------------------------------------------------------


def test_value_bilinear_hits_corner_values_and_is_linear_on_lattice_lines():
    rng = _rng(7)
    i = rng.integers(-100, 100, 200)
    j = rng.integers(-100, 100, 200)
    seed = 77
    corner = np.array([_val_py(int(h)) for h in ref.hash2(i, j, seed)])
    np.testing.assert_array_equal(ref.value2(i.astype(float), j.astype(float), seed), corner)
    right = np.array([_val_py(int(h)) for h in ref.hash2(i + 1, j, seed)])
    t = rng.uniform(0, 1, 200)
    np.testing.assert_allclose(
        ref.value2(i + t, j.astype(float), seed), (1 - t) * corner + t * right, atol=1e-14
    )
    up = np.array([_val_py(int(h)) for h in ref.hash2(i, j + 1, seed)])
    np.testing.assert_allclose(
        ref.value2(i.astype(float), j + t, seed), (1 - t) * corner + t * up, atol=1e-14
    )
    k = rng.integers(-100, 100, 200)
    corner3 = np.array([_val_py(int(h)) for h in ref.hash3(i, j, k, seed)])
    np.testing.assert_array_equal(ref.value3(i * 1.0, j * 1.0, k * 1.0, seed), corner3)
    back = np.array([_val_py(int(h)) for h in ref.hash3(i, j, k + 1, seed)])
    np.testing.assert_allclose(
        ref.value3(i * 1.0, j * 1.0, k + t, seed), (1 - t) * corner3 + t * back, atol=1e-14
    )


def test_value_bicubic_interpolates_scaled_lattice_values():
    rng = _rng(8)
    i = rng.integers(-100, 100, 200)
    j = rng.integers(-100, 100, 200)
    k = rng.integers(-100, 100, 200)
    seed = 78
    v2 = np.array([_val_py(int(h)) for h in ref.hash2(i, j, seed)])
    v3 = np.array([_val_py(int(h)) for h in ref.hash3(i, j, k, seed)])
    got2 = ref.value2(i * 1.0, j * 1.0, seed, "bicubic")
    got3 = ref.value3(i * 1.0, j * 1.0, k * 1.0, seed, "bicubic")
    np.testing.assert_allclose(got2, v2 / 1.25**2, rtol=0, atol=1e-15)
    np.testing.assert_allclose(got3, v3 / 1.25**3, rtol=0, atol=1e-15)


def test_value_noise_range_and_continuity():
    rng = _rng(9)
    p = rng.uniform(-100, 100, (3, 20000))
    for interp in ("bilinear", "bicubic"):
        n2 = ref.value2(p[0], p[1], 3, interp)
        n3 = ref.value3(p[0], p[1], p[2], 3, interp)
        assert n2.min() >= -1.0
        assert n2.max() <= 1.0
        assert n3.min() >= -1.0
        assert n3.max() <= 1.0
        edge = np.round(p[0])
        a = ref.value2(edge - 1e-9, p[1], 3, interp)
        b = ref.value2(edge + 1e-9, p[1], 3, interp)
        np.testing.assert_allclose(a, b, atol=1e-8)


def test_catmull_rom_weights():
    t = np.linspace(0.0, 1.0, 1001)
    w = ref.catmull_rom_weights(t)
    np.testing.assert_allclose(sum(w), 1.0, atol=1e-15)
    overshoot = sum(np.abs(x) for x in w)
    assert overshoot.max() <= 1.25 + 1e-15
    assert overshoot[500] == pytest.approx(1.25, abs=1e-15)


# --------------------------------------------------------------------------------------------
# white noise
# --------------------------------------------------------------------------------------------


def test_white_in_unit_interval_and_constant_per_cell():
    rng = _rng(10)
    i = rng.integers(-1000, 1000, 3000).astype(np.float64)
    j = rng.integers(-1000, 1000, 3000).astype(np.float64)
    k = rng.integers(-1000, 1000, 3000).astype(np.float64)
    w2 = ref.white2(i, j, 4)
    w3 = ref.white3(i, j, k, 4)
    for w in (w2, w3):
        assert w.min() >= 0.0
        assert w.max() < 1.0
        assert 0.45 < w.mean() < 0.55
    for _ in range(3):
        f = rng.uniform(0, 1, (3, 3000))
        f = np.minimum(f, np.nextafter(1.0, 0.0))
        np.testing.assert_array_equal(ref.white2(i + f[0], j + f[1], 4), w2)
        np.testing.assert_array_equal(ref.white3(i + f[0], j + f[1], k + f[2], 4), w3)
    expect = [
        (int(h) >> 8) * 2.0**-24
        for h in ref.hash2(i[:50].astype(np.int64), j[:50].astype(np.int64), 4)
    ]
    np.testing.assert_array_equal(w2[:50], expect)


# --------------------------------------------------------------------------------------------
# fractal sums
# --------------------------------------------------------------------------------------------

_BASES = [
    ("perlin2", ref.perlin2, 2),
    ("perlin3", ref.perlin3, 3),
    ("value2-bicubic", functools.partial(ref.value2, interp="bicubic"), 2),
    ("value3-bilinear", functools.partial(ref.value3, interp="bilinear"), 3),
]


@pytest.mark.parametrize(("name", "base", "dim"), _BASES, ids=[b[0] for b in _BASES])
def test_fractal_one_octave_reduces_to_base(name, base, dim):
    rng = _rng(11)
    pos = tuple(rng.uniform(-20, 20, 3000) for _ in range(dim))
    n0 = base(*pos, 123)
    kw = {"octaves": 1, "lacunarity": 2.0, "gain": 0.5}
    np.testing.assert_array_equal(ref.fractal(base, pos, 123, kind="fbm", **kw), n0)
    np.testing.assert_array_equal(ref.fractal(base, pos, 123, kind="turbulence", **kw), abs(n0))
    np.testing.assert_array_equal(ref.fractal(base, pos, 123, kind="ridged", **kw), 1 - abs(n0))
    # gain = 0 silences every octave after the first.
    kw = {"octaves": 5, "lacunarity": 2.0, "gain": 0.0}
    np.testing.assert_array_equal(ref.fractal(base, pos, 123, kind="fbm", **kw), n0)


def test_fractal_octave_seeds_and_offsets():
    seed = 0xCAFEF00D
    assert ref.octave_seed(seed, 0) == seed
    assert ref.octave_offset(seed, 0) == (0.0, 0.0, 0.0)
    for k in (1, 2, 7):
        sk = _mix_py(seed ^ ((k * 0x9E3779B9) % M32))
        assert ref.octave_seed(seed, k) == sk
        q = _mix_py(sk ^ 0x68E31DA4)
        o = ((q & 0xFFFF) / 65536, (q >> 16) / 65536, (_mix_py(q) & 0xFFFF) / 65536)
        assert ref.octave_offset(sk, k) == o
    # Two octaves, written out by hand from the spec.
    rng = _rng(12)
    x, y = rng.uniform(-10, 10, (2, 1000))
    s1 = ref.octave_seed(seed, 1)
    o1 = ref.octave_offset(s1, 1)
    n0 = ref.perlin2(x, y, seed)
    n1 = ref.perlin2(x * 3.0 + o1[0], y * 3.0 + o1[1], s1)
    kw = {"octaves": 2, "lacunarity": 3.0, "gain": 0.25}
    np.testing.assert_allclose(
        ref.fractal(ref.perlin2, (x, y), seed, kind="fbm", **kw),
        (n0 + 0.25 * n1) / 1.25,
        atol=1e-15,
    )
    r0 = 1 - abs(n0)
    r1 = (1 - abs(n1)) * np.clip(2 * r0, 0, 1)
    np.testing.assert_allclose(
        ref.fractal(ref.perlin2, (x, y), seed, kind="ridged", **kw),
        (r0 + 0.25 * r1) / 1.25,
        atol=1e-15,
    )


@pytest.mark.parametrize("kind", ["turbulence", "ridged"])
@pytest.mark.parametrize(("name", "base", "dim"), _BASES, ids=[b[0] for b in _BASES])
def test_turbulence_and_ridged_in_unit_interval(kind, name, base, dim):
    rng = _rng(13)
    pos = tuple(rng.uniform(-50, 50, 4000) for _ in range(dim))
    out = ref.fractal(base, pos, 9, octaves=6, lacunarity=2.0, gain=0.5, kind=kind)
    assert out.min() >= 0.0
    assert out.max() <= 1.0


def test_fractal_tileable_is_periodic():
    rng = _rng(14)
    x, y = (rng.integers(-256, 256, 1000) / 32.0 for _ in range(2))
    kw = {"octaves": 4, "lacunarity": 2.0, "gain": 0.5, "period": 3}
    value = functools.partial(ref.value2, interp="bicubic")
    for base in (ref.perlin2, value):
        a = ref.fractal(base, (x, y), 5, kind="fbm", **kw)
        b = ref.fractal(base, (x + 3.0, y - 6.0), 5, kind="fbm", **kw)
        np.testing.assert_allclose(a, b, atol=1e-12)


# --------------------------------------------------------------------------------------------
# render wrappers
# --------------------------------------------------------------------------------------------


def test_render_wrappers_match_direct_calls():
    shape, scale = (6, 7), 4.0
    x, y = ref.pixel_centres(shape)
    np.testing.assert_array_equal(
        ref.render_perlin(shape, scale=scale, seed=3), ref.perlin2(scale * x, scale * y, 3)
    )
    np.testing.assert_array_equal(
        ref.render_value(shape, scale=scale, seed=3, interp="bicubic", tileable=True),
        ref.value2(scale * x, scale * y, 3, "bicubic", period=4),
    )
    np.testing.assert_array_equal(
        ref.render_white(shape, scale=scale, seed=3), ref.white2(scale * x, scale * y, 3)
    )
    np.testing.assert_array_equal(
        ref.render_fractal(
            "ridged",
            "value",
            shape,
            scale=scale,
            seed=3,
            octaves=3,
            lacunarity=2.0,
            gain=0.5,
            interp="bicubic",
        ),
        ref.fractal(
            functools.partial(ref.value2, interp="bicubic"),
            (scale * x, scale * y),
            3,
            octaves=3,
            kind="ridged",
        ),
    )


def test_tileable_render_has_period_one_in_region_units():
    shape = (8, 8)
    kw = {"scale": 4, "seed": 17, "tileable": True}
    a = ref.render_perlin(shape, region=(0.0, 0.0, 1.0, 1.0), **kw)
    b = ref.render_perlin(shape, region=(1.0, -2.0, 2.0, -1.0), **kw)
    np.testing.assert_allclose(a, b, atol=1e-12)
    fa = ref.render_fractal(
        "fbm",
        "perlin",
        shape,
        octaves=3,
        lacunarity=2.0,
        gain=0.5,
        region=(0.0, 0.0, 1.0, 1.0),
        **kw,
    )
    fb = ref.render_fractal(
        "fbm",
        "perlin",
        shape,
        octaves=3,
        lacunarity=2.0,
        gain=0.5,
        region=(-1.0, 3.0, 0.0, 4.0),
        **kw,
    )
    np.testing.assert_allclose(fa, fb, atol=1e-12)


def test_invalid_arguments():
    with pytest.raises(ValueError, match="period"):
        ref.perlin2(0.5, 0.5, 1, period=2.5)
    with pytest.raises(ValueError, match="interp"):
        ref.value2(0.5, 0.5, 1, "nearest")
    with pytest.raises(ValueError, match="seed"):
        ref.perlin2(0.5, 0.5, -1)
    with pytest.raises(ValueError, match="kind"):
        ref.fractal(ref.perlin2, (0.5, 0.5), 1, octaves=2, kind="billow")
