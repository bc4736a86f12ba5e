"""The field graph: arithmetic and functions against NumPy, exact regions, codegen promises."""

from __future__ import annotations

import re
import subprocess
import sys

import numpy as np
import pytest
from numpy.testing import assert_allclose, assert_array_equal
from reference import noise as ref

import texlib as tl
from texlib._runtime import programs as _kernels

ATOL_F32 = 2e-6  # float32 arithmetic on values of order 1 vs float64


def _grid(shape, region=None):
    return ref.pixel_centres(shape, region or (0.0, 0.0, 1.0, 1.0))


def test_coords_are_pixel_centres():
    x, y = tl.coords()
    shape = (5, 7)
    X, Y = _grid(shape)
    assert_allclose(x.render(shape), X, rtol=1e-7)
    assert_allclose(y.render(shape), Y, rtol=1e-7)
    region = (-2.0, 10.0, 3.0, 10.5)
    X, Y = _grid(shape, region)
    assert_allclose(tl.stack(x, y).render(shape, region=region), np.stack([X, Y], -1), rtol=1e-7)


ARITHMETIC = [
    ("x + y", lambda x, y: x + y),
    ("x - 2.5", lambda x, y: x - 2.5),
    ("3 - x * y", lambda x, y: 3 - x * y),
    ("x / (y + 1)", lambda x, y: x / (y + 1)),
    ("2 / (x + 0.5)", lambda x, y: 2 / (x + 0.5)),
    ("x ** 2 + y ** 0.5", lambda x, y: x**2 + y**0.5),
    ("2 ** x", lambda x, y: 2**x),
    ("-x + abs(y - 0.5)", lambda x, y: -x + abs(y - 0.5)),
]


@pytest.mark.parametrize(("label", "fn"), ARITHMETIC, ids=[a[0] for a in ARITHMETIC])
def test_arithmetic_matches_numpy(label, fn):
    x, y = tl.coords()
    shape = (17, 23)
    X, Y = _grid(shape)
    assert_allclose(fn(x, y).render(shape), fn(X, Y), rtol=2e-6, atol=ATOL_F32)


FUNCTIONS = [
    ("sin", lambda m, a: m.sin(7 * a[0])),
    ("cos", lambda m, a: m.cos(7 * a[0])),
    ("tan", lambda m, a: m.tan(a[0])),
    ("sqrt", lambda m, a: m.sqrt(a[0])),
    ("exp", lambda m, a: m.exp(a[0] - a[1])),
    ("log", lambda m, a: m.log(a[0] + 0.1)),
    ("floor", lambda m, a: m.floor(a[0] * 10)),
    ("fract", lambda m, a: m.fract(a[0] * 10) if m is tl else a[0] * 10 - np.floor(a[0] * 10)),
    ("minimum", lambda m, a: m.minimum(a[0], a[1])),
    ("maximum", lambda m, a: m.maximum(a[0], 0.4)),
    ("clamp", lambda m, a: m.clamp(a[0], 0.2, 0.7) if m is tl else np.clip(a[0], 0.2, 0.7)),
    ("mix", lambda m, a: m.mix(a[0], a[1], 0.3) if m is tl else a[0] + (a[1] - a[0]) * 0.3),
    ("smoothstep", lambda m, a: m.smoothstep(0.2, 0.8, a[0]) if m is tl else _smooth(a[0])),
    ("abs", lambda m, a: m.abs(a[0] - a[1])),
]


def _smooth(v):
    t = np.clip((v - 0.2) / 0.6, 0, 1)
    return t * t * (3 - 2 * t)


@pytest.mark.parametrize(("name", "fn"), FUNCTIONS, ids=[f[0] for f in FUNCTIONS])
def test_functions_match_numpy(name, fn):
    x, y = tl.coords()
    shape = (19, 21)
    X, Y = _grid(shape)
    got = fn(tl, (x, y)).render(shape)
    want = fn(np, (X, Y))
    assert_allclose(got, want, rtol=2e-6, atol=4e-6)


