"""Filters against scipy.ndimage in every border mode, dtypes, hard cases, fields, errors."""

from __future__ import annotations

import re
import warnings

import numpy as np
import pytest
import scipy.ndimage as ndi
from numpy.testing import assert_allclose, assert_array_equal
from reference import filters as ref

import texlib as tl
from texlib import filters
from texlib._runtime.context import runtime
from texlib._runtime.programs import build_count, kernels_dir
from texlib.image import filters as image_filters
from texlib.image import sources

# float32 kernels vs scipy in float64, for values in [0, 1] (the measured maxima over the
# cases below: gaussian 7e-7, box 1.1e-7, sobel 2.5e-7, magnitude 3.5e-7, laplace 3.1e-7;
# median is exact). Sobel/laplace outputs reach ~6, hence their larger bound.
ATOL = {"gaussian": 2e-6, "box": 1e-6, "sobel": 2e-6, "laplace": 2e-6}
ATOL_F64 = 1e-12
MODES = filters.MODES
SHAPES = [(1, 1), (1, 9), (13, 11), (64, 77)]
CVAL = 0.3


def _img(shape, seed=0, dtype=np.float32):
    return np.random.default_rng(seed).random(shape).astype(dtype)


def _sobel_ref(image, axis, mode, cval=0.0):
    def one(a):
        if axis is None:
            s0 = ndi.sobel(a, 0, mode=mode, cval=cval)
            return np.hypot(s0, ndi.sobel(a, 1, mode=mode, cval=cval))
        return ndi.sobel(a, axis, mode=mode, cval=cval)

    return ref.per_channel(one, image)


# ---- border modes --------------------------------------------------------------------------


def test_border_enum_mirrors_the_cl_defines():
    text = (kernels_dir() / "common" / "border.cl").read_text()
    defines = dict(re.findall(r"#define TL_BORDER_(\w+) (\d+)", text))
    assert {k: int(v) for k, v in defines.items()} == {m.name: int(m) for m in filters.Border}
    assert filters.MODES == ("reflect", "mirror", "nearest", "wrap", "constant")


@pytest.mark.parametrize("n", [1, 2, 3, 5])
@pytest.mark.parametrize("mode", MODES)
def test_border_index_matches_numpy_pad(n, mode):
    index = np.arange(-4 * n - 7, 5 * n + 7)
    assert_array_equal(filters.border_index(index, n, mode), ref.border_map(index, n, mode))


@pytest.mark.parametrize(
    ("alias", "hint"),
    [
        ("symmetric", "reflect"),
        ("edge", "nearest"),
        ("reflect_101", "mirror"),
        ("grid-wrap", "wrap"),
    ],
)
def test_other_libraries_mode_names_are_refused_with_texlib_name(alias, hint):
    with pytest.raises(ValueError, match=f"use {hint}"):
        filters.gaussian(_img((4, 4)), 1.0, mode=alias)


def test_mode_accepts_border_enum():
    img = _img((9, 8))
    assert_array_equal(
        filters.box(img, 3, mode=filters.Border.WRAP), filters.box(img, 3, mode="wrap")
    )


# ---- each filter against scipy, every mode ---------------------------------------------------


@pytest.mark.parametrize("mode", MODES)
@pytest.mark.parametrize("shape", SHAPES)
@pytest.mark.parametrize("sigma", [0.1, 1.5, (0.7, 3.0), 40.0])
def test_gaussian_matches_scipy(mode, shape, sigma):
    img = _img(shape)
    got = filters.gaussian(img, sigma, mode=mode, cval=CVAL)
    assert got.dtype == np.float32 and got.shape == shape
    want = ndi.gaussian_filter(img.astype(np.float64), sigma, mode=mode, cval=CVAL)
    assert_allclose(got, want, rtol=0, atol=ATOL["gaussian"])


@pytest.mark.parametrize("mode", MODES)
@pytest.mark.parametrize("truncate", [1.0, 2.5])
def test_gaussian_truncate_matches_scipy(mode, truncate):
    img = _img((20, 23))
    got = filters.gaussian(img, 2.0, mode=mode, truncate=truncate, cval=CVAL)
    want = ndi.gaussian_filter(img.astype(np.float64), 2.0, mode=mode, truncate=truncate, cval=CVAL)
    assert_allclose(got, want, rtol=0, atol=ATOL["gaussian"])


