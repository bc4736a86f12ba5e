"""Exact derivatives: texlib.gradient against float64 differences of independent references."""

from __future__ import annotations

import functools

import numpy as np
import pytest
from numpy.testing import assert_allclose
from reference import noise as ref

import texlib as tl

RNG = np.random.default_rng(20261217)


def richardson(f, p: np.ndarray, axis: int, h: float) -> np.ndarray:
    """d f / d p[axis] by the fourth-order central difference (error ~h^4 f^(5))."""

    def at(k: float) -> np.ndarray:
        q = [np.array(c, dtype=np.float64) for c in p]
        q[axis] = q[axis] + k * h
        return f(*q)

    return (8 * (at(1) - at(-1)) - (at(2) - at(-2))) / (12 * h)


def lattice_points(n: int, centre: float) -> tuple[np.ndarray, np.ndarray]:
    return centre + RNG.uniform(0, 8, n), centre + RNG.uniform(0, 8, n)


# Perlin's exact partials hold to the float64 reference's fourth-order difference within
# this many lattice units
PERLIN_BOUND = 2e-5


@pytest.mark.parametrize("centre", [0.0, 1e6, -3.7e5])
@pytest.mark.parametrize("seed", [0, 7, 2**32 - 1])
def test_perlin_2d_gradient_matches_the_reference(centre, seed):
    scale = 5.0
    px, py = lattice_points(200, centre)
    dx, dy = tl.perlin(scale=scale, seed=seed).gradient()
    got = tl.stack(dx, dy).sample(px / scale, py / scale)

    def reference(a, b):
        return ref.perlin2(a, b, seed)

    for axis in (0, 1):
        want = richardson(reference, (px, py), axis, 1e-3) * scale  # per texture unit
        assert_allclose(got[:, axis], want, rtol=0, atol=PERLIN_BOUND * scale)


@pytest.mark.parametrize("centre", [0.0, 2e5])
def test_perlin_3d_gradient_matches_the_reference(centre):
    x, y = tl.coords()
    px, py = lattice_points(200, centre)
    pz = 0.37 * px  # z varies with x: the chain rule through at
    n = tl.perlin(scale=1.0, seed=3, at=(x, y, 0.37 * x))
    dx, dy = n.gradient()
    got = tl.stack(dx, dy).sample(px, py)

    def reference(a, b):
        return ref.perlin3(a, b, 0.37 * a, 3)

    assert pz.shape == px.shape
    for axis in (0, 1):
        want = richardson(reference, (px, py), axis, 1e-3)
        assert_allclose(got[:, axis], want, rtol=0, atol=PERLIN_BOUND)


@pytest.mark.parametrize("kind", ["fbm", "turbulence", "ridged"])
@pytest.mark.parametrize("tileable", [False, True])
def test_fractal_gradients_match_the_reference(kind, tileable):
    scale, octaves = 4, 5
    px, py = lattice_points(300, 0.0)
    px, py = px % scale, py % scale
    noise = tl.perlin(scale=scale, seed=11, tileable=tileable)
    f = {"fbm": tl.fbm, "turbulence": tl.turbulence, "ridged": tl.ridged}[kind]
    dx, dy = f(noise, octaves=octaves).gradient()
    got = tl.stack(dx, dy).sample(px / scale, py / scale)
    period = scale if tileable else None

    def reference(a, b):
        return ref.fractal(ref.perlin2, (a, b), 11, octaves=octaves, kind=kind, period=period)

    for axis in (0, 1):
        want = richardson(reference, (px, py), axis, 2e-5) * scale
        # |n| and the ridges' clamp have kinks: points within a step of one are left out
        smooth = np.abs(richardson(reference, (px, py), axis, 1e-5) * scale - want) < 1e-3
        assert smooth.mean() > 0.9
        bound = 5e-6 * scale  # measured max 6.5e-7 * scale away from the kinks
        assert_allclose(got[smooth, axis], want[smooth], rtol=0, atol=bound)


def _jet_sources():
    x, y = tl.coords()
    return {
        "fbm-tiled": tl.fbm(tl.perlin(scale=3, seed=1, tileable=True), octaves=8),
        "ridged": tl.ridged(tl.perlin(scale=3, seed=2), octaves=5),
        "turbulence-3d": tl.turbulence(tl.perlin(scale=3, seed=4, at=(x, y, 0.2)), octaves=4),
        "perlin": tl.perlin(scale=7),
        "fbm-value": tl.fbm(tl.value_noise(scale=3), octaves=3),
    }


