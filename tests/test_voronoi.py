"""Voronoi against a brute-force float64 reference: exact at full jitter, every metric/output."""

from __future__ import annotations

import numpy as np
import pytest
from numpy.testing import assert_allclose, assert_array_equal
from reference import noise as ref
from reference import voronoi as vref

import texlib as tl

ATOL = 2e-6  # float32 distances (lattice units, values up to ~2) vs float64
# minkowski distances are ill-conditioned near the axes for small exponents (the slope of
# |dx|^e grows without bound as dx -> 0): measured relative error 1.8e-5 at e = 0.5, 2.5e-4
# at e = 0.25, <= 8e-6 from e = 0.7 to 30 (float32; precision="float64": 6e-8)
ATOL_MINKOWSKI = 3e-5
RTOL_MINKOWSKI = 3e-4
# the minkowski edge (a search along each bisector, float32): measured max 2.0e-6 over
# 25,500 random points at exponents 1.02 to 32 (kernels/voronoi/minkowski_edge.cl)
ATOL_MINKOWSKI_EDGE = 3e-6
GAP = 1e-5  # nearest sites closer than this in distance may swap under float32 rounding

rng = np.random.default_rng(20261214)


def _points(n, spread=50.0, seed=0):
    g = np.random.default_rng(seed)
    return g.uniform(-spread, spread, n), g.uniform(-spread, spread, n)


def _check(field_kw, xs, ys, scale=1.0, window=4):
    """Compare a texlib voronoi sample with the reference, tolerating near-tie swaps."""
    got = tl.voronoi(scale=scale, **field_kw).sample(xs, ys).astype(np.float64)
    kw = {k: v for k, v in field_kw.items() if k not in ("tileable",)}
    period = int(scale) if field_kw.get("tileable") else None
    want = vref.voronoi(scale * xs, scale * ys, period=period, window=window, **kw)
    output = field_kw.get("output", "f1")
    if output in ("cell_value", "cell_id", "position"):
        gap = vref.voronoi(
            scale * xs, scale * ys, period=period, window=window, **{**kw, "output": "f2-f1"}
        )
        clear = gap > GAP
        if output == "position":
            clear = clear[..., None] & np.ones(2, bool)
            want = want / scale
        assert clear.mean() > 0.99
        minkowski = field_kw.get("metric") == "minkowski"
        atol = ATOL_MINKOWSKI if minkowski else ATOL
        assert_allclose(got[clear], want[clear], rtol=RTOL_MINKOWSKI * minkowski, atol=atol)
        return got.size
    minkowski = field_kw.get("metric") == "minkowski"
    atol = ATOL_MINKOWSKI if minkowski else ATOL
    rtol = RTOL_MINKOWSKI if minkowski else 0
    assert_allclose(got, want, rtol=rtol, atol=atol * (4 if output == "smooth_f1" else 1))
    return got.size


@pytest.mark.parametrize("metric", vref.METRICS)
@pytest.mark.parametrize("jitter", [0.0, 0.5, 1.0])
@pytest.mark.parametrize("output", ["f1", "f2", "f2-f1", "cell_value", "cell_id"])
def test_matches_brute_force_for_every_metric_and_jitter(metric, jitter, output):
    xs, ys = _points(12000, seed=len(metric) * 100 + int(jitter * 10) + len(output))
    window = 8 if metric == "minkowski" else 4
    _check(
        {
            "seed": 2376609660,
            "jitter": jitter,
            "metric": metric,
            "exponent": 0.7 if metric == "minkowski" else 3.0,
            "output": output,
        },
        xs,
        ys,
        window=window,
    )


@pytest.mark.parametrize("exponent", [0.25, 0.5, 1.5, 4.0, 30.0])
def test_minkowski_exponents(exponent):
    # 30: |dx|^30 underflows float for |dx| < 0.05, so distances are not summed as powers
    # small exponents inflate distances (the reference window grows with them)
    xs, ys = _points(3000 if exponent < 0.5 else 12000, seed=3)
    for output in ("f1", "f2"):
        _check(
            {"seed": 5, "metric": "minkowski", "exponent": exponent, "output": output},
            xs,
            ys,
            window=16 if exponent < 0.5 else (10 if exponent < 1 else 4),
        )