def test_functions_accept_numbers_and_fields_mix():
    x, _ = tl.coords()
    assert_allclose(tl.sin(0.5).render((2, 2)), np.full((2, 2), np.sin(0.5)), rtol=1e-6)
    assert_allclose(tl.minimum(0.25, x).render((1, 4)), [[0.125, 0.25, 0.25, 0.25]])
    assert_allclose(tl.clamp(x, 0.3, 0.6).render((1, 4)), [[0.3, 0.375, 0.6, 0.6]])


def test_fused_graph_equals_node_by_node_evaluation():
    x, _y = tl.coords()
    n1 = tl.perlin(scale=5, seed=7)
    n2 = tl.value_noise(scale=9, seed=3, interp="bicubic")
    shape = (33, 35)
    a, b = n1.render(shape).astype(np.float64), n2.render(shape).astype(np.float64)
    X, _ = _grid(shape)
    fused = (tl.sin(8 * (x + n1)) * 0.5 + tl.abs(n2) * n1 - tl.minimum(n1, n2)).render(shape)
    separate = np.sin(8 * (X + a)) * 0.5 + np.abs(b) * a - np.minimum(a, b)
    assert_allclose(fused, separate, atol=1e-5)


def test_shared_node_is_computed_once_and_equals_its_copy():
    n = tl.perlin(scale=4, seed=2)
    shared = n * n + n
    body = tl.show_source(shared).split("void tl_field(")[1]
    assert body.count("tl_perlin2(") == 1
    copy = tl.perlin(scale=4, seed=2) * tl.perlin(scale=4, seed=2) + tl.perlin(scale=4, seed=2)
    assert_array_equal(shared.render((20, 20)), copy.render((20, 20)))


def test_kernel_contains_only_what_the_output_needs():
    x, _y = tl.coords()
    source = tl.show_source(tl.sin(x))
    assert "tl_perlin2" not in source and "tl_value2" not in source
    assert "noise/gradient.cl" not in source
    source = tl.show_source(tl.perlin(scale=3) + 1)
    assert "tl_value2_linear" not in source and "noise/value.cl" not in source
    assert source.count("__kernel") == 2  # field_grid and field_points, one program


def test_numbers_are_arguments_changing_them_never_rebuilds():
    def graph(seed, scale, gain, k):
        x, _y = tl.coords()
        noise = tl.fbm(tl.perlin(scale=scale, seed=seed), octaves=k, gain=gain)
        return (1 + tl.sin(k * 10.0 * (x + noise))) / 2

    first = graph(1, 5.0, 0.5, 4)
    first.render((16, 16))
    builds = _kernels.build_count()
    images = []
    for seed, scale, gain, k in [(2, 5.0, 0.5, 4), (3, 7.5, 0.3, 6), (2**32 - 1, 1.0, 0.9, 1)]:
        g = graph(seed, scale, gain, k)
        assert tl.show_source(g) == tl.show_source(first)
        images.append(g.render((16, 16)))
    assert _kernels.build_count() == builds
    assert not np.array_equal(images[0], images[1])


def test_different_structures_get_different_programs():
    assert tl.show_source(tl.perlin()) != tl.show_source(tl.perlin(tileable=True))
    assert tl.show_source(tl.perlin()) != tl.show_source(tl.value_noise())


# ---- exact regions ------------------------------------------------------------------------------


def _marble_like():
    _x, y = tl.coords()
    return tl.fbm(tl.perlin(scale=7, seed=3), octaves=5) * tl.cos(9 * y) + tl.marble(seed=4)


@pytest.mark.parametrize(
    ("shape", "block"),
    [
        ((64, 64), (16, 32, 8, 48)),
        ((100, 100), (30, 60, 20, 50)),
        ((97, 61), (13, 71, 7, 40)),
        ((120, 300), (0, 120, 150, 300)),
    ],
)
def test_region_equals_the_same_pixels_of_the_whole_bit_for_bit(shape, block):
    field = _marble_like()
    whole = field.render(shape)
    r0, r1, c0, c1 = block
    rows, cols = shape
    region = (c0 / cols, r0 / rows, c1 / cols, r1 / rows)
    tile = field.render((r1 - r0, c1 - c0), region=region)
    assert_array_equal(tile, whole[r0:r1, c0:c1])


