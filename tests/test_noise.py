"""Noise generators against the float64 reference, their promised properties and errors."""

from __future__ import annotations

import numpy as np
import pytest
from numpy.testing import assert_allclose, assert_array_equal
from reference import noise as ref

import texlib as tl
from texlib._runtime.device import simulate_device

# float32 kernels vs the float64 reference. The measured maxima (tests/reference/
# measure_errors.py: 5 seeds x 5 scales x 4 regions, origin and near 1e9) are in the
# generators' docstrings; these bounds leave 2-3x headroom.
ATOL = {
    "perlin": 1e-6,  # measured 3.0e-7
    "perlin3": 1e-6,  # measured 2.1e-7
    "value_bilinear": 5e-7,  # measured 2.1e-7
    "value_bicubic": 6e-7,  # measured 2.4e-7 (2D), 2.1e-7 (3D)
    "white": 0.0,  # multiples of 2^-24: exact
    "fractal": 1e-6,  # measured 1.9e-7 (2D fbm-8)
}
SHAPES = [(1, 1), (13, 11), (64, 77)]
SEEDS = [0, 1, 2376609660, 2**32 - 1]


def _render2(kind, shape, scale, seed, tileable=False, region=None):
    if kind == "perlin":
        field = tl.perlin(scale=scale, seed=seed, tileable=tileable)
        want = ref.render_perlin(shape, scale=scale, seed=seed, tileable=tileable, region=region)
    elif kind == "white":
        field = tl.white_noise(scale=scale, seed=seed, tileable=tileable)
        want = ref.render_white(shape, scale=scale, seed=seed, tileable=tileable, region=region)
    else:
        interp = kind.split("_")[1]
        field = tl.value_noise(scale=scale, seed=seed, interp=interp, tileable=tileable)
        want = ref.render_value(
            shape, scale=scale, seed=seed, interp=interp, tileable=tileable, region=region
        )
    return field.render(shape, region=region), want


@pytest.mark.parametrize("kind", ["perlin", "value_bilinear", "value_bicubic", "white"])
@pytest.mark.parametrize("shape", SHAPES)
@pytest.mark.parametrize("seed", SEEDS)
def test_2d_generators_match_float64_reference(kind, shape, seed):
    scale = 77.0 if kind == "white" else 10.0
    got, want = _render2(kind, shape, scale, seed)
    assert got.dtype == np.float32
    assert got.shape == shape
    assert_allclose(got, want, rtol=0, atol=ATOL[kind])


@pytest.mark.parametrize("kind", ["perlin", "value_bilinear", "value_bicubic", "white"])
@pytest.mark.parametrize("scale", [0.37, 3.0, 1234.5])
def test_2d_generators_match_reference_at_odd_scales(kind, scale):
    got, want = _render2(kind, (40, 33), scale, 99)
    assert_allclose(got, want, rtol=0, atol=ATOL[kind])


@pytest.mark.parametrize("kind", ["perlin", "value_bilinear", "value_bicubic", "white"])
def test_tileable_generators_match_reference(kind):
    got, want = _render2(kind, (48, 40), 4.0, 7, tileable=True)
    assert_allclose(got, want, rtol=0, atol=ATOL[kind])


def _sample_points(n, seed, spread):
    rng = np.random.default_rng(seed)
    return rng.uniform(-spread, spread, n), rng.uniform(-spread, spread, n)


