"""Band-limited fractal sums: error against supersampling, footprints through the graph."""

from __future__ import annotations

import numpy as np
import pytest
from numpy.testing import assert_allclose

import texlib as tl
from texlib.generators.fractal import MEAN_ABS, MEAN_GRAD2

# 9x9 subsamples: an odd count never falls at one phase of a power-of-two lattice (8x8 sampled
# the fine octaves of these cases at one fraction of their cells)
SIDE, SUPER = 96, 9


def relative_rmse(render, truth):
    return np.sqrt(np.mean((render - truth) ** 2)) / np.std(truth)


# what antialias must reach against point sampling, as a fraction of its error (measured on
# the benchmark's cases, 256^2: fbm 0.26-0.38, turbulence 0.21-0.30, ridged 0.23-0.32)
AT_MOST = {"fbm": 0.42, "turbulence": 0.36, "ridged": 0.38}


@pytest.mark.parametrize("kind", ["fbm", "turbulence", "ridged"])
@pytest.mark.parametrize(("pixels_per_cell", "seed"), [(4, 1), (8, 5)])
def test_antialias_cuts_the_error_against_supersampling(kind, pixels_per_cell, seed):
    make = getattr(tl, kind)
    base = tl.perlin(scale=SIDE / pixels_per_cell, seed=seed)
    point = make(base, octaves=8, gain=0.7)
    fine = point.render((SIDE * SUPER, SIDE * SUPER)).astype(np.float64)
    truth = fine.reshape(SIDE, SUPER, SIDE, SUPER).mean(axis=(1, 3))
    e_point = relative_rmse(point.render((SIDE, SIDE)), truth)
    e_band = relative_rmse(
        make(base, octaves=8, gain=0.7, antialias=True).render((SIDE, SIDE)), truth
    )
    assert e_band <= AT_MOST[kind] * e_point, (e_band, e_point)


@pytest.mark.parametrize("kind", ["fbm", "turbulence", "ridged"])
def test_points_have_no_footprint_and_stay_point_sampled(kind):
    make = getattr(tl, kind)
    base = tl.perlin(scale=7, seed=2)
    rng = np.random.default_rng(3)
    x, y = rng.uniform(0, 3, 500), rng.uniform(0, 3, 500)
    point = make(base, octaves=6).sample(x, y)
    band = make(base, octaves=6, antialias=True).sample(x, y)
    assert np.array_equal(point, band)


def test_fine_pixels_change_little_and_coarse_ones_fade_to_the_mean():
    base = tl.perlin(scale=4, seed=9)
    turb = tl.turbulence(base, octaves=6, antialias=True)
    fine = turb.render((2048, 2048))[::64, ::64]
    plain = tl.turbulence(base, octaves=6).render((2048, 2048))[::64, ::64]
    assert np.abs(fine - plain).max() < 0.05  # 512 px per cell: little is filtered
    coarse = tl.turbulence(tl.perlin(scale=4096, seed=9), octaves=6, antialias=True)
    assert_allclose(coarse.render((16, 16)), MEAN_ABS["tl_perlin2"], atol=1e-3)
    ridge = tl.ridged(tl.perlin(scale=4096, seed=9), octaves=1, antialias=True)
    assert_allclose(ridge.render((8, 8)), 1 - MEAN_ABS["tl_perlin2"], atol=1e-3)
    fbm = tl.fbm(tl.perlin(scale=4096, seed=9), octaves=6, antialias=True)
    assert np.abs(fbm.render((16, 16))).max() < 1e-3  # fBm's mean is 0


@pytest.mark.parametrize("kind", ["fbm", "turbulence", "ridged"])
def test_octaves_that_grow_coarser_are_band_limited_too(kind):
    # lacunarity < 1: the footprint shrinks from octave to octave, so no octave count is cut
    make = getattr(tl, kind)
    base = tl.perlin(scale=400, seed=6)
    band = make(base, octaves=6, lacunarity=0.5, antialias=True).render((64, 64))
    fine = make(base, octaves=6, lacunarity=0.5).render((512, 512)).astype(np.float64)
    truth = fine.reshape(64, 8, 64, 8).mean(axis=(1, 3))
    point = make(base, octaves=6, lacunarity=0.5).render((64, 64))
    assert relative_rmse(band, truth) < 0.6 * relative_rmse(point, truth)


def test_scales_and_warps_through_at_count_in_the_footprint():
    x, y = tl.coords()
    scaled = tl.fbm(tl.perlin(scale=8, seed=4, at=(3 * x, 3 * y)), octaves=6, antialias=True)
    direct = tl.fbm(tl.perlin(scale=24, seed=4), octaves=6, antialias=True)
    assert_allclose(scaled.render((64, 64)), direct.render((64, 64)), atol=2e-6)
    # a warp applied after building the sum: the footprint follows the final coordinates
    warped = tl.warp(
        tl.fbm(tl.perlin(scale=8, seed=4), octaves=6, antialias=True), (2 * x, 2 * y), 1.0
    )
    # warp by (2x, 2y) with amount 1: f(x + 2x, y + 2y) = f(3x, 3y)
    assert_allclose(warped.render((64, 64)), scaled.render((64, 64)), atol=2e-6)


