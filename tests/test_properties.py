"""Property-based tests (hypothesis) over the public surface: random graphs, polygons, filter
and resampling inputs and image files. Every run is derandomised (the same examples each
time, no example database), so CI is deterministic; the ``_long`` variants under ``-m slow``
try more examples. The properties: nothing crashes, every refusal is a documented texlib
error, and results equal the float64 references or invariants a wrong kernel breaks."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.ndimage as ndi
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from numpy.testing import assert_allclose, assert_array_equal
from reference import filters as ref_filters
from reference import raster as ref_raster

import texlib as tl
from texlib.graph.ops import as_field

QUICK = settings(
    max_examples=12,
    derandomize=True,
    database=None,
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large],
)
LONG = settings(QUICK, max_examples=120)

# --------------------------------------------------------------------------- graphs

_LEAVES = ("x", "y", "const", "perlin", "value", "white", "voronoi")
_UNARY = ("abs", "sin", "fract", "neg", "sqrt_abs", "fbm", "clamp")
_BINARY = ("+", "-", "*", "/", "mix", "min", "max")


@st.composite
def graphs(draw, depth=3):
    """A random field graph (and its description, for failure messages)."""
    x, y = tl.coords()
    kind = draw(st.sampled_from(_LEAVES if depth == 0 else _LEAVES + _UNARY + _BINARY))
    scale = draw(st.floats(0.5, 40.0))
    seed = draw(st.integers(0, 2**32 - 1))
    if kind == "x":
        return x
    if kind == "y":
        return y
    if kind == "const":
        return draw(st.floats(-4.0, 4.0))
    if kind == "perlin":
        return tl.perlin(scale=scale, seed=seed)
    if kind == "value":
        interp = draw(st.sampled_from(["bilinear", "bicubic"]))
        return tl.value_noise(scale=scale, seed=seed, interp=interp)
    if kind == "white":
        return tl.white_noise(scale=scale, seed=seed)
    if kind == "voronoi":
        output = draw(st.sampled_from(["f1", "f2", "f2-f1", "edge", "cell_value"]))
        metric = draw(st.sampled_from(["euclidean", "manhattan", "chebyshev"]))
        return tl.voronoi(scale=scale, seed=seed, output=output, metric=metric)
    if kind in _UNARY:
        inner = draw(graphs(depth=depth - 1))
        if kind == "fbm":
            base = tl.perlin(scale=scale, seed=seed)
            octaves = draw(st.integers(1, 6))
            gain = draw(st.floats(0.2, 3.0))
            return tl.fbm(base, octaves=octaves, gain=gain) + inner
        inner = as_field(inner) if isinstance(inner, float) else inner
        return {
            "abs": lambda f: abs(f),
            "sin": tl.sin,
            "fract": tl.fract,
            "neg": lambda f: -f,
            "sqrt_abs": lambda f: tl.sqrt(abs(f)),
            "clamp": lambda f: tl.clamp(f, -0.5, 0.5),
        }[kind](inner)
    a, b = draw(graphs(depth=depth - 1)), draw(graphs(depth=depth - 1))
    if isinstance(a, float) and isinstance(b, float):
        a = as_field(a)
    return {
        "+": lambda: a + b,
        "-": lambda: a - b,
        "*": lambda: a * b,
        "/": lambda: a / (abs(b) + 0.5),
        "mix": lambda: tl.mix(a, b, 0.3),
        "min": lambda: tl.minimum(a, b),
        "max": lambda: tl.maximum(a, b),
    }[kind]()


def _tile_region(region, r0, c0, r1, c1, rows, cols):
    x0, y0, x1, y1 = region
    px, py = (x1 - x0) / cols, (y1 - y0) / rows
    return (x0 + c0 * px, y0 + r0 * py, x0 + c1 * px, y0 + r1 * py)


def _check_graph_regions(field, precision, data):
    field = as_field(field)
    rows, cols = data.draw(st.integers(2, 24)), data.draw(st.integers(2, 40))
    x0 = data.draw(st.sampled_from([0.0, 0.5, -3.0, 1e4, 1e8]))
    per_x = data.draw(st.sampled_from([16, 100, 300, 1000]))
    per_y = data.draw(st.sampled_from([16, 64, 1000]))
    region = (x0, -x0, x0 + cols / per_x, -x0 + rows / per_y)
    whole = field.render((rows, cols), region=region, precision=precision)
    r0, c0 = data.draw(st.integers(0, rows - 1)), data.draw(st.integers(0, cols - 1))
    r1, c1 = data.draw(st.integers(r0 + 1, rows)), data.draw(st.integers(c0 + 1, cols))
    # the tile's bounds as a user writes them: from the pixel counts, not the whole's pitch
    tile_region = (x0 + c0 / per_x, -x0 + r0 / per_y, x0 + c1 / per_x, -x0 + r1 / per_y)
    tile = field.render((r1 - r0, c1 - c0), region=tile_region, precision=precision)
    assert_array_equal(tile, whole[r0:r1, c0:c1], err_msg=field.describe())
    halo = data.draw(st.integers(1, 3))
    grown = field.render(
        (r1 - r0, c1 - c0),
        region=_tile_region(region, r0, c0, r1, c1, rows, cols),
        halo=halo,
        precision=precision,
    )
    assert_array_equal(grown[halo:-halo, halo:-halo], tile, err_msg=field.describe())


@QUICK
@given(graphs(), st.sampled_from(["float32", "fast", "float64"]), st.data())
def test_random_graphs_render_regions_equal_to_the_whole(field, precision, data):
    _check_graph_regions(field, precision, data)


@pytest.mark.slow
@LONG
@given(graphs(depth=4), st.sampled_from(["float32", "fast", "float64"]), st.data())
def test_random_graphs_render_regions_equal_to_the_whole_long(field, precision, data):
    _check_graph_regions(field, precision, data)


# --------------------------------------------------------------------------- polygons

_COORD_SCALES = [1.0, 1e-6, 1e3, 1e7]


@st.composite
def polygons(draw):
    """A random polygon: random, collinear or repeated vertices, tiny or huge coordinates."""
    n = draw(st.integers(3, 9))
    style = draw(st.sampled_from(["random", "collinear", "repeated", "grid"]))
    scale = draw(st.sampled_from(_COORD_SCALES))
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    centre = np.array([16.0, 12.0])
    if style == "collinear":
        direction = rng.normal(size=2)
        pts = centre + rng.uniform(-1, 1, (n, 1)) * direction * 10 * scale
    elif style == "grid":
        pts = rng.integers(-4, 36, (n, 2)) / draw(st.sampled_from([1, 2, 4]))
    else:
        pts = centre + rng.normal(size=(n, 2)) * 8 * scale
        if style == "repeated":
            pts[rng.integers(0, n, n // 2)] = pts[0]
    return pts


def _check_polygon(pts, rule):
    shape = (24, 32)
    got = tl.fill_polygon(shape, pts, rule=rule)
    assert_array_equal(got > 0, ref_raster.polygon_mask(shape, [pts], rule))
    cover = tl.fill_polygon(shape, pts, rule=rule, antialias=True)
    assert ((cover >= 0) & (cover <= 1)).all()
    assert_allclose(cover, ref_raster.coverage_exact(shape, [pts], rule), rtol=0, atol=2e-6)


@QUICK
@given(polygons(), st.sampled_from(["nonzero", "evenodd"]))
def test_random_polygons_equal_the_references(pts, rule):
    _check_polygon(pts, rule)


@pytest.mark.slow
@LONG
@given(polygons(), st.sampled_from(["nonzero", "evenodd"]))
def test_random_polygons_equal_the_references_long(pts, rule):
    _check_polygon(pts, rule)


def _check_fan_partition(pts):
    # the vertices sorted by angle around their mean make a star-shaped polygon, and the fan
    # from the mean partitions it: every pixel owned at most once (shared edges, the
    # top-left rule), exactly the polygon's pixels, and degenerate (zero-area) triangles,
    # from repeated or collinear vertices, own nothing
    shape = (24, 32)
    centre = pts.mean(axis=0)
    star = pts[np.argsort(np.arctan2(*(pts - centre).T[::-1]), kind="stable")]
    verts = np.vstack([centre, star])
    n = len(star)
    tris = [(0, 1 + k, 1 + (k + 1) % n) for k in range(n)]
    count = np.zeros(shape)
    for t in tris:
        count += tl.fill_triangles(shape, verts, [t], np.ones(len(verts))) > 0
    assert count.max() <= 1
    assert_array_equal(count > 0, tl.fill_polygon(shape, star) > 0)


@QUICK
@given(polygons())
def test_triangle_fans_partition_their_polygon(pts):
    _check_fan_partition(pts)


# --------------------------------------------------------------------------- filters

_DTYPES = [np.uint8, np.uint16, np.float32, np.float64]
_MODES = ["reflect", "mirror", "nearest", "wrap", "constant"]


@st.composite
def images(draw, max_side=40):
    rows, cols = draw(st.integers(1, max_side)), draw(st.integers(1, max_side))
    channels = draw(st.sampled_from([None, 1, 3]))
    dtype = draw(st.sampled_from(_DTYPES))
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    shape = (rows, cols) if channels is None else (rows, cols, channels)
    if np.dtype(dtype).kind == "u":
        img = rng.integers(0, np.iinfo(dtype).max, shape, endpoint=True).astype(dtype)
    else:
        img = rng.random(shape).astype(dtype)
    if draw(st.booleans()) and rows > 1 and cols > 1:  # a strided view
        img = img[::2, ::-1]
    return img


def _as_unit_float(img):
    if img.dtype.kind == "u":
        return img.astype(np.float64) / np.iinfo(img.dtype).max
    return img.astype(np.float64)


def _check_gaussian(img, sigma, mode):
    got = tl.gaussian(img, sigma, mode=mode)
    assert got.shape == img.shape
    want = ndi.gaussian_filter(
        img.astype(np.float64), sigma, mode=mode, axes=(0, 1) if img.ndim == 3 else None
    )
    if img.dtype.kind == "u":  # float32 work, rounded to nearest and clamped, as documented
        assert got.dtype == img.dtype
        top = np.iinfo(img.dtype).max
        assert np.abs(got.astype(np.float64) - want).max() <= 0.5 + 2e-6 * top
    else:
        tol = 1e-12 if img.dtype == np.float64 else 2e-6
        assert_allclose(got, want, rtol=0, atol=tol)


@QUICK
@given(images(), st.floats(0.3, 4.0), st.sampled_from(_MODES))
def test_gaussian_of_random_images_equals_scipy(img, sigma, mode):
    _check_gaussian(img, sigma, mode)


@pytest.mark.slow
@LONG
@given(images(), st.floats(0.3, 4.0), st.sampled_from(_MODES))
def test_gaussian_of_random_images_equals_scipy_long(img, sigma, mode):
    _check_gaussian(img, sigma, mode)


def _check_resize(img, out_rows, out_cols):
    got = tl.resize_bilinear(img, (out_rows, out_cols))
    assert got.shape == (out_rows, out_cols, *img.shape[2:])
    plain = img.astype(np.float64)
    rows, cols = img.shape[:2]
    wy = (
        ref_filters.area_matrix(rows, out_rows)
        if out_rows < rows
        else ref_filters.linear_resize(np.eye(rows), (out_rows, rows))
    )
    wx = (
        ref_filters.area_matrix(cols, out_cols)
        if out_cols < cols
        else ref_filters.linear_resize(np.eye(cols), (out_cols, cols))
    )
    want = np.einsum("ri,ij...,cj->rc...", wy, plain, wx)
    if img.dtype.kind == "u":
        top = np.iinfo(img.dtype).max
        assert np.abs(got.astype(np.float64) - want).max() <= 0.5 + 2e-6 * top
    else:
        tol = 1e-12 if img.dtype == np.float64 else 1e-6 * max(1.0, np.abs(want).max())
        assert_allclose(got, want, rtol=0, atol=tol)


@QUICK
@given(images(), st.integers(1, 60), st.integers(1, 60))
def test_resize_of_random_images_equals_the_reference_weights(img, out_rows, out_cols):
    _check_resize(img, out_rows, out_cols)


@pytest.mark.slow
@LONG
@given(images(), st.integers(1, 60), st.integers(1, 60))
def test_resize_of_random_images_equals_the_reference_weights_long(img, out_rows, out_cols):
    _check_resize(img, out_rows, out_cols)


# --------------------------------------------------------------------------- files


def _check_round_trip(tmp_path, img, suffix):
    path = tmp_path / f"img{suffix}"
    tl.io.write_image(path, img)
    back = tl.io.read_image(path)
    expected_shape = img.shape[:2] if img.ndim == 3 and img.shape[2] == 1 else img.shape
    assert back.shape == expected_shape
    unit = _as_unit_float(img).reshape(back.shape)
    if back.dtype.kind == "u":  # an integer file: scaled, clipped, rounded to nearest
        top = np.iinfo(back.dtype).max
        assert np.abs(back / top - np.clip(unit, 0, 1)).max() <= 0.5 / top + 1e-9
    else:  # a float file stores float32 (or the integers scaled to [0, 1]) unchanged
        assert_array_equal(back, unit.astype(np.float32))


@QUICK
@given(images(max_side=24), st.sampled_from([".png", ".tif", ".exr"]))
def test_image_files_round_trip(tmp_path_factory, img, suffix):
    _check_round_trip(tmp_path_factory.mktemp("io"), img, suffix)


# --------------------------------------------------------------------------- bad arguments

_ODD_VALUES = st.one_of(
    st.none(),
    st.booleans(),
    st.integers(-(2**70), 2**70),
    st.floats(allow_nan=True, allow_infinity=True),
    st.text(max_size=4),
    st.tuples(st.integers(-5, 5), st.integers(-5, 5)),
    st.lists(st.floats(-10, 10), max_size=5),
    st.sampled_from(
        [
            np.zeros((0, 3)),
            np.zeros((3, 3), np.complex64),
            np.zeros((2, 2, 9), np.float32),
            np.full((4, 4), np.nan),
            np.ones((3, 3), bool),
            object(),
        ]
    ),
)
_IMG = np.random.default_rng(5).random((9, 11)).astype(np.float32)
_CALLS = {
    "perlin": (lambda **k: tl.perlin(**k).render((4, 4)), {"scale": 4.0, "seed": 1}),
    "voronoi": (
        lambda **k: tl.voronoi(**k).render((4, 4)),
        {"scale": 4.0, "seed": 1, "jitter": 1.0, "metric": "euclidean", "output": "f1"},
    ),
    "fbm": (
        lambda **k: tl.fbm(tl.perlin(), **k).render((4, 4)),
        {"octaves": 3, "lacunarity": 2.0, "gain": 0.5},
    ),
    "render": (
        lambda **k: tl.perlin().render(**k),
        {"shape": (4, 4), "region": (0, 0, 1, 1), "halo": 0, "precision": "float32"},
    ),
    "gaussian": (
        lambda **k: tl.gaussian(**k),
        {"image": _IMG, "sigma": 1.0, "mode": "reflect", "truncate": 4.0, "cval": 0.0},
    ),
    "median": (lambda **k: tl.median(**k), {"image": _IMG, "size": 3, "mode": "reflect"}),
    "resize": (lambda **k: tl.resize_bilinear(**k), {"image": _IMG, "shape": (5, 5)}),
    "sample_bilinear": (
        lambda **k: tl.sample_bilinear(**k),
        {"image": _IMG, "u": [0.1, 0.5], "v": [0.2, 0.9], "mode": "wrap"},
    ),
    "fill_polygon": (
        lambda **k: tl.fill_polygon(**k),
        {"shape": (8, 8), "polygons": [(0, 0), (6, 1), (2, 7)], "rule": "nonzero", "value": 1.0},
    ),
    "seed_fill": (
        lambda **k: tl.seed_fill(**k),
        {"image": np.zeros((6, 6), np.uint8), "seed": (1, 1), "value": 3, "tolerance": 0.0},
    ),
    "value_noise": (
        lambda **k: tl.value_noise(**k).render((4, 4)),
        {"scale": 3.0, "seed": 2, "interp": "bicubic", "tileable": False},
    ),
    "white_noise": (lambda **k: tl.white_noise(**k).render((4, 4)), {"scale": 3.0, "seed": 2}),
    "marble": (lambda **k: tl.marble(**k).render((4, 4)), {"seed": 7}),
    "render out": (
        lambda **k: tl.perlin().render((4, 4), **k),
        {"out": np.zeros((4, 4), np.float32), "dtype": np.float32},
    ),
    "sample": (lambda **k: tl.perlin().sample(**k), {"x": [0.1, 0.2], "y": [0.3, 0.4]}),
    "mix": (lambda **k: tl.mix(**k).render((4, 4)), {"a": 0.0, "b": tl.perlin(), "t": 0.5}),
    "clamp": (lambda **k: tl.clamp(tl.perlin(), **k).render((4, 4)), {"lo": 0.0, "hi": 1.0}),
    "texture": (
        lambda **k: tl.texture(**k).render((4, 4)),
        {"image": _IMG, "mode": "wrap"},
    ),
    "box": (lambda **k: tl.box(**k), {"image": _IMG, "size": 3, "mode": "wrap"}),
    "sobel": (lambda **k: tl.sobel(**k), {"image": _IMG, "mode": "nearest"}),
    "mipmaps": (lambda **k: tl.mipmaps(**k), {"image": _IMG, "levels": 2, "mode": "wrap"}),
    "fill_triangles": (
        lambda **k: tl.fill_triangles(**k),
        {
            "shape": (8, 8),
            "vertices": [(0, 0), (6, 1), (2, 7)],
            "triangles": [(0, 1, 2)],
            "values": [1.0, 0.5, 0.2],
        },
    ),
}


@QUICK
@given(st.sampled_from(sorted(_CALLS)), st.data(), _ODD_VALUES)
def test_odd_arguments_fail_only_with_texlib_errors(name, data, odd):
    call, kwargs = _CALLS[name]
    param = data.draw(st.sampled_from(sorted(kwargs)))
    message = "no error"
    try:
        call(**{**kwargs, param: odd})
    except tl.TexlibError as err:
        message = str(err)
    # anything else (a raw TypeError from NumPy, an OpenCL error, a crash) fails the test
    assert message


@pytest.mark.slow
@settings(LONG, max_examples=400)
@given(st.sampled_from(sorted(_CALLS)), st.data(), _ODD_VALUES)
def test_odd_arguments_fail_only_with_texlib_errors_long(name, data, odd):
    test_odd_arguments_fail_only_with_texlib_errors.hypothesis.inner_test(name, data, odd)