@pytest.mark.parametrize("mode", MODES)
@pytest.mark.parametrize("shape", SHAPES)
@pytest.mark.parametrize("size", [1, 2, 5, (3, 8), 25])
def test_box_matches_scipy_uniform_filter(mode, shape, size):
    img = _img(shape, seed=1)
    got = filters.box(img, size, mode=mode, cval=CVAL)
    want = ndi.uniform_filter(img.astype(np.float64), size, mode=mode, cval=CVAL)
    assert_allclose(got, want, rtol=0, atol=ATOL["box"])


@pytest.mark.parametrize("mode", MODES)
@pytest.mark.parametrize("shape", SHAPES)
@pytest.mark.parametrize("axis", [0, 1, -1, None])
def test_sobel_matches_scipy(mode, shape, axis):
    img = _img(shape, seed=2)
    got = filters.sobel(img, axis=axis, mode=mode, cval=CVAL)
    want = _sobel_ref(img, axis, mode, CVAL)
    assert got.dtype == np.float32
    assert_allclose(got, want, rtol=0, atol=ATOL["sobel"])


@pytest.mark.parametrize("mode", MODES)
@pytest.mark.parametrize("shape", SHAPES)
def test_laplacian_matches_scipy(mode, shape):
    img = _img(shape, seed=3)
    got = filters.laplacian(img, mode=mode, cval=CVAL)
    want = ndi.laplace(img.astype(np.float64), mode=mode, cval=CVAL)
    assert_allclose(got, want, rtol=0, atol=ATOL["laplace"])


@pytest.mark.parametrize("mode", MODES)
@pytest.mark.parametrize("shape", SHAPES)
@pytest.mark.parametrize("size", [1, 2, 3, 4, 7, (3, 5)])
def test_median_equals_scipy(mode, shape, size):
    img = _img(shape, seed=4)
    got = filters.median(img, size, mode=mode, cval=CVAL)
    assert_array_equal(got, ndi.median_filter(img, size, mode=mode, cval=CVAL))


def test_sobel_scale_and_border_values_as_scipy():
    ramp = np.tile(np.arange(5, dtype=np.float32), (3, 1))
    assert_array_equal(filters.sobel(ramp, axis=1)[1], [4, 8, 8, 8, 4])  # reflect: column 0 is 4
    assert_array_equal(filters.sobel(ramp, axis=1, mode="mirror")[1], [0, 8, 8, 8, 0])


@pytest.mark.parametrize("mode", MODES)
def test_sharpen_is_unsharp_mask(mode):
    img = _img((21, 17), seed=5)
    got = filters.sharpen(img, 1.5, 0.8, mode=mode, cval=CVAL)
    x = img.astype(np.float64)
    want = x + 0.8 * (x - ndi.gaussian_filter(x, 1.5, mode=mode, cval=CVAL))
    assert_allclose(got, want, rtol=0, atol=3e-6)


# ---- dtypes, channels, views -------------------------------------------------------------------


def test_float64_is_filtered_in_double():
    img = _img((30, 31), dtype=np.float64)
    for mode in MODES:
        got = filters.gaussian(img, 2.5, mode=mode, cval=CVAL)
        assert got.dtype == np.float64
        want = ndi.gaussian_filter(img, 2.5, mode=mode, cval=CVAL)
        assert_allclose(got, want, rtol=0, atol=ATOL_F64)
    assert_allclose(filters.sobel(img), _sobel_ref(img, None, "reflect"), rtol=0, atol=ATOL_F64)
    assert_array_equal(filters.median(img, 3), ndi.median_filter(img, 3))