@pytest.mark.parametrize("seed", [3, 2376609660])
def test_3d_generators_match_reference(seed):
    xs, ys = _sample_points(5000, seed, 50.0)
    x, y = tl.coords()
    for z in (0.0, 0.371, -17.25):
        for name, field, want, atol in [
            (
                "perlin3",
                tl.perlin(scale=2.5, seed=seed, at=(x, y, z)),
                ref.perlin3(2.5 * xs, 2.5 * ys, np.full_like(xs, 2.5 * z), seed),
                ATOL["perlin3"],
            ),
            (
                "value3 bilinear",
                tl.value_noise(scale=2.5, seed=seed, at=(x, y, z)),
                ref.value3(2.5 * xs, 2.5 * ys, np.full_like(xs, 2.5 * z), seed, "bilinear"),
                ATOL["value_bilinear"],
            ),
            (
                "value3 bicubic",
                tl.value_noise(scale=2.5, seed=seed, interp="bicubic", at=(x, y, z)),
                ref.value3(2.5 * xs, 2.5 * ys, np.full_like(xs, 2.5 * z), seed, "bicubic"),
                ATOL["value_bicubic"],
            ),
            (
                "white3",
                tl.white_noise(scale=2.5, seed=seed, at=(x, y, z)),
                ref.white3(2.5 * xs, 2.5 * ys, np.full_like(xs, 2.5 * z), seed),
                0.0,
            ),
        ]:
            got = field.sample(xs, ys)
            assert_allclose(got, want, rtol=0, atol=atol, err_msg=name)
    # z varying per point: at=(x, y, x + y) exercises a computed third axis
    got = tl.perlin(scale=2.5, seed=seed, at=(x, y, x + y)).sample(xs, ys)
    want = ref.perlin3(2.5 * xs, 2.5 * ys, 2.5 * (xs + ys), seed)
    assert_allclose(got, want, rtol=0, atol=ATOL["perlin3"])


@pytest.mark.parametrize("kind", ["fbm", "turbulence", "ridged"])
@pytest.mark.parametrize("base", ["perlin", "value"])
@pytest.mark.parametrize(
    ("octaves", "lacunarity", "gain"),
    # gain > 1: 20**31 overflows float32 unless the amplitudes are scaled (first_amplitude)
    [(1, 2.0, 0.5), (8, 2.0, 0.5), (5, 2.7, 0.61), (32, 1.3, 20.0), (24, 1.4, 3.0)],
)
def test_fractals_match_reference(kind, base, octaves, lacunarity, gain):
    shape, scale, seed = (45, 38), 3.0, 2376609660
    noise = (
        tl.perlin(scale=scale, seed=seed)
        if base == "perlin"
        else tl.value_noise(scale=scale, seed=seed, interp="bicubic")
    )
    got = getattr(tl, kind)(noise, octaves=octaves, lacunarity=lacunarity, gain=gain)
    want = ref.render_fractal(
        kind,
        base,
        shape,
        scale=scale,
        seed=seed,
        octaves=octaves,
        lacunarity=lacunarity,
        gain=gain,
        interp="bicubic",
    )
    assert_allclose(got.render(shape), want, rtol=0, atol=ATOL["fractal"])


@pytest.mark.parametrize("precision", ["float32", "fast", "float64"])
def test_fractals_with_huge_gains_stay_finite(precision):
    f = tl.fbm(tl.perlin(scale=4, seed=1), octaves=32, gain=200.0, lacunarity=1.2)
    got = f.render((24, 24), precision=precision)
    assert np.isfinite(got).all()
    want = ref.render_fractal(
        "fbm", "perlin", (24, 24), scale=4.0, seed=1, octaves=32, lacunarity=1.2, gain=200.0
    )
    assert_allclose(got, want, rtol=0, atol=1e-5 if precision == "fast" else ATOL["fractal"])


def test_fractal_gains_whose_weights_overflow_are_refused():
    with pytest.raises(ValueError, match=r"gain\*\*\(octaves - 1\)"):
        tl.fbm(tl.perlin(), octaves=32, gain=1e3)
    tl.fbm(tl.perlin(), octaves=8, gain=1e3)  # 1e21: fine
    tl.ridged(tl.perlin(), octaves=32, gain=250.0)


def test_fractal_of_3d_noise_matches_reference():
    x, y = tl.coords()
    xs, ys = _sample_points(3000, 5, 4.0)
    got = tl.fbm(tl.perlin(scale=3, seed=4, at=(x, y, 0.25)), octaves=6).sample(xs, ys)
    want = ref.fractal(
        ref.perlin3,
        (3 * xs, 3 * ys, np.full_like(xs, 0.75)),
        4,
        octaves=6,
        lacunarity=2.0,
        gain=0.5,
        kind="fbm",
    )
    assert_allclose(got, want, rtol=0, atol=ATOL["fractal"])


