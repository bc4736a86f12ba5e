"""Resampling: resize vs OpenCV/scikit-image, mipmaps, bilinear lookup, planar mapping."""

from __future__ import annotations

import itertools

import numpy as np
import pyopencl as cl
import pytest
import skimage.transform as skt
from numpy.testing import assert_allclose, assert_array_equal
from reference import filters as ref

import texlib as tl
from texlib import filters, resample
from texlib._runtime.context import runtime
from texlib._runtime.device import simulate_device
from texlib._runtime.programs import build_program, inline_includes

# float32 kernels vs float64 formulas for values in [0, 1] (measured maxima: resize vs the
# float64 formula 1.2e-7, area 1.2e-7, lookup 3e-8).
ATOL = 3e-7
ATOL_F64 = 1e-12
MODES = filters.MODES
RESIZES = [
    ((64, 64), (32, 32)),
    ((64, 77), (128, 150)),
    ((13, 11), (5, 3)),
    ((100, 100), (37, 91)),
    ((20, 30), (20, 31)),
    ((300, 200), (701, 333)),
    ((9, 2), (3, 5)),
]


def _img(shape, seed=0, dtype=np.float32):
    return np.random.default_rng(seed).random(shape).astype(dtype)


def _cv2(image, shape, interpolation):
    """cv2.resize with ``interpolation`` "linear" or "area"; skips the test without OpenCV
    (opencv-python-headless is a test-only peer)."""
    cv2 = pytest.importorskip("cv2")
    flag = {"linear": cv2.INTER_LINEAR, "area": cv2.INTER_AREA}[interpolation]
    return cv2.resize(image, (shape[1], shape[0]), interpolation=flag)


# ---- resize ------------------------------------------------------------------------------------


@pytest.mark.parametrize(("src", "dst"), RESIZES)
def test_plain_bilinear_matches_skimage_and_the_formula(src, dst):
    img = _img(src)
    got = resample.resize_bilinear(img, dst, antialias=False)
    assert got.dtype == np.float32 and got.shape == dst
    sk = skt.resize(img.astype(np.float64), dst, order=1, anti_aliasing=False, mode="edge")
    assert_allclose(got, sk, rtol=0, atol=ATOL)
    assert_allclose(got, ref.linear_resize(img, dst), rtol=0, atol=ATOL)


@pytest.mark.parametrize(("src", "dst"), RESIZES)
def test_plain_bilinear_equals_cv2_bit_for_bit(src, dst):
    img = _img(src)
    assert_array_equal(
        resample.resize_bilinear(img, dst, antialias=False), _cv2(img, dst, "linear")
    )


@pytest.mark.parametrize(("src", "dst"), [((1, 7), (3, 20)), ((7, 1), (3, 5))])
def test_single_row_or_column_is_within_an_ulp_of_cv2(src, dst):
    """OpenCV takes another path for one input row or column (it rounds differently)."""
    img = _img(src)
    got = resample.resize_bilinear(img, dst, antialias=False)
    assert_allclose(got, _cv2(img, dst, "linear"), rtol=0, atol=1.2e-7)
    assert_allclose(got, ref.linear_resize(img, dst), rtol=0, atol=ATOL)


@pytest.mark.parametrize(
    ("src", "dst"), [(s, d) for s, d in RESIZES if d[0] <= s[0] and d[1] <= s[1]]
)
def test_antialiased_downscale_is_the_exact_area_average(src, dst):
    img = _img(src, seed=1)
    got = resample.resize_bilinear(img, dst)
    assert_allclose(got, ref.area_resize(img, dst), rtol=0, atol=ATOL)
    assert_allclose(got, _cv2(img, dst, "area"), rtol=0, atol=ATOL)
    sk = skt.resize_local_mean(img.astype(np.float64), dst)
    assert_allclose(got, sk, rtol=0, atol=ATOL)


def test_antialias_removes_aliasing():
    row = np.array([[1, 0, 0, 0] * 4], np.float32)
    assert_array_equal(resample.resize_bilinear(row, (1, 4)), [[0.25] * 4])
    assert_array_equal(resample.resize_bilinear(row, (1, 4), antialias=False), [[0.0] * 4])