@pytest.mark.parametrize("jitter", [0.0, 0.5, 1.0])
def test_edge_position_and_smooth_match_brute_force(jitter):
    xs, ys = _points(20000, seed=9)
    _check({"seed": 11, "jitter": jitter, "output": "edge"}, xs, ys)
    _check({"seed": 11, "jitter": jitter, "output": "position"}, xs, ys, scale=3.0)
    for s in (0.0, 0.05, 0.3):
        _check(
            {"seed": 11, "jitter": jitter, "output": "smooth_f1", "smoothness": s}, xs, ys, window=6
        )


@pytest.mark.parametrize("seed", [0, 1, 2**32 - 1])
def test_renders_match_brute_force(seed):
    shape = (96, 80)
    x, y = ref.pixel_centres(shape)
    for output in ("f1", "f2", "edge"):
        got = tl.voronoi(scale=12, seed=seed, output=output).render(shape)
        want = vref.voronoi(12 * x, 12 * y, seed, output=output)
        assert_allclose(got, want, rtol=0, atol=ATOL)


@pytest.mark.slow
def test_millions_of_samples_at_full_jitter_have_no_mismatch():
    # the 3x3-search failure modes (F2 and edges wrong ~2e-4 of samples) would show here
    total = 0
    for seed in range(4):
        xs, ys = _points(250000, spread=2000.0, seed=100 + seed)
        for output in ("f2", "edge"):
            total += _check({"seed": seed, "output": output}, xs, ys)
    assert total == 2_000_000


def test_huge_coordinates_are_as_exact_as_near_the_origin():
    xs, ys = _points(20000, spread=1.0, seed=4)
    for offset in (1e8, -3e8):
        for output in ("f1", "f2", "edge"):
            got = tl.voronoi(scale=3, seed=7, output=output).sample(xs + offset, ys - offset)
            want = vref.voronoi(3 * (xs + offset), 3 * (ys - offset), 7, output=output)
            assert_allclose(got, want, rtol=0, atol=ATOL)


def test_tileable_sites_wrap_at_the_unit_square():
    xs, ys = rng.uniform(0, 1, 5000), rng.uniform(0, 1, 5000)
    for output in ("f1", "f2", "edge", "cell_id", "cell_value", "position"):
        field = tl.voronoi(scale=5, seed=3, output=output, tileable=True)
        base = field.sample(xs, ys)
        for dx, dy in [(1, 0), (0, -1), (3, 2)]:
            assert_allclose(field.sample(xs + dx, ys + dy), base, atol=1e-5, err_msg=output)
    for metric in ("manhattan", "chebyshev"):
        field = tl.voronoi(scale=5, seed=3, metric=metric, output="edge", tileable=True)
        assert_allclose(field.sample(xs - 2, ys + 1), field.sample(xs, ys), atol=1e-5)
    _check({"seed": 3, "output": "f2", "tileable": True}, xs * 4, ys * 4, scale=5.0)
    _check({"seed": 3, "output": "cell_id", "tileable": True}, xs, ys, scale=5.0)


def test_ties_follow_the_documented_rule_and_never_flicker():
    # jitter 0: sites on the cell centres; manhattan makes many exact ties (dyadic positions
    # keep float32 exact, so the tie rule is visible exactly)
    field = tl.voronoi(scale=8, seed=1, jitter=0.0, metric="manhattan", output="cell_id")
    whole = field.render((128, 128))
    x, y = ref.pixel_centres((128, 128))
    want = vref.voronoi(8 * x, 8 * y, 1, jitter=0.0, metric="manhattan", output="cell_id")
    assert_array_equal(whole, want)
    tile = field.render((32, 64), region=(0.25, 0.5, 0.75, 0.75))
    assert_array_equal(tile, whole[64:96, 32:96])
    assert_array_equal(field.render((128, 128)), whole)