@pytest.mark.parametrize(
    "make",
    [
        lambda: tl.perlin(scale=5, seed=3),
        lambda: tl.value_noise(scale=5, seed=3, interp="bicubic"),
        lambda: tl.white_noise(scale=5, seed=3),
    ],
)
def test_fbm_with_one_octave_equals_its_base_bit_for_bit(make):
    base = make()
    assert_array_equal(tl.fbm(base, octaves=1).render((31, 29)), base.render((31, 29)))


def test_turbulence_and_ridged_with_one_octave_are_abs_and_one_minus_abs():
    base = tl.perlin(scale=5, seed=3)
    n = base.render((31, 29))
    assert_allclose(tl.turbulence(base, octaves=1).render((31, 29)), np.abs(n), atol=1e-7)
    assert_allclose(tl.ridged(base, octaves=1).render((31, 29)), 1 - np.abs(n), atol=1e-7)


# ---- huge coordinates: as accurate far from the origin as near it ----------------------------


@pytest.mark.parametrize("offset", [0.0, 1e4, 1e7, 1e8, -1e8])
@pytest.mark.parametrize("kind", ["perlin", "value_bicubic"])
def test_huge_coordinate_renders_as_accurate_as_near_the_origin(offset, kind):
    # lattice positions up to scale * (offset + 1) ~ 1e9
    region = (offset, offset, offset + 1.0, offset + 1.0)
    got, want = _render2(kind, (32, 48), 10.0, 11, region=region)
    assert np.isfinite(got).all()
    assert_allclose(got, want, rtol=0, atol=ATOL[kind])
    assert np.std(got) > 0.1  # real noise, not a constant or zeros


def test_huge_coordinate_white_noise_is_exact():
    region = (1e8, -1e8, 1e8 + 1.0, -1e8 + 1.0)
    got, want = _render2("white", (32, 32), 32.0, 5, region=region)
    assert_array_equal(got, want)


def test_huge_coordinate_samples_and_fbm():
    rng = np.random.default_rng(42)
    xs = 1e8 + rng.uniform(0, 1, 4000)
    ys = -3e8 + rng.uniform(0, 1, 4000)
    got = tl.perlin(scale=3, seed=1).sample(xs, ys)  # lattice positions near 3e8 and -9e8
    assert_allclose(got, ref.perlin2(3 * xs, 3 * ys, 1), rtol=0, atol=ATOL["perlin"])
    got = tl.fbm(tl.perlin(scale=3, seed=1), octaves=4).sample(xs, ys)
    want = ref.fractal(ref.perlin2, (3 * xs, 3 * ys), 1, octaves=4, kind="fbm")
    assert_allclose(got, want, rtol=0, atol=ATOL["fractal"])


def test_huge_coordinates_have_no_seam_or_nan():
    # a row crossing the lattice cell 1e9 exactly: continuous values, no NaN
    x = np.linspace(1e9 - 2, 1e9 + 2, 4001) / 10
    got = tl.perlin(scale=10, seed=2).sample(x, np.full_like(x, 0.123))
    assert np.isfinite(got).all()
    assert np.abs(np.diff(got)).max() < 0.01


# ---- properties a wrong kernel breaks ----------------------------------------------------------


def test_perlin_is_zero_at_lattice_points():
    ix, iy = np.meshgrid(np.arange(-20, 21), np.arange(-20, 21))
    for seed in (0, 7, 2**32 - 1):
        assert_array_equal(tl.perlin(scale=1, seed=seed).sample(ix, iy), 0)
        x, y = tl.coords()
        assert_array_equal(tl.perlin(scale=1, seed=seed, at=(x, y, 3.0)).sample(ix, iy), 0)


def test_perlin_is_c2_across_cell_borders():
    # One-sided second differences on each side of a cell border agree (C2); a cubic fade
    # (C1 only) would differ there by O(1). float64 renders keep the differences clean.
    h = 1e-4
    field = tl.perlin(scale=1, seed=9)
    for border, yv in [(5.0, 0.3), (-3.0, 0.71), (12.0, -4.2)]:
        for axis in (0, 1):
            lo, hi = border - 4 * h, border + 4 * h
            region = (lo, yv, hi, yv + h) if axis == 0 else (yv, lo, yv + h, hi)
            shape = (1, 8) if axis == 0 else (8, 1)
            f = field.render(shape, region=region, precision="float64", dtype=np.float64)
            f = f.ravel()  # samples at border + (k - 3.5) h, k = 0..7
            left = (f[3] - 2 * f[2] + f[1]) / h**2
            right = (f[6] - 2 * f[5] + f[4]) / h**2
            assert abs(left - right) < 0.05, (border, axis, left, right)