def test_antialias_changes_nothing_on_upscale():
    img = _img((30, 20), seed=2)
    assert_array_equal(
        resample.resize_bilinear(img, (45, 61)),
        resample.resize_bilinear(img, (45, 61), antialias=False),
    )
    # mixed: rows shrink (area), columns grow (bilinear)
    got = resample.resize_bilinear(img, (7, 50))
    want = ref.area_matrix(30, 7) @ ref.linear_resize(img, (30, 50))
    assert_allclose(got, want, rtol=0, atol=ATOL)


@pytest.mark.parametrize("mode", MODES)
def test_resize_border_modes_follow_the_formula(mode):
    img = _img((9, 12), seed=3)
    got = resample.resize_bilinear(img, (20, 25), antialias=False, mode=mode, cval=0.3)
    assert_allclose(got, ref.linear_resize(img, (20, 25), mode, 0.3), rtol=0, atol=ATOL)


@pytest.mark.parametrize("mode", MODES)
@pytest.mark.parametrize("dst", [(90, 150), (50, 53), (37, 30)])
def test_wide_resize_strips_follow_the_formula(mode, dst):
    """At least 32 columns: on AVX-512 a 16-column strip whose taps lie in 32 consecutive
    pixels reads them with two vector loads and permutes; the others (wrapped or constant
    edges, shrinks by more than about 2: 70 -> 30) gather. Both give the formula."""
    img = _img((40, 70), seed=18)
    got = resample.resize_bilinear(img, dst, antialias=False, mode=mode, cval=0.3)
    assert_allclose(got, ref.linear_resize(img, dst, mode, 0.3), rtol=0, atol=ATOL)
    if mode == "nearest":
        assert_array_equal(got, _cv2(img, dst, "linear"))


def test_resize_same_size_is_the_identity():
    img = _img((17, 19))
    assert_array_equal(resample.resize_bilinear(img, (17, 19)), img)


def test_resize_dtypes_channels_views():
    img = _img((40, 50, 3), seed=4)
    got = resample.resize_bilinear(img, (23, 77), antialias=False)
    assert got.shape == (23, 77, 3) and got.flags.c_contiguous
    for k in range(3):
        assert_array_equal(
            got[..., k], resample.resize_bilinear(img[..., k], (23, 77), antialias=False)
        )
    assert_allclose(got, ref.linear_resize(img, (23, 77)), rtol=0, atol=ATOL)
    view = img[::2, ::-1, 1]
    assert_array_equal(
        resample.resize_bilinear(view, (9, 31)),
        resample.resize_bilinear(np.ascontiguousarray(view), (9, 31)),
    )
    d = img[..., 0].astype(np.float64)
    got64 = resample.resize_bilinear(d, (23, 77), antialias=False)
    assert got64.dtype == np.float64
    assert_allclose(got64, ref.linear_resize(d, (23, 77)), rtol=0, atol=ATOL_F64)
    u8 = (img[..., 0] * 255).astype(np.uint8)
    got8 = resample.resize_bilinear(u8, (23, 77), antialias=False)
    assert got8.dtype == np.uint8
    want8 = np.rint(ref.linear_resize(u8, (23, 77)))
    assert np.abs(got8 - want8).max() <= 1 and np.mean(got8 == want8) > 0.99  # float32 ties


def test_resize_channels_and_uint8_against_cv2():
    img = _img((40, 50, 3), seed=4)
    assert_array_equal(
        resample.resize_bilinear(img, (23, 77), antialias=False), _cv2(img, (23, 77), "linear")
    )
    u8 = (img[..., 0] * 255).astype(np.uint8)
    got8 = resample.resize_bilinear(u8, (23, 77), antialias=False)
    # OpenCV's uint8 path uses 11-bit fixed-point weights: within 1 of ours
    assert np.abs(got8.astype(int) - _cv2(u8, (23, 77), "linear")).max() <= 1


def test_resize_exact_2x_fast_path_equals_the_formula_and_cv2():
    img = _img((64, 96), seed=5)
    fast = resample.resize_bilinear(img, (32, 48), antialias=False)
    blocks = img.astype(np.float64).reshape(32, 2, 48, 2).mean(axis=(1, 3))
    assert_allclose(fast, blocks, rtol=0, atol=ATOL)
    assert_array_equal(fast, resample.resize_bilinear(img, (32, 48)))  # area: the same
    assert_array_equal(fast, _cv2(img, (32, 48), "linear"))
    assert_array_equal(fast, _cv2(img, (32, 48), "area"))


