"""Raster fills against scikit-image, the float64 reference, and the lecture notes' hard cases."""

from __future__ import annotations

import numpy as np
import pytest
from numpy.testing import assert_allclose, assert_array_equal
from reference import raster as ref
from skimage.draw import polygon as sk_polygon
from skimage.segmentation import flood_fill

from texlib._runtime.device import simulate_device
from texlib.raster import fill_polygon, fill_triangles, seed_fill

# Coverage (float32) against the float64 exact-area reference: the measured maximum over the
# random polygons below is 3.6e-8 (float32 rounding of values <= 1); 1e-6 leaves headroom.
ATOL_COVER = 1e-6
# Sum of the coverage against the polygon's area: the project's bound (measured < 1e-6).
RTOL_AREA = 1e-4
# Gouraud values (float32) against the float64 barycentric reference, values in [0, 1]:
# measured 6e-8.
ATOL_GOURAUD = 1e-6


def _random_polygon(rng, n, lo, hi):
    return rng.uniform(lo, hi, (n, 2))


def _radial_polygon(rng, n, centre, r_lo, r_hi):
    """A simple (star-shaped) polygon: vertices at sorted angles and random radii."""
    t = np.sort(rng.uniform(0, 2 * np.pi, n))
    r = rng.uniform(r_lo, r_hi, n)
    return np.stack([centre[0] + r * np.cos(t), centre[1] + r * np.sin(t)], axis=1)


def _shoelace(p):
    x, y = p[:, 0], p[:, 1]
    return 0.5 * abs(np.dot(x, np.roll(y, -1)) - np.dot(np.roll(x, -1), y))


def _skimage_mask(shape, p):
    """skimage's closed, integer-centre, even-odd fill of ``p`` shifted by half a pixel."""
    mask = np.zeros(shape, bool)
    rr, cc = sk_polygon(p[:, 1] - 0.5, p[:, 0] - 0.5, shape)
    mask[rr, cc] = True
    return mask


def _jittered_mesh(rng, n_cells, size, jitter):
    """Triangles tiling [0, size]^2: a grid with jittered interior vertices, two triangles
    per cell. Returns (vertices, triangles)."""
    g = np.linspace(0.0, size, n_cells + 1)
    vx, vy = np.meshgrid(g, g)
    v = np.stack([vx.ravel(), vy.ravel()], axis=1)
    inner = (vx.ravel() > 0) & (vx.ravel() < size) & (vy.ravel() > 0) & (vy.ravel() < size)
    v[inner] += rng.uniform(-jitter, jitter, (int(inner.sum()), 2))
    tris = []
    m = n_cells + 1
    for i in range(n_cells):
        for j in range(n_cells):
            a, b, c, d = i * m + j, i * m + j + 1, (i + 1) * m + j, (i + 1) * m + j + 1
            tris += [(a, b, d), (a, d, c)] if (i + j) % 2 else [(a, b, c), (b, d, c)]
    return v, np.array(tris)