def test_lipschitz_and_ordering_properties():
    xs, ys = _points(20000, spread=20.0, seed=8)
    h = 1e-3
    ang = rng.uniform(0, 2 * np.pi, xs.size)
    qx, qy = xs + h * np.cos(ang), ys + h * np.sin(ang)
    for output in ("f1", "edge"):
        f = tl.voronoi(scale=1, seed=2, output=output)
        diff = np.abs(f.sample(qx, qy).astype(np.float64) - f.sample(xs, ys))
        assert diff.max() <= h * (1 + 1e-3) + 4e-6, output
    f1 = tl.voronoi(seed=2, output="f1").sample(xs, ys)
    f2 = tl.voronoi(seed=2, output="f2").sample(xs, ys)
    assert (f2 >= f1).all()
    # manhattan F1 is 1-Lipschitz under the manhattan metric
    fm = tl.voronoi(seed=2, metric="manhattan")
    diff = np.abs(fm.sample(qx, qy).astype(np.float64) - fm.sample(xs, ys))
    assert (diff <= np.abs(qx - xs) + np.abs(qy - ys) + 4e-6).all()


@pytest.mark.parametrize("metric", ["manhattan", "chebyshev"])
@pytest.mark.parametrize("jitter", [0.0, 0.5, 1.0])
def test_polygonal_metric_edges_match_brute_force(metric, jitter):
    # the reference finds each bisector by bisection over balls (an independent route to the
    # kernel's closed-form polylines); jitter 0 puts whole tie wedges next to every cell
    xs, ys = _points(2500, seed=30 + int(10 * jitter) + len(metric))
    _check({"seed": 17, "jitter": jitter, "metric": metric, "output": "edge"}, xs, ys)
    offset = 3e8  # huge coordinates: the same bound
    got = tl.voronoi(seed=17, jitter=jitter, metric=metric, output="edge").sample(
        xs[:500] + offset, ys[:500] - offset
    )
    want = vref.voronoi(
        xs[:500] + offset, ys[:500] - offset, 17, jitter=jitter, metric=metric, output="edge"
    )
    assert_allclose(got, want, rtol=0, atol=ATOL)


@pytest.mark.parametrize(
    ("exponent", "jitter"),
    [
        (3.0, 1.0),
        *(
            pytest.param(e, j, marks=pytest.mark.slow)  # the sweep: about a minute
            for e, j in [(1.1, 1.0), (1.5, 0.5), (3.0, 0.0), (8.0, 1.0), (30.0, 0.5), (30.0, 0.0)]
        ),
    ],
)
def test_minkowski_edges_match_brute_force(exponent, jitter):
    # the reference solves 1025 lines across each bisector and refines every local minimum;
    # the kernel sweeps 17 to 129 lines: a missed minimum would show as a too-large edge.
    # 1.1: the bends sharpen towards the manhattan polyline; 30: near-ties at jitter 0
    xs, ys = _points(250, seed=50 + int(10 * exponent) + int(10 * jitter))
    kw = {"seed": 23, "jitter": jitter, "metric": "minkowski", "exponent": exponent}
    got = tl.voronoi(output="edge", **kw).sample(xs, ys)
    want = vref.voronoi(xs, ys, output="edge", **kw)
    assert_allclose(got, want, rtol=0, atol=ATOL_MINKOWSKI_EDGE)
    assert (want > 0.05).mean() > 0.5  # not a test of zeros


@pytest.mark.slow
def test_minkowski_edge_at_huge_coordinates_and_its_closed_form_cases():
    xs, ys = _points(150, spread=1.0, seed=60)
    kw = {"seed": 8, "metric": "minkowski", "exponent": 2.5}
    field = tl.voronoi(output="edge", **kw)
    for offset in (0.0, 3e8):
        want = vref.voronoi(xs + offset, ys - offset, output="edge", **kw)
        got = field.sample(xs + offset, ys - offset)
        assert_allclose(got, want, rtol=0, atol=ATOL_MINKOWSKI_EDGE)
    # exponents 1 and 2 are manhattan and euclidean, and take their closed forms
    xs, ys = _points(3000, seed=61)
    for exponent, metric in ((1.0, "manhattan"), (2.0, "euclidean")):
        mink = tl.voronoi(seed=8, metric="minkowski", exponent=exponent, output="edge")
        want = vref.voronoi(xs, ys, 8, metric=metric, output="edge")
        assert_allclose(mink.sample(xs, ys), want, rtol=0, atol=ATOL)