@pytest.mark.parametrize("dtype", [np.uint8, np.uint16])
def test_integer_images_round_to_nearest_and_clamp(dtype):
    top = np.iinfo(dtype).max
    img = (np.random.default_rng(6).random((25, 26)) * top).astype(dtype)
    got = filters.gaussian(img, 1.7)
    assert got.dtype == dtype
    want = np.rint(ndi.gaussian_filter(img.astype(np.float64), 1.7))
    # float32 arithmetic can land on the other side of a .5 tie in rare pixels
    assert np.abs(got.astype(np.int64) - want).max() <= 1
    assert np.mean(got == want) > 0.99
    sharp = filters.sharpen(img, 2.0, 3.0)
    assert sharp.dtype == dtype and sharp.min() == 0 and sharp.max() == top  # clamped
    edges = filters.sobel(img, axis=0)
    assert edges.dtype == np.float32 and edges.min() < 0  # signed, in the input's units
    rel = np.abs(edges - ndi.sobel(img.astype(np.float64), 0)).max() / (8.0 * top)
    assert rel < 1e-6
    assert_array_equal(filters.median(img, 3), ndi.median_filter(img, 3))


def test_box_rounds_where_scipy_truncates():
    img = np.array([[0, 0, 2, 0, 0]], np.uint8)
    assert_array_equal(filters.box(img, (1, 3)), [[0, 1, 1, 1, 0]])
    assert_array_equal(ndi.uniform_filter(img, (1, 3)), [[0, 0, 0, 0, 0]])


def test_channels_are_filtered_independently():
    img = _img((19, 23, 3), seed=7)
    got = filters.gaussian(img, 2.0, mode="wrap")
    assert got.shape == img.shape and got.flags.c_contiguous
    want = ref.per_channel(ndi.gaussian_filter, img, 2.0, mode="wrap")
    assert_allclose(got, want, rtol=0, atol=ATOL["gaussian"])
    assert_array_equal(filters.median(img, 3), ref.per_channel(ndi.median_filter, img, 3))
    assert_allclose(
        filters.sobel(img), _sobel_ref(img, None, "reflect"), rtol=0, atol=ATOL["sobel"]
    )


def test_non_contiguous_views():
    base = _img((40, 60, 3), seed=8)
    for view in (base[::2, ::-3, 1], base[..., 0].T, base[5:30, 7:50:2]):
        got = filters.box(view, 3, mode="mirror")
        want = ref.per_channel(ndi.uniform_filter, view, 3, mode="mirror")
        assert_allclose(got, want, rtol=0, atol=ATOL["box"])


# ---- hard cases ---------------------------------------------------------------------------------


_SCIPY = {"gaussian": ndi.gaussian_filter, "box": ndi.uniform_filter, "median": ndi.median_filter}


@pytest.mark.parametrize("mode", MODES)
@pytest.mark.parametrize(
    ("shape", "name", "arg"),
    [
        ((3, 3), "gaussian", 5.0),
        ((1, 2), "box", 7),
        ((1, 1), "gaussian", 30.0),
        ((2, 5), "median", 7),
    ],
)
def test_radius_larger_than_the_image(mode, shape, name, arg):
    """sigma 5 on 3x3 (radius 20), box 7 on 1x2, ...: scipy handles every mode, so do we."""
    img = _img(shape, seed=13)
    got = getattr(filters, name)(img, arg, mode=mode, cval=CVAL)
    want = _SCIPY[name](img.astype(np.float64), arg, mode=mode, cval=CVAL)
    assert_allclose(got, want, rtol=0, atol=ATOL["gaussian"])


@pytest.mark.parametrize("mode", MODES)
def test_folded_weights_match_an_unfolded_reference(mode):
    """A 161-tap blur on 9 rows, against scipy's two passes written with np.pad."""
    img = _img((9, 12), seed=9)
    w, r = filters.gaussian_weights(20.0)
    want = ref.correlate_separable(img, w, r, w, r, mode, CVAL)
    assert_allclose(filters.gaussian(img, 20.0, mode=mode, cval=CVAL), want, rtol=0, atol=2e-6)


def test_sigma_point_one_is_the_identity():
    img = _img((7, 9))
    assert_array_equal(filters.gaussian(img, 0.1), img)
    assert_array_equal(filters.gaussian(img, (0.0, 0.0)), img)