@pytest.mark.parametrize("width", [1, 4, 8])
def test_gpu_style_resize_code_paths(width):
    """What a GPU gets (narrow vectors, driver-chosen groups, a work-item per vector, no
    zero-copy outputs, no AVX-512 permutes) gives the same values as the PoCL layout."""
    img = _img((70, 134), seed=19)
    calls = [  # each returns a list of arrays
        lambda: [resample.resize_bilinear(img, (35, 67))],  # exact 2x
        lambda: [resample.resize_bilinear(img, (150, 301), antialias=False, mode="wrap")],
        lambda: [resample.resize_bilinear(img, (23, 50))],  # area tables
        lambda: resample.mipmaps(img),
    ]
    wants = [call() for call in calls]
    gpu = {"host_unified_memory": False, "grid_local_size": None, "points_local_size": None}
    with simulate_device(vector_width=width, **gpu):
        for call, want in zip(calls, wants, strict=True):
            for got, expected in zip(call(), want, strict=True):
                assert_array_equal(got, expected)


# ---- mipmaps -----------------------------------------------------------------------------------


@pytest.mark.parametrize("shape", [(64, 64), (37, 64), (5, 8), (1, 9), (9, 1), (6, 6, 3), (1, 1)])
def test_mipmaps_are_exact_area_averages_of_the_level_above(shape):
    img = _img(shape, seed=6)
    chain = resample.mipmaps(img)
    assert chain[0] is img
    assert chain[-1].shape[:2] == (1, 1)
    assert len(chain) == 1 + int(max(shape[:2])).bit_length() - 1
    for above, level in itertools.pairwise(chain):
        rows, cols = above.shape[:2]
        assert level.shape[:2] == (max(rows // 2, 1), max(cols // 2, 1))
        assert_allclose(level, ref.area_resize(above, level.shape[:2]), rtol=0, atol=ATOL)
    for above, level in itertools.pairwise(chain):
        cv = _cv2(above, level.shape[:2], "area").reshape(level.shape)
        assert_allclose(level, cv, rtol=0, atol=ATOL)


def test_mipmaps_host_levels_equal_the_device_kernel():
    """Small even levels are averaged on the host with the kernel's float operations."""
    img = _img((512, 256), seed=17)
    chain = resample.mipmaps(img)
    for above, level in itertools.pairwise(chain):
        assert_array_equal(level, resample.resize_bilinear(above, level.shape[:2]))


def test_mipmaps_of_a_tileable_image_stay_tileable():
    tile = tl.perlin(scale=4, seed=1, tileable=True).render((64, 64))
    chain = resample.mipmaps(tile)
    rolled = resample.mipmaps(np.roll(tile, (16, 32), axis=(0, 1)))
    for k, (a, b) in enumerate(zip(chain, rolled, strict=True)):
        if k <= 4:  # the shift is a whole number of level-k pixels
            assert_array_equal(b, np.roll(a, (16 >> k, 32 >> k), axis=(0, 1)))
    for mode in MODES:
        assert all(
            np.array_equal(a, b)
            for a, b in zip(chain, resample.mipmaps(tile, mode=mode), strict=True)
        )


def test_mipmaps_levels_and_integers():
    img = (_img((20, 12), seed=7) * 255).astype(np.uint8)
    chain = resample.mipmaps(img, levels=3)
    assert [m.shape for m in chain] == [(20, 12), (10, 6), (5, 3)]
    assert all(m.dtype == np.uint8 for m in chain)
    assert_array_equal(chain[1], np.rint(ref.area_resize(img, (10, 6))))
    assert_array_equal(chain[2], np.rint(ref.area_resize(chain[1], (5, 3))))
    with pytest.raises(ValueError, match="levels"):
        resample.mipmaps(img, levels=6)
    with pytest.raises(ValueError, match="mode"):
        resample.mipmaps(img, mode="periodic")


# ---- bilinear lookup ---------------------------------------------------------------------------


@pytest.mark.parametrize("mode", MODES)
def test_sample_bilinear_matches_the_lecture_formula(mode):
    img = _img((7, 9), seed=8)
    rng = np.random.default_rng(9)
    u, v = rng.uniform(-3, 3, 2000), rng.uniform(-3, 3, 2000)
    got = resample.sample_bilinear(img, u, v, mode=mode, cval=0.3)
    assert got.dtype == np.float32 and got.shape == (2000,)
    assert_allclose(got, ref.bilinear(img, u, v, mode, 0.3), rtol=0, atol=ATOL)


def test_sample_bilinear_at_pixel_centres_returns_the_pixels():
    img = _img((5, 6), seed=10)
    r, c = np.mgrid[0:5, 0:6]
    assert_array_equal(resample.sample_bilinear(img, (c + 0.5) / 6, (r + 0.5) / 5), img)


def test_sample_bilinear_channels_broadcasting_huge_and_nan():
    img = _img((8, 10, 3), seed=11)
    u = np.linspace(0, 1, 7)[None, :]
    v = np.linspace(0, 1, 4)[:, None]
    got = resample.sample_bilinear(img, u, v)
    assert got.shape == (4, 7, 3)
    assert_allclose(got, ref.bilinear(img, *np.broadcast_arrays(u, v), "wrap"), rtol=0, atol=ATOL)
    frac = np.random.default_rng(12).random(50)
    for mode in ("wrap", "reflect"):  # periods of 1 and 2 texture units
        far = resample.sample_bilinear(img[..., 0], frac + 1e6, frac - 3e5, mode=mode)
        near = resample.sample_bilinear(img[..., 0], frac, frac, mode=mode)
        assert_allclose(far, near, rtol=0, atol=1e-6)
    edge = resample.sample_bilinear(img[..., 0], [1e30, -1e30], [0.5, 0.5], mode="nearest")
    assert_array_equal(
        edge, resample.sample_bilinear(img[..., 0], [2.0, -1.0], [0.5, 0.5], mode="nearest")
    )
    nan = resample.sample_bilinear(img[..., 0], [np.nan, np.inf, 0.5], [0.5, 0.5, -np.inf])
    assert np.isnan(nan).all()
    assert resample.sample_bilinear(img, [], []).shape == (0, 3)


def _weight_matrix(n, m):
    """The (m, n) reference weights of one axis resized from n to m samples."""
    return ref.area_matrix(n, m) if m < n else ref.linear_resize(np.eye(n), (m, n))


NAN_RESIZES = [(64, 64, 32, 32), (64, 64, 48, 48), (64, 64, 21, 37), (64, 64, 128, 128)]
NAN_RESIZES += [(64, 64, 100, 90), (30, 20, 7, 50), (9, 12, 27, 4), (64, 64, 64, 64)]
NAN_RESIZES += [(7, 9, 5, 5), (8, 9, 3, 5), (39, 37, 11, 13)]


@pytest.mark.parametrize(("rows", "cols", "out_rows", "out_cols"), NAN_RESIZES)
@pytest.mark.parametrize("where", [(10, 20), (0, 0), (-1, -1), (31, 5)])
def test_a_nan_pixel_reaches_only_the_outputs_that_weigh_it(rows, cols, out_rows, out_cols, where):
    img = _img((rows, cols), seed=20)
    where = (where[0] % rows, where[1] % cols)
    img[where] = np.nan
    got = resample.resize_bilinear(img, (out_rows, out_cols))
    one_hot = np.zeros((rows, cols))
    one_hot[where] = 1.0
    weighs = _weight_matrix(rows, out_rows) @ one_hot @ _weight_matrix(cols, out_cols).T != 0
    assert_array_equal(np.isnan(got), weighs)
    finite = ~weighs
    want = (
        _weight_matrix(rows, out_rows)
        @ np.nan_to_num(img.astype(np.float64))
        @ (_weight_matrix(cols, out_cols).T)
    )
    assert_allclose(got[finite], want[finite], rtol=0, atol=ATOL)


@pytest.mark.parametrize("mode", ["wrap", "reflect", "nearest", "constant"])
def test_a_nan_texel_stays_in_its_pixel_at_pixel_centres(mode):
    img = _img((16, 12), seed=21)
    img[5, 7] = np.nan
    r, c = np.mgrid[0:16, 0:12]
    got = resample.sample_bilinear(img, (c + 0.5) / 12, (r + 0.5) / 16, mode=mode)
    assert_array_equal(np.isnan(got), np.isnan(img))
    rendered = tl.texture(img, mode=mode).render(img.shape)
    assert_array_equal(np.isnan(rendered), np.isnan(img))
    # halfway between texels both neighbours weigh 1/2 and the NaN spreads to them
    half = resample.sample_bilinear(img, (c + 1.0) / 12, (r + 0.5) / 16, mode=mode)
    assert np.isnan(half[5, 6]) and np.isnan(half[5, 7]) and np.isnan(half).sum() == 2


def test_bilinear_device_function_is_reusable_from_a_vector_program():
    """tl_bilinear_v from another program (as the texture field node will call it)."""
    queue = runtime().queue
    source = inline_includes(
        """
        #define TL_W 4
        #define TL_REAL_DOUBLE 0
        #define TL_COORD_DOUBLE 1
        #define TL_FAST 0
        #define TL_BILINEAR_DEVICE_ONLY
        #include "resample/bilinear.cl"
        __kernel void probe(__global float *out, __global const float *img,
                            __global const double *u, __global const double *v)
        {
            const int i = get_global_id(0) * TL_W;
            const realv r = tl_bilinear_v(img, 7, 9, 9, 1, vload4(0, u + i), vload4(0, v + i),
                                          TL_BORDER_WRAP, 0.0f);
            vstore4(r, 0, out + i);
        }
        """,
        "<test>",
    )
    (kernel,) = build_program(queue.context, source, origin="<test>")
    img = _img((7, 9), seed=13)
    rng = np.random.default_rng(14)
    u, v = rng.uniform(-2, 2, 64), rng.uniform(-2, 2, 64)
    out = np.empty(64, np.float32)
    mf = cl.mem_flags
    bufs = [
        cl.Buffer(queue.context, mf.READ_ONLY | mf.COPY_HOST_PTR, hostbuf=a) for a in (img, u, v)
    ]
    out_buf = cl.Buffer(queue.context, mf.WRITE_ONLY, out.nbytes)
    assert kernel.function_name == "probe"
    kernel(queue, (16,), None, out_buf, *bufs)
    cl.enqueue_copy(queue, out, out_buf)
    assert_allclose(out, ref.bilinear(img, u, v, "wrap"), rtol=0, atol=ATOL)


# ---- planar mapping ------------------------------------------------------------------------------


def test_planar_uv_is_the_lecture_formula():
    pts = np.random.default_rng(15).uniform(-5, 5, (10, 2))
    u, v = resample.planar_uv(pts, (-5, -2, 5, 8), uv=(0.2, 0.0, 0.6, 2.0))
    assert_allclose(u, 0.2 + (pts[:, 0] + 5) / 10 * 0.4)
    assert_allclose(v, 0.0 + (pts[:, 1] + 2) / 10 * 2.0)
    u, v = resample.planar_uv([[0.0, 0.0], [10.0, 10.0]], (10, 10, 0, 0))  # reversed: flipped
    assert u.tolist() == [1.0, 0.0] and v.tolist() == [1.0, 0.0]
    with pytest.raises(ValueError, match="bounds"):
        resample.planar_uv(pts, (0, 0, 0, 1))
    with pytest.raises(ValueError, match="points"):
        resample.planar_uv(np.zeros((3, 3)), (0, 0, 1, 1))
    with pytest.raises(TypeError, match="bounds"):
        resample.planar_uv(pts, (0, 1))


def test_planar_uv_then_sample():
    """A 16 x 16-unit plane textured by a 16 x 16 image: point (2.5, 3.5) is pixel (3, 2)."""
    img = _img((16, 16), seed=16)
    u, v = resample.planar_uv([[2.5, 3.5]], (0, 0, 16, 16))
    assert_array_equal(resample.sample_bilinear(img, u, v), [img[3, 2]])


# ---- errors ------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("call", "exc", "match"),
    [
        (lambda: resample.resize_bilinear(_img((4, 4)), (0, 4)), ValueError, "shape"),
        (lambda: resample.resize_bilinear(_img((4, 4)), (4,)), TypeError, "shape"),
        (
            lambda: resample.resize_bilinear(_img((4, 4)), (2, 2), antialias=1),
            TypeError,
            "antialias",
        ),
        (
            lambda: resample.resize_bilinear(_img((4, 4)), (2, 2), mode="edge"),
            ValueError,
            "nearest",
        ),
        (lambda: resample.resize_bilinear(np.zeros((4, 4), np.int16), (2, 2)), TypeError, "dtype"),
        (
            lambda: resample.sample_bilinear(_img((4, 4)), [0.1], [0.1], cval=np.inf),
            ValueError,
            "cval",
        ),
        (lambda: resample.mipmaps(_img((4, 4)), levels=0), ValueError, "levels"),
    ],
)
def test_bad_arguments_name_the_parameter(call, exc, match):
    with pytest.raises(exc, match=match):
        call()