# two kernels each: two cases by default, the rest with the slow tests (CI runs both)
@pytest.mark.parametrize(
    "name",
    [
        n if n in ("fbm-tiled", "ridged") else pytest.param(n, marks=pytest.mark.slow)
        for n in sorted(_jet_sources())
    ],
)
def test_a_jet_gives_the_value_the_node_gives_alone(name):
    h = _jet_sources()[name]
    dx, dy = h.gradient()
    alone = h.render((33, 70))
    together = tl.stack(h, dx, dy).render((33, 70))[..., 0]
    assert np.array_equal(alone, together), h.describe()


def _render64(field, region):
    return field.render((5, 5), region=region, precision="float64", dtype=np.float64)


def field_richardson(field, x0: float, y0: float, h: float = 1e-4) -> tuple[float, float]:
    """The float64 render's fourth-order differences at (x0, y0)."""
    region = (x0 - 2.5 * h, y0 - 2.5 * h, x0 + 2.5 * h, y0 + 2.5 * h)
    v = _render64(field, region)
    row, col = v[2], v[:, 2]
    ddx = (8 * (row[3] - row[1]) - (row[4] - row[0])) / (12 * h)
    ddy = (8 * (col[3] - col[1]) - (col[4] - col[0])) / (12 * h)
    return float(ddx), float(ddy)


def _compositions():
    x, y = tl.coords()
    n = tl.perlin(scale=3, seed=5)
    return {
        "polynomial": x * x * y - 3 * y**3 + 0.5,
        "quotient": (x + 2) / (y * y + 1),
        "trig": tl.sin(3 * x) * tl.cos(2 * y) + tl.tan(0.5 * x),
        "exp-log-sqrt": tl.exp(0.3 * x) + tl.log(y + 2) + tl.sqrt(x + y + 1),
        "pow": (x + 1) ** (y + 0.5),
        "mix-smoothstep": tl.mix(x, y * y, tl.smoothstep(0.1, 0.9, x * y + 0.2)),
        "min-max-clamp": tl.minimum(x, 0.4) + tl.maximum(y * 2, x) + tl.clamp(3 * x, 0.2, 0.8),
        "select": tl.select(x < 0.5, x * x, 2 * y),
        "warp": tl.warp(n, tl.stack(tl.sin(5 * y), tl.cos(4 * x)), 0.1),
        "colour": tl.ramp(n * 0.5 + 0.5, [(0, "#102030"), (0.4, (0.5, 0.2, 0.1)), (1, "#ffffff")]),
        "blend": tl.blend(tl.stack(x, y, 0.5), tl.stack(y, n, x), "overlay", opacity=0.7),
        "fbm-of-any": tl.fbm(tl.sin(7 * x) * y + n, octaves=3),
        "abs-neg": -tl.abs(x - 0.5) * y,
        "inverse-trig": tl.atan2(y - 0.3, x - 0.6)
        + tl.asin(0.9 * x)
        + tl.acos(0.8 * y)
        + tl.atan(3 * x),
    }


# each composition is its own kernels to build: the colour, blend and function-heavy ones
# run with the slow tests (CI runs both), the rest by default
_SLOW_COMPOSITIONS = {"colour", "blend", "fbm-of-any", "exp-log-sqrt", "pow", "mix-smoothstep"}


@pytest.mark.parametrize(
    "name",
    [
        pytest.param(n, marks=pytest.mark.slow) if n in _SLOW_COMPOSITIONS else n
        for n in sorted(_compositions())
    ],
)
def test_compositions_differentiate_by_their_calculus(name):
    f = _compositions()[name]
    dx, dy = f.gradient()
    points = [(0.3, 0.6), (0.71, 0.23), (0.137, 0.911)]
    for x0, y0 in points:
        gx, gy = (g.sample([x0], [y0], precision="float64")[0] for g in (dx, dy))
        want = [field_richardson(f[c] if f.channels > 1 else f, x0, y0) for c in range(f.channels)]
        want_x = np.array([w[0] for w in want])
        want_y = np.array([w[1] for w in want])
        assert_allclose(np.ravel(gx), want_x, rtol=1e-5, atol=1e-5, err_msg=f"{name} d/dx")
        assert_allclose(np.ravel(gy), want_y, rtol=1e-5, atol=1e-5, err_msg=f"{name} d/dy")


def test_piecewise_constant_nodes_have_zero_derivatives():
    x, y = tl.coords()
    for f in (
        tl.floor(4 * x + y),
        tl.step(0.5, x),
        x < y,
        tl.white_noise(scale=8, seed=1),
        tl.voronoi(scale=4, output="cell_id"),
        tl.voronoi(scale=4, output="cell_value"),
        tl.bricks(4, 4, output="tile_value"),
    ):
        dx, dy = f.gradient()
        assert not tl.stack(dx, dy).render((16, 16)).any(), f.describe()