def test_bilinear_value_noise_is_linear_along_lattice_lines():
    t = np.linspace(0, 1, 33)
    field = tl.value_noise(scale=1, seed=5)
    for cell in (0, 3, -2):
        line = field.sample(cell + t, np.full_like(t, 4.0), precision="float64")
        assert_allclose(line, line[0] + t * (line[-1] - line[0]), atol=1e-6)


@pytest.mark.parametrize(
    "make",
    [
        lambda: tl.perlin(scale=6, seed=1, tileable=True),
        lambda: tl.value_noise(scale=6, seed=1, tileable=True),
        lambda: tl.value_noise(scale=6, seed=1, interp="bicubic", tileable=True),
        lambda: tl.white_noise(scale=6, seed=1, tileable=True),
        lambda: tl.fbm(tl.perlin(scale=3, seed=1, tileable=True), octaves=6),
        lambda: tl.ridged(tl.value_noise(scale=3, seed=1, tileable=True), octaves=4, lacunarity=3),
    ],
)
def test_tileable_noise_equals_itself_shifted_by_one(make):
    field = make()
    rng = np.random.default_rng(1)
    xs, ys = rng.uniform(0, 1, 2000), rng.uniform(0, 1, 2000)
    base = field.sample(xs, ys, precision="float64")
    for dx, dy in [(1, 0), (0, 1), (-1, 1), (5, -3)]:
        assert_allclose(field.sample(xs + dx, ys + dy, precision="float64"), base, atol=1e-6)
    # and a tileable render's opposite edges continue into each other
    img = field.render((64, 64))
    wrap = field.render((64, 1), region=(1.0, 0.0, 1.0 + 1 / 64, 1.0))
    assert_allclose(wrap[:, 0], img[:, 0], atol=1e-6)


def test_white_noise_is_uniform_chi_square():
    img = tl.white_noise(scale=512, seed=12345).render((512, 512)).ravel()
    counts, _ = np.histogram(img, bins=64, range=(0, 1))
    expected = img.size / 64
    chi2 = ((counts - expected) ** 2 / expected).sum()
    # 63 degrees of freedom: the 99.9 % quantile is about 103
    assert chi2 < 103, chi2


def test_white_noise_has_no_neighbour_correlation():
    img = tl.white_noise(scale=512, seed=777).render((512, 512)).astype(np.float64)
    v = img - img.mean()
    for a, b in [(v[:, 1:], v[:, :-1]), (v[1:, :], v[:-1, :]), (v[1:, 1:], v[:-1, :-1])]:
        r = (a * b).mean() / v.var()
        assert abs(r) < 0.01, r  # 4 sigma for 262144 samples is 0.008


def test_white_noise_is_constant_per_cell():
    img = tl.white_noise(scale=8, seed=3).render((64, 64))
    blocks = img.reshape(8, 8, 8, 8)
    assert (blocks == blocks[:, :1, :, :1]).all()
    assert len(np.unique(img)) == 64


def test_generators_stay_in_their_documented_ranges():
    shape = (256, 256)
    cases = {
        "perlin": (tl.perlin(scale=37, seed=1), -1, 1),
        "perlin3": (tl.perlin(scale=37, seed=1, at=(*tl.coords(), 0.5)), -1, 1),
        "bilinear": (tl.value_noise(scale=37, seed=1), -1, 1),
        "bicubic": (tl.value_noise(scale=37, seed=1, interp="bicubic"), -1, 1),
        "white": (tl.white_noise(scale=256, seed=1), 0, 1),
        "fbm": (tl.fbm(tl.perlin(scale=5, seed=1)), -1, 1),
        "turbulence": (tl.turbulence(tl.perlin(scale=5, seed=1)), 0, 1),
        "ridged": (tl.ridged(tl.perlin(scale=5, seed=1)), 0, 1),
    }
    for name, (field, lo, hi) in cases.items():
        img = field.render(shape)
        assert lo <= img.min() and img.max() <= hi, name
        assert img.max() - img.min() > 0.3, name