@pytest.mark.slow  # kernel-heavy: with the slow set (CI runs both)
def test_a_footprint_the_same_in_every_pixel_is_a_scalar_and_warps_keep_per_lane_ones():
    def body(field):  # tl_field's generated code
        source = tl.show_source(field)
        return source[source.index("void tl_field(") :]

    x, y = tl.coords()
    for at in [None, (3 * x, 3 * y), (0.6 * x - 0.8 * y, 0.8 * x + 0.6 * y)]:
        base = tl.perlin(scale=8, seed=4) if at is None else tl.perlin(scale=8, seed=4, at=at)
        code = body(tl.turbulence(base, octaves=6, antialias=True))
        assert "tl_aa_octaves" in code and "tl_aa_weight1" in code  # counted, scalar
    warped = tl.perlin(scale=8, seed=4, at=(x + 0.1 * tl.sin(7 * y), y))
    code = body(tl.turbulence(warped, octaves=6, antialias=True))
    assert "tl_aa_octaves" not in code and "tl_aa_needed" in code
    # both paths model the same: a warp too small to move anything changes a few ulps
    for make in (tl.fbm, tl.turbulence, tl.ridged):
        for scale in (16, 64):
            plain = make(tl.perlin(scale=scale, seed=11), octaves=8, gain=0.7, antialias=True)
            still = tl.perlin(scale=scale, seed=11, at=(x + 1e-7 * tl.sin(y), y))
            lanes = make(still, octaves=8, gain=0.7, antialias=True)
            assert_allclose(lanes.render((96, 96)), plain.render((96, 96)), atol=2e-5)


def test_mean_abs_constants_match_the_noises():
    x, y = tl.coords()
    slices = [tl.perlin(scale=301.3, seed=k, at=(x, y, (k + 0.5) / 16)) for k in range(16)]
    for function, noises in (
        ("tl_perlin2", [tl.perlin(scale=437.77, seed=21)]),
        ("tl_perlin3", slices),  # a slice's mean depends on its z: the mean over slices
        ("tl_value2_linear", [tl.value_noise(scale=437.77, seed=21)]),
        ("tl_value2_cubic", [tl.value_noise(scale=437.77, seed=21, interp="bicubic")]),
    ):
        side = 2048 if len(noises) == 1 else 512
        measured = np.mean(
            [np.abs(n.render((side, side)).astype(np.float64)).mean() for n in noises]
        )
        assert abs(measured - MEAN_ABS[function]) < 3e-3, (function, measured)


@pytest.mark.slow  # 4096^2 samples per noise: with the slow set (CI runs both)
def test_mean_gradient_constants_match_the_noises():
    def mean_square(field, side):
        return field.render((side, side), precision="float64", dtype=np.float64).mean()

    x, y = tl.coords()
    for function, noise, scale in (
        ("tl_perlin2", tl.perlin(scale=437.77, seed=21), 437.77),
        ("tl_value2_linear", tl.value_noise(scale=437.77, seed=21), 437.77),
        ("tl_value2_cubic", tl.value_noise(scale=437.77, seed=21, interp="bicubic"), 437.77),
    ):
        dx, dy = noise.gradient()
        measured = mean_square(dx * dx + dy * dy, 1024) / scale**2
        assert abs(measured / MEAN_GRAD2[function] - 1) < 0.03, (function, measured)
    # 3D: over slices at every z, the z partial by a central difference
    scale, h, total = 301.3, 1e-3, []
    for k in range(8):
        z = (k + 0.5) / 8

        def at(dz, k=k, z=z):
            return tl.perlin(scale=scale, seed=k, at=(x, y, z + dz / scale))

        dx, dy = at(0.0).gradient()
        dz = (at(h) - at(-h)) * (0.5 / h)
        total.append(mean_square(dx * dx + dy * dy, 256) / scale**2 + mean_square(dz * dz, 256))
    assert abs(np.mean(total) / MEAN_GRAD2["tl_perlin3"] - 1) < 0.05, np.mean(total)


def test_antialiased_sums_differentiate():
    base = tl.perlin(scale=6, seed=2)
    for make in (tl.fbm, tl.turbulence, tl.ridged):
        f = make(base, octaves=5, antialias=True)
        dx, dy = f.gradient()
        together = tl.stack(f, dx, dy).render((32, 32))
        assert np.array_equal(together[..., 0], f.render((32, 32)))  # the jet's value
        assert np.isfinite(together).all() and np.abs(together[..., 1:]).max() > 0


def test_antialias_needs_a_lattice_noise_base():
    x, _ = tl.coords()
    with pytest.raises(ValueError, match="antialias=True needs"):
        tl.fbm(tl.voronoi(scale=4), antialias=True)
    with pytest.raises(ValueError, match="antialias=True needs"):
        tl.fbm(tl.sin(9 * x), antialias=True)
    with pytest.raises(TypeError, match="antialias must be"):
        tl.fbm(tl.perlin(), antialias="yes")


@pytest.mark.parametrize(
    "precision",
    [
        "float32",
        pytest.param("fast", marks=pytest.mark.slow),
        pytest.param("float64", marks=pytest.mark.slow),
    ],
)
def test_band_limited_sums_build_in_every_precision(precision):
    base = tl.perlin(scale=24, seed=3)
    for make in (tl.fbm, tl.turbulence, tl.ridged):
        f = make(base, octaves=6, antialias=True)
        got = f.render((16, 16), precision=precision)
        want = f.render((16, 16))
        assert_allclose(got, want, atol=2e-3)  # native exponentials in the weights