def test_fract_has_the_slope_of_its_argument():
    x, y = tl.coords()
    dx, dy = tl.fract(3 * x + 0.5 * y).gradient()
    assert_allclose(tl.stack(dx, dy).render((4, 4)), np.broadcast_to([3.0, 0.5], (4, 4, 2)))


_NUMERIC = {
    "value": lambda: tl.value_noise(scale=4, seed=2),
    "value-bicubic": lambda: tl.value_noise(scale=4, seed=2, interp="bicubic"),
    "voronoi-edge": lambda: tl.voronoi(scale=4, seed=2, output="edge"),
}


@pytest.mark.parametrize(
    "name",
    ["value", pytest.param("value-bicubic", marks=pytest.mark.slow), "voronoi-edge"],
)
def test_numeric_generators_are_within_their_stated_step_error(name):
    # value noise and the Voronoi edge distance: central differences of 2^-10 cells
    noise = _NUMERIC[name]()
    dx, dy = noise.gradient()
    got = tl.stack(dx, dy).render((1, 1), region=(0.31, 0.62, 0.3101, 0.6201))[0, 0]
    want = field_richardson(noise, 0.31005, 0.62005, h=1e-5)
    assert_allclose(got, want, rtol=0, atol=2e-3 * max(1.0, np.abs(want).max()))


def test_images_differentiate_within_a_texel():
    ramp_image = np.tile(np.linspace(0, 1, 32, dtype=np.float32), (32, 1))
    dx, dy = tl.texture(ramp_image).gradient()
    got = tl.stack(dx, dy).sample([0.5], [0.5])[0]
    # the texels rise 1/31 per texel of 1/32 texture units
    assert_allclose(got, [32 / 31, 0.0], atol=1e-3)


def test_gradient_refuses_non_fields():
    with pytest.raises(TypeError, match="field must be a texlib Field"):
        tl.gradient(np.zeros((4, 4)))


@functools.cache
def _tile_check_field():
    return tl.fbm(tl.perlin(scale=4, seed=9, tileable=True), octaves=6)


def test_tileable_fields_have_tileable_gradients():
    dx, dy = _tile_check_field().gradient()
    g = tl.stack(dx, dy)
    a = g.render((8, 32), region=(0.0, 0.0, 1.0, 0.25))
    b = g.render((8, 32), region=(1.0, 0.0, 2.0, 0.25))
    assert_allclose(a, b, atol=1e-4)


@pytest.mark.parametrize(
    "metric",
    [
        "euclidean",
        pytest.param("manhattan", marks=pytest.mark.slow),
        pytest.param("chebyshev", marks=pytest.mark.slow),
        "minkowski",
    ],
)
@pytest.mark.parametrize("output", ["f1", "f2", "f2-f1"])
def test_voronoi_distances_differentiate_exactly(metric, output):
    # the gradient of the distance to the site(s) the search found, against float64 central
    # differences of the reference, near the origin and 1e5 cells out; points whose two
    # one-sided differences disagree straddle a cell border (no derivative there) and are
    # left out
    from reference import voronoi as vref

    scale, n, h = 5.0, 24, 1e-5
    for x0 in (0.0, 2e4):
        region = (x0 + 0.13, 0.41, x0 + 1.13, 1.41)
        field = tl.voronoi(scale=scale, seed=3, metric=metric, exponent=2.5, output=output)
        dx, dy = field.gradient()
        got = tl.stack(dx, dy).render((n, n), region=region, dtype=np.float64, precision="float64")
        xs = region[0] + (np.arange(n) + 0.5) / n
        ys = region[1] + (np.arange(n) + 0.5) / n
        px, py = np.meshgrid(scale * xs, scale * ys)

        def ref(ax, ay):
            return vref.voronoi(ax, ay, 3, metric=metric, exponent=2.5, output=output)

        centre = ref(px, py)
        for k, (ox, oy) in enumerate(((h, 0.0), (0.0, h))):
            ahead = (ref(px + ox, py + oy) - centre) / h
            behind = (centre - ref(px - ox, py - oy)) / h
            smooth = np.abs(ahead - behind) < 1e-2
            assert smooth.mean() > 0.9
            want = scale * 0.5 * (ahead + behind)
            assert_allclose(got[..., k][smooth], want[smooth], rtol=0, atol=1e-5 * scale)