@pytest.mark.parametrize("precision", ["float32", "fast", "float64"])
def test_noise_regions_equal_the_whole_in_every_precision(precision):
    # A region's vectors of 16 pixels start at other columns than the whole render's, so the
    # noises take other paths for the same pixel (one cell, a table of cells, per lane): all
    # must give the same bits, also under relaxed math
    x, y = tl.coords()
    fields = [
        tl.perlin(scale=3, seed=1) + tl.perlin(scale=40, seed=2, at=(x, y, 0.3)),
        tl.fbm(tl.perlin(scale=2, seed=3), octaves=7),
        tl.value_noise(scale=3, seed=4, interp="bicubic") * tl.white_noise(scale=5, seed=5),
        tl.ridged(tl.value_noise(scale=2, seed=6, at=(x, y, 0.7)), octaves=5),
    ]
    shape, (r0, r1, c0, c1) = (40, 200), (3, 29, 7, 150)
    region = (c0 / 200, r0 / 40, c1 / 200, r1 / 40)
    for field in fields:
        whole = field.render(shape, precision=precision)
        tile = field.render((r1 - r0, c1 - c0), region=region, precision=precision)
        assert_array_equal(tile, whole[r0:r1, c0:c1], err_msg=field.describe())


def test_tiles_assemble_into_the_whole_render():
    field = tl.ridged(tl.value_noise(scale=6, seed=8, interp="bicubic"), octaves=4)
    rows, cols = 90, 150
    whole = field.render((rows, cols), region=(2.0, -1.0, 4.5, 0.5))
    pitch_x, pitch_y = 2.5 / cols, 1.5 / rows
    assembled = np.empty_like(whole)
    for r0 in range(0, rows, 30):
        for c0 in range(0, cols, 50):
            region = (
                2.0 + c0 * pitch_x,
                -1.0 + r0 * pitch_y,
                2.0 + (c0 + 50) * pitch_x,
                -1.0 + (r0 + 30) * pitch_y,
            )
            assembled[r0 : r0 + 30, c0 : c0 + 50] = field.render((30, 50), region=region)
    assert_array_equal(assembled, whole)


def test_region_far_from_origin_equals_whole():
    field = tl.perlin(scale=10, seed=1)
    base = (1e8, 1e8, 1e8 + 1, 1e8 + 1)
    whole = field.render((64, 64), region=base)
    tile = field.render((32, 16), region=(1e8 + 0.25, 1e8 + 0.5, 1e8 + 0.5, 1e8 + 1.0))
    assert_array_equal(tile, whole[32:64, 16:32])


@pytest.mark.parametrize("precision", ["float32", "float64"])
@pytest.mark.parametrize("x0", [0.3, 1e4, 1e4 + 0.123, 1e8, 1e8 + 0.77, -3e7, 123456.789])
def test_regions_off_the_origin_at_any_density_equal_the_whole(precision, x0):
    # non-dyadic pitches (1000 or 300 pixels per unit) far from the origin: the bounds carry
    # float64 rounding at that magnitude, and the grid still snaps to the same pitch
    rng = np.random.default_rng(int(abs(x0)) % 1000)
    x, _ = tl.coords()
    field = tl.stack(tl.perlin(scale=0.37, seed=3), tl.value_noise(scale=2.1, seed=2) + x)
    for per_unit_x, per_unit_y in [(1000, 300), (300, 1000), (640, 7)]:
        cols, rows = per_unit_x // 4, 8
        y0 = -x0 / 3
        region = (x0, y0, x0 + cols / per_unit_x, y0 + rows / per_unit_y)
        whole = field.render((rows, cols), region=region, precision=precision)
        for _ in range(4):
            c0, c1 = sorted(rng.choice(cols + 1, 2, replace=False))
            r0, r1 = sorted(rng.choice(rows + 1, 2, replace=False))
            tile = field.render(
                (r1 - r0, c1 - c0),
                region=(
                    x0 + c0 / per_unit_x,
                    y0 + r0 / per_unit_y,
                    x0 + c1 / per_unit_x,
                    y0 + r1 / per_unit_y,
                ),
                precision=precision,
            )
            assert_array_equal(tile, whole[r0:r1, c0:c1])