def test_direct_fallback_equals_the_tiled_kernel():
    rt = runtime()
    img = _img((37, 70), seed=10)
    src = sources.source_of(rt, img, None, None, ((-6, 6), (-6, 6)), filters.Border.CONSTANT, 0.0)
    w, r = filters.gaussian_weights(1.5)
    for mode in filters.Border:
        tiled = image_filters._correlate(rt, src, w, r, w, r, mode, CVAL)
        direct = image_filters._correlate(rt, src, w, r, w, r, mode, CVAL, force_direct=True)
        assert_allclose(direct, tiled, rtol=0, atol=1e-6)


@pytest.mark.parametrize("mode", MODES)
def test_nan_pixels_spread_only_through_their_windows(mode):
    img = _img((24, 29), seed=11)
    img[5, 7] = img[20, 0] = np.nan
    nan = np.isnan(img)
    cases = [
        (filters.gaussian(img, 1.0, mode=mode), ((-4, 4), (-4, 4))),
        (filters.box(img, 4, mode=mode), ((-2, 1), (-2, 1))),
        (filters.median(img, 3, mode=mode), ((-1, 1), (-1, 1))),
        (filters.laplacian(img, mode=mode), None),
    ]
    for got, taps in cases:
        if taps is None:  # 5-point stencil
            want = np.zeros_like(nan)
            for dy, dx in [(0, 0), (1, 0), (-1, 0), (0, 1), (0, -1)]:
                want |= ref.reach(nan, ((dy, dy), (dx, dx)), mode)
        else:
            want = ref.reach(nan, taps, mode)
        assert_array_equal(np.isnan(got), want)
    # away from the NaNs gaussian still equals scipy
    g = filters.gaussian(img, 1.0, mode=mode)
    s = ndi.gaussian_filter(img.astype(np.float64), 1.0, mode=mode)
    assert_array_equal(np.isnan(g), np.isnan(s))
    assert_allclose(g[~np.isnan(g)], s[~np.isnan(s)], rtol=0, atol=ATOL["gaussian"])


def test_blur_keeps_the_mean_in_wrap_mode():
    img = _img((50, 64), seed=12)
    assert abs(float(filters.gaussian(img, 4.0, mode="wrap").mean()) - float(img.mean())) < 1e-6


# ---- fields ------------------------------------------------------------------------------------

_FILTERS = {
    "gaussian": lambda im, **k: filters.gaussian(im, 2.5, **k),
    "box": lambda im, **k: filters.box(im, 4, **k),
    "sobel": lambda im, **k: filters.sobel(im, **k),
    "median": lambda im, **k: filters.median(im, 3, **k),
    "sharpen": lambda im, **k: filters.sharpen(im, 1.0, 2.0, **k),
}


@pytest.mark.parametrize("name", list(_FILTERS))
@pytest.mark.parametrize("mode", MODES)
def test_field_region_equals_crop_of_whole(name, mode):
    fn = _FILTERS[name]
    field = tl.perlin(scale=5, seed=3)
    whole = fn(field, shape=(48, 64), mode=mode, cval=CVAL)
    assert_array_equal(whole, fn(field.render((48, 64)), mode=mode, cval=CVAL))
    tile = fn(field, shape=(12, 16), region=(0.75, 0.75, 1.0, 1.0), mode=mode, cval=CVAL)
    assert_array_equal(tile, whole[36:, 48:])
    inner = fn(field, shape=(12, 16), region=(0.25, 0.25, 0.5, 0.5), mode=mode, cval=CVAL)
    assert_array_equal(inner, whole[12:24, 16:32])


def test_field_with_multiple_channels():
    x, y = tl.coords()
    field = tl.stack(tl.perlin(scale=3, seed=1), x * y)
    got = filters.gaussian(field, 1.5, shape=(20, 24), region=(0.5, 0.0, 1.0, 0.5), mode="wrap")
    whole = filters.gaussian(field.render((40, 48)), 1.5, mode="wrap")
    assert got.shape == (20, 24, 2)
    assert_array_equal(got, whole[:20, 24:])