def test_seeds_decorrelate():
    a = tl.perlin(scale=8, seed=1).render((128, 128)).ravel()
    b = tl.perlin(scale=8, seed=2).render((128, 128)).ravel()
    assert abs(np.corrcoef(a, b)[0, 1]) < 0.1


def test_fbm_is_not_pinned_to_zero_at_the_origin():
    values = [tl.fbm(tl.perlin(scale=1, seed=s), octaves=8).sample(0.0, 0.0) for s in range(8)]
    assert np.abs(values).max() > 1e-3  # octave offsets: later octaves are not all 0 there


# ---- errors -------------------------------------------------------------------------------------


@pytest.mark.parametrize("scale", [0, -1.0, float("nan"), float("inf")])
def test_bad_scale(scale):
    with pytest.raises(ValueError, match="scale"):
        tl.perlin(scale=scale)


@pytest.mark.parametrize("seed", [-1, 2**32, 1.5])
def test_bad_seed(seed):
    with pytest.raises((ValueError, TypeError), match="seed"):
        tl.value_noise(seed=seed)


def test_tileable_needs_integer_scale():
    with pytest.raises(ValueError, match="scale must be an integer"):
        tl.perlin(scale=2.5, tileable=True)
    with pytest.raises(ValueError, match="lacunarity must be an integer"):
        tl.fbm(tl.perlin(scale=2, tileable=True), lacunarity=2.5)


@pytest.mark.parametrize("octaves", [0, 33, -2])
def test_bad_octaves(octaves):
    with pytest.raises(ValueError, match="octaves"):
        tl.fbm(tl.perlin(), octaves=octaves)


def test_bad_interp_at_and_base():
    with pytest.raises(ValueError, match="interp"):
        tl.value_noise(interp="cubic")
    x, y = tl.coords()
    with pytest.raises(ValueError, match="at"):
        tl.perlin(at=(x,))
    with pytest.raises(ValueError, match="at"):
        tl.perlin(at=(x, y, x, y))
    with pytest.raises(TypeError, match="at"):
        tl.perlin(at=x)
    with pytest.raises(ValueError, match=r"at\[1\]"):
        tl.perlin(at=(x, tl.stack(x, y)))
    with pytest.raises(TypeError, match="noise"):
        tl.fbm("perlin")
    # any field is a base (its octaves are unrolled), fractals of fractals included
    assert tl.fbm(x + 1, octaves=2).render((2, 2)).shape == (2, 2)
    assert tl.fbm(tl.fbm(tl.perlin(), octaves=2), octaves=2).render((2, 2)).shape == (2, 2)
    with pytest.raises(ValueError, match="gain"):
        tl.fbm(tl.perlin(), gain=float("nan"))
    with pytest.raises(ValueError, match="lacunarity"):
        tl.ridged(tl.perlin(), lacunarity=0)


def test_positions_beyond_the_split_limit_clamp_like_the_reference():
    limit = 2.0**51 - 1
    far = [2.0**70, -(2.0**70), 1e300, -1e300, 2.0**62 + 2**40, np.inf, -np.inf]
    xs = np.array([*far, limit, -limit, limit - 0.5, 2.0**51, -(2.0**51), 2.0**50 + 0.75])
    ys = np.full_like(xs, 3.0)
    # tiled positions beyond the supported 2^53 stay in range (their cells are unspecified)
    tiled = tl.perlin(scale=7, seed=2, tileable=True)
    for precision in ("float32", "float64"):
        far = tiled.sample(np.array([-(2.0**66), 1e20, 1e300]), 0.3, precision=precision)
        assert (np.abs(far) <= 1).all()
    # NaN: the interpolating noises give NaN, a cell hash takes cell 0
    assert np.isnan(tl.perlin(seed=2).sample(np.nan, 3.0))
    white = tl.white_noise(scale=1, seed=2)
    assert white.sample(np.nan, 3.0) == np.float32(ref.white2(0.0, 3.0, 2))
    for field, want in [
        (tl.value_noise(scale=1, seed=2), ref.value2(xs, ys, 2)),
        (tl.white_noise(scale=1, seed=2), ref.white2(xs, ys, 2)),
        (tl.perlin(scale=1, seed=2), ref.perlin2(xs, ys, 2)),
    ]:
        got = field.sample(xs, ys)
        assert np.isfinite(got).all()
        assert_allclose(got, want, rtol=0, atol=1e-6)