def test_which_axes_are_canonical():
    from fractions import Fraction

    from texlib.graph.grid import axis_grid

    assert axis_grid(0.0, 1.0, 1000).exact
    assert axis_grid(1e8 + 0.25, 1e8 + 0.5, 250).exact  # 1e-3 pitch at 1e8
    assert not axis_grid(np.pi, 2 * np.pi, 1000).exact  # pitch pi/1000: no fraction
    assert not axis_grid(0.1234567, 0.5, 3).exact  # start off the pitch's grid
    grid = axis_grid(1e8 + 0.25, 1e8 + 0.5, 250)
    assert (grid.origin, grid.pitch, grid.offset) == (0.0, 0.001, 100000000250)
    shifted = axis_grid(1e4 + 0.123, 1e4 + 0.373, 75)  # 300 per unit: phase 9/10 pixel
    assert shifted.exact and shifted.offset == 3000036
    assert shifted.origin == float(Fraction(9, 10) * Fraction(1, 300))


def test_sample_equals_render_at_pixel_centres():
    field = _marble_like()
    shape = (24, 40)
    X, Y = _grid(shape)
    assert_allclose(field.sample(X, Y), field.render(shape), atol=1e-6)


# ---- channels, dtypes, precisions -----------------------------------------------------------


def test_stack_channels_and_broadcasting():
    x, y = tl.coords()
    rgb = tl.stack(x, y, 0.5)
    img = rgb.render((3, 4))
    assert img.shape == (3, 4, 3)
    X, Y = _grid((3, 4))
    assert_allclose(img[..., 2], 0.5)
    scaled = (rgb * 2 + tl.perlin(scale=3)).render((3, 4))
    noise = tl.perlin(scale=3).render((3, 4))
    assert_allclose(
        scaled, np.stack([2 * X, 2 * Y, np.ones_like(X)], -1) + noise[..., None], atol=1e-6
    )
    rg = tl.stack(x, y) * tl.stack(y, x)
    assert_allclose(rg.render((3, 4)), np.stack([X * Y, X * Y], -1), rtol=1e-6)
    assert tl.stack(rg, x, 1).render((2, 2)).shape == (2, 2, 4)
    samples = rgb.sample([0.1, 0.2], [0.3, 0.4])
    assert samples.shape == (2, 3)


def test_mismatched_channels_are_an_error():
    x, y = tl.coords()
    with pytest.raises(ValueError, match="channels"):
        tl.stack(x, y) + tl.stack(x, y, x)
    with pytest.raises(ValueError, match=r"\bt has 2"):
        tl.mix(tl.stack(x, y, x), x, tl.stack(x, y))
    with pytest.raises(ValueError, match="2-4 channels"):
        tl.stack(x)
    with pytest.raises(ValueError, match="2-4 channels"):
        tl.stack(x, y, x, y, x)


def test_render_dtype_and_precision_modes():
    field = tl.fbm(tl.perlin(scale=6, seed=2), octaves=5)
    shape = (40, 40)
    want = ref.render_fractal(
        "fbm", "perlin", shape, scale=6.0, seed=2, octaves=5, lacunarity=2.0, gain=0.5
    )
    f64 = field.render(shape, dtype=np.float64, precision="float64")
    assert f64.dtype == np.float64
    assert_allclose(f64, want, rtol=0, atol=1e-12)
    f32 = field.render(shape)
    assert_allclose(f32, want, rtol=0, atol=4e-6)
    fast = field.render(shape, precision="fast")
    assert fast.dtype == np.float32
    assert_allclose(fast, want, rtol=0, atol=1e-3)


def test_sample_shapes_broadcast_and_empty():
    field = tl.perlin(scale=3)
    assert field.sample(0.5, 0.25).shape == ()
    assert field.sample(np.zeros((3, 1)), np.zeros((1, 5))).shape == (3, 5)
    assert field.sample([], []).shape == (0,)
    assert field.sample(np.zeros(17), 0.0).dtype == np.float32
    assert np.isnan(field.sample(np.nan, 0.5))