def test_tileable_field_blurred_in_wrap_mode_stays_tileable():
    field = tl.perlin(scale=4, seed=9, tileable=True)
    whole = filters.gaussian(field, 3.0, shape=(64, 64), mode="wrap")
    shifted = filters.gaussian(
        field, 3.0, shape=(64, 64), region=(0.5, 0.25, 1.5, 1.25), mode="wrap"
    )
    assert_array_equal(shifted, np.roll(whole, (-16, -32), axis=(0, 1)))
    # the same as rendering the periodic field over the enlarged region (up to float32
    # coordinate rounding beyond the unit square) and cropping
    r = 12
    big = field.render((64 + 2 * r, 64 + 2 * r), region=(-r / 64, -r / 64, 1 + r / 64, 1 + r / 64))
    direct = filters.gaussian(big, 3.0, mode="wrap")[r:-r, r:-r]
    assert_allclose(whole, direct, rtol=0, atol=1e-5)


def test_non_tileable_field_in_wrap_mode_is_periodic():
    field = tl.perlin(scale=3.5, seed=2)
    whole = filters.box(field, 5, shape=(32, 40), mode="wrap")
    left = filters.box(field, 5, shape=(32, 8), region=(-0.2, 0.0, 0.0, 1.0), mode="wrap")
    assert_array_equal(left, whole[:, 32:])


def test_field_with_huge_sigma():
    field = tl.value_noise(scale=6, seed=4)
    tile = filters.gaussian(field, 100.0, shape=(16, 16), region=(0.5, 0.5, 0.75, 0.75))
    whole = filters.gaussian(field.render((64, 64)), 100.0)
    assert_array_equal(tile, whole[32:48, 32:48])


def test_field_errors():
    field = tl.perlin(scale=4)
    with pytest.raises(TypeError, match="shape"):
        filters.gaussian(field, 1.0)
    with pytest.raises(TypeError, match="only when image is a Field"):
        filters.gaussian(_img((4, 4)), 1.0, shape=(4, 4))
    with pytest.raises(ValueError, match="pitch"):
        filters.gaussian(field, 1.0, shape=(100, 100), region=(0.0, 0.0, 0.3, 0.3))
    with pytest.raises(ValueError, match="pitch"):
        filters.gaussian(field, 1.0, shape=(10, 10), region=(0.013, 0.0, 0.113, 0.1))


# ---- argument errors and caching -----------------------------------------------------------------


@pytest.mark.parametrize(
    ("call", "exc", "match"),
    [
        (lambda: filters.gaussian(_img((4, 4)), -1.0), ValueError, "sigma"),
        (lambda: filters.gaussian(_img((4, 4)), (1.0, 2.0, 3.0)), ValueError, "sigma"),
        (lambda: filters.gaussian(_img((4, 4)), 1.0, truncate=0), ValueError, "truncate"),
        (lambda: filters.gaussian(_img((4, 4)), 1.0, mode="bogus"), ValueError, "mode"),
        (lambda: filters.gaussian(_img((4, 4)), 1.0, cval=np.nan), ValueError, "cval"),
        (lambda: filters.gaussian(np.zeros((4, 4), np.int32), 1.0), TypeError, "dtype"),
        (lambda: filters.gaussian(np.zeros(4, np.float32), 1.0), ValueError, "2-D"),
        (lambda: filters.gaussian(np.zeros((0, 4), np.float32), 1.0), ValueError, "empty"),
        (lambda: filters.gaussian("image", 1.0), TypeError, "numpy array"),
        (lambda: filters.box(_img((4, 4)), 0), ValueError, "size"),
        (lambda: filters.box(_img((4, 4)), 2.5), TypeError, "size"),
        (lambda: filters.median(_img((4, 4)), 8), ValueError, "size"),
        (lambda: filters.sobel(_img((4, 4)), axis=2), ValueError, "axis"),
        (lambda: filters.sharpen(_img((4, 4)), 1.0, np.inf), ValueError, "amount"),
    ],
)
def test_bad_arguments_name_the_parameter(call, exc, match):
    with pytest.raises(exc, match=match):
        call()


def test_kernels_are_built_and_retrieved_once():
    img = _img((16, 16))
    filters.gaussian(img, 1.0)
    filters.sobel(img)
    before = build_count()
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        for _ in range(3):
            filters.gaussian(img, 1.0, mode="wrap")
            filters.sobel(img)
    assert build_count() == before