def test_manhattan_ties_are_decided_exactly_at_any_jitter():
    # near diagonal pairs that tie in exact arithmetic but whose rounded positions differ
    # (u_k - u_1 = v_k - v_1 at jitter 0.95): the tie wedges must not be lost to rounding
    xs = np.array([175.91, 175.91, 104.494, 104.495, 104.496, 175.9105082635044, 175.944876])
    ys = np.array([31.999, 32.0, -325.755, -325.755, -325.755, 31.873225704057521, 32.2662])
    field = tl.voronoi(seed=17, jitter=0.95, metric="manhattan", output="edge")
    want = vref.voronoi(xs, ys, 17, jitter=0.95, metric="manhattan", output="edge")
    assert_allclose(field.sample(xs, ys), want, rtol=0, atol=ATOL)
    assert_allclose(field.sample(xs, ys, precision="float64"), want, rtol=0, atol=1e-7)
    # 1-Lipschitz across the lattice line y = 32 (the lost wedge made it jump by 0.029)
    step = abs(ys[1] - ys[0])
    assert abs(float(field.sample(xs[1], ys[1])) - float(field.sample(xs[0], ys[0]))) <= step


def _norm(metric, dx, dy, exponent=3.0):
    if metric == "manhattan":
        return np.abs(dx) + np.abs(dy)
    if metric == "chebyshev":
        return np.maximum(np.abs(dx), np.abs(dy))
    if metric == "minkowski":
        return (np.abs(dx) ** exponent + np.abs(dy) ** exponent) ** (1 / exponent)
    return np.hypot(dx, dy)


@pytest.mark.parametrize("metric", ["euclidean", "manhattan", "chebyshev", "minkowski"])
def test_edge_properties_under_every_metric(metric):
    # on many samples: 1-Lipschitz under the metric, >= (F2 - F1) / 2 (a point as near to
    # another site is at least that far by the triangle inequality), <= the distance to the
    # midpoint of the two nearest sites, and 0 on borders (minkowski at exponent 3: its
    # search costs ~300x more per sample, so fewer samples)
    n = 40000 if metric == "minkowski" else 400000
    xs, ys = _points(n, spread=1000.0, seed=40 + len(metric))
    field = tl.voronoi(seed=21, metric=metric, output="edge")
    edge = field.sample(xs, ys).astype(np.float64)
    gap = tl.voronoi(seed=21, metric=metric, output="f2-f1").sample(xs, ys)
    assert (edge >= 0).all()
    assert (edge >= gap / 2 - 2e-6).all()
    h = 1e-3
    ang = rng.uniform(0, 2 * np.pi, xs.size)
    qx, qy = xs + h * np.cos(ang), ys + h * np.sin(ang)
    step = _norm(metric, qx - xs, qy - ys)
    assert (np.abs(field.sample(qx, qy) - edge) <= step * (1 + 1e-3) + 4e-6).all()
    # a pair of neighbouring sites: their midpoint is equidistant from both, so where no third
    # site is nearer it lies on the border
    g = np.random.default_rng(42)
    ci, cj = g.integers(-500, 500, 20000), g.integers(-500, 500, 20000)
    ax, ay, _ = vref.sites(ci, cj, 21, 1.0)
    bx, by, _ = vref.sites(ci + g.integers(-1, 2, ci.size), cj + 1, 21, 1.0)
    mx, my = (ax + bx) / 2, (ay + by) / 2
    on_border = vref.voronoi(mx, my, 21, metric=metric, output="f2-f1") < 1e-9
    assert on_border.sum() > 1000
    assert np.abs(field.sample(mx[on_border], my[on_border])).max() < 1e-5


def test_edge_is_zero_on_borders():
    # midpoints of neighbouring sites lie on a border when no third site is nearer
    g = np.random.default_rng(12)
    ci, cj = g.integers(-500, 500, 20000), g.integers(-500, 500, 20000)
    ax, ay, _ = vref.sites(ci, cj, 4, 1.0)
    bx, by, _ = vref.sites(ci + 1, cj + g.integers(-1, 2, ci.size), 4, 1.0)
    mx, my = (ax + bx) / 2, (ay + by) / 2
    on_border = vref.voronoi(mx, my, 4, output="f2-f1") < 1e-9
    assert on_border.sum() > 1000
    edge = tl.voronoi(seed=4, output="edge").sample(mx[on_border], my[on_border])
    assert np.abs(edge).max() < 1e-5
    # elsewhere the edge distance is between (F2 - F1) / 2 and F2 (a bisector is never
    # nearer than (d2 - d1) / 2)
    xs, ys = _points(50000, spread=30.0, seed=12)
    gap = tl.voronoi(seed=4, output="f2-f1").sample(xs, ys)
    edge = tl.voronoi(seed=4, output="edge").sample(xs, ys)
    assert (edge >= gap / 2 - 1e-6).all()
    assert (edge >= 0).all()