def _spiral(n):
    """A spiral corridor (0) between walls (1), one pixel wide, entered at (1, 1): walls on
    the even rings, each odd ring blocked below its top-left corner and opened into the
    next one just past the block, so the path runs around every ring in turn."""
    img = np.zeros((n, n), np.uint8)
    for k in range(0, n // 2, 2):
        img[k, k : n - k] = img[n - 1 - k, k : n - k] = 1
        img[k : n - k, k] = img[k : n - k, n - 1 - k] = 1
    for k in range(1, n // 2 - 2, 2):
        if k + 2 < n - 2 - k:
            img[k + 1, k] = 1  # block the ring
            img[k + 2, k + 1] = 0  # door to the next ring
    return img


# ---------------------------------------------------------------------------------------------
# Binary polygon fill


@pytest.mark.parametrize("seed", range(6))
def test_binary_matches_skimage_shifted_by_half_a_pixel(seed):
    rng = np.random.default_rng(seed)
    shape = (37, 53)
    for n in (3, 5, 9, 17):
        p = _random_polygon(rng, n, -4.0, 57.0)
        got = fill_polygon(shape, p, rule="evenodd")
        assert got.dtype == np.float32 and got.shape == shape
        assert_array_equal(got.astype(bool), _skimage_mask(shape, p))


@pytest.mark.parametrize("rule", ["nonzero", "evenodd"])
@pytest.mark.parametrize("seed", range(4))
def test_binary_matches_reference_winding(rule, seed):
    rng = np.random.default_rng(100 + seed)
    shape = (41, 29)
    contours = [_random_polygon(rng, int(rng.integers(3, 12)), -3, 45) for _ in range(3)]
    got = fill_polygon(shape, contours, rule=rule, value=2.5)
    want = ref.polygon_mask(shape, contours, rule)
    assert_array_equal(got, np.where(want, 2.5, 0.0).astype(np.float32))


@pytest.mark.parametrize(("x0", "y0", "x1", "y1"), [(1, 1, 4, 4), (0, 0, 7, 3), (2, 5, 3, 6)])
def test_integer_vertex_squares_area_equals_pixel_count(x0, y0, x1, y1):
    p = np.array([(x0, y0), (x1, y0), (x1, y1), (x0, y1)], float)
    mask = fill_polygon((8, 8), p)
    assert mask.sum() == (x1 - x0) * (y1 - y0)
    assert_array_equal(mask[y0:y1, x0:x1], 1)
    assert_array_equal(fill_polygon((8, 8), p, antialias=True), mask)  # coverage is 0 or 1


def test_half_integer_vertices_follow_the_top_left_rule():
    # every centre on the boundary: top and left edges are in, bottom and right edges out
    p = np.array([(1.5, 1.5), (4.5, 1.5), (4.5, 4.5), (1.5, 4.5)])
    want = np.zeros((8, 8), np.float32)
    want[1:4, 1:4] = 1
    for q in (p, p[::-1]):
        assert_array_equal(fill_polygon((8, 8), q), want)
    cover = fill_polygon((8, 8), p, antialias=True)
    assert_allclose(cover[2:4, 2:4], 1.0)
    assert_allclose(cover[1, 2:4], 0.5)
    assert_allclose(cover[1, 1], 0.25)
    assert_allclose(cover.sum(), 9.0, rtol=1e-7)


@pytest.mark.parametrize(
    "p",
    [
        [(1, 1), (6, 6), (1, 1)],  # zero area, there and back
        [(1, 1), (3, 3), (6, 6)],  # collinear
        [(2.5, 2.5), (2.5, 2.5), (2.5, 2.5), (2.5, 2.5)],  # one repeated vertex
        [(1, 2.5), (6, 2.5), (3, 2.5)],  # horizontal, through pixel centres
        [(3.5, 0), (3.5, 7), (3.5, 3)],  # vertical, through pixel centres
    ],
    ids=["there_and_back", "collinear", "repeated", "horizontal", "vertical"],
)
@pytest.mark.parametrize("rule", ["nonzero", "evenodd"])
def test_zero_area_collinear_repeated_vertices_fill_nothing(p, rule):
    p = np.array(p, float)
    assert fill_polygon((8, 8), p, rule=rule).sum() == 0
    assert np.abs(fill_polygon((8, 8), p, rule=rule, antialias=True)).max() < 1e-7


def test_repeated_vertices_do_not_change_the_fill():
    p = np.array([(1.2, 1.1), (6.3, 2.2), (5.1, 6.7), (1.4, 5.5)])
    q = np.repeat(p, 3, axis=0)
    assert_array_equal(fill_polygon((8, 8), q), fill_polygon((8, 8), p))
    assert_allclose(
        fill_polygon((8, 8), q, antialias=True), fill_polygon((8, 8), p, antialias=True), atol=1e-7
    )


@pytest.mark.parametrize(
    ("p", "area"),
    [
        ([(2, 0), (2.4, 0), (2.4, 8), (2, 8)], 3.2),  # vertical, 0.4 px wide
        ([(1, 2.1), (6, 2.1), (6, 2.4), (1, 2.4)], 1.5),  # horizontal, 0.3 px high
        ([(0.5, 0.5), (7.5, 7.3), (7.5, 7.5)], 0.5 * 7 * 0.2),  # diagonal needle
        ([(3.01, 1), (3.02, 1), (3.02, 7), (3.01, 7)], 0.06),  # 0.01 px, inside one column
    ],
    ids=["vertical", "horizontal", "needle", "hair"],
)
def test_slivers_thinner_than_a_pixel(p, area):
    p = np.array(p, float)
    shape = (8, 8)
    assert_array_equal(fill_polygon(shape, p).astype(bool), ref.polygon_mask(shape, [p]))
    cover = fill_polygon(shape, p, antialias=True)
    assert_allclose(cover.sum(), area, rtol=RTOL_AREA)
    assert_allclose(cover, ref.coverage_exact(shape, [p]), atol=ATOL_COVER)


def test_vertical_sliver_drops_out_in_binary_mode():
    p = np.array([(2, 0), (2.4, 0), (2.4, 8), (2, 8)])  # no centre inside: drop-out
    assert fill_polygon((8, 8), p).sum() == 0


def _pentagram(centre, radius):
    t = -np.pi / 2 + np.arange(5) * 4 * np.pi / 5
    return np.stack([centre[0] + radius * np.cos(t), centre[1] + radius * np.sin(t)], axis=1)


@pytest.mark.parametrize("rule", ["nonzero", "evenodd"])
def test_pentagram_under_both_rules(rule):
    shape = (40, 40)
    p = _pentagram((20.0, 20.3), 18.0)
    mask = fill_polygon(shape, p, rule=rule)
    assert_array_equal(mask.astype(bool), ref.polygon_mask(shape, [p], rule))
    assert mask[20, 20] == (1 if rule == "nonzero" else 0)  # the centre pentagon
    cover = fill_polygon(shape, p, rule=rule, antialias=True)
    want = ref.coverage_exact(shape, [p], rule)
    assert_allclose(cover, want, atol=ATOL_COVER)
    assert cover[20, 20] == (1 if rule == "nonzero" else 0)


@pytest.mark.parametrize("rule", ["nonzero", "evenodd"])
def test_bowtie_under_both_rules(rule):
    shape = (20, 30)
    p = np.array([(2.3, 2.2), (27.1, 17.6), (27.4, 2.9), (2.2, 17.1)])  # lobes of +-1
    assert_array_equal(
        fill_polygon(shape, p, rule=rule).astype(bool), ref.polygon_mask(shape, [p], rule)
    )
    cover = fill_polygon(shape, p, rule=rule, antialias=True)
    assert_allclose(cover, ref.coverage_exact(shape, [p], rule), atol=ATOL_COVER)
    # both lobes count under both rules: the area is not the (cancelling) signed area
    lobes = ref.filled_trapezoids([p], rule)
    area = np.abs(ref.clip_area(lobes, np.tile([-1e9, -1e9, 1e9, 1e9], (len(lobes), 1)))).sum()
    assert_allclose(cover.sum(), area, rtol=RTOL_AREA)


def test_vertices_far_outside_the_canvas():
    shape = (30, 40)
    p = np.array([(-500.3, -20.7), (35.2, -800.1), (900.6, 25.3), (12.3, 1200.9)])
    assert_array_equal(fill_polygon(shape, p).astype(bool), ref.polygon_mask(shape, [p]))
    cover = fill_polygon(shape, p, antialias=True)
    assert_allclose(cover, ref.coverage_exact(shape, [p]), atol=ATOL_COVER)
    # a polygon entirely off the canvas fills nothing
    assert fill_polygon(shape, p + np.array([5000, 0])).sum() == 0
    assert fill_polygon(shape, p + np.array([0, -5000]), antialias=True).sum() == 0


def test_vertices_at_plus_minus_1e7():
    shape = (24, 32)
    big = np.array([(-1e7, -1e7), (1e7, -1e7), (1e7, 1e7), (-1e7, 1e7)])
    assert_array_equal(fill_polygon(shape, big), 1)
    assert_allclose(fill_polygon(shape, big, antialias=True), 1, atol=1e-7)
    # a wedge whose edges cross the canvas from +-1e7
    p = np.array([(-1e7, -1e7 + 3.3), (1e7, 1e7 + 7.1), (1e7, -1e7)])
    assert_array_equal(fill_polygon(shape, p).astype(bool), ref.polygon_mask(shape, [p]))
    cover = fill_polygon(shape, p, antialias=True)
    assert_allclose(cover, ref.coverage_exact(shape, [p]), atol=1e-6)


@pytest.mark.parametrize("antialias", [False, True])
def test_orientation_and_start_vertex_invariance(antialias):
    rng = np.random.default_rng(7)
    shape = (33, 35)
    for _ in range(6):
        p = _random_polygon(rng, int(rng.integers(3, 10)), -2, 37)
        want = fill_polygon(shape, p, antialias=antialias)
        for q in (p[::-1], np.roll(p, 2, axis=0), np.roll(p[::-1], 1, axis=0)):
            assert_array_equal(fill_polygon(shape, q, antialias=antialias), want)


def test_integer_translation_shifts_the_mask_exactly():
    rng = np.random.default_rng(11)
    shape = (48, 48)
    for _ in range(5):
        p = np.round(_random_polygon(rng, 7, 2, 30) * 8) / 8  # on a 1/8 grid: exact shifts
        base = fill_polygon(shape, p)
        base_aa = fill_polygon(shape, p, antialias=True)
        for dx, dy in [(5, 0), (0, 9), (13, 7)]:
            moved = fill_polygon(shape, p + np.array([dx, dy]))
            assert_array_equal(moved[dy:, dx:], base[: shape[0] - dy, : shape[1] - dx])
            moved_aa = fill_polygon(shape, p + np.array([dx, dy]), antialias=True)
            assert_allclose(
                moved_aa[dy:, dx:], base_aa[: shape[0] - dy, : shape[1] - dx], atol=1e-7
            )


def test_shared_edges_partition_the_canvas():
    # polygons sharing edges (a jittered triangle mesh) own every pixel exactly once
    rng = np.random.default_rng(0)
    v, tris = _jittered_mesh(rng, 8, 64.0, 2.5)
    total = np.zeros((64, 64), np.float32)
    for t in tris:
        total += fill_polygon((64, 64), v[t])
    assert_array_equal(total, 1)
    # the same with integer and half-integer vertices: edges through pixel centres
    v2, tris2 = _jittered_mesh(rng, 8, 64.0, 0.0)
    v2 = np.round(v2 + rng.uniform(-3, 3, v2.shape) * (v2 % 64 != 0)) + 0.5 * (v2 % 64 != 0)
    total = np.zeros((64, 64), np.float32)
    for t in tris2:
        total += fill_polygon((64, 64), v2[t])
    assert_array_equal(total, 1)


def test_shared_diagonal_with_near_half_integer_vertices():
    # vertices a hair off pixel centres: the shared diagonal must leave no holes
    a, b = 0.49993896484375, 6.50006103515625
    quad = np.array([(a, a), (b, a), (b, b), (a, b)])
    t1, t2 = quad[[0, 1, 2]], quad[[0, 2, 3]]
    total = fill_polygon((8, 8), t1) + fill_polygon((8, 8), t2)
    assert_array_equal(total, fill_polygon((8, 8), quad))
    assert total.max() == 1


def test_many_triangles_in_one_call():
    rng = np.random.default_rng(5)
    shape = (96, 112)
    centres = rng.uniform(0, 112, (1500, 1, 2))
    tris = centres + rng.uniform(-6, 6, (1500, 3, 2))
    for rule in ("nonzero", "evenodd"):
        got = fill_polygon(shape, tris, rule=rule)
        assert_array_equal(got.astype(bool), ref.polygon_mask(shape, list(tris), rule))
    # as a list of arrays (ragged lengths too)
    mixed = [*list(tris[:20]), np.array([(3, 3), (40, 5), (50, 60), (10, 50)], float)]
    got = fill_polygon(shape, mixed)
    assert_array_equal(got.astype(bool), ref.polygon_mask(shape, mixed))


def test_holes_by_rule():
    outer = np.array([(2, 2), (30, 2), (30, 30), (2, 30)], float)
    inner = np.array([(10, 10), (20, 10), (20, 20), (10, 20)], float)
    shape = (32, 32)
    ring = fill_polygon(shape, [outer, inner[::-1]])  # nonzero: opposite orientation
    assert ring.sum() == 28 * 28 - 100
    assert fill_polygon(shape, [outer, inner], rule="evenodd").sum() == 28 * 28 - 100
    assert fill_polygon(shape, [outer, inner]).sum() == 28 * 28  # same orientation: no hole
    cover = fill_polygon(shape, [outer, inner[::-1]], antialias=True)
    assert_array_equal(cover, ring)


# ---------------------------------------------------------------------------------------------
# Anti-aliased (exact-area) fill


@pytest.mark.parametrize("rule", ["nonzero", "evenodd"])
@pytest.mark.parametrize("seed", range(5))
def test_coverage_matches_exact_area_reference(rule, seed):
    rng = np.random.default_rng(200 + seed)
    shape = (30, 42)
    contours = [_random_polygon(rng, int(rng.integers(3, 9)), -4, 46) for _ in range(2)]
    got = fill_polygon(shape, contours, rule=rule, antialias=True)
    assert got.dtype == np.float32
    assert got.min() >= 0 and got.max() <= 1
    assert_allclose(got, ref.coverage_exact(shape, contours, rule), atol=ATOL_COVER)


@pytest.mark.parametrize("seed", range(4))
def test_coverage_of_simple_polygons_matches_sutherland_hodgman(seed):
    rng = np.random.default_rng(300 + seed)
    shape = (36, 44)
    p = _radial_polygon(rng, int(rng.integers(3, 25)), (22.3, 17.9), 4, 21)
    got = fill_polygon(shape, p, antialias=True, value=1.0)
    assert_allclose(got, np.abs(ref.coverage_signed(shape, [p])), atol=ATOL_COVER)


@pytest.mark.parametrize("seed", range(4))
def test_coverage_sum_equals_area_clipped_to_canvas(seed):
    rng = np.random.default_rng(400 + seed)
    shape = (50, 60)
    p = _radial_polygon(rng, 40, rng.uniform(0, 60, 2), 5, 45)
    got = fill_polygon(shape, p, antialias=True)
    clipped = abs(ref.clip_area(p[None], np.array([[0, 0, shape[1], shape[0]]], float))[0])
    assert_allclose(got.sum(dtype=np.float64), clipped, rtol=RTOL_AREA)
    inside = _radial_polygon(rng, 30, (30, 25), 3, 20)
    assert_allclose(
        fill_polygon(shape, inside, antialias=True).sum(dtype=np.float64),
        _shoelace(inside),
        rtol=RTOL_AREA,
    )


def test_abutting_polygons_add_up_to_their_union():
    rng = np.random.default_rng(9)
    shape = (40, 40)
    p = _radial_polygon(rng, 12, (20, 20), 8, 18)
    a, b = p[:7], np.concatenate([p[6:], p[:1]])  # split along the chord p[0]-p[6]
    union = fill_polygon(shape, p, antialias=True)
    both = fill_polygon(shape, a, antialias=True) + fill_polygon(shape, b, antialias=True)
    assert_allclose(both, union, atol=ATOL_COVER)
    # a whole mesh: coverage sums to exactly one inside, no conflation seams
    v, tris = _jittered_mesh(rng, 6, 40.0, 2.0)
    total = np.zeros(shape)
    for t in tris:
        total += fill_polygon(shape, v[t], antialias=True)
    assert_allclose(total, 1.0, atol=1e-6)


def test_overlapping_identical_contours_count_once_under_nonzero():
    shape = (12, 12)
    sq = np.array([(1.3, 2.2), (9.6, 2.2), (9.6, 8.7), (1.3, 8.7)])
    one = fill_polygon(shape, sq, antialias=True)
    assert_array_equal(fill_polygon(shape, [sq, sq], antialias=True), one)
    assert_array_equal(fill_polygon(shape, [sq, sq, sq], antialias=True), one)
    assert fill_polygon(shape, [sq, sq], rule="evenodd", antialias=True).max() == 0
    # partly overlapping: nonzero gives the union's area, not the sum
    shifted = sq + np.array([2.5, 1.5])
    got = fill_polygon(shape, [sq, shifted], antialias=True)
    assert_allclose(got, ref.coverage_exact(shape, [sq, shifted]), atol=ATOL_COVER)
    assert got.max() <= 1


def test_coverage_does_not_depend_on_contour_order():
    rng = np.random.default_rng(12)
    contours = [_random_polygon(rng, 6, 0, 30) for _ in range(5)]
    want = fill_polygon((30, 30), contours, antialias=True)
    for perm in ([4, 3, 2, 1, 0], [2, 0, 4, 1, 3]):
        got = fill_polygon((30, 30), [contours[i] for i in perm], antialias=True)
        assert_array_equal(got, want)


def test_value_scales_and_channels():
    p = np.array([(1.5, 1.25), (6.2, 2.0), (4.0, 6.9)])
    cover = fill_polygon((8, 8), p, antialias=True)
    assert_allclose(fill_polygon((8, 8), p, antialias=True, value=3.0), 3 * cover, rtol=1e-6)
    rgb = fill_polygon((8, 8), p, antialias=True, value=(1.0, 0.5, 2.0))
    assert rgb.shape == (8, 8, 3)
    assert_allclose(rgb, cover[..., None] * np.array([1.0, 0.5, 2.0]), rtol=1e-6)
    mask = fill_polygon((8, 8), p)
    rgb = fill_polygon((8, 8), p, value=[0.25, 4.0])
    assert_array_equal(rgb, mask[..., None] * np.array([0.25, 4.0], np.float32))


def test_out_is_drawn_onto():
    p = np.array([(1.5, 1.25), (6.2, 2.0), (4.0, 6.9)])
    base = np.random.default_rng(1).uniform(0, 1, (8, 8)).astype(np.float32)
    mask = fill_polygon((8, 8), p).astype(bool)
    out = base.copy()
    assert fill_polygon((8, 8), p, value=5.0, out=out) is out
    assert_array_equal(out, np.where(mask, 5.0, base).astype(np.float32))
    cover = fill_polygon((8, 8), p, antialias=True)
    out = base.copy()
    fill_polygon((8, 8), p, value=5.0, antialias=True, out=out)
    assert_allclose(out, base * (1 - cover) + 5.0 * cover, rtol=1e-6)
    # a non-contiguous view
    big = np.zeros((8, 16), np.float32)
    fill_polygon((8, 8), p, out=big[:, ::2])
    assert_array_equal(big[:, ::2], mask)
    assert big[:, 1::2].max() == 0
    rgb = np.ones((8, 8, 2), np.float32)
    fill_polygon((8, 8), p, value=(2.0, 3.0), out=rgb)
    assert_array_equal(rgb[mask], np.tile([2.0, 3.0], (int(mask.sum()), 1)))
    assert_array_equal(rgb[~mask], 1)


def test_polygon_errors():
    sq = np.array([(1, 1), (4, 1), (4, 4)], float)
    with pytest.raises(ValueError, match="polygons must hold finite"):
        fill_polygon((8, 8), [(1, 1), (np.nan, 2), (3, 3)])
    with pytest.raises(ValueError, match=r"polygons\[1\] must hold finite"):
        fill_polygon((8, 8), [sq, np.array([(1, 1), (np.inf, 2), (3, 3), (4, 4)])])
    with pytest.raises(ValueError, match="at least 3 vertices"):
        fill_polygon((8, 8), [(1, 1), (2, 2)])
    with pytest.raises(ValueError, match=r"polygons\[0\] must have at least 3"):
        fill_polygon((8, 8), np.zeros((2, 2, 2)))
    with pytest.raises(ValueError, match=r"\(N, 2\)"):
        fill_polygon((8, 8), np.zeros((5, 3)))
    with pytest.raises(ValueError, match=r"\(N, 2\)"):
        fill_polygon((8, 8), np.zeros(6))
    with pytest.raises(ValueError, match="at least one contour"):
        fill_polygon((8, 8), [])
    with pytest.raises(TypeError, match="polygons"):
        fill_polygon((8, 8), "abc")
    with pytest.raises(ValueError, match=r"shape\[0\]"):
        fill_polygon((0, 8), sq)
    with pytest.raises(ValueError, match=r"shape\[1\]"):
        fill_polygon((8, 70000), sq)
    with pytest.raises(TypeError, match="shape"):
        fill_polygon(8, sq)
    with pytest.raises(TypeError, match="shape"):
        fill_polygon((8.0, 8), sq)
    with pytest.raises(ValueError, match="rule"):
        fill_polygon((8, 8), sq, rule="winding")
    with pytest.raises(TypeError, match="antialias"):
        fill_polygon((8, 8), sq, antialias=1)
    with pytest.raises(ValueError, match="value"):
        fill_polygon((8, 8), sq, value=np.nan)
    with pytest.raises(ValueError, match="value"):
        fill_polygon((8, 8), sq, value=[1.0, np.inf])
    with pytest.raises(TypeError, match="value"):
        fill_polygon((8, 8), sq, value="red")
    with pytest.raises(TypeError, match="out"):
        fill_polygon((8, 8), sq, out=np.zeros((8, 8)))
    with pytest.raises(ValueError, match="out"):
        fill_polygon((8, 8), sq, out=np.zeros((8, 9), np.float32))
    with pytest.raises(ValueError, match="out"):
        fill_polygon((8, 8), sq, value=(1, 2), out=np.zeros((8, 8), np.float32))


# ---------------------------------------------------------------------------------------------
# Gouraud triangles


@pytest.mark.parametrize("channels", [None, 1, 3, 4])
def test_triangles_match_barycentric_reference(channels):
    rng = np.random.default_rng(21 if channels is None else channels)
    shape = (45, 38)
    v = rng.uniform(-5, 45, (30, 2))
    tris = np.array([rng.choice(30, 3, replace=False) for _ in range(12)])
    vals = rng.uniform(0, 1, 30 if channels is None else (30, channels))
    got = fill_triangles(shape, v, tris, vals)
    want = ref.gouraud_triangles(shape, v, tris, vals)
    assert got.dtype == np.float32 and got.shape == want.shape
    assert_allclose(got, want, atol=ATOL_GOURAUD)


def test_triangle_ownership_follows_the_binary_fill():
    rng = np.random.default_rng(3)
    v, tris = _jittered_mesh(rng, 7, 56.0, 2.0)
    shape = (56, 56)
    # each triangle's own colour: the owner map, with no gaps and no double cover
    flat_v = v[tris].reshape(-1, 2)
    flat_t = np.arange(len(flat_v)).reshape(-1, 3)
    ids = np.repeat(np.arange(len(tris)) + 1.0, 3)
    owner = fill_triangles(shape, flat_v, flat_t, ids)
    assert_array_equal(owner, ref.owned_by_triangle(shape, v, tris) + 1)
    assert owner.min() == 1
    for t in range(0, len(tris), 9):
        assert_array_equal(owner == t + 1, fill_polygon(shape, v[tris[t]]).astype(bool))
    # shared vertices interpolate continuously across edges
    smooth = fill_triangles(shape, v, tris, v[:, 0] * 0.01 + v[:, 1] * 0.02)
    cy, cx = np.mgrid[0:56, 0:56] + 0.5
    assert_allclose(smooth, cx * 0.01 + cy * 0.02, atol=1e-5)


def test_overlapping_triangles_later_index_wins():
    v = np.array([(1, 1), (15, 2), (3, 14), (2, 2), (14, 3), (8, 15)], float)
    tris = np.array([(0, 1, 2), (3, 4, 5)])
    vals = np.array([1, 1, 1, 2, 2, 2], float)
    got = fill_triangles((16, 16), v, tris, vals)
    assert_allclose(got, ref.gouraud_triangles((16, 16), v, tris, vals), atol=ATOL_GOURAUD)
    flipped = fill_triangles((16, 16), v, tris[::-1], vals)
    assert_allclose(
        flipped, ref.gouraud_triangles((16, 16), v, tris[::-1], vals), atol=ATOL_GOURAUD
    )
    assert (got == 2).sum() > (flipped == 2).sum()


def test_triangles_far_outside_and_degenerate():
    shape = (20, 24)
    v = np.array([(-1e7, -3e6), (1e7, 10.3), (-2e6, 1e7), (5, 5), (10, 10), (15, 15)])
    tris = np.array([(0, 1, 2), (3, 4, 5)])  # a huge one and a collinear one
    vals = np.array([0.0, 1.0, 0.5, 9.0, 9.0, 9.0])
    got = fill_triangles(shape, v, tris, vals)
    assert_allclose(got, ref.gouraud_triangles(shape, v, tris, vals), atol=1e-5)
    assert (got == 9).sum() == 0
    assert fill_triangles(shape, v, np.zeros((0, 3), int), vals).max() == 0


def test_triangles_out_and_errors():
    v = np.array([(0, 0), (8, 0), (0, 8)], float)
    out = np.full((8, 8, 2), 7.0, np.float32)
    got = fill_triangles((8, 8), v, [(0, 1, 2)], [(1, 2), (1, 2), (1, 2)], out=out)
    assert got is out
    mask = fill_polygon((8, 8), v).astype(bool)
    assert_array_equal(out[mask], np.tile([1, 2], (int(mask.sum()), 1)))
    assert_array_equal(out[~mask], 7)
    with pytest.raises(ValueError, match="triangles must hold vertex indices in"):
        fill_triangles((8, 8), v, [(0, 1, 3)], [0, 0, 0])
    with pytest.raises(TypeError, match="triangles"):
        fill_triangles((8, 8), v, [(0.0, 1.0, 2.0)], [0, 0, 0])
    with pytest.raises(ValueError, match=r"\(T, 3\)"):
        fill_triangles((8, 8), v, [(0, 1)], [0, 0, 0])
    with pytest.raises(ValueError, match="1 to 4 channels"):
        fill_triangles((8, 8), v, [(0, 1, 2)], np.zeros((3, 5)))
    with pytest.raises(ValueError, match="values must have shape"):
        fill_triangles((8, 8), v, [(0, 1, 2)], [0, 0])
    with pytest.raises(ValueError, match="values must be finite"):
        fill_triangles((8, 8), v, [(0, 1, 2)], [0, np.nan, 0])
    with pytest.raises(ValueError, match="vertices must be finite"):
        fill_triangles((8, 8), [(0, 0), (np.inf, 0), (0, 8)], [(0, 1, 2)], [0, 0, 0])
    with pytest.raises(ValueError, match=r"vertices must be a \(V, 2\)"):
        fill_triangles((8, 8), np.zeros((3, 3)), [(0, 1, 2)], [0, 0, 0])
    with pytest.raises(ValueError, match="out"):
        fill_triangles((8, 8), v, [(0, 1, 2)], [0, 0, 0], out=np.zeros((8, 8, 1), np.float32))


# ---------------------------------------------------------------------------------------------
# Seed fill


@pytest.mark.parametrize("dtype", [np.uint8, np.int32, np.float32, np.float64])
@pytest.mark.parametrize("connectivity", [4, 8])
def test_interior_fill_matches_skimage_flood_fill(dtype, connectivity):
    rng = np.random.default_rng(int(np.dtype(dtype).itemsize) * connectivity)
    for _ in range(6):
        shape = tuple(int(s) for s in rng.integers(1, 48, 2))
        img = rng.integers(0, 4, shape).astype(dtype)
        seed = (int(rng.integers(shape[0])), int(rng.integers(shape[1])))
        for tol in (0, 1):
            got = seed_fill(img, seed, 9, connectivity=connectivity, tolerance=tol)
            want = flood_fill(img, seed, 9, connectivity=connectivity // 4, tolerance=tol)
            assert got.dtype == img.dtype
            assert_array_equal(got, want)


@pytest.mark.parametrize("connectivity", [4, 8])
def test_interior_fill_with_float_tolerance_matches_skimage(connectivity):
    rng = np.random.default_rng(connectivity)
    img = rng.uniform(0, 1, (60, 50)).astype(np.float32)
    for tol in (0.25, 0.5):
        got = seed_fill(img, (30, 20), -1.0, connectivity=connectivity, tolerance=tol)
        want = flood_fill(img, (30, 20), -1.0, connectivity=connectivity // 4, tolerance=tol)
        assert_array_equal(got, want)


@pytest.mark.parametrize("connectivity", [4, 8])
@pytest.mark.parametrize("channels", [None, 3])
def test_boundary_fill_matches_the_lecture_stack_algorithm(connectivity, channels):
    rng = np.random.default_rng(connectivity + (channels or 0))
    for _ in range(6):
        shape = tuple(int(s) for s in rng.integers(1, 32, 2))
        full = shape if channels is None else (*shape, channels)
        img = (rng.uniform(0, 1, full) < 0.35).astype(np.uint8) * 2
        if channels:
            img[..., 1] = (rng.uniform(0, 1, shape) < 0.9) * 2  # mostly boundary-like
        seed = (int(rng.integers(shape[0])), int(rng.integers(shape[1])))
        if np.all(img[seed] == 2):  # on the boundary: inside no region, refused
            with pytest.raises(ValueError, match="boundary pixel"):
                seed_fill(img, seed, 5, connectivity=connectivity, boundary=2)
            continue
        got = seed_fill(img, seed, 5, connectivity=connectivity, boundary=2)
        want = ref.seed_fill_stack(img, seed, 5, connectivity=connectivity, boundary=2)
        assert_array_equal(got, want)


def test_boundary_fill_refuses_a_seed_on_the_boundary():
    img = np.zeros((7, 7), np.float32)
    img[3, :] = 1.0  # a wall across the image
    with pytest.raises(ValueError, match=r"seed \(3, 2\) is a boundary pixel"):
        seed_fill(img, (3, 2), 5.0, boundary=1.0)
    img[3, 2] = 1.05  # within the tolerance of the boundary value: still boundary
    with pytest.raises(ValueError, match="boundary pixel"):
        seed_fill(img, (3, 2), 5.0, boundary=1.0, tolerance=0.1)
    # just outside the tolerance it is a gap in the wall, and the fill floods both sides
    got = seed_fill(img, (3, 2), 5.0, boundary=1.0, tolerance=0.01)
    assert (got[:3] == 5).all() and (got[4:] == 5).all() and got[3, 2] == 5
    rgb = np.zeros((5, 5, 3), np.uint8)
    rgb[2] = (9, 9, 9)
    with pytest.raises(ValueError, match="boundary pixel"):
        seed_fill(rgb, (2, 0), (1, 1, 1), boundary=(9, 9, 9))
    rgb[2, 0] = (9, 9, 8)  # one channel differs: not a boundary pixel
    assert (seed_fill(rgb, (2, 0), (1, 1, 1), boundary=(9, 9, 9))[0] == 1).all()
    # a seed that already has the fill value is filled from like any other
    img = np.zeros((4, 4), np.uint8)
    img[0, 0] = 5
    assert (seed_fill(img, (0, 0), 5, boundary=1) == 5).all()


def test_eight_connected_fill_leaks_through_a_diagonal_gap():
    # the lecture notes' warning (docs/lectures.md, Seed fill): a boundary that is 8-connected
    # but has a diagonal gap
    img = np.zeros((9, 9), np.uint8)
    ring = [
        (2, 2),
        (2, 3),
        (2, 4),
        (2, 5),
        (3, 6),
        (4, 6),
        (5, 6),
        (6, 5),
        (6, 4),
        (6, 3),
        (6, 2),
        (5, 2),
        (4, 2),
        (3, 2),
    ]  # corners (2,6), (6,6) missing: diagonal steps
    for r, c in ring:
        img[r, c] = 1
    inside = np.zeros_like(img, bool)
    inside[3:6, 3:6] = True
    inside[3:6, 3:6] &= img[3:6, 3:6] == 0
    four = seed_fill(img, (4, 4), 7, connectivity=4, boundary=1)
    eight = seed_fill(img, (4, 4), 7, connectivity=8, boundary=1)
    assert_array_equal(four == 7, inside)  # respected
    assert (eight == 7).sum() == (img == 0).sum()  # leaked out to the whole outside
    assert eight[0, 0] == 7 and four[0, 0] == 0
    # interior-defined: the same
    assert seed_fill(img, (4, 4), 7, connectivity=4)[0, 0] == 0
    assert seed_fill(img, (4, 4), 7, connectivity=8)[0, 0] == 7


def test_inner_boundaries_are_not_crossed():
    img = np.zeros((12, 12), np.uint8)
    img[0, :] = img[-1, :] = img[:, 0] = img[:, -1] = 1  # outer boundary
    img[4, 4:8] = img[7, 4:8] = img[4:8, 4] = img[4:8, 7] = 1  # inner boundary
    img[5:7, 5:7] = 3  # the island's inside
    got = seed_fill(img, (2, 2), 9, boundary=1)
    assert_array_equal(got[5:7, 5:7], 3)
    assert (got == 9).sum() == 10 * 10 - 12 - 4  # minus the island's ring and inside
    assert_array_equal(got, ref.seed_fill_stack(img, (2, 2), 9, boundary=1))


def test_multichannel_images_compare_whole_pixels():
    img = np.zeros((6, 6, 3), np.uint8)
    img[:, 3] = (0, 0, 1)  # differs from black in one channel only: a wall
    img[2, 1] = (0, 0, 0)
    got = seed_fill(img, (0, 0), (255, 0, 0))
    assert_array_equal(got[:, :3], np.broadcast_to([255, 0, 0], (6, 3, 3)))
    assert_array_equal(got[:, 3:], img[:, 3:])
    # transparent black is not opaque black
    rgba = np.zeros((4, 4, 4), np.float32)
    rgba[:, 2, 3] = 1.0
    got = seed_fill(rgba, (0, 0), 0.5)
    assert (got[:, :2] == 0.5).all() and (got[:, 2:, :3] == 0).all()
    with pytest.raises(ValueError, match="value"):
        seed_fill(img, (0, 0), (1, 2))


def test_nan_pixels_never_match():
    img = np.zeros((8, 8), np.float32)
    img[4, :] = np.nan
    got = seed_fill(img, (0, 0), 1.0)
    assert (got[:4] == 1).all() and np.isnan(got[4]).all() and (got[5:] == 0).all()
    assert_array_equal(got, flood_fill(img, (0, 0), 1.0, connectivity=1))
    # a NaN seed fills only itself
    nan_seed = seed_fill(img, (4, 3), 2.0, tolerance=1.0)
    assert nan_seed[4, 3] == 2 and np.isnan(np.delete(nan_seed[4], 3)).all()
    # a NaN pixel is no boundary either: the boundary fill passes through it
    img[4, 5:] = 7
    got = seed_fill(img, (0, 0), 1.0, boundary=7)
    assert (got[4, :5] == 1).all() and (got[7] == 1).all()


def test_tolerance_is_inclusive_and_seed_relative():
    ramp = np.tile(np.arange(64, dtype=np.uint8) * 2, (8, 1))
    got = seed_fill(ramp, (4, 10), 255, tolerance=2)  # values 18..22: 3 columns
    assert (got == 255).sum() == 3 * 8
    assert_array_equal(got, flood_fill(ramp, (4, 10), 255, connectivity=1, tolerance=2))
    got = seed_fill(ramp, (0, 0), 255, tolerance=4.5)  # 0, 2, 4
    assert (got == 255).sum() == 3 * 8


def test_seed_fill_spiral_1024():
    img = _spiral(1024)
    corridor = img == 0
    got = seed_fill(img, (1, 1), 2)
    assert_array_equal(got == 2, corridor)
    assert_array_equal(got, flood_fill(img, (1, 1), 2, connectivity=1))
    got = seed_fill(img, (1, 1), 2, boundary=1, connectivity=8)
    assert (got == 2).sum() == corridor.sum()


def test_seed_fill_small_and_odd_images():
    for shape in [(1, 1), (1, 17), (19, 1), (2, 2)]:
        img = np.zeros(shape, np.int16)
        assert_array_equal(seed_fill(img, (0, 0), -3), np.full(shape, -3, np.int16))
    img = np.array([[True, False], [False, True]])
    assert_array_equal(seed_fill(img, (0, 1), True), [[True, True], [False, True]])
    got = seed_fill(img, (0, 1), True, connectivity=8)
    assert got.dtype == np.bool_ and got.all()
    half = np.zeros((3, 3), np.float16)
    half[1] = 1
    got = seed_fill(half, (0, 0), 0.5)
    assert got.dtype == np.float16 and (got[0] == 0.5).all() and (got[2] == 0).all()
    big = np.array([[2**53, 2**53 + 2]], np.int64)
    assert_array_equal(seed_fill(big, (0, 0), 1), [[1, 2**53 + 2]])
    img = np.zeros((4, 4), np.uint8)
    seed_fill(img, (1, 1), 9)
    assert img.max() == 0  # the input is never modified


def test_seed_fill_errors():
    img = np.zeros((5, 6), np.uint8)
    with pytest.raises(ValueError, match=r"seed\[0\]"):
        seed_fill(img, (5, 0), 1)
    with pytest.raises(ValueError, match=r"seed\[1\]"):
        seed_fill(img, (0, -1), 1)
    with pytest.raises(TypeError, match="seed"):
        seed_fill(img, (0.5, 1), 1)
    with pytest.raises(TypeError, match="seed"):
        seed_fill(img, 3, 1)
    with pytest.raises(ValueError, match="connectivity"):
        seed_fill(img, (0, 0), 1, connectivity=6)
    with pytest.raises(ValueError, match="tolerance"):
        seed_fill(img, (0, 0), 1, tolerance=-1)
    with pytest.raises(ValueError, match="tolerance"):
        seed_fill(img, (0, 0), 1, tolerance=np.nan)
    with pytest.raises(ValueError, match="value"):
        seed_fill(img, (0, 0), 256)
    with pytest.raises(ValueError, match="value"):
        seed_fill(img, (0, 0), 1.5)
    with pytest.raises(ValueError, match="boundary"):
        seed_fill(img, (0, 0), 1, boundary=np.nan)
    with pytest.raises(ValueError, match="image"):
        seed_fill(np.zeros((0, 3)), (0, 0), 1)
    with pytest.raises(ValueError, match="image"):
        seed_fill(np.zeros(5), (0, 0), 1)
    with pytest.raises(TypeError, match="image"):
        seed_fill(np.zeros((3, 3), complex), (0, 0), 1)


def test_seed_fill_accepts_views_lists_and_tolerance_none():
    img = np.zeros((9, 7), np.float32)
    img[4] = 1
    want = seed_fill(img, (0, 0), 3.0)
    frozen = img.copy()
    frozen.setflags(write=False)
    assert_array_equal(seed_fill(frozen, (0, 0), 3.0), want)
    assert_array_equal(seed_fill(img.T, (0, 0), 3.0), want.T)  # not C-contiguous
    assert_array_equal(
        seed_fill(img.tolist(), [np.int64(0), np.int32(0)], 3.0), want.astype(np.float64)
    )
    assert_array_equal(seed_fill(img, (0, 0), 3.0, tolerance=None), want)


def test_float32_geometry_fallback():
    # devices without fp64 get float geometry; run that path here too
    with simulate_device(fp64=False):
        _check_float32_geometry()


def _check_float32_geometry():
    shape = (40, 40)
    p = np.array([(1.3, 2.2), (30.6, 5.2), (20.6, 38.7), (3.3, 30.7)])
    assert_array_equal(fill_polygon(shape, p).astype(bool), ref.polygon_mask(shape, [p]))
    assert_allclose(
        fill_polygon(shape, p, antialias=True), ref.coverage_exact(shape, [p]), atol=1e-5
    )
    v = np.array([(0, 0), (40, 0), (0, 40), (40, 40)], float)
    t = [(0, 1, 2), (1, 3, 2)]
    vals = [0.0, 1.0, 1.0, 2.0]
    assert_allclose(
        fill_triangles(shape, v, t, vals), ref.gouraud_triangles(shape, v, t, vals), atol=1e-5
    )
    img = (np.random.default_rng(0).uniform(0, 1, (30, 30)) < 0.4).astype(np.uint8)
    assert_array_equal(seed_fill(img, (3, 3), 5), flood_fill(img, (3, 3), 5, connectivity=1))
    with pytest.raises(ValueError, match="fp64"):
        seed_fill(np.zeros((3, 3)), (0, 0), 1.0)


def test_interior_fill_with_tolerance_matches_the_stack_reference():
    rng = np.random.default_rng(17)
    for dtype, tol in ((np.float32, 0.3), (np.int16, 2.5), (np.float64, 0.15)):
        img = (rng.uniform(-3, 3, (40, 30)) * (1 if dtype != np.int16 else 4)).astype(dtype)
        for conn in (4, 8):
            got = seed_fill(img, (20, 15), 7, connectivity=conn, tolerance=tol)
            want = ref.seed_fill_stack(img, (20, 15), 7, connectivity=conn, tolerance=tol)
            assert_array_equal(got, want)
    # integers: the bounds are the integers within seed -+ tolerance
    # (skimage truncates the lower bound 7.5 to 7 and fills the 7 too)
    row = np.array([[10, 8, 12, 7, 13]], np.uint8)
    assert_array_equal(seed_fill(row, (0, 0), 99, tolerance=2.5), [[99, 99, 99, 7, 13]])


def test_coverage_of_a_vertex_where_rounding_parts_the_edges():
    # the two edges meet at (16, 24.5) but, clipped at x = 0 and x = cols, their computed x
    # there differ by rounding: the strip must still treat them as touching
    p = np.array([(-2.0, 12.0), (16.0, 24.5), (31.0, 13.5)])
    for shape in [(25, 28), (26, 28), (25, 40)]:
        got = fill_polygon(shape, p, antialias=True)
        assert_allclose(got, ref.coverage_exact(shape, [p]), atol=ATOL_COVER)


@pytest.mark.parametrize("kind", ["integer", "half_integer", "horizontal_edges", "quarter"])
def test_coverage_and_mask_on_vertices_with_ties(kind):
    # vertices on pixel boundaries and centres, horizontal edges inside strips
    rng = np.random.default_rng(
        ["integer", "half_integer", "horizontal_edges", "quarter"].index(kind)
    )
    for _ in range(12):
        shape = (int(rng.integers(1, 30)), int(rng.integers(1, 30)))
        contours = []
        for _ in range(int(rng.integers(1, 4))):
            n = int(rng.integers(3, 14))
            if kind == "integer":
                p = rng.integers(-3, 33, (n, 2)).astype(float)
            elif kind == "half_integer":
                p = rng.integers(-6, 66, (n, 2)) / 2.0
            elif kind == "horizontal_edges":
                p = rng.uniform(-5, 35, (n, 2))
                p[1::2, 1] = p[0 : n - 1 : 2, 1][: len(p[1::2])]
            else:
                p = np.round(rng.uniform(-5, 35, (n, 2)) * 4) / 4
            contours.append(p)
        for rule in ("nonzero", "evenodd"):
            mask = fill_polygon(shape, contours, rule=rule)
            assert_array_equal(mask.astype(bool), ref.polygon_mask(shape, contours, rule))
            cover = fill_polygon(shape, contours, rule=rule, antialias=True)
            assert_allclose(cover, ref.coverage_exact(shape, contours, rule), atol=ATOL_COVER)


# ------------------------------------------------------------------------------ degenerate


def _collinear_sets(rng, count, grid, n_points, span=40):
    """``count`` sets of ``n_points`` points on one line, on a ``1/grid`` grid: a start and a
    primitive direction on the grid, and integer multiples of it."""
    sets = []
    while len(sets) < count:
        start = rng.integers(-8 * grid, (span + 8) * grid, 2)
        step = rng.integers(-12 * grid, 12 * grid + 1, 2)
        if not step.any():
            continue
        step //= np.gcd(abs(int(step[0])), abs(int(step[1])))
        k = rng.integers(-6 * grid, 6 * grid + 1, n_points)
        pts = (start + k[:, None] * step) / grid
        if grid == 1 and len(sets) % 2:
            pts = pts + 0.5  # half-integers: lines through pixel centres
        sets.append(pts)
    return sets


@pytest.mark.parametrize("grid", [1, 2, 256])
def test_collinear_triangles_and_polygons_own_no_pixel(grid):
    rng = np.random.default_rng(300 + grid)
    shape = (48, 48)
    triangles = _collinear_sets(rng, 1500, grid, 3)
    # all at once in one launch (10k-triangle path) and each polygon on its own
    verts = np.concatenate(triangles)
    tri = np.arange(len(verts)).reshape(-1, 3)
    canvas = fill_triangles(shape, verts, tri, np.ones(len(verts)))
    assert not canvas.any()
    assert not fill_polygon(shape, np.stack(triangles)).any()
    for pts in _collinear_sets(rng, 200, grid, 5):
        for rule in ("nonzero", "evenodd"):
            assert not fill_polygon(shape, pts, rule=rule).any()
        assert_allclose(fill_polygon(shape, pts, antialias=True), 0.0, rtol=0, atol=ATOL_COVER)


def test_a_degenerate_triangle_beside_a_real_one_changes_nothing():
    rng = np.random.default_rng(7)
    shape = (32, 32)
    real = np.array([[3.5, 2.5], [29.5, 11.5], [8.5, 30.5]])
    want = fill_triangles(shape, real, [(0, 1, 2)], np.ones(3))
    for pts in _collinear_sets(rng, 50, 1, 3, span=30):
        verts = np.concatenate([real, pts])
        got = fill_triangles(shape, verts, [(0, 1, 2), (3, 4, 5)], np.ones(6) * 2.0)
        assert_array_equal(got > 0, want > 0)


@pytest.mark.parametrize("grid", [1, 2, 8])
def test_centres_on_edges_follow_the_exact_top_left_rule(grid):
    # vertices on a fine grid put many pixel centres exactly on edges
    rng = np.random.default_rng(40 + grid)
    shape = (40, 40)
    for _ in range(30):
        pts = rng.integers(0, 40 * grid, (int(rng.integers(3, 9)), 2)) / grid + 0.5 / grid
        for rule in ("nonzero", "evenodd"):
            want = ref.polygon_mask(shape, [pts], rule)
            assert_array_equal(fill_polygon(shape, pts, rule=rule) > 0, want)