# ---- uniform axes: the scalar twins give the per-lane bits -----------------------------------


def _grid_points(region, nan_row):
    # the render's own pixel positions (texlib/graph/grid.py: canonical where the grid is)
    from texlib.graph.grid import axis_grid

    x0, y0, x1, y1 = region
    xs = axis_grid(x0, x1, 64).positions(64)
    ys = axis_grid(y0, y1, 64).positions(64)
    X, Y = np.meshgrid(xs, ys)
    if nan_row:
        Y[5] = np.nan
    return X, Y


def _uniform_axis_fields():
    x, y = tl.coords()
    return [
        tl.perlin(scale=10, seed=3),
        tl.perlin(scale=6, seed=4, at=(x, y, 0.37)),
        tl.perlin(scale=6, seed=4, at=(y, 0.61, x)),
        tl.value_noise(scale=7, seed=5),
        tl.value_noise(scale=7, seed=5, at=(x, y, -0.37)),
        tl.white_noise(scale=9, seed=6),
        tl.white_noise(scale=9, seed=6, at=(x, 0.2, y)),
        tl.fbm(tl.perlin(scale=5, seed=7), octaves=6),
        tl.ridged(tl.perlin(scale=5, seed=7, at=(x, y, 0.3)), octaves=5),
        tl.fbm(tl.perlin(scale=4, seed=8, tileable=True), octaves=3),
    ]


@pytest.mark.parametrize(
    "region", [(0.0, 0.0, 1.0, 1.0), (-3.7, -2.2, -1.1, 0.4), (1e8, 1e8, 1e8 + 0.5, 1e8 + 2)]
)
@pytest.mark.parametrize(
    "precision",
    [
        "float32",
        pytest.param("fast", marks=pytest.mark.slow),
        pytest.param("float64", marks=pytest.mark.slow),
    ],
)
def test_uniform_axes_give_the_per_lane_bits(region, precision):
    # A render's y (and a numeric z) is the same in every lane of a work-item; such an axis is
    # split, hashed and faded once by scalar twins of the vector code (common/lattice.cl).
    # Sampled row by row, every vector of points shares one y (the twins); column by column,
    # the lanes differ (the vector code). Both must give the render's bits, NaN rows included.
    for field in _uniform_axis_fields():
        for nan_row in (False, True):
            X, Y = _grid_points(region, nan_row)
            by_rows = field.sample(X.ravel(), Y.ravel(), precision=precision).reshape(64, 64)
            by_columns = field.sample(X.T.ravel(), Y.T.ravel(), precision=precision)
            assert_array_equal(by_rows, by_columns.reshape(64, 64).T, err_msg=field.describe())
            # runs of 5 equal y: vectors whose lanes agree only in part
            X5, Y5 = X[:, :5], Y[:, :5]
            runs = field.sample(X5.ravel(), Y5.ravel(), precision=precision).reshape(64, 5)
            assert_array_equal(runs, by_rows[:, :5], err_msg=field.describe())
        rendered = field.render((64, 64), region=region, precision=precision)
        X, Y = _grid_points(region, False)
        by_rows = field.sample(X.ravel(), Y.ravel(), precision=precision).reshape(64, 64)
        assert_array_equal(rendered, by_rows, err_msg=field.describe())


# ---- one-cell vectors: corners hashed once give the per-lane bits ------------------------------