def test_fractal_over_voronoi_matches_reference():
    xs, ys = _points(5000, spread=3.0, seed=13)
    got = tl.fbm(tl.voronoi(scale=4, seed=6), octaves=4).sample(xs, ys)

    def base(px, py, seed, period=None):
        return vref.voronoi(px, py, seed, period=period)

    want = ref.fractal(base, (4 * xs, 4 * ys), 6, octaves=4, kind="fbm")
    assert_allclose(got, want, rtol=0, atol=ATOL)
    tiled = tl.ridged(tl.voronoi(scale=3, seed=6, output="f2-f1", tileable=True), octaves=3)
    assert_allclose(tiled.sample(xs + 1, ys), tiled.sample(xs, ys), atol=1e-5)


def test_composes_with_the_field_graph():
    x, y = tl.coords()
    warped = tl.voronoi(scale=6, seed=1, at=(x + 0.1 * tl.perlin(scale=3), y))
    colour = tl.stack(tl.voronoi(scale=6, output="cell_value"), x, y)
    assert warped.render((16, 16)).shape == (16, 16)
    assert colour.render((16, 16)).shape == (16, 16, 3)
    pos = tl.voronoi(scale=6, seed=1, output="position").render((16, 16))
    assert pos.shape == (16, 16, 2)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"jitter": 1.5}, "jitter"),
        ({"jitter": -0.1}, "jitter"),
        ({"exponent": 0}, "exponent"),
        ({"exponent": 0.2}, "exponent"),
        ({"smoothness": 4.5}, "smoothness"),
        ({"exponent": float("nan")}, "exponent"),
        ({"metric": "cosine"}, "metric"),
        ({"output": "f3"}, "output"),
        ({"smoothness": -1}, "smoothness"),
        ({"output": "edge", "metric": "minkowski", "exponent": 0.5}, "exponent"),
        ({"output": "edge", "metric": "minkowski", "exponent": 40}, "chebyshev"),
        ({"scale": 2.5, "tileable": True}, "integer"),
        ({"scale": 0}, "scale"),
    ],
)
def test_bad_input(kwargs, match):
    with pytest.raises((ValueError, TypeError), match=match):
        tl.voronoi(**kwargs)


def test_bad_at_and_fractal_of_position():
    x, y = tl.coords()
    with pytest.raises(ValueError, match="2 components"):
        tl.voronoi(at=(x, y, 0.5))
    with pytest.raises(ValueError, match="1-channel"):
        tl.ridged(tl.voronoi(output="position"))
    # fbm sums any field's octaves: the site position's two channels each
    assert tl.fbm(tl.voronoi(output="position"), octaves=2).render((2, 2)).shape == (2, 2, 2)


@pytest.mark.parametrize("metric", ["euclidean", "manhattan", "chebyshev", "minkowski"])
def test_nan_positions_give_nan_distances_and_cell_zero(metric):
    # as Field.sample documents: values that depend on the position within the cell are NaN,
    # cell hashes take the cell the lattice gives NaN (cell 0 on that axis)
    xs = np.array([np.nan, 0.3, np.nan, 0.3])
    ys = np.array([0.6, np.nan, np.nan, 0.6])
    for output in ("f1", "f2", "f2-f1", "edge", "smooth_f1", "position"):
        got = tl.voronoi(scale=4, seed=9, output=output, metric=metric).sample(xs, ys)
        got = got.reshape(len(xs), -1)
        assert np.isnan(got[:3]).all(), output
        assert np.isfinite(got[3]).all(), output
    for output in ("cell_value", "cell_id"):
        got = tl.voronoi(scale=4, seed=9, output=output, metric=metric).sample(xs, ys)
        assert np.isfinite(got).all(), output