def test_render_is_deterministic_across_processes():
    code = (
        "import numpy as np, texlib as tl;"
        "img = tl.marble(seed=5).render((64, 64)) + tl.fbm(tl.perlin(scale=9, seed=8)).render("
        "(64, 64));"
        "import hashlib, sys; sys.stdout.write(hashlib.sha256(img.tobytes()).hexdigest())"
    )
    digests = {
        subprocess.run(
            [sys.executable, "-c", code], capture_output=True, text=True, check=True
        ).stdout
        for _ in range(2)
    }
    img = tl.marble(seed=5).render((64, 64)) + tl.fbm(tl.perlin(scale=9, seed=8)).render((64, 64))
    import hashlib

    digests.add(hashlib.sha256(img.tobytes()).hexdigest())
    assert len(digests) == 1


def test_show_source_is_readable_opencl():
    source = tl.show_source(tl.marble())
    assert "__kernel void field_grid" in source
    assert '#line 1 "noise/gradient.cl"' in source
    assert "#pragma OPENCL FP_CONTRACT OFF" in source
    assert "50" not in source.split("void tl_field(")[1].split("}")[0]  # numbers are args


# ---- bad input ------------------------------------------------------------------------------


@pytest.mark.parametrize("shape", [(0, 4), (4, 0), (-1, 3), (3,), "ab", (2.5, 3), (1 << 17, 1)])
def test_bad_shapes(shape):
    with pytest.raises((ValueError, TypeError), match="shape"):
        tl.perlin().render(shape)


@pytest.mark.parametrize(
    "region",
    [
        (0, 0, 1),
        (0, 0, 0, 1),
        (1, 0, 0, 1),
        (0, 0, 1, float("nan")),
        "abcd",
        (0, 0, float("inf"), 1),
    ],
)
def test_bad_regions(region):
    with pytest.raises((ValueError, TypeError), match="region"):
        tl.perlin().render((4, 4), region=region)


def test_bad_dtype_precision_and_ctx():
    with pytest.raises(TypeError, match="dtype"):
        tl.perlin().render((4, 4), dtype=np.int32)
    with pytest.raises(ValueError, match="precision"):
        tl.perlin().render((4, 4), precision="half")
    with pytest.raises(TypeError, match="ctx"):
        tl.perlin().render((4, 4), ctx="cpu")


def test_operands_must_be_fields_or_numbers():
    x, _ = tl.coords()
    with pytest.raises(TypeError):
        x + "1"
    with pytest.raises(TypeError, match="Field or a real number"):
        tl.sin("x")
    with pytest.raises(TypeError, match="truth value"):
        bool(x)
    with pytest.raises(TypeError, match="field"):
        tl.show_source(3)


def test_threads_can_render_concurrently():
    from concurrent.futures import ThreadPoolExecutor

    fields = [tl.fbm(tl.perlin(scale=4 + k, seed=k), octaves=3) for k in range(8)]
    want = [f.render((64, 64)) for f in fields]
    with ThreadPoolExecutor(4) as pool:
        got = list(pool.map(lambda f: f.render((64, 64)), fields * 3))
    for k, img in enumerate(got):
        assert_array_equal(img, want[k % 8])


def test_render_into_out():
    field = tl.marble(seed=2)
    want = field.render((20, 30))
    out = np.full((20, 30), np.nan, np.float32)
    assert field.render((20, 30), out=out) is out
    assert_array_equal(out, want)
    every_other = np.zeros((20, 60), np.float32)[:, ::2]
    transposed = np.zeros((30, 20), np.float32).T
    for bad in (
        np.zeros((20, 31), np.float32),
        np.zeros((20, 30)),
        every_other,
        transposed,
        [[0.0] * 30] * 20,
    ):
        with pytest.raises(ValueError, match="out"):
            field.render((20, 30), out=bad)


@pytest.mark.parametrize("channels", [1, 3])
def test_render_into_a_rect_of_a_larger_image(channels):
    # an atlas page: the rect gets the render's bits, every pixel around it is left alone
    x, y = tl.coords()
    field = tl.marble(seed=2) if channels == 1 else tl.stack(x, tl.marble(seed=2), y)
    want = field.render((21, 37))
    page = np.full((50, 61, channels)[: 2 + (channels > 1)], -5.0, np.float32)
    rect = page[13:34, 9:46]
    assert field.render((21, 37), out=rect) is rect
    assert_array_equal(rect, want)
    outside = np.ones(page.shape[:2], bool)
    outside[13:34, 9:46] = False
    assert (page[outside] == -5.0).all()