def _one_cell_fields():
    # low frequencies, so that most vectors of neighbouring pixels lie in one lattice cell
    x, y = tl.coords()
    return [
        tl.perlin(scale=1.5, seed=3),
        tl.perlin(scale=2, seed=4, at=(x, y, 0.37)),
        tl.perlin(scale=2, seed=4, at=(y, 0.61, x)),
        tl.value_noise(scale=2, seed=5),
        tl.value_noise(scale=2, seed=5, at=(x, y, -0.37)),
        tl.value_noise(scale=2, seed=5, interp="bicubic"),
        tl.value_noise(scale=2, seed=5, interp="bicubic", at=(x, 0.3, y)),
        tl.fbm(tl.value_noise(scale=2, seed=5, interp="bicubic", tileable=True), octaves=3),
        tl.white_noise(scale=3, seed=6),
        tl.white_noise(scale=3, seed=6, at=(x, 0.2, y)),
        tl.fbm(tl.perlin(scale=1.5, seed=7), octaves=5),
        tl.turbulence(tl.value_noise(scale=1.5, seed=7), octaves=4),
        tl.ridged(tl.perlin(scale=1.5, seed=7, at=(x, y, 0.3)), octaves=4),
        tl.fbm(tl.perlin(scale=2, seed=8, tileable=True), octaves=3),
        # Voronoi hashes and places a shared cell's 3x3 sites once (voronoi/cells.cl)
        tl.voronoi(scale=2, seed=9),
        tl.voronoi(scale=3, seed=9, output="edge", tileable=True),
        tl.voronoi(scale=2, seed=9, output="f2", metric="manhattan", jitter=0.5),
    ]


def _check_one_cell_bits(field, region, precision="float32", render=True):
    # Points in row order take the one-cell path wherever a vector's lanes share a cell (y
    # split per lane); in a random order each vector's lanes lie in different cells (the
    # per-lane path). A render takes the one-cell path with y split once. With float
    # coordinates (render=False) a render's pixel centres are not the float64 points.
    X, Y = _grid_points(region, False)
    order = np.random.default_rng(1).permutation(X.size)
    by_rows = field.sample(X.ravel(), Y.ravel(), precision=precision)
    shuffled = field.sample(X.ravel()[order], Y.ravel()[order], precision=precision)
    assert_array_equal(shuffled, by_rows[order], err_msg=field.describe())
    if render:
        rendered = field.render((64, 64), region=region, precision=precision)
        assert_array_equal(by_rows, rendered.ravel(), err_msg=field.describe())


@pytest.mark.parametrize(
    "region", [(0.0, 0.0, 1.0, 1.0), (-3.7, -2.2, -3.1, -1.5), (1e8, 1e8, 1e8 + 0.5, 1e8 + 2)]
)
@pytest.mark.parametrize(
    "precision",
    [
        "float32",
        pytest.param("fast", marks=pytest.mark.slow),
        pytest.param("float64", marks=pytest.mark.slow),
    ],
)
def test_one_cell_vectors_give_the_per_lane_bits(region, precision):
    # the case is real: most runs of 16 pixels lie in one cell of the first octave
    X, _ = _grid_points(region, False)
    cells = np.floor(1.5 * X[0]).reshape(-1, 16)
    assert (cells == cells[:, :1]).all(axis=1).mean() >= 0.5
    for field in _one_cell_fields():
        _check_one_cell_bits(field, region, precision)


@pytest.mark.parametrize(
    "device",
    [{"vector_width": 8}, {"vector_width": 1, "vector_width_double": 1, "grid_rows": 1}],
    ids=["8 lanes", "1 lane (GPU)"],
)
@pytest.mark.slow
def test_vector_widths_give_the_same_bits(device):
    # 16 float lanes on AVX-512 look the gradients up by a permute and tabulate cells (noise/
    # gradient.cl), 8 lanes select them, 1 lane (a GPU's width) takes every axis as uniform:
    # the same arithmetic, so the same bits, for renders and samples
    fields = _uniform_axis_fields() + _one_cell_fields()
    region = (-3.7, -2.2, -1.1, 0.4)
    X, Y = _grid_points(region, True)
    want = [
        (field.sample(X.ravel(), Y.ravel()), field.render((64, 64), region=region))
        for field in fields
    ]
    with simulate_device(**device):
        for field, (samples, image) in zip(fields, want, strict=True):
            assert f"#define TL_W {device['vector_width']}\n" in tl.show_source(field)
            samples_now = field.sample(X.ravel(), Y.ravel())
            assert_array_equal(samples_now, samples, err_msg=field.describe())
            image_now = field.render((64, 64), region=region)
            assert_array_equal(image_now, image, err_msg=field.describe())


@pytest.mark.parametrize(
    "device", [{"fp64": False}, {"vector_width": 8}, {"vector_width": 4, "fp64": False}]
)
@pytest.mark.slow
def test_uniform_axes_on_other_devices(device):
    # devices without fp64 split float coordinates, and narrower vectors reduce the lanes'
    # comparison differently: their scalar twins must agree as well
    with simulate_device(**device):
        _check_uniform_axes(device)


def _check_uniform_axes(device):
    for field in _uniform_axis_fields():
        source = tl.show_source(field)
        if "vector_width" in device:
            assert f"#define TL_W {device['vector_width']}" in source
        assert f"#define TL_COORD_DOUBLE {int(device.get('fp64', True))}" in source
        for region in [(0.1234, -0.77, 1.3, 0.61), (-3e4, 2e4, -3e4 + 1, 2e4 + 3)]:
            X, Y = _grid_points(region, True)
            by_rows = field.sample(X.ravel(), Y.ravel()).reshape(64, 64)
            by_columns = field.sample(X.T.ravel(), Y.T.ravel()).reshape(64, 64).T
            assert_array_equal(by_rows, by_columns, err_msg=field.describe())
            runs = field.sample(X[:, :5].ravel(), Y[:, :5].ravel()).reshape(64, 5)
            assert_array_equal(runs, by_rows[:, :5], err_msg=field.describe())
    for field in _one_cell_fields():
        for region in [(0.1234, -0.77, 1.3, 0.61), (-3e4, 2e4, -3e4 + 1, 2e4 + 3)]:
            _check_one_cell_bits(field, region, render=device.get("fp64", True))


# ---- the int64 <-> double detour of AVX2 targets gives the same bits -----------------------------


def _detour_fields():
    x, y = tl.coords()
    return [
        tl.perlin(scale=10, seed=3),
        tl.perlin(scale=6, seed=4, at=(y, 0.61, x)),
        tl.fbm(tl.perlin(scale=5, seed=7), octaves=6),
        tl.white_noise(scale=9, seed=6),
        tl.value_noise(scale=7, seed=5, interp="bicubic"),
        tl.fbm(tl.perlin(scale=4, seed=8, tileable=True), octaves=3),
        tl.voronoi(scale=6, seed=2),
    ]


# lattice cells near 0, near +-2^33 (beyond 32 bits) and past the clamp at 2^51, negative ones
_DETOUR_REGIONS = [
    (-3.7, -2.2, -1.1, 0.4),
    (-1.2e9, 9.9e8, -1.2e9 + 3, 9.9e8 + 1),
    (2.5e14, -2.5e14, 2.5e14 + 2, -2.5e14 + 1),
]


def _check_detour(fields, lanes):
    for field in fields:
        for region in _DETOUR_REGIONS:
            X, Y = _grid_points(region, True)
            got = []
            for detour in (False, True):
                with simulate_device(int64_double_detour=detour, **lanes):
                    source = tl.show_source(field)
                    assert f"#define TL_SCALAR_INT64_DOUBLE {int(detour)}\n" in source
                    got.append(
                        (field.render((64, 64), region=region), field.sample(X.ravel(), Y.ravel()))
                    )
            (image, samples), (image_detour, samples_detour) = got
            assert_array_equal(image_detour, image, err_msg=f"{field.describe()} {region}")
            assert_array_equal(samples_detour, samples, err_msg=f"{field.describe()} {region}")


def test_the_int64_detour_gives_the_same_bits():
    # x86-64 below AVX-512DQ splits lattice positions through exact 32-bit conversions
    # (common/lattice.cl): the cells it finds are the int64 path's, bit for bit
    _check_detour(_detour_fields()[:3], {})


@pytest.mark.slow
@pytest.mark.parametrize("lanes", [{}, {"vector_width": 8}, {"vector_width": 4}])
def test_the_int64_detour_gives_the_same_bits_everywhere(lanes):
    _check_detour(_detour_fields(), lanes)