def test_fast_mode_keeps_huge_coordinates_exact():
    region = (1e8, 1e8, 1e8 + 1, 1e8 + 1)
    got = tl.perlin(scale=10, seed=3).render((32, 32), region=region, precision="fast")
    want = ref.render_perlin((32, 32), scale=10, seed=3, region=region)
    assert_allclose(got, want, rtol=0, atol=1e-5)


@pytest.mark.slow
def test_fused_rows_give_the_bits_of_single_rows(monkeypatch):
    # On CPU devices a fractal of a lattice noise evaluates grid_rows rows in one octave
    # loop (codegen._fuses_rows); every row must come out as it does alone
    from texlib.graph import codegen

    x, y = tl.coords()
    fields = [
        tl.fbm(tl.perlin(scale=5, seed=1), octaves=5),
        tl.fbm(tl.perlin(scale=3, seed=7, at=(x, y, 0.4)), octaves=4),
        tl.fbm(tl.perlin(scale=4, seed=8, tileable=True), octaves=3),
        tl.turbulence(tl.value_noise(scale=3, seed=9, interp="bicubic"), octaves=3),
        tl.ridged(tl.value_noise(scale=3, seed=9, at=(y, x, x - y)), octaves=3),
        tl.ridged(tl.perlin(scale=3, seed=2), octaves=4) * tl.sin(x * 3),
        tl.turbulence(tl.value_noise(scale=4, seed=3), octaves=3) + tl.fbm(tl.perlin(seed=4)),
        tl.stack(tl.fbm(tl.perlin(scale=4, seed=5), octaves=3), x * 2, tl.perlin(seed=6)),
    ]
    shape, region = (37, 45), (-1.3, 0.2, 0.9, 1.7)
    X, Y = _grid((9, 13))
    fused = [(f.render(shape, region=region), f.sample(X, Y)) for f in fields]
    for f in fields:  # fused: as many rows per call as the grid kernel's work-items take
        source = tl.show_source(f)
        grid_rows = re.search(r"#define TL_GRID_ROWS (\d+)", source).group(1)
        assert f"#define TL_FIELD_ROWS {grid_rows}\n" in source
    monkeypatch.setattr(codegen, "_fuses_rows", lambda order: False)
    codegen._generated.clear()
    for f, (image, samples) in zip(fields, fused, strict=True):
        assert "#define TL_FIELD_ROWS 1\n" in tl.show_source(f)
        assert_array_equal(f.render(shape, region=region), image, err_msg=f.describe())
        assert_array_equal(f.sample(X, Y), samples, err_msg=f.describe())
    codegen._generated.clear()


@pytest.mark.parametrize("dtype", [np.uint8, np.uint16])
def test_integer_renders_are_scaled_rounded_half_even_and_clamped(dtype):
    x, _ = tl.coords()
    field = tl.stack(1.4 * x - 0.2, tl.perlin(scale=4, seed=2) * 0.5 + 0.5, tl.sqrt(x - 0.5))
    floats = field.render((33, 47))
    got = field.render((33, 47), dtype=dtype)
    top = np.iinfo(dtype).max
    want = np.clip(np.rint(np.nan_to_num(floats.astype(np.float64)) * top), 0, top)
    assert got.dtype == dtype
    assert_array_equal(got, want.astype(dtype))
    assert (got[..., 2][np.isnan(floats[..., 2])] == 0).all()  # NaN (sqrt < 0) gives 0
    out = np.empty((33, 47, 3), dtype)
    assert field.render((33, 47), dtype=dtype, out=out) is out
    assert_array_equal(out, got)
    halo = field.render((33, 47), dtype=dtype, halo=2)
    assert_array_equal(halo[2:-2, 2:-2], got)


def test_star_import_shadows_no_builtin():
    import builtins

    assert not [name for name in tl.__all__ if hasattr(builtins, name)]
    assert callable(tl.abs)  # still an attribute
